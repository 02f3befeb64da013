/* Plans and tile energies (T§3, paper Sec. 6): E = (Em/24) int h^3 |n'|^2 L ds per tile, by
 * Gauss-Legendre panels (adaptive bisection, split at the s where a ruling switches boundary
 * pieces) or GSL's adaptive qag; a constant integrand (constant kappa, tau, kappa0 and a
 * boundary concentric with the crease, like the annulus) is integrated exactly from one
 * evaluation: model no more than the scene needs. */
#include "core/core.h"

#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_KINKS 256
#define BISECT_STACK 64

#define CF_REFKEY 10 /* the doubles of a reference crease's key (ref_key) */
struct cf_plan {
  const cf_problem *p;
  cf_refcrease *ref;       /* the reference crease of the left tile's sheet (of both, on one sheet) */
  cf_refcrease *ref_right; /* the right tile's own sheet (two sheets), or NULL */
  int ref_depends_on_t[2]; /* per sheet: in design mode kappa0 = kappa sin(gamma) moves with t */
  double ref_t[2];
  int n, m; /* Gauss-Legendre orders: value and (coarser) error estimate */
  double *xn, *wn, *xm, *wm;
  gsl_integration_workspace *ws;
  int closed[2];      /* constant integrand */
  int multi[2];       /* more than one piece, or pieces whose hit can switch: find kinks */
  double kinks[2][MAX_KINKS];
  size_t nkinks[2];
  /* interior table knots of the fields (per side: h differs), sorted: fixed breakpoints */
  size_t nknots[2];
  double *knots[2];
  double *brk;        /* breakpoints of the integral: knots and kinks of both tiles merged */
  /* context of the current evaluation (the GSL callback has only a void pointer) */
  double t;
  cf_side side;
  cf_status st;
  cf_side fail_side;
  double fail_s;
  int evals[2];
  double margin_rulings[2], margin_kappa; /* minima over the evaluated s */
  double margin_kappa_max;                /* and the maximum of the kappa margin (the largest fold angle) */
  double refkey[2][CF_REFKEY]; /* what each sheet's reference crease was built from (cf_plan_update) */
  double last_vt[2];  /* the ruling lengths of the last evaluation */
  double end_vt[2][2]; /* the ruling lengths at s1 and s2, per side */
  /* recording (cf_plan_record): unit thickness, every panel's nodes kept */
  int rec;
  cf_qnodes *recout;
  cf_qnode cur[2];     /* the node of the last evaluation, per side */
  cf_qnode pan[2][64]; /* the nodes of the current panel's n-point rule */
  double hx_err;       /* sheet thickness: the largest relative error estimate of a ruling mean */
  /* within one energy evaluation whose folded and reference fields are constant in s (to the
   * bit: constants, expressions without s, Legendre series of degree 0), the crease point and
   * the rulings are the same at every s: computed at the first s and kept (cp_cache) */
  int cp_cache, cp_have[2], r_have[2];
  cf_status cp_st[2];
  cf_crease_point cp0[2]; /* per sheet (one sheet: [0] for both tiles) */
  cf_ruling r0[2];
  /* straight segments (kappa = kappa0 = 0 on an interval) at seg_t: found by every energy
   * evaluation, kept for the tile points of a mesh at the same t (seg_valid: the list is current) */
  size_t nseg;
  struct straight_seg {
    double s[2];        /* ends; s[0] == s[1]: a zero at a crease end (no segment, an open end) */
    int curved[2];      /* a curved part lies beyond this end */
    double gamma[2][2]; /* [end][side]: the curved parts' limits of each tile's gamma at the ends */
    double alpha[2][2]; /* [end][side]: the limits of each tile's ruling angle there */
    double phi;         /* int tau ds over the segment: how far the Frenet frame turns about T */
  } seg[CF_MAX_STRAIGHT];
  int seg_valid;
  double seg_t;
};

/* The inputs of the reference crease; a constant kappa0 counts by value, an expression by
 * identity (a scan replaces it by a constant when it is an axis). */
/* A field in the key: a constant by its value, any other by its stamp (unique to the field and
 * its present values, so a parameter set in its expression or new coefficients count as a change;
 * the field's address did not, found by review) */
static double field_key(const cf_field *f, double s)
{
  double d[3] = {0, 0, 0};
  if (!f) return 0;
  if (cf_field_get_kind(f) == CF_FIELD_CONST) {
    cf_field_eval(f, s, 0, 0, d);
    return d[0];
  }
  unsigned long long st = cf_field_stamp(f);
  memcpy(&d[0], &st, sizeof st < sizeof d[0] ? sizeof st : sizeof d[0]);
  return d[0];
}

static void ref_key(const cf_problem *p, int side, double k[CF_REFKEY])
{
  cf_crease view;
  const cf_crease *c = cf_crease_side(&p->crease, side, &view);
  const cf_field *f = c->kappa0 ? c->kappa0 : c->gamma;
  k[0] = c->s1, k[1] = c->s2, k[2] = c->start[0], k[3] = c->start[1], k[4] = c->heading, k[5] = field_key(f, c->s1);
  k[6] = c->gamma ? 1 : 0, k[7] = (double)cf_field_get_kind(f);
  /* design mode: kappa0 = kappa sin(gamma), so the reference follows kappa too */
  k[8] = c->gamma ? field_key(c->kappa, c->s1) : 0;
  k[9] = c->gamma ? (double)cf_field_get_kind(c->kappa) : 0;
}

/* the reference crease of a tile's sheet */
static const cf_refcrease *side_ref(const cf_plan *pl, int side) { return side && pl->ref_right ? pl->ref_right : pl->ref; }

/* Each sheet's reference crease at t: rebuilt where it follows t (design mode) */
static cf_status refs_at(cf_plan *pl, double t)
{
  for (int k = 0; k < 2; k++) {
    cf_refcrease *r = k ? pl->ref_right : pl->ref;
    if (!r || !pl->ref_depends_on_t[k] || t == pl->ref_t[k]) continue;
    cf_crease view;
    cf_status st = cf_refcrease_update(r, cf_crease_side(&pl->p->crease, k, &view), t);
    if (st != CF_OK) return st;
    pl->ref_t[k] = t;
  }
  return CF_OK;
}

void cf_quad_opts_default(cf_quad_opts *o)
{
  o->method = CF_QUAD_GAUSS;
  o->nodes = 16;
  o->rtol = 1e-10;
  o->atol = 1e-300;
  o->max_panels = 4096;
  o->kink_samples = 64;
}

/* the side's letter: 0 A, 1 B (branches A, B, AB, BA) */
static int side_letter(cf_branch branch, cf_side side)
{
  static const unsigned char left[4] = {0, 1, 0, 1}, right[4] = {0, 1, 1, 0};
  return (side == CF_LEFT ? left : right)[(unsigned)branch & 3u];
}

int cf_side_surface(cf_branch branch, cf_side side)
{
  return (side_letter(branch, side) == 0) == (side == CF_LEFT) ? 1 : 2;
}

double cf_side_direction(cf_branch branch, cf_side side)
{
  return side_letter(branch, side) == 0 ? 1.0 : -1.0;
}

const char *cf_side_name(cf_side side) { return side == CF_LEFT ? "left" : "right"; }

const char *cf_branch_name(cf_branch branch)
{
  static const char *const names[4] = {"A", "B", "AB", "BA"};
  return (unsigned)branch < 4 ? names[branch] : "?";
}

cf_branch cf_branch_other(cf_branch branch) { return (cf_branch)((unsigned)branch ^ 1u); }

/* ---------------------------------------------------------------- the integrand */
/* The geometry of one side's ruling at a crease point (T§2). */
typedef struct {
  cf_ruling r;
  double e[2];  /* reference ruling e_sigma */
  double d;     /* the tile lies along d e_sigma */
  double vt;    /* ruling length */
  size_t piece; /* boundary piece hit (and root bracket for curves) */
  double x0[2]; /* the crease point */
} side_geom;

static cf_status geom(const cf_plan *pl, cf_side side, const cf_crease_point *cp, const double x0[2],
                      const double dir[2], const cf_ruling *rc, side_geom *g)
{
  const cf_problem *p = pl->p;
  g->d = cf_side_direction(p->branch, side);
  if (rc) g->r = *rc;
  else cf_ruling_eval(cp, cf_side_surface(p->branch, side), &g->r);
  double ct = dir[0], sn = dir[1], ca = g->r.ca, sa = g->r.a;
  /* e = cos(a) x0' - sin(a) p0 with x0' = (cos th, sin th), p0 = (-sin th, cos th) */
  g->e[0] = ca * ct + sa * sn;
  g->e[1] = ca * sn - sa * ct;
  double w[2] = {g->d * g->e[0], g->d * g->e[1]};
  g->x0[0] = x0[0];
  g->x0[1] = x0[1];
  cf_status st = cf_boundary_hit_id(&p->tile[side].boundary, x0, w, &g->vt, &g->piece);
  /* a ruling that meets the envelope of the rulings (a + d b v = 0 at v > 0) before any
   * boundary: the rulings cross inside the tile, which is the cause to report */
  if (st == CF_EMISS && g->r.b != 0.0 && -g->r.a / (g->d * g->r.b) > 0) st = CF_ECROSS;
  return st;
}

/* ---------------------------------------------------------------- sheet thickness */
/* Along a ruling |a + d b v| = A + B v > 0 (A = |a|, B = sign(a) d b), and u(v) = (1/L) int_0^v
 * dv'/(A + B v') maps [0, vt] onto [0, 1]: v(u) = (A/B) expm1(B u L), written with expm1(x)/x so
 * that b -> 0 (v = u vt) stays exact.  In u the ruling's weight 1/|a + d b v| is uniform, so
 * int_0^vt h^3 dv/|a + d b v| = L int_0^1 h(x(v(u)))^3 du: a smooth integrand (T§3: a thickness
 * that varies along the ruling breaks the log form, and this is its numerical integral). */
double cf_ruling_v(double A, double B, double L, double u)
{
  double x = B * u * L;
  double r = fabs(x) < 1e-8 ? 1 + 0.5 * x : expm1(x) / x;
  return A * u * L * r;
}

static double hx3(const cf_field *hx, const double x0[2], const double dir[2], double v, int *bad)
{
  double d[3];
  cf_field_eval(hx, x0[0] + v * dir[0], x0[1] + v * dir[1], 0, d);
  if (!(d[0] > 0) || !isfinite(d[0])) *bad = 1;
  return d[0] * d[0] * d[0];
}

cf_status cf_ruling_mean_h3(const cf_field *hx, const double x0[2], const double dir[2], double A, double B,
                            double L, double rtol, double *H, double *relerr)
{
  /* Gauss-Legendre 16 against 12 points on [0, 1], bisected (up to 64 pieces) until they agree */
  static const double x16[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
                                0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
  static const double w16[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
                                0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};
  static const double x12[6] = {0.1252334085114689, 0.3678314989981802, 0.5873179542866175,
                                0.7699026741943047, 0.9041172563704749, 0.9815606342467192};
  static const double w12[6] = {0.2491470458134028, 0.2334925365383548, 0.2031674267230659,
                                0.1600783285433462, 0.1069393259953184, 0.0471753363865118};
  double stack[64][2], sum = 0, err = 0;
  int top = 0, bad = 0, pieces = 0;
  stack[top][0] = 0;
  stack[top][1] = 1;
  top++;
  while (top > 0) {
    top--;
    double lo = stack[top][0], hi = stack[top][1], m = 0.5 * (lo + hi), hl = 0.5 * (hi - lo), qn = 0, qm = 0;
    for (int i = 0; i < 8; i++)
      for (int sg = -1; sg <= 1; sg += 2)
        qn += w16[i] * hx3(hx, x0, dir, cf_ruling_v(A, B, L, m + sg * hl * x16[i]), &bad);
    for (int i = 0; i < 6; i++)
      for (int sg = -1; sg <= 1; sg += 2)
        qm += w12[i] * hx3(hx, x0, dir, cf_ruling_v(A, B, L, m + sg * hl * x12[i]), &bad);
    if (bad) return CF_EINVAL;
    qn *= hl;
    qm *= hl;
    double e = fabs(qn - qm);
    if (e <= rtol * fabs(qn) || top + 2 > 64 || pieces + top + 2 > 64) {
      sum += qn;
      err += e;
      pieces++;
    } else {
      stack[top][0] = m;
      stack[top][1] = hi;
      top++;
      stack[top][0] = lo;
      stack[top][1] = m;
      top++;
    }
  }
  *H = sum;
  *relerr = sum > 0 ? err / sum : 0;
  return isfinite(sum) ? CF_OK : CF_ENONFINITE;
}

/* h^3 |n'|^2 L (T§3); with a sheet thickness, |n'|^2 L times the mean of h^3 along the ruling in u */
static cf_status value(cf_plan *pl, cf_side side, double s, const side_geom *g, double *f)
{
  double L;
  cf_status st = cf_ruling_length_integral(g->r.a, g->r.b, g->d, 0.0, g->vt, &L);
  if (st != CF_OK) return st;
  const cf_tile *tl = &pl->p->tile[side];
  double A = fabs(g->r.a), B = (g->r.a < 0 ? -1 : 1) * g->d * g->r.b;
  double dir[2] = {g->d * g->e[0], g->d * g->e[1]};
  double h3 = tl->thickness * tl->thickness * tl->thickness;
  if (pl->rec) {
    cf_qnode *q = &pl->cur[side];
    q->s = s;
    q->x0[0] = g->x0[0];
    q->x0[1] = g->x0[1];
    q->dir[0] = dir[0];
    q->dir[1] = dir[1];
    q->A = A;
    q->B = B;
    q->L = L;
    q->vt = g->vt;
    q->nprime2 = g->r.nprime2;
    h3 = 1.0;
  } else if (tl->h) {
    double hd[3];
    cf_field_eval(tl->h, s, pl->t, 0, hd);
    if (!(hd[0] > 0)) return hd[0] <= 0 ? CF_EINVAL : CF_ENONFINITE;
    h3 = hd[0] * hd[0] * hd[0];
  } else if (tl->hx) {
    double rel;
    st = cf_ruling_mean_h3(tl->hx, g->x0, dir, A, B, L, 0.1 * pl->p->quad.rtol, &h3, &rel);
    if (st != CF_OK) return st;
    if (rel > pl->hx_err) pl->hx_err = rel;
  }
  double val = h3 * g->r.nprime2 * L;
  if (!isfinite(val)) return CF_ENONFINITE;
  *f = val;
  return CF_OK;
}

/* The integrands of the sides in `mask` (bit 0 left, bit 1 right) at s: the crease
 * kinematics and the reference crease are evaluated once for both tiles.  On failure the
 * side and s are kept in the plan. */
/* f NULL: the geometry only (the hit pieces, the margins), not the integrand; ray (when not NULL)
 * gets each side's ruling as x0[0], x0[1], w[0], w[1] */
/* The crease point of a sheet (0: the left tile's or the only one, 1: the right tile's own) at s,
 * with the kappa margins; kept within one evaluation of a crease constant in s */
static cf_status sheet_point(cf_plan *pl, int sheet, cf_side side, double s, cf_crease_point *cp)
{
  cf_status st;
  cf_crease view;
  const cf_crease *c = cf_crease_side(&pl->p->crease, sheet, &view);
  if (pl->cp_cache) {
    if (!pl->cp_have[sheet]) {
      pl->cp_st[sheet] = cf_crease_eval(c, s, pl->t, &pl->cp0[sheet]);
      pl->cp_have[sheet] = 1;
    }
    *cp = pl->cp0[sheet];
    cp->s = s;
    st = pl->cp_st[sheet];
  } else {
    st = cf_crease_eval(c, s, pl->t, cp);
  }
  if (st == CF_OK || st == CF_EKAPPA || st == CF_EFLAT) {
    /* how far from |kappa0| = |kappa|, relative; negative when it cannot fold */
    double mk = (fabs(cp->kappa) - fabs(cp->kappa0)) / fabs(cp->kappa);
    if (mk < pl->margin_kappa) pl->margin_kappa = mk;
    if (mk > pl->margin_kappa_max) pl->margin_kappa_max = mk;
  }
  if (st != CF_OK) {
    pl->fail_side = side;
    pl->fail_s = s;
  }
  return st;
}

static cf_status eval_ray(cf_plan *pl, unsigned mask, double s, double f[2], size_t piece[2], double ray[2][4])
{
  cf_crease_point cp;
  int two = pl->ref_right != NULL, have = 0;
  cf_status st;
  double x0[2], th, dir[2];
  for (int side = 0; side < 2; side++) {
    if (!(mask & (1u << side))) continue;
    if (!have || two) {
      /* one sheet: one crease point for both tiles; two: each tile's own sheet */
      int sheet = two ? side : 0;
      if ((st = sheet_point(pl, sheet, (cf_side)side, s, &cp)) != CF_OK) return st;
      cf_refcrease_eval_dir(side_ref(pl, sheet), s, x0, &th, dir);
      have = 1;
    }
    side_geom g;
    const cf_ruling *rc = NULL;
    if (pl->cp_cache) {
      if (!pl->r_have[side]) {
        cf_ruling_eval(&cp, cf_side_surface(pl->p->branch, (cf_side)side), &pl->r0[side]);
        pl->r_have[side] = 1;
      }
      rc = &pl->r0[side];
    }
    st = geom(pl, (cf_side)side, &cp, x0, dir, rc, &g);
    if (st == CF_OK || st == CF_ECROSS) {
      /* 1 + q = J(vtilde)/J(0) at the ruling's end (or where it meets the envelope) */
      double opq = g.r.a != 0 ? (st == CF_OK ? (g.r.a + g.d * g.r.b * g.vt) / g.r.a : 0.0) : 0.0;
      if (opq < pl->margin_rulings[side]) pl->margin_rulings[side] = opq;
    }
    if (st == CF_OK && f) st = value(pl, (cf_side)side, s, &g, &f[side]);
    if (st != CF_OK) {
      pl->fail_side = (cf_side)side;
      pl->fail_s = s;
      return st;
    }
    if (piece) piece[side] = g.piece;
    if (ray) {
      ray[side][0] = g.x0[0], ray[side][1] = g.x0[1];
      ray[side][2] = g.d * g.e[0], ray[side][3] = g.d * g.e[1];
    }
    pl->last_vt[side] = g.vt;
    pl->evals[side]++;
  }
  return CF_OK;
}

static cf_status eval_at(cf_plan *pl, unsigned mask, double s, double f[2], size_t piece[2])
{
  return eval_ray(pl, mask, s, f, piece, NULL);
}

/* One side at one (s, t), outside an energy evaluation: the reference crease follows t (design
 * mode), then the crease point and the side's ruling geometry. */
static cf_status single(cf_plan *pl, cf_side side, double s, double t, cf_crease_point *cp,
                        double x0[2], side_geom *g)
{
  cf_status st = refs_at(pl, t);
  if (st != CF_OK) return st;
  pl->t = t;
  cf_crease view;
  st = cf_crease_eval(cf_crease_side(&pl->p->crease, side, &view), s, t, cp);
  if (st != CF_OK) return st;
  double th, dir[2];
  cf_refcrease_eval_dir(side_ref(pl, side), s, x0, &th, dir);
  return geom(pl, side, cp, x0, dir, NULL, g);
}

static cf_status planar_point(cf_plan *pl, cf_side side, double s, double t, double vfrac,
                              const cf_frame_point *fr, int fr_at_end, cf_tile_point *out, int *planar);

cf_status cf_plan_integrand(cf_plan *plan, cf_side side, double s, double t, double *f, double *vt)
{
  int planar;
  cf_tile_point tp;
  cf_status pst = planar_point(plan, side, s, t, 1.0, NULL, 0, &tp, &planar);
  if (pst != CF_OK || planar) {
    if (pst == CF_OK) *f = 0.0; /* a planar tile: no curvature, no energy */
    if (pst == CF_OK && vt) *vt = tp.vt;
    return pst;
  }
  cf_crease_point cp;
  double x0[2];
  side_geom g;
  cf_status st = single(plan, side, s, t, &cp, x0, &g);
  if (st == CF_OK) st = value(plan, side, s, &g, f);
  if (st == CF_OK && vt) *vt = g.vt;
  return st;
}

/* ---------------------------------------------------------------- planning */
static int field_const(const cf_field *f) { return !f || cf_field_is_const_in_s(f); }

/* Constant kappa, tau, kappa0 (or gamma), thickness, and a boundary that keeps vtilde
 * constant: one circle concentric with the circular crease, a line parallel to a straight
 * crease, or a constant length.  Then the integrand does not depend on s. */
static int integrand_is_constant(const cf_problem *p, cf_side side)
{
  cf_crease view;
  const cf_crease *c = cf_crease_side(&p->crease, side, &view);
  const cf_tile *tl = &p->tile[side];
  if (!field_const(c->kappa) || !field_const(c->tau) || !field_const(c->kappa0) ||
      !field_const(c->gamma) || !field_const(tl->h) || tl->hx || tl->boundary.n != 1)
    return 0;
  if (c->gamma) return 0; /* kappa0 = kappa sin(gamma): the reference circle moves with t */
  const cf_piece *pc = &tl->boundary.pieces[0];
  if (pc->kind == CF_PIECE_CONSTANT) return 1;
  double k0[3];
  cf_field_eval(c->kappa0, c->s1, 0, 0, k0);
  double px = -sin(c->heading), py = cos(c->heading);
  if (pc->kind == CF_PIECE_CIRCLE && k0[0] != 0.0) {
    double cx = c->start[0] + px / k0[0], cy = c->start[1] + py / k0[0];
    return hypot(pc->c[0] - cx, pc->c[1] - cy) <= 1e-14 * (1 + 1 / fabs(k0[0]));
  }
  if (pc->kind == CF_PIECE_LINE && k0[0] == 0.0) {
    double cr = pc->q[0] * sin(c->heading) - pc->q[1] * cos(c->heading);
    return fabs(cr) <= 1e-15 * hypot(pc->q[0], pc->q[1]);
  }
  return 0;
}

static int needs_kinks(const cf_problem *p, cf_side side)
{
  const cf_boundary *b = &p->tile[side].boundary;
  if (b->n > 1) return 1;
  return b->n == 1 && b->pieces[0].kind == CF_PIECE_CURVE;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* the fields a tile's integrand reads: the folded crease, its sheet's reference, its thickness */
static void side_fields(const cf_problem *p, cf_side side, const cf_field *f[5])
{
  cf_crease view;
  const cf_crease *c = cf_crease_side(&p->crease, side, &view);
  f[0] = c->kappa, f[1] = c->tau, f[2] = c->kappa0, f[3] = c->gamma, f[4] = p->tile[side].h;
}

static int has_tables(const cf_problem *p, cf_side side)
{
  const cf_field *f[5];
  side_fields(p, side, f);
  for (int i = 0; i < 5; i++)
    if (f[i] && cf_field_get_kind(f[i]) == CF_FIELD_TABLE) return 1;
  return 0;
}

static cf_status collect_knots(const cf_problem *p, cf_side side, double **out, size_t *n)
{
  const cf_field *f[5];
  side_fields(p, side, f);
  size_t total = 0;
  for (int i = 0; i < 5; i++) {
    const double *k;
    if (f[i]) total += cf_field_knots(f[i], &k);
  }
  *n = 0;
  *out = malloc((total ? total : 1) * sizeof **out);
  if (!*out) return CF_ENOMEM;
  for (int i = 0; i < 5; i++) {
    const double *k;
    size_t m = f[i] ? cf_field_knots(f[i], &k) : 0;
    for (size_t j = 0; j < m; j++)
      if (k[j] > p->crease.s1 && k[j] < p->crease.s2) (*out)[(*n)++] = k[j];
  }
  qsort(*out, *n, sizeof **out, cmp_double);
  size_t u = 0;
  for (size_t j = 0; j < *n; j++)
    if (u == 0 || (*out)[j] != (*out)[u - 1]) (*out)[u++] = (*out)[j];
  *n = u;
  return CF_OK;
}

static cf_status find_kinks(cf_plan *pl, cf_side side, double lo, double hi, int olo, int ohi);

static cf_status gl_table(int n, double **x, double **w)
{
  gsl_integration_glfixed_table *tb = gsl_integration_glfixed_table_alloc((size_t)n);
  *x = malloc((size_t)n * sizeof **x);
  *w = malloc((size_t)n * sizeof **w);
  if (!tb || !*x || !*w) {
    if (tb) gsl_integration_glfixed_table_free(tb);
    return CF_ENOMEM;
  }
  for (int i = 0; i < n; i++) gsl_integration_glfixed_point(-1, 1, (size_t)i, &(*x)[i], &(*w)[i], tb);
  gsl_integration_glfixed_table_free(tb);
  return CF_OK;
}

cf_status cf_plan_alloc(const cf_problem *p, cf_plan **out)
{
  *out = NULL;
  const cf_quad_opts *q = &p->quad;
  if (!(p->crease.s1 < p->crease.s2) || !p->crease.kappa || !p->crease.tau ||
      (!p->crease.kappa0) == (!p->crease.gamma) || (p->crease.right.kappa0 && p->crease.right.gamma) ||
      (unsigned)p->branch > 3u || (p->branch >= CF_BRANCH_AB && !cf_crease_two_sheets(&p->crease)) ||
      q->nodes < 2 || q->nodes > 64 ||
      !(q->rtol > 0) || !(q->atol > 0) || q->max_panels < 1 || q->kink_samples < 2 ||
      q->kink_samples > MAX_KINKS || !(p->modulus > 0) || !isfinite(p->modulus))
    return CF_EINVAL;
  for (int i = 0; i < 2; i++)
    if (p->tile[i].boundary.n == 0 || (!p->tile[i].h && !(p->tile[i].thickness > 0)))
      return CF_EINVAL;
  cf_plan *pl = calloc(1, sizeof *pl);
  if (!pl) return CF_ENOMEM;
  pl->p = p;
  pl->n = q->nodes;
  pl->m = (3 * q->nodes) / 4 > 1 ? (3 * q->nodes) / 4 : 1;
  cf_status st = gl_table(pl->n, &pl->xn, &pl->wn);
  if (st == CF_OK) st = gl_table(pl->m, &pl->xm, &pl->wm);
  if (st == CF_OK && q->method == CF_QUAD_ADAPTIVE) {
    pl->ws = gsl_integration_workspace_alloc((size_t)q->max_panels);
    if (!pl->ws) st = CF_ENOMEM;
  }
  /* in design mode kappa0 = kappa sin(gamma) moves with t when kappa does */
  int sheets = cf_crease_two_sheets(&p->crease) ? 2 : 1;
  for (int k = 0; k < sheets && st == CF_OK; k++) {
    cf_crease view;
    const cf_crease *c = cf_crease_side(&p->crease, k, &view);
    pl->ref_depends_on_t[k] = c->gamma != NULL;
    pl->ref_t[k] = p->t;
    st = cf_refcrease_alloc(c, p->t, k ? &pl->ref_right : &pl->ref);
    ref_key(p, k, pl->refkey[k]);
  }
  if (st != CF_OK) {
    cf_plan_free(pl);
    return st;
  }
  for (int i = 0; i < 2 && st == CF_OK; i++) {
    pl->closed[i] = integrand_is_constant(p, (cf_side)i);
    pl->multi[i] = needs_kinks(p, (cf_side)i);
    st = collect_knots(p, (cf_side)i, &pl->knots[i], &pl->nknots[i]);
  }
  if (st == CF_OK) {
    pl->brk = malloc((pl->nknots[0] + pl->nknots[1] + 2 * MAX_KINKS + 2) * sizeof *pl->brk);
    if (!pl->brk) st = CF_ENOMEM;
  }
  if (st != CF_OK) {
    cf_plan_free(pl);
    return st;
  }
  *out = pl;
  return CF_OK;
}

cf_status cf_plan_update(cf_plan *pl)
{
  const cf_problem *p = pl->p;
  if (!(p->crease.s1 < p->crease.s2)) return CF_EINVAL;
  /* the number of sheets is the plan's: a key cannot add or remove the right tile's sheet */
  if (cf_crease_two_sheets(&p->crease) != (pl->ref_right != NULL)) return CF_EINVAL;
  cf_status st = CF_OK;
  for (int k = 0; k < (pl->ref_right ? 2 : 1); k++) {
    double key[CF_REFKEY];
    ref_key(p, k, key);
    if (memcmp(key, pl->refkey[k], sizeof key) != 0 || (pl->ref_depends_on_t[k] && p->t != pl->ref_t[k])) {
      cf_crease view;
      st = cf_refcrease_update(k ? pl->ref_right : pl->ref, cf_crease_side(&p->crease, k, &view), p->t);
      if (st != CF_OK) return st;
      memcpy(pl->refkey[k], key, sizeof key);
      pl->ref_t[k] = p->t;
    }
  }
  pl->seg_valid = 0; /* the straight segments are found anew */
  for (int i = 0; i < 2; i++) {
    pl->closed[i] = integrand_is_constant(p, (cf_side)i);
    pl->multi[i] = needs_kinks(p, (cf_side)i);
    if (pl->nknots[i] == 0 && !has_tables(p, (cf_side)i)) continue; /* nothing to re-collect */
    free(pl->knots[i]);
    pl->knots[i] = NULL;
    st = collect_knots(p, (cf_side)i, &pl->knots[i], &pl->nknots[i]);
    if (st != CF_OK) return st;
  }
  double *nb = realloc(pl->brk, (pl->nknots[0] + pl->nknots[1] + 2 * MAX_KINKS + 2) * sizeof *nb);
  if (!nb) return CF_ENOMEM;
  pl->brk = nb;
  return CF_OK;
}

void cf_plan_free(cf_plan *pl)
{
  if (!pl) return;
  free(pl->xn);
  free(pl->wn);
  free(pl->xm);
  free(pl->wm);
  if (pl->ws) gsl_integration_workspace_free(pl->ws);
  cf_refcrease_free(pl->ref);
  cf_refcrease_free(pl->ref_right);
  free(pl->knots[0]);
  free(pl->knots[1]);
  free(pl->brk);
  free(pl);
}

/* ---------------------------------------------------------------- kinks */
/* The gap g(s) = v_from(s) - v_to(s) between the distances along the ruling at s to the piece hit
 * before the switch and to the one hit after it: negative on the `from` side, zero at the switch;
 * CF_EMISS when a piece is missed or is a curve (whose root brackets are ids of their own). */
static cf_status switch_gap(const cf_plan *pl, cf_side side, size_t from, size_t to, const double ray[4], double *g)
{
  const cf_boundary *bd = &pl->p->tile[side].boundary;
  size_t i = from >> 20, j = to >> 20;
  if (i >= bd->n || j >= bd->n || bd->pieces[i].kind == CF_PIECE_CURVE || bd->pieces[j].kind == CF_PIECE_CURVE)
    return CF_EMISS;
  double vi, vj;
  if (cf_boundary_piece_hit(bd, i, ray, ray + 2, &vi) != CF_OK || cf_boundary_piece_hit(bd, j, ray, ray + 2, &vj) != CF_OK)
    return CF_EMISS;
  *g = vi - vj;
  return isfinite(*g) ? CF_OK : CF_EMISS;
}

/* The switch point between s = *a (hit piece `from`) and *b (`to`, or any other piece), narrowed
 * to rounding (ray_a, ray_b: the rulings at the two ends): the bracket is always kept by the hit
 * piece itself, as a bisection would keep it,
 * so the point is the same floating-point transition.  Where both pieces are lines, circles,
 * segments or constants, each step goes to the Illinois regula falsi point of their gap g (smooth
 * in s, zero at the switch: superlinear, about 8 steps where bisection takes 50); a step that
 * does not halve the bracket, a gap that disagrees with the hit piece, or a curve piece falls back
 * to the midpoint. */
static cf_status switch_point(cf_plan *pl, cf_side side, size_t from, size_t to, const double ray_a[4],
                              const double ray_b[4], double *ap, double *bp)
{
  unsigned mask = 1u << side;
  double x[2] = {*ap, *bp}, g[2] = {NAN, NAN}; /* the bracket: x[0] hits `from`, x[1] does not */
  int secant = 1, last = -1, slow = 0, mid = 0;
  double ray[2][4];
  size_t pm[2];
  /* the gaps at the bracket's ends, from the samples' rulings */
  if (switch_gap(pl, side, from, to, ray_a, &g[0]) != CF_OK || switch_gap(pl, side, from, to, ray_b, &g[1]) != CF_OK ||
      !(g[0] < 0 && g[1] > 0))
    secant = 0;
  /* to rounding of s, and near s = 0 to rounding of the crease's length (a bracket at 0 would
   * otherwise narrow to the 200-step cap: found by review) */
  const cf_crease *cr = &pl->p->crease;
  double wmin = 4e-16 * fmax(fabs(x[0]) + fabs(x[1]), cr->s2 - cr->s1);
  for (int it = 0; it < 200 && x[1] - x[0] > wmin; it++) {
    double w0 = x[1] - x[0], c = 0.5 * (x[0] + x[1]);
    if (secant && !mid) {
      double r = x[0] - g[0] * (x[1] - x[0]) / (g[1] - g[0]);
      if (r > x[0] && r < x[1]) c = r;
    }
    mid = 0;
    cf_status st = eval_ray(pl, mask, c, NULL, pm, ray);
    if (st != CF_OK) return st;
    int k = pm[side] == from ? 0 : 1; /* the end that c replaces */
    double gc = NAN;
    /* a third piece, or the gap's rounding at the switch: bisect from here */
    if (secant && (switch_gap(pl, side, from, to, ray[side], &gc) != CF_OK || (k == 0) != (gc < 0))) secant = 0;
    /* Anderson-Bjorck: the end kept again has its value scaled by 1 - g_new/g_replaced (by 1/2
     * when that is not positive), which moves the next point across the root */
    if (secant && last == k) {
      double m = 1 - gc / g[k];
      g[1 - k] *= m > 0 ? m : 0.5;
    }
    x[k] = c;
    if (secant) g[k] = gc;
    last = k;
    /* three steps in a row that did not halve the bracket: the next one bisects */
    slow = x[1] - x[0] > 0.5 * w0 ? slow + 1 : 0;
    if (slow >= 3) mid = 1, slow = 0;
  }
  *ap = x[0], *bp = x[1];
  return CF_OK;
}

/* Sample s on [lo, hi], and where the hit piece changes, narrow to the switch point, to rounding
 * (switch_point; a switch where the ruling's length jumps -- a boundary that is not convex --
 * puts a jump in the integrand, whose panel end must be exact; where it is continuous, 1e-10
 * would do).  The narrowing needs the geometry only, not the integrand.  An open
 * end (olo, ohi: the end of a straight segment, where kappa = 0 and the rulings exist only as a
 * limit) is not sampled: the search starts at the first sample inside, so a switch closer to
 * that end than (hi - lo)/K is not split (its panel converges by bisection all the same). */
static cf_status find_kinks(cf_plan *pl, cf_side side, double lo, double hi, int olo, int ohi)
{
  const cf_crease *c = &pl->p->crease;
  int K = pl->p->quad.kink_samples;
  unsigned mask = 1u << side;
  size_t n = 0, prev = 0, pc[2];
  double sprev = lo, f[2], rprev[4] = {0, 0, 0, 0};
  int first = olo ? 1 : 0, last = ohi ? K - 1 : K;
  for (int i = first; i <= last; i++) {
    double s = i == K ? hi : lo + (hi - lo) * i / K;
    double ray[2][4];
    cf_status st = eval_ray(pl, mask, s, f, pc, ray);
    if (st != CF_OK) return st;
    if (i == 0 || i == K) pl->end_vt[i == K][side] = pl->last_vt[side]; /* for corner detection */
    if (i > first && pc[side] != prev && n < MAX_KINKS) {
      double a = sprev, b = s;
      st = switch_point(pl, side, prev, pc[side], rprev, ray[side], &a, &b);
      if (st != CF_OK) return st;
      /* a switch within 1e-9 of the crease's length of an end is not one: there a boundary piece
       * through the crease's end ties with the piece the rulings hit (a hit just behind the
       * ruling's start counts as v = 0), and the sliver it would split off, its integrand about 0
       * with a jump at its end, took tanh-sinh to its last level and failed (found by review) */
      double k = 0.5 * (a + b), tol = 1e-9 * (c->s2 - c->s1);
      if (k - lo > tol && hi - k > tol) pl->kinks[side][n++] = k;
    }
    prev = pc[side];
    sprev = s;
    memcpy(rprev, ray[side], sizeof rprev);
  }
  pl->nkinks[side] = n;
  return CF_OK;
}

/* ---------------------------------------------------------------- quadrature */
static cf_status rec_push(cf_qnodes *r, const cf_qnode *q)
{
  if (r->n == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 256;
    cf_qnode *v = realloc(r->v, cap * sizeof *v);
    if (!v) return CF_ENOMEM;
    r->v = v;
    r->cap = cap;
  }
  r->v[r->n++] = *q;
  return CF_OK;
}

/* keep the last evaluation's node of every side in mask with weight w */
static cf_status rec_mask(cf_plan *pl, unsigned mask, double w)
{
  for (int k = 0; k < 2; k++) {
    if (!(mask & (1u << k))) continue;
    cf_qnode q = pl->cur[k];
    q.w = w;
    cf_status st = rec_push(&pl->recout[k], &q);
    if (st != CF_OK) return st;
  }
  return CF_OK;
}

static cf_status gl(cf_plan *pl, unsigned mask, double a, double b, int n, const double *x,
                    const double *w, double q[2])
{
  double hl = 0.5 * (b - a), m = 0.5 * (a + b), sum[2] = {0, 0}, f[2] = {0, 0};
  int keep = pl->rec && n == pl->n;
  for (int i = 0; i < n; i++) {
    cf_status st = eval_at(pl, mask, m + hl * x[i], f, NULL);
    if (st != CF_OK) return st;
    if (keep)
      for (int k = 0; k < 2; k++) {
        pl->pan[k][i] = pl->cur[k];
        pl->pan[k][i].w = hl * w[i];
      }
    sum[0] += w[i] * f[0];
    sum[1] += w[i] * f[1];
  }
  q[0] = hl * sum[0];
  q[1] = hl * sum[1];
  return CF_OK;
}

/* Adaptive Gauss-Legendre panels on [a, b] for the sides in mask: accept a panel when the n-
 * and 3n/4-point rules agree to rtol (relative to the panel) or atol for every side; else
 * bisect.  The reported error is the sum of |Q_n - Q_m|, an upper estimate: for analytic
 * integrands Q_n converges geometrically, so its error is far below that of Q_m. */
static cf_status gauss_adaptive(cf_plan *pl, unsigned mask, double a, double b, double res[2],
                                double err[2], int *panels)
{
  const cf_quad_opts *o = &pl->p->quad;
  double stack[BISECT_STACK][2];
  int top = 0;
  stack[top][0] = a;
  stack[top][1] = b;
  top++;
  while (top > 0) {
    top--;
    double lo = stack[top][0], hi = stack[top][1], qn[2], qm[2], e[2] = {0, 0};
    cf_status st = gl(pl, mask, lo, hi, pl->n, pl->xn, pl->wn, qn);
    if (st == CF_OK) st = gl(pl, mask, lo, hi, pl->m, pl->xm, pl->wm, qm);
    if (st != CF_OK) return st;
    int accept = 1;
    for (int k = 0; k < 2; k++) {
      if (!(mask & (1u << k))) continue;
      e[k] = fabs(qn[k] - qm[k]);
      if (e[k] > fmax(o->rtol * fabs(qn[k]), o->atol * (hi - lo) / (b - a))) accept = 0;
    }
    if (!accept && (top + 2 > BISECT_STACK || *panels + 2 > o->max_panels ||
                    hi - lo < 1e-12 * (fabs(lo) + fabs(hi) + 1))) {
      accept = 1; /* cannot split further: keep the value, report the error honestly */
      pl->st = CF_EQUAD;
    }
    if (accept) {
      for (int k = 0; k < 2; k++) {
        res[k] += qn[k];
        err[k] += e[k];
        if (pl->rec && (mask & (1u << k))) {
          /* qn came from the n-point rule, whose nodes gl() kept; the m-point call that followed
           * does not overwrite them (it has fewer nodes and keep = 0) */
          for (int i = 0; i < pl->n; i++) {
            cf_status rs = rec_push(&pl->recout[k], &pl->pan[k][i]);
            if (rs != CF_OK) return rs;
          }
        }
      }
      (*panels)++;
    } else {
      double mid = 0.5 * (lo + hi);
      /* push the right half first so panels are summed left to right (deterministic) */
      stack[top][0] = mid;
      stack[top][1] = hi;
      top++;
      stack[top][0] = lo;
      stack[top][1] = mid;
      top++;
    }
  }
  return CF_OK;
}

/* Tanh-sinh (double exponential) on [a, b] for the sides in mask: s = a + (b - a)/2 (1 + x),
 * x = tanh(pi/2 sinh t), step h halved until two levels agree to rtol; the nodes crowd to the
 * ends doubly exponentially, so a square-root end (vtilde -> 0 at a tile corner) keeps
 * near-exponential convergence.  Points are placed by their distance to the nearer end, so
 * none falls on the end itself. */
static cf_status tanh_sinh(cf_plan *pl, unsigned mask, double a, double b, double res[2], double err[2])
{
  const cf_quad_opts *o = &pl->p->quad;
  double half = 0.5 * (b - a), prev[2] = {0, 0}, sum[2] = {0, 0}, f[2] = {0, 0};
  const double PI2 = 1.5707963267948966;
  /* level 0: h = 1 over t in [-T, T]; each level adds the odd multiples of h/2 */
  double h = 1.0, T = 3.5;
  size_t first[2] = {0, 0};
  if (pl->rec)
    for (int k = 0; k < 2; k++) first[k] = pl->recout[k].n;
  cf_status st = eval_at(pl, mask, a + half, f, NULL);
  if (st != CF_OK) return st;
  if (pl->rec && (st = rec_mask(pl, mask, PI2)) != CF_OK) return st;
  for (int k = 0; k < 2; k++) sum[k] = PI2 * f[k];
  for (int level = 0; level < 12; level++) {
    int step = level == 0 ? 1 : 2;
    double hh = level == 0 ? h : h / 2;
    for (int j = level == 0 ? 1 : 1; j * hh <= T; j += step) {
      double t = j * hh, u = PI2 * sinh(t), w = PI2 * cosh(t) / (cosh(u) * cosh(u));
      double d = (b - a) / (1 + exp(2 * u)); /* distance to the nearer end */
      if (!(d > 0) || w < 1e-300) break;
      for (int end = 0; end < 2; end++) {
        st = eval_at(pl, mask, end ? b - d : a + d, f, NULL);
        if (st != CF_OK) return st;
        if (pl->rec && (st = rec_mask(pl, mask, w)) != CF_OK) return st;
        for (int k = 0; k < 2; k++) sum[k] += w * f[k];
      }
    }
    if (level > 0) h /= 2;
    double cur[2] = {half * h * sum[0], half * h * sum[1]};
    int done = level >= 2;
    for (int k = 0; k < 2; k++)
      if ((mask & (1u << k)) && !(fabs(cur[k] - prev[k]) <= fmax(o->rtol * fabs(cur[k]), o->atol))) done = 0;
    if (done || level == 11) {
      for (int k = 0; k < 2; k++) {
        res[k] += cur[k];
        err[k] += fabs(cur[k] - prev[k]);
        if (pl->rec && (mask & (1u << k)))
          for (size_t i = first[k]; i < pl->recout[k].n; i++) pl->recout[k].v[i].w *= half * h;
      }
      if (!done) pl->st = CF_EQUAD;
      return CF_OK;
    }
    prev[0] = cur[0], prev[1] = cur[1];
  }
  return CF_OK;
}

static double gsl_cb(double s, void *data)
{
  cf_plan *pl = data;
  if (pl->st != CF_OK) return 0.0;
  double f[2] = {0, 0};
  cf_status st = eval_at(pl, 1u << pl->side, s, f, NULL);
  if (st != CF_OK) {
    pl->st = st;
    return 0.0;
  }
  return f[pl->side];
}

/* The integrals of the open (non-constant) sides over one curved interval [lo, hi] (the whole
 * crease unless it has straight segments), split at every kink and knot, added to res and err
 * (without Em/24); olo, ohi: an end of a straight segment, where the integrand is a limit and
 * is never evaluated. */
static cf_status integrate_range(cf_plan *pl, unsigned open, double lo, double hi, int olo, int ohi,
                                 double res[2], double err[2], int *panels, size_t nk[2], cf_energy *e,
                                 int *corner_seen)
{
  const cf_problem *p = pl->p;
  double f[2];
  for (int side = 0; side < 2; side++) {
    pl->nkinks[side] = 0;
    if ((open & (1u << side)) && pl->multi[side]) {
      cf_status st = find_kinks(pl, (cf_side)side, lo, hi, olo, ohi);
      if (st != CF_OK) return st;
    }
    nk[side] += pl->nkinks[side];
  }
  /* the ends are outside every Gauss node: check that the fold exists there too (the kink
   * search samples them already) */
  /* and a tile corner at an end (the boundary meets the crease: vtilde -> 0 like a square
   * root) takes tanh-sinh on the end segment, which keeps its convergence there */
  int corner_lo = 0, corner_hi = 0;
  {
    /* the kink search has evaluated its sides at both ends already */
    unsigned ends = open & ~((pl->multi[0] ? 1u : 0u) | (pl->multi[1] ? 2u : 0u));
    if (ends) {
      cf_status st = CF_OK;
      if (!olo) st = eval_at(pl, ends, lo, f, NULL);
      for (int side = 0; side < 2; side++)
        if (ends & (1u << side)) pl->end_vt[0][side] = pl->last_vt[side];
      if (st == CF_OK && !ohi) st = eval_at(pl, ends, hi, f, NULL);
      for (int side = 0; side < 2; side++)
        if (ends & (1u << side)) pl->end_vt[1][side] = pl->last_vt[side];
      if (st != CF_OK) return st;
    }
    double scale = p->crease.s2 - p->crease.s1;
    for (int side = 0; side < 2; side++)
      if (open & (1u << side)) {
        corner_lo |= !olo && pl->end_vt[0][side] <= 1e-9 * scale;
        corner_hi |= !ohi && pl->end_vt[1][side] <= 1e-9 * scale;
      }
  }
  size_t nb = 0;
  pl->brk[nb++] = lo;
  pl->brk[nb++] = hi;
  for (int side = 0; side < 2; side++) {
    if (!(open & (1u << side))) continue;
    for (size_t i = 0; i < pl->nkinks[side]; i++) pl->brk[nb++] = pl->kinks[side][i];
    for (size_t i = 0; i < pl->nknots[side]; i++)
      if (pl->knots[side][i] > lo && pl->knots[side][i] < hi) pl->brk[nb++] = pl->knots[side][i];
  }
  qsort(pl->brk, nb, sizeof *pl->brk, cmp_double);
  size_t u = 0;
  for (size_t i = 0; i < nb; i++)
    if (u == 0 || pl->brk[i] > pl->brk[u - 1]) pl->brk[u++] = pl->brk[i];
  nb = u;
  for (size_t i = 0; i + 1 < nb; i++) {
    double a = pl->brk[i], b = pl->brk[i + 1];
    if ((i == 0 && corner_lo) || (i + 2 == nb && corner_hi)) {
      cf_status st = tanh_sinh(pl, open, a, b, res, err);
      if (st != CF_OK) return st;
      (*panels)++;
      e->method = "tanh-sinh at a tile corner, gauss-legendre panels elsewhere";
      continue;
    }
    /* next to a straight segment's end (open: kappa = 0 there, the integrand only a limit, its
     * rulings ill-conditioned within ~1e-3 of it) CVODES, which evaluates its interval's ends and
     * steps close to them, cannot integrate: that piece takes the Gauss panels, whose nodes keep
     * away from the ends (found by review) */
    int open_end = (i == 0 && olo) || (i + 2 == nb && ohi);
    if (p->quad.method == CF_QUAD_GAUSS || pl->rec || (p->quad.method == CF_QUAD_CVODES && open_end)) {
      cf_status st = gauss_adaptive(pl, open, a, b, res, err, panels);
      if (st != CF_OK) return st;
      if (p->quad.method == CF_QUAD_CVODES) *corner_seen = 1, e->method = "gauss-legendre panels next to straight segments, cvodes quadrature elsewhere";
      continue;
    }
    if (p->quad.method == CF_QUAD_CVODES) {
      for (int side = 0; side < 2; side++) {
        if (!(open & (1u << side))) continue;
        double r = 0;
        long nst = 0;
        pl->side = (cf_side)side;
        cf_status cs = cf_cvodes_integrate(gsl_cb, pl, a, b, p->quad.rtol, p->quad.atol > 1e-250 ? p->quad.atol : 1e-30, &r, &nst);
        if (pl->st != CF_OK && pl->st != CF_EQUAD) return pl->st;
        if (cs != CF_OK) return cs;
        e->tile[side].panels += (int)nst;
        res[side] += r;
        /* CVODES controls the local error; 100 rtol |I| bounds the global error on the scenes of
         * docs/ACCURACY.md */
        err[side] += 100 * p->quad.rtol * fabs(r);
      }
      continue;
    }
    for (int side = 0; side < 2; side++) {
      if (!(open & (1u << side))) continue;
      double r = 0, ee = 0;
      gsl_function F = {gsl_cb, pl};
      pl->side = (cf_side)side;
      int gs = gsl_integration_qag(&F, a, b, p->quad.atol, p->quad.rtol, (size_t)p->quad.max_panels,
                                   GSL_INTEG_GAUSS21, pl->ws, &r, &ee);
      if (pl->st != CF_OK && pl->st != CF_EQUAD) return pl->st;
      if (gs != 0) pl->st = CF_EQUAD;
      e->tile[side].panels += (int)pl->ws->size;
      res[side] += r;
      err[side] += ee;
    }
  }
  if (!corner_lo && !corner_hi && !*corner_seen)
    e->method = p->quad.method == CF_QUAD_GAUSS      ? "gauss-legendre panels"
                : p->quad.method == CF_QUAD_ADAPTIVE ? "gsl qag (Gauss-Kronrod 21)"
                                                     : "cvodes quadrature";
  else
    *corner_seen = 1;
  return CF_OK;
}

/* The integrals of the open (non-constant) sides over the curved parts of [s1, s2]: the whole
 * crease, or the intervals between its straight segments (plan->seg), whose planar tiles store
 * no energy. */
static cf_status integrate_open(cf_plan *pl, unsigned open, cf_energy *e)
{
  const cf_problem *p = pl->p;
  const cf_crease *c = &p->crease;
  double res[2] = {0, 0}, err[2] = {0, 0};
  int panels = 0, corner = 0;
  size_t nk[2] = {0, 0};
  double lo = c->s1;
  int olo = 0;
  cf_status st = CF_OK;
  for (size_t k = 0; k <= pl->nseg && st == CF_OK; k++) {
    double hi = k < pl->nseg ? pl->seg[k].s[0] : c->s2;
    int ohi = k < pl->nseg;
    if (hi > lo) st = integrate_range(pl, open, lo, hi, olo, ohi, res, err, &panels, nk, e, &corner);
    if (k < pl->nseg) lo = pl->seg[k].s[1], olo = 1;
  }
  if (st != CF_OK) return st;
  double scale = p->modulus / 24.0;
  for (int side = 0; side < 2; side++) {
    if (!(open & (1u << side))) continue;
    cf_tile_energy *te = &e->tile[side];
    te->energy = scale * res[side];
    te->abserr = scale * err[side];
    if (p->quad.method == CF_QUAD_GAUSS || pl->rec) te->panels = panels;
    te->nkinks = nk[side];
    if (!isfinite(te->energy) || !isfinite(te->abserr)) {
      pl->fail_side = (cf_side)side;
      return CF_ENONFINITE;
    }
  }
  return CF_OK;
}

/* the fields of the crease give the same crease point at every s, to the bit */
static int bitwise_const_in_s(const cf_field *f)
{
  return !f || (cf_field_get_kind(f) != CF_FIELD_BERNSTEIN && cf_field_is_const_in_s(f));
}

static cf_status plan_energy(cf_plan *pl, double t, cf_energy *e);
/* ---------------------------------------------------------------- straight segments */
/* Where the folded crease is straight and was straight on the sheet (kappa = kappa0 = 0 on an
 * interval; in design mode kappa = 0, since kappa0 = kappa sin(gamma)), each tile is planar: its
 * two planes meet along the segment, their normals are the normals of the curved parts' last
 * rulings on either side, and they store no energy (paper Sec. 3, the remark after eq.
 * kappa0-1, and Fig. continuous_normal). */

/* kappa = kappa0 = 0 exactly at s: no tolerance (a field that vanishes on an interval gives
 * exact zeros there; one that only crosses zero is nonzero at the doubles next to its zero) */
static int straight_at(const cf_crease *c, double s, double t)
{
  double k[3];
  cf_field_eval(c->kappa, s, t, 0, k);
  if (k[0] != 0.0) return 0;
  /* and each sheet straight there: kappa0 = 0, or gamma given (kappa0 = kappa sin(gamma) = 0) */
  const cf_field *k0f[2] = {c->kappa0, c->right.kappa0};
  for (int i = 0; i < 2; i++) {
    if (!k0f[i]) continue;
    double k0[3];
    cf_field_eval(k0f[i], s, t, 0, k0);
    if (k0[0] != 0.0) return 0;
  }
  return 1;
}

/* The end of a straight run between a, where the predicate holds, and b, where it does not:
 * bisection on the exact predicate keeps that bracket, so it stops at the width of the rounding
 * of s (4e-16 of |s1| + |s2|), and returns a, the last s seen to be straight.  Nothing but the
 * representation of s limits it: the same argument as the boundary switch points (find_kinks).
 * (A zero of high order that underflows, kappa = s^3 at |s| < 1e-108, counts as a zero there;
 * that is below the stopping width unless the crease itself is that short.) */
static double straight_end(const cf_crease *c, double a, double b, double t)
{
  double tol = 4e-16 * (fabs(c->s1) + fabs(c->s2));
  for (int it = 0; it < 200 && fabs(b - a) > tol; it++) {
    double mid = 0.5 * (a + b);
    if (straight_at(c, mid, t))
      a = mid;
    else
      b = mid;
  }
  return a;
}

/* int tau ds over [a, b]: exact for a constant tau, else Gauss-Legendre panels (the plan's n- and
 * m-point rules) bisected until they agree to 1e-14 absolute */
static cf_status tau_integral(cf_plan *pl, double a, double b, double t, double *phi)
{
  const cf_field *tau = pl->p->crease.tau;
  double d[3];
  if (cf_field_is_const_in_s(tau)) {
    cf_field_eval(tau, a, t, 0, d);
    *phi = d[0] * (b - a);
    return isfinite(*phi) ? CF_OK : CF_ENONFINITE;
  }
  double stack[BISECT_STACK][2], sum = 0;
  int top = 0;
  stack[top][0] = a, stack[top][1] = b, top++;
  while (top > 0) {
    top--;
    double lo = stack[top][0], hi = stack[top][1], m = 0.5 * (lo + hi), hl = 0.5 * (hi - lo), qn = 0, qm = 0;
    for (int i = 0; i < pl->n; i++) cf_field_eval(tau, m + hl * pl->xn[i], t, 0, d), qn += pl->wn[i] * d[0];
    for (int i = 0; i < pl->m; i++) cf_field_eval(tau, m + hl * pl->xm[i], t, 0, d), qm += pl->wm[i] * d[0];
    qn *= hl, qm *= hl;
    if (!isfinite(qn) || !isfinite(qm)) return CF_ENONFINITE;
    if (fabs(qn - qm) <= 1e-14 || top + 2 > BISECT_STACK || hi - lo < 1e-12 * (fabs(lo) + fabs(hi) + 1)) {
      sum += qn;
    } else {
      stack[top][0] = m, stack[top][1] = hi, top++;
      stack[top][0] = lo, stack[top][1] = m, top++;
    }
  }
  *phi = sum;
  return CF_OK;
}

/* The curved part's limits at the end sE of a straight segment, from the side dir (+1: the curved
 * part is at s > sE): gamma from sE + dir delta and sE + 2 dir delta, delta = 2^-20 of the
 * crease, Richardson's 2 g(delta) - g(2 delta) (error O(delta^2) ~ 1e-12; gamma comes from
 * kappa0/kappa, a ratio without cancellation however small both are); the ruling angles from
 * three points H, 2H, 3H inside (H = 1/64 of the curved part), extrapolated quadratically
 * (3 a1 - 3 a2 + a3): closer in, gamma' / kappa loses its digits to cancellation (the rulings of a
 * crease about to straighten are ill-conditioned), so the bounding ruling of the mesh is an
 * extrapolation to about H^3, not a value to rounding. */
/* per sheet: each tile's own sheet gives its gamma (one sheet: the same for both tiles, its crease
 * points evaluated once); the five samples are sE + dir (k + 1) delta, k = 0, 1, then + dir (k + 1) H,
 * k = 0, 1, 2 */
static cf_status straight_limits(cf_plan *pl, double sE, double dir, double len, double t, double gamma[2],
                                 double alpha[2])
{
  const cf_problem *p = pl->p;
  double delta = ldexp(p->crease.s2 - p->crease.s1, -20);
  if (delta > 0.25 * len) delta = 0.25 * len;
  double H = len / 64;
  int two = pl->ref_right != NULL;
  for (int sheet = 0; sheet < (two ? 2 : 1); sheet++) {
    cf_crease view;
    const cf_crease *c = cf_crease_side(&p->crease, sheet, &view);
    double g[2], a[3][2];
    for (int k = 0; k < 5; k++) {
      double s = sE + dir * (k < 2 ? (k + 1) * delta : (k - 1) * H);
      cf_crease_point cp;
      cf_status st = cf_crease_eval(c, s, t, &cp);
      if (st != CF_OK) {
        pl->fail_side = (cf_side)sheet, pl->fail_s = s;
        return st;
      }
      if (k < 2) g[k] = cp.gamma;
      for (int side = 0; k >= 2 && side < 2; side++) {
        cf_ruling r;
        cf_ruling_eval(&cp, cf_side_surface(p->branch, (cf_side)side), &r);
        a[k - 2][side] = r.alpha;
      }
    }
    /* the tiles this sheet carries: both on one sheet, its own tile on two */
    for (int side = 0; side < 2; side++) {
      if (two && side != sheet) continue;
      gamma[side] = 2 * g[0] - g[1];
      alpha[side] = 3 * a[0][side] - 3 * a[1][side] + a[2][side];
    }
  }
  return CF_OK;
}

/* The straight segments of the crease at t into pl->seg: kink_samples + 1 samples of the exact
 * predicate, each run's ends bisected to rounding (straight_end); the curved parts' limits at
 * each end; and whether each segment closes.  A run of one sample that bisects to a single
 * point is an isolated zero (an inflection with matching zeros): inside the crease it is
 * integrated through as before; at a crease end it is kept as an empty segment, an end that the
 * quadrature does not evaluate.  A segment shorter than the sample spacing can be missed: a
 * quadrature node inside it then fails as `inflect`. */
static cf_status find_straight(cf_plan *pl, double t)
{
  const cf_problem *p = pl->p;
  const cf_crease *c = &p->crease;
  pl->nseg = 0;
  pl->seg_valid = 0;
  pl->seg_t = t;
  double d[3];
  if (cf_field_is_const_in_s(c->kappa)) {
    cf_field_eval(c->kappa, c->s1, t, 0, d);
    if (d[0] != 0.0) { /* the common case, and every crease of constant nonzero curvature */
      pl->seg_valid = 1;
      return CF_OK;
    }
  }
  if (c->kappa0 && cf_field_is_const_in_s(c->kappa0)) {
    cf_field_eval(c->kappa0, c->s1, t, 0, d);
    if (d[0] != 0.0) {
      pl->seg_valid = 1;
      return CF_OK;
    }
  }
  int K = p->quad.kink_samples;
  unsigned char flag[MAX_KINKS + 1];
  double sk[MAX_KINKS + 1];
  for (int i = 0; i <= K; i++) {
    sk[i] = i == K ? c->s2 : c->s1 + (c->s2 - c->s1) * i / K;
    flag[i] = (unsigned char)straight_at(c, sk[i], t);
  }
  for (int i = 0; i <= K; i++) {
    if (!flag[i] || (i > 0 && flag[i - 1])) continue;
    int j = i;
    while (j < K && flag[j + 1]) j++;
    double sa = i == 0 ? c->s1 : straight_end(c, sk[i], sk[i - 1], t);
    double sb = j == K ? c->s2 : straight_end(c, sk[j], sk[j + 1], t);
    if (sa == c->s1 && sb == c->s2) {
      pl->fail_side = CF_LEFT;
      pl->fail_s = c->s1;
      return CF_ESTRAIGHT; /* straight throughout: nothing fixes the angle of the two planes */
    }
    if (!(sb > sa) && sa != c->s1 && sb != c->s2) continue; /* an isolated zero inside */
    if (pl->nseg == CF_MAX_STRAIGHT) {
      pl->fail_side = CF_LEFT;
      pl->fail_s = sa;
      return CF_EINVAL;
    }
    struct straight_seg *g = &pl->seg[pl->nseg++];
    memset(g, 0, sizeof *g);
    g->s[0] = sa, g->s[1] = sb;
    g->curved[0] = sa > c->s1, g->curved[1] = sb < c->s2;
    i = j;
  }
  /* the limits need each curved part's extent: from the previous segment (or s1) to the next */
  for (size_t k = 0; k < pl->nseg; k++) {
    struct straight_seg *g = &pl->seg[k];
    for (int end = 0; end < 2; end++) {
      if (!g->curved[end]) continue;
      double other = end == 0 ? (k > 0 ? pl->seg[k - 1].s[1] : c->s1) : (k + 1 < pl->nseg ? pl->seg[k + 1].s[0] : c->s2);
      double len = fabs(g->s[end] - other);
      cf_status st = straight_limits(pl, g->s[end], end == 0 ? -1.0 : 1.0, len, t, g->gamma[end], g->alpha[end]);
      if (st != CF_OK) return st;
    }
    cf_status st = tau_integral(pl, g->s[0], g->s[1], t, &g->phi);
    if (st != CF_OK) {
      pl->fail_side = CF_LEFT, pl->fail_s = g->s[0];
      return st;
    }
    if (g->curved[0] && g->curved[1]) {
      /* In the Frenet frame (P, B) at s_a the frame at s_b is turned by phi about T, so surface
       * 1's normal cos(g) p + sin(g) b arrives at the angle g_b + phi and surface 2's
       * -cos(g) p + sin(g) b at g_b - phi: each tile's plane closes when its angle equals g_a
       * (mod 2 pi), that is g_a = g_b and phi = 0 (mod 2 pi). */
      for (int side = 0; side < 2; side++) {
        double dg = g->gamma[0][side] - g->gamma[1][side];
        double mis = cf_side_surface(p->branch, (cf_side)side) == 1 ? fabs(remainder(dg - g->phi, 2 * CF_PI))
                                                                    : fabs(remainder(dg + g->phi, 2 * CF_PI));
        if (!(mis <= CF_STRAIGHT_TOL)) {
          pl->fail_side = (cf_side)side;
          pl->fail_s = g->s[0];
          return CF_ESTRAIGHT;
        }
      }
    }
  }
  pl->seg_valid = 1;
  return CF_OK;
}

/* The straight segment that holds s (inclusive), or NULL.  An end is the last s seen straight,
 * within the bisection's width w of the true end: an s beyond it by less than w that is straight
 * too (a mesh's grid point on the true end) belongs to the segment. */
static const struct straight_seg *seg_at(const cf_plan *pl, double s)
{
  const cf_crease *c = &pl->p->crease;
  double w = 4e-16 * (fabs(c->s1) + fabs(c->s2));
  for (size_t k = 0; k < pl->nseg; k++) {
    const struct straight_seg *g = &pl->seg[k];
    if (s >= g->s[0] && s <= g->s[1]) return g;
    if (s >= g->s[0] - w && s <= g->s[1] + w && straight_at(c, s, pl->seg_t)) return g;
  }
  return NULL;
}

cf_status cf_plan_energy(cf_plan *pl, double t, cf_energy *e)
{
  const cf_crease *c = &pl->p->crease;
  pl->cp_cache = bitwise_const_in_s(c->kappa) && bitwise_const_in_s(c->tau) && bitwise_const_in_s(c->kappa0) &&
                 bitwise_const_in_s(c->gamma) && bitwise_const_in_s(c->right.kappa0) && bitwise_const_in_s(c->right.gamma);
  pl->cp_have[0] = pl->cp_have[1] = pl->r_have[0] = pl->r_have[1] = 0;
  cf_status st = plan_energy(pl, t, e);
  pl->cp_cache = 0; /* the other entry points evaluate afresh: the problem may change between calls */
  return st;
}

static cf_status plan_energy(cf_plan *pl, double t, cf_energy *e)
{
  memset(e, 0, sizeof *e);
  e->method = "none";
  const cf_problem *p = pl->p;
  const cf_crease *c = &p->crease;
  if (!isfinite(t)) {
    e->status = CF_EINVAL;
    return e->status;
  }
  pl->t = t;
  pl->st = CF_OK;
  pl->fail_side = CF_LEFT;
  pl->fail_s = c->s1;
  pl->evals[0] = pl->evals[1] = 0;
  pl->margin_rulings[0] = pl->margin_rulings[1] = pl->margin_kappa = INFINITY;
  pl->margin_kappa_max = -INFINITY;
  pl->hx_err = 0;
  cf_status st = refs_at(pl, t);
  if (st == CF_OK) st = find_straight(pl, t);
  if (st == CF_OK)
    for (size_t k = 0; k < pl->nseg; k++)
      if (pl->seg[k].s[1] > pl->seg[k].s[0]) {
        e->straight[e->nstraight][0] = pl->seg[k].s[0];
        e->straight[e->nstraight][1] = pl->seg[k].s[1];
        e->nstraight++;
      }
  unsigned open = 0;
  for (int side = 0; side < 2 && st == CF_OK; side++) {
    cf_tile_energy *te = &e->tile[side];
    te->side = (cf_side)side;
    te->surface = cf_side_surface(p->branch, (cf_side)side);
    if (!pl->closed[side] || pl->rec) {
      open |= 1u << side;
      continue;
    }
    double f[2], len = c->s2 - c->s1;
    st = eval_at(pl, 1u << side, c->s1 + 0.5 * len, f, NULL);
    if (st != CF_OK) break;
    te->energy = p->modulus / 24.0 * f[side] * len;
    te->abserr = 8 * 2.220446049250313e-16 * te->energy; /* rounding of a few operations */
    te->panels = 1;
    e->method = "constant integrand (exact)";
  }
  if (st == CF_OK && open) st = integrate_open(pl, open, e);
  if (st == CF_OK && pl->st != CF_OK) st = pl->st; /* CF_EQUAD: a panel missed its tolerance */
  for (int side = 0; side < 2; side++) {
    e->tile[side].evals = pl->evals[side];
    e->tile[side].margin_rulings = pl->margin_rulings[side];
  }
  e->margin_kappa = pl->margin_kappa;
  e->margin_kappa_max = pl->margin_kappa_max;
  if (st == CF_OK) {
    for (int side = 0; side < 2; side++) /* a sheet thickness: its ruling means' error estimate */
      if (p->tile[side].hx && !pl->rec) e->tile[side].abserr += pl->hx_err * e->tile[side].energy;
    /* an energy beyond doubles (a modulus near 1e308, say): a status, as every failure, never an
     * inf or NaN result */
    if (!isfinite(e->tile[0].energy + e->tile[1].energy) || !isfinite(e->tile[0].abserr + e->tile[1].abserr)) {
      st = CF_ENONFINITE;
      pl->fail_side = isfinite(e->tile[0].energy) && isfinite(e->tile[0].abserr) ? CF_RIGHT : CF_LEFT;
      pl->fail_s = c->s1;
    }
  }
  if (st != CF_OK) {
    e->status = st;
    e->fail_side = pl->fail_side;
    e->fail_s = pl->fail_s;
    for (int side = 0; side < 2; side++) e->tile[side].energy = e->tile[side].abserr = 0; /* never half-valid */
    return st;
  }
  e->total = e->tile[0].energy + e->tile[1].energy;
  e->abserr = e->tile[0].abserr + e->tile[1].abserr;
  e->status = CF_OK;
  return CF_OK;
}

const cf_problem *cf_plan_problem(const cf_plan *pl) { return pl->p; }
int cf_plan_closed(const cf_plan *pl, int side) { return pl->closed[side]; }

cf_status cf_plan_record(cf_plan *pl, double t, int nodes, cf_qnodes rec[2], cf_energy *e)
{
  if (nodes < 2 || nodes > 64) return CF_EINVAL;
  int n0 = pl->n, m0 = pl->m;
  double *xn = pl->xn, *wn = pl->wn, *xm = pl->xm, *wm = pl->wm;
  pl->n = nodes;
  pl->m = (3 * nodes) / 4 > 1 ? (3 * nodes) / 4 : 1;
  cf_status st = gl_table(pl->n, &pl->xn, &pl->wn);
  if (st == CF_OK) st = gl_table(pl->m, &pl->xm, &pl->wm);
  if (st == CF_OK) {
    for (int k = 0; k < 2; k++) rec[k].n = 0;
    pl->rec = 1;
    pl->recout = rec;
    st = cf_plan_energy(pl, t, e);
    pl->rec = 0;
    pl->recout = NULL;
  }
  free(pl->xn);
  free(pl->wn);
  free(pl->xm);
  free(pl->wm);
  pl->n = n0, pl->m = m0, pl->xn = xn, pl->wn = wn, pl->xm = xm, pl->wm = wm;
  return st;
}

/* The plan's straight segments at t: those of the last energy at t, else found anew */
static cf_status segments_at(cf_plan *pl, double t)
{
  cf_status st = refs_at(pl, t);
  if (st != CF_OK) return st;
  if (!pl->seg_valid || pl->seg_t != t) return find_straight(pl, t);
  return CF_OK;
}

cf_status cf_plan_straight_at(cf_plan *pl, double s, double t, int *on, double *s_end)
{
  *on = 0;
  cf_status st = segments_at(pl, t);
  if (st != CF_OK) {
    *on = (int)pl->fail_side; /* where the search failed: the side and s it names */
    *s_end = pl->fail_s;
    return st;
  }
  const struct straight_seg *g = seg_at(pl, s);
  if (g) {
    *on = 1;
    *s_end = g->s[g->curved[0] ? 0 : 1];
  }
  return CF_OK;
}

/* A point of a planar tile on a straight segment (planar = 1), or planar = 0 when s is on no
 * straight segment.  fr: the frame at s, or (fr_at_end) at the segment's bounding end s_E. */
static cf_status planar_point(cf_plan *pl, cf_side side, double s, double t, double vfrac,
                              const cf_frame_point *fr, int fr_at_end, cf_tile_point *out, int *planar)
{
  *planar = 0;
  cf_status st0 = segments_at(pl, t);
  if (st0 != CF_OK) return st0;
  const struct straight_seg *g = seg_at(pl, s);
  if (!g) return CF_OK;
  *planar = 1;
  const cf_problem *p = pl->p;
  int E = g->curved[0] ? 0 : 1; /* the end whose curved part gives the plane */
  double alpha = g->alpha[E][side];
  if (g->curved[0] && g->curved[1] && g->s[1] > g->s[0])
    alpha = g->alpha[0][side] + (g->alpha[1][side] - g->alpha[0][side]) * (s - g->s[0]) / (g->s[1] - g->s[0]);
  double x0[2], th;
  cf_refcrease_eval(side_ref(pl, side), s, x0, &th);
  double ct = cos(th), sn = sin(th), ca = cos(alpha), sa = sin(alpha), d = cf_side_direction(p->branch, side);
  double e[2] = {ca * ct + sa * sn, ca * sn - sa * ct}, w[2] = {d * e[0], d * e[1]}, vt;
  size_t piece;
  cf_status st = cf_boundary_hit_id(&p->tile[side].boundary, x0, w, &vt, &piece);
  if (st != CF_OK) return st;
  double v = vfrac * vt;
  out->vt = vt;
  out->x[0] = x0[0] + v * w[0];
  out->x[1] = x0[1] + v * w[1];
  out->lambda2 = 0.0;
  if (fr) {
    /* the Frenet frame at the bounding end s_E: given, or (p, b) at s turned by int_s^{s_E} tau
     * about T (T is constant on the segment) */
    double phi = 0, sE = g->s[E], y0[3];
    if (!fr_at_end) {
      st = s <= sE ? tau_integral(pl, s, sE, t, &phi) : tau_integral(pl, sE, s, t, &phi);
      if (st != CF_OK) return st;
      if (s > sE) phi = -phi;
    }
    for (int i = 0; i < 3; i++) y0[i] = fr_at_end ? fr->y[i] + (s - sE) * fr->T[i] : fr->y[i];
    double cf = cos(phi), sf = sin(phi), cg = cos(g->gamma[E][side]), sg = sin(g->gamma[E][side]);
    double sgn = cf_side_surface(p->branch, side) == 1 ? 1.0 : -1.0;
    for (int i = 0; i < 3; i++) {
      double pE = cf * fr->p[i] + sf * fr->b[i], bE = -sf * fr->p[i] + cf * fr->b[i];
      double n = sgn * cg * pE + sg * bE;
      double nxT = sg * pE - sgn * cg * bE; /* n x T */
      out->n[i] = n;
      out->y[i] = y0[i] + v * d * (ca * fr->T[i] - sa * nxT);
    }
  }
  return CF_OK;
}

cf_status cf_plan_tile_point(cf_plan *pl, cf_side side, double s, double t, double vfrac,
                             const cf_frame_point *fr, cf_tile_point *out)
{
  int planar;
  cf_status pst = planar_point(pl, side, s, t, vfrac, fr, 0, out, &planar);
  if (pst != CF_OK || planar) return pst;
  cf_crease_point cp;
  double x0[2];
  side_geom g;
  cf_status st = single(pl, side, s, t, &cp, x0, &g);
  if (st != CF_OK) return st;
  const cf_ruling *r = &g.r;
  double d = g.d, v = vfrac * g.vt;
  double J = r->a + d * r->b * v;
  if (J == 0.0 || (r->a + d * r->b * g.vt) * r->a <= 0) return r->a == 0 ? CF_ETANGENT : CF_ECROSS;
  out->vt = g.vt;
  out->x[0] = x0[0] + v * d * g.e[0];
  out->x[1] = x0[1] + v * d * g.e[1];
  out->lambda2 = r->nprime2 / (J * J);
  if (fr) {
    int surface = cf_side_surface(pl->p->branch, side);
    double cg = cp.cg, sg = cp.sg, ca = r->ca, sa = r->a;
    double sgn = surface == 1 ? 1.0 : -1.0;
    for (int i = 0; i < 3; i++) {
      double n = sgn * cg * fr->p[i] + sg * fr->b[i];
      double nxT = sg * fr->p[i] - sgn * cg * fr->b[i]; /* n x T */
      double tv = ca * fr->T[i] - sa * nxT;
      out->n[i] = n;
      out->y[i] = fr->y[i] + v * d * tv;
    }
  }
  return CF_OK;
}

cf_status cf_plan_planar_point(cf_plan *pl, cf_side side, double s, double t, double vfrac,
                               const cf_frame_point *fr_end, cf_tile_point *out)
{
  int planar;
  cf_status st = planar_point(pl, side, s, t, vfrac, fr_end, 1, out, &planar);
  return st == CF_OK && !planar ? CF_EINVAL : st;
}
