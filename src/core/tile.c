/* Tile boundaries in the reference plane and the ruling length vtilde(s) (T§2): the
 * distance from the crease along a ruling to the nearest boundary piece, in closed form for
 * circles, lines, constants and segments, by root bracketing for parametric curves. */
#include "core/core.h"

#include <math.h>
#include <stdlib.h>

/* Roots within EPS_V of the ruling's start count as hits at v = 0 (the crease touching its
 * boundary at a tile corner), not as misses caused by rounding. */
#define EPS_V 1e-13

void cf_boundary_clear(cf_boundary *b)
{
  for (size_t i = 0; i < b->n; i++) {
    cf_field_free(b->pieces[i].x);
    cf_field_free(b->pieces[i].y);
  }
  free(b->pieces);
  b->pieces = NULL;
  b->n = 0;
}

static int take(double v, double *best)
{
  if (!(v > -EPS_V) || !isfinite(v)) return 0;
  if (v < 0) v = 0;
  if (v < *best) {
    *best = v;
    return 1;
  }
  return 0;
}

static void hit_circle(const cf_piece *p, const double x[2], const double w[2], double *best,
                       int *hit)
{
  double d0 = x[0] - p->c[0], d1 = x[1] - p->c[1];
  double beta = d0 * w[0] + d1 * w[1];
  double gam = (d0 - p->r) * (d0 + p->r) + d1 * d1; /* |d|^2 - r^2 */
  double disc = beta * beta - gam;
  if (disc < 0) return;
  double sq = sqrt(disc);
  /* the two roots -beta -+ sq, each in its cancellation-free form */
  double vA, vB;
  if (beta > 0) {
    vA = -beta - sq;
    vB = -gam / (beta + sq);
  } else {
    vB = -beta + sq;
    vA = (sq - beta) > 0 ? gam / (sq - beta) : -beta;
  }
  if (take(vA, best)) *hit = 1;
  if (take(vB, best)) *hit = 1;
}

/* x + v w = p + u (q - p) */
static int ray_line(const double x[2], const double w[2], const double p[2], const double dq[2],
                    double *v, double *u)
{
  double det = dq[0] * w[1] - dq[1] * w[0];
  if (det == 0.0) return 0;
  double r0 = p[0] - x[0], r1 = p[1] - x[1];
  *v = (dq[0] * r1 - dq[1] * r0) / det;
  *u = (w[0] * r1 - w[1] * r0) / det;
  return 1;
}

static double curve_g(const cf_piece *p, double u, const double x[2], const double w[2],
                      double *v)
{
  double X[3], Y[3];
  cf_field_eval(p->x, u, 0, 0, X);
  cf_field_eval(p->y, u, 0, 0, Y);
  *v = (X[0] - x[0]) * w[0] + (Y[0] - x[1]) * w[1];
  return w[0] * (Y[0] - x[1]) - w[1] * (X[0] - x[0]);
}

static void hit_curve(const cf_piece *p, const double x[2], const double w[2], double *best,
                      int *hit, size_t *bracket)
{
  int n = p->samples > 1 ? p->samples : 64;
  double v, ua = p->u1, ga = curve_g(p, ua, x, w, &v);
  if (ga == 0.0 && take(v, best)) *hit = 1, *bracket = 0;
  for (int i = 1; i <= n; i++) {
    double ub = p->u1 + (p->u2 - p->u1) * i / n, vb, gb = curve_g(p, ub, x, w, &vb);
    if (gb == 0.0 && take(vb, best)) *hit = 1, *bracket = (size_t)i;
    if (isfinite(ga) && isfinite(gb) && ga * gb < 0) {
      /* Illinois regula falsi on the bracket: superlinear and never leaves it */
      double a = ua, b = ub, fa = ga, fb = gb, c = a, vc = 0;
      int side = 0;
      for (int it = 0; it < 200 && fabs(b - a) > 1e-15 * (fabs(a) + fabs(b) + 1e-300); it++) {
        c = (a * fb - b * fa) / (fb - fa);
        double fc = curve_g(p, c, x, w, &vc);
        if (fc == 0.0) break;
        if (fc * fb < 0) {
          a = b;
          fa = fb;
          if (side == -1) fa *= 0.5;
          side = -1;
        } else {
          if (side == 1) fa *= 0.5;
          side = 1;
        }
        b = c;
        fb = fc;
      }
      curve_g(p, c, x, w, &vc);
      if (take(vc, best)) *hit = 1, *bracket = (size_t)i;
    }
    ua = ub;
    ga = gb;
  }
}

cf_status cf_boundary_hit(const cf_boundary *b, const double x[2], const double w[2], double *v,
                          size_t *piece)
{
  size_t id;
  cf_status st = cf_boundary_hit_id(b, x, w, v, &id);
  if (st == CF_OK && piece) *piece = id >> 20;
  return st;
}

/* piece p's nearest hit of the ray x + v w (v >= 0) into *best when nearer; 1 if it hit */
static int piece_hit(const cf_piece *p, const double x[2], const double w[2], double *best, size_t *bracket)
{
  int hit = 0;
  double vv, u;
  switch (p->kind) {
  case CF_PIECE_CIRCLE: hit_circle(p, x, w, best, &hit); break;
  case CF_PIECE_LINE:
    if (ray_line(x, w, p->p, p->q, &vv, &u) && take(vv, best)) hit = 1;
    break;
  case CF_PIECE_CONSTANT:
    if (take(p->length, best)) hit = 1;
    break;
  case CF_PIECE_SEGMENT: {
    double dq[2] = {p->q[0] - p->p[0], p->q[1] - p->p[1]};
    if (ray_line(x, w, p->p, dq, &vv, &u) && u >= -1e-14 && u <= 1 + 1e-14 && take(vv, best)) hit = 1;
    break;
  }
  case CF_PIECE_CURVE: hit_curve(p, x, w, best, &hit, bracket); break;
  }
  return hit;
}

/* As cf_boundary_hit, with an id that also changes when the ruling's hit on a curve moves to
 * another root bracket (a non-convex curve: vtilde jumps or kinks there): piece << 20 | bracket. */
cf_status cf_boundary_hit_id(const cf_boundary *b, const double x[2], const double w[2], double *v,
                             size_t *id)
{
  double best = INFINITY;
  size_t which = 0, bracket = 0, which_bracket = 0;
  for (size_t i = 0; i < b->n; i++) {
    const cf_piece *p = &b->pieces[i];
    if (piece_hit(p, x, w, &best, &bracket)) {
      which = i;
      which_bracket = p->kind == CF_PIECE_CURVE ? bracket : 0;
    }
  }
  if (!isfinite(best)) return CF_EMISS;
  *v = best;
  *id = (which << 20) | which_bracket;
  return CF_OK;
}

/* Piece i alone: the distance v >= 0 along the ray to its nearest point, CF_EMISS when the ray
 * misses it.  The switch-point search interpolates the difference of two pieces' distances,
 * which is smooth in s where each is, and vanishes where the nearest piece changes. */
cf_status cf_boundary_piece_hit(const cf_boundary *b, size_t i, const double x[2], const double w[2], double *v)
{
  double best = INFINITY;
  size_t bracket = 0;
  if (i >= b->n || !piece_hit(&b->pieces[i], x, w, &best, &bracket) || !isfinite(best)) return CF_EMISS;
  *v = best;
  return CF_OK;
}
