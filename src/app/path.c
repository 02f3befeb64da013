/* Minimum-energy folding paths (paper Sec. 6.2): a path of folded-crease states from a start
 * (the flat sheet by default) to an end state, through images joined by a Catmull-Rom spline
 * in the state space; each state is the Legendre coefficients of kappa(s) and tau(s).  NLopt
 * minimises the barrier (epigraph form) or the energy integrated along the path, under the
 * constraints that every sample of the path (images and points inside every segment) is an
 * isometric fold with margins; every result is re-checked on a dense sampling.  A graph
 * search on a grid is the exact reference for two-parameter problems.  The only file that
 * touches NLopt. */
#define _POSIX_C_SOURCE 200809L
#include "app/app.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void cf_path_opts_default(cf_path_opts *o)
{
  memset(o, 0, sizeof *o);
  o->objective = CF_PATH_BARRIER;
  o->images = 16;
  o->modes_kappa = o->modes_tau = 1;
  o->samples = 4;
  o->margin_rulings = 0.01;
  o->margin_kappa = 0.0;
  o->max_fold_angle = NAN;
  o->algorithm = "LD_SLSQP";
  o->local_algorithm = "LD_MMA";
  o->xtol_rel = 1e-6;
  o->ftol_rel = 1e-10;
  o->maxeval = 2000;
  o->maxtime = 60;
  o->seed = 1;
  o->recheck = 32;
  o->fd_step = 1e-6;
  o->reference_n = 0;
  o->t_end = NAN;
  o->self_gap = -1; /* negative: 1 % of the crease length */
  o->tile_gap = -1;  /* negative: not an optimiser constraint (the re-check still requires that
                      * the tiles do not cross) */
  o->kappa_lo = o->kappa_hi = o->tau_lo = o->tau_hi = NAN; /* derived from the end points */
}

/* ---------------------------------------------------------------- states */
#define NSELF 97 /* crease points for self-intersection (not a helix), one Magnus pass; each close
                   * pair is then refined by Gauss-Newton on their Hermite interpolant (refine_pair) */

typedef struct {
  cf_problem q;     /* a copy whose kappa and tau are Legendre series */
  cf_plan *plan;
  cf_frame *frame;  /* Magnus, fixed step: the crease for the self-intersection margin */
  double s[NSELF];
  cf_frame_point fp[NSELF];
  int mk, mt, D;
  double len;       /* s2 - s1: the metric weight */
  long evals;
  /* the tiles' closest pair on the last mesh (for the tile distance's derivative): mesh vertex
   * indices of the point and the triangle, the mesh's ns and nv; pair < 0: none */
  int pair, pv[4];
  size_t pns, pnv;
  cf_frame *pframe; /* the mesh's frame method, for the pair's positions */
} ctx_state;

static cf_status state_open(ctx_state *c, const cf_problem *p, int mk, int mt)
{
  memset(c, 0, sizeof *c);
  cf_status st = cf_problem_clone(p, &c->q);
  if (st != CF_OK) return st;
  c->mk = mk;
  c->mt = mt;
  c->D = mk + mt;
  c->len = p->crease.s2 - p->crease.s1;
  double z[64] = {0};
  cf_field *k, *t;
  if (cf_field_legendre((size_t)mk, z, p->crease.s1, p->crease.s2, &k) != CF_OK ||
      cf_field_legendre((size_t)mt, z, p->crease.s1, p->crease.s2, &t) != CF_OK)
    return CF_ENOMEM;
  cf_field_free(c->q.crease.kappa);
  cf_field_free(c->q.crease.tau);
  c->q.crease.kappa = k;
  c->q.crease.tau = t;
  cf_frame_opts fo;
  cf_frame_opts_default(&fo);
  fo.method = CF_FRAME_MAGNUS;
  fo.magnus_h = c->len / (NSELF - 1); /* a step per point: O(h^4) error far below any gap */
  for (int i = 0; i < NSELF; i++) c->s[i] = p->crease.s1 + c->len * i / (NSELF - 1.0);
  c->s[NSELF - 1] = p->crease.s2;
  cf_status st2 = cf_frame_alloc(&c->q.crease, &fo, &c->frame);
  if (st2 != CF_OK) return st2;
  /* meshes of the states (the tiles' distance): Magnus frames, exact for helices */
  c->q.frame.method = CF_FRAME_MAGNUS;
  c->q.frame.magnus_h = c->len / 48;
  c->pair = -1;
  st2 = cf_frame_alloc(&c->q.crease, &c->q.frame, &c->pframe);
  if (st2 != CF_OK) return st2;
  return cf_plan_alloc(&c->q, &c->plan);
}

#define TILE_NS 24
#define TILE_NV 6
#define TILE_BAND 0.1 /* rows nearer the crease than 10 % of the ruling are left out */
#define TILE_FD_NEAR(c) (3 * (c)->o->tile_gap + 0.05 * (c)->st.len)

/* The distance between the two tiles away from the crease on a TILE_NS x TILE_NV mesh, 0 when
 * they cross (the exact triangle test), capped at a quarter of the crease length; -1 when no
 * mesh can be built. */
static double tile_margin_capped(ctx_state *c, int ns, int nv, int *capped)
{
  cf_mesh m;
  *capped = 0;
  cf_side fs;
  double fsv, d = -1;
  if (cf_mesh_build(c->plan, &c->q, 0.0, (size_t)ns, (size_t)nv, &m, &fs, &fsv) != CF_OK) return -1;
  /* if two triangles cross at X, a vertex of one is within its diameter of the other: the
   * exact (all-pairs) test is needed only when the distance is below the largest diameter */
  double diam = 0;
  for (size_t t = 0; t < m.nt; t++)
    for (int e = 0; e < 3; e++) {
      const double *a = &m.y[3 * m.tri[3 * t + e]], *b = &m.y[3 * m.tri[3 * t + (e + 1) % 3]];
      diam = fmax(diam, (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
    }
  diam = sqrt(diam);
  /* the cap (and hash cell): distances beyond a few triangle sizes are "far"; every margin
   * the optimiser or the re-check compares is below it */
  double cap = fmax(2 * diam, 0.02 * c->len);
  int vk, tv[3];
  c->pair = -1;
  if (cf_mesh_tile_distance_pair(&m, TILE_BAND, cap, &d, &vk, tv) != CF_OK) d = -1;
  else if (vk >= 0) {
    c->pair = 1;
    c->pv[0] = vk, c->pv[1] = tv[0], c->pv[2] = tv[1], c->pv[3] = tv[2];
    c->pns = m.ns, c->pnv = m.nv;
  }
  else if (d <= diam && cf_mesh_tiles_intersect(&m, TILE_BAND)) d = 0;
  else if (d >= cap) *capped = 1;
  cf_mesh_clear(&m);
  return d;
}

/* the distance of the last mesh's closest pair (a vertex of one tile, a triangle of the other) in
 * the current state: the four vertices rebuilt alone (same frame method as the mesh), so that
 * the tile distance's derivative costs four tile points, not a mesh and a search; -1: none */
static double pair_distance(ctx_state *c)
{
  if (c->pair < 0) return -1;
  double sv[4], y[4][3];
  int side[4];
  double vf[4];
  size_t ns = c->pns, nv = c->pnv;
  const cf_crease *cr = &c->q.crease;
  for (int k = 0; k < 4; k++) {
    size_t v = (size_t)c->pv[k], i, j;
    if (v <= ns) {
      side[k] = 0, i = v, j = 0;
    } else {
      size_t r = v - (ns + 1);
      side[k] = (int)(r / ((ns + 1) * nv));
      size_t rem = r % ((ns + 1) * nv);
      i = rem / nv, j = rem % nv + 1;
    }
    sv[k] = i == ns ? cr->s2 : cr->s1 + (cr->s2 - cr->s1) * (double)i / (double)ns;
    vf[k] = (double)j / (double)nv;
  }
  /* frames at the sorted distinct s */
  double ss[4];
  int n = 0;
  for (int k = 0; k < 4; k++) ss[n++] = sv[k];
  for (int a = 1; a < n; a++)
    for (int b = a; b > 0 && ss[b - 1] > ss[b]; b--) {
      double t = ss[b];
      ss[b] = ss[b - 1];
      ss[b - 1] = t;
    }
  cf_frame_point fp[4];
  if (cf_frame_solve(c->pframe, 0.0, 4, ss, fp) != CF_OK) return -1;
  for (int k = 0; k < 4; k++) {
    int f = 0;
    while (f < 3 && ss[f] != sv[k]) f++;
    cf_tile_point tp;
    if (cf_plan_tile_point(c->plan, (cf_side)side[k], sv[k], 0.0, vf[k], &fp[f], &tp) != CF_OK) return -1;
    memcpy(y[k], tp.y, sizeof tp.y);
  }
  return cf_point_triangle_distance(y[0], y[1], y[2], y[3]);
}

static double tile_margin(ctx_state *c, int ns, int nv)
{
  int capped;
  return tile_margin_capped(c, ns, nv, &capped);
}

static void state_close(ctx_state *c)
{
  cf_plan_free(c->plan);
  cf_frame_free(c->frame);
  cf_frame_free(c->pframe);
  cf_problem_clear(&c->q);
}

/* The helix's chord |y(s + D) - y(s)| for arc separation D */
static double helix_chord(double k, double t, double w, double D)
{
  double a = t * D / w, b = 2 * k / (w * w) * sin(w * D / 2);
  return sqrt(a * a + b * b);
}

/* the least of f over [lo, hi] near a sampled minimum: golden-section search (f smooth there) */
static double golden_min(double k, double t, double w, double lo, double hi)
{
  const double g = 0.38196601125010515;
  double a = lo, b = hi, x1 = a + g * (b - a), x2 = b - g * (b - a);
  double f1 = helix_chord(k, t, w, x1), f2 = helix_chord(k, t, w, x2);
  for (int it = 0; it < 64 && b - a > 1e-15 * (1 + fabs(b)); it++) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = a + g * (b - a);
      f1 = helix_chord(k, t, w, x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = b - g * (b - a);
      f2 = helix_chord(k, t, w, x2);
    }
  }
  return fmin(fmin(f1, f2), fmin(helix_chord(k, t, w, lo), helix_chord(k, t, w, hi)));
}

/* The crease's position and tangent at s by cubic Hermite interpolation of the NSELF frame points
 * (values and tangents at both ends of the interval): error <= h^4 max|y^(4)|/384 ~ h^4 kappa^3/384,
 * below 1e-6 of the length for kappa len up to ~30 */
static void crease_at(const ctx_state *c, double s, double y[3], double T[3])
{
  double h = c->len / (NSELF - 1.0);
  int i = (int)floor((s - c->s[0]) / h);
  if (i < 0) i = 0;
  if (i > NSELF - 2) i = NSELF - 2;
  double t = (s - c->s[i]) / h, t2 = t * t, t3 = t2 * t;
  double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  double d00 = (6 * t2 - 6 * t) / h, d10 = 3 * t2 - 4 * t + 1, d01 = (-6 * t2 + 6 * t) / h, d11 = 3 * t2 - 2 * t;
  const cf_frame_point *A = &c->fp[i], *B = &c->fp[i + 1];
  for (int k = 0; k < 3; k++) {
    y[k] = h00 * A->y[k] + h10 * h * A->T[k] + h01 * B->y[k] + h11 * h * B->T[k];
    T[k] = d00 * A->y[k] + d10 * A->T[k] + d01 * B->y[k] + d11 * B->T[k];
  }
}

/* Refine a sampled close pair (a, b) of the crease (b - a >= ell) by damped Gauss-Newton on
 * |y(a) - y(b)|^2: the linearisation y(a + da) - y(b + db) = r + T_a da - T_b db, steps at most
 * a sample spacing, a and b kept in [s1, s2] with b - a >= ell.  Returns the least distance seen
 * (never above the sampled one, so refinement can only tighten the margin). */
static double refine_pair(const ctx_state *c, double a, double b, double ell, double d0)
{
  double best = d0, h = 4 * c->len / (NSELF - 1.0), s1 = c->s[0], s2 = c->s[NSELF - 1];
  for (int it = 0; it < 16; it++) {
    double ya[3], yb[3], Ta[3], Tb[3];
    crease_at(c, a, ya, Ta);
    crease_at(c, b, yb, Tb);
    double r[3] = {ya[0] - yb[0], ya[1] - yb[1], ya[2] - yb[2]};
    best = fmin(best, cf_norm3(r));
    /* normal equations of min |r + T_a da - T_b db|^2, damped (parallel tangents: the distance is
     * stationary along the common direction, and the damping keeps the step there small) */
    double ct = cf_dot3(Ta, Tb), ga = cf_dot3(Ta, r), gb = -cf_dot3(Tb, r), mu = 1e-3;
    double A = cf_dot3(Ta, Ta) + mu, Bm = -ct, C = cf_dot3(Tb, Tb) + mu, det = A * C - Bm * Bm;
    if (!(fabs(det) > 1e-300)) break;
    double da = -(C * ga - Bm * gb) / det, db = -(A * gb - Bm * ga) / det;
    double step = hypot(da, db);
    if (step > h) da *= h / step, db *= h / step;
    double na = fmin(fmax(a + da, s1), s2), nb = fmin(fmax(b + db, s1), s2);
    if (nb - na < ell) { /* on the constraint b - a = ell: move the pair together */
      double mid = 0.5 * (na + nb);
      nb = fmin(s2, fmax(s1, mid - 0.5 * ell) + ell);
      na = nb - ell;
    }
    if (fabs(na - a) + fabs(nb - b) < 1e-13 * c->len) break;
    a = na, b = nb;
  }
  return best;
}

/* The crease's distance to itself: the least distance between two of its points whose arc
 * separation exceeds half a turn (pi/max|kappa|), where a curve can come back to itself; the
 * crease length if no two points are that far apart.
 *  - a helix: the chord depends on the arc separation D only, |y(s + D) - y(s)|^2 =
 *    (tau D/w)^2 + (2 kappa/w^2 sin(w D/2))^2 with w = sqrt(kappa^2 + tau^2), minimised over
 *    D in [pi/|kappa|, len] exactly (512 samples, then golden section at every sampled local
 *    minimum: near tau = 0 the least distance is ~2 pi |tau|/w^2, far below a sample spacing);
 *  - otherwise NSELF Magnus-integrated points (step len/(NSELF - 1)), every sampled local minimum
 *    within a spacing of the least refined by Gauss-Newton in (a, b) on the points' Hermite
 *    interpolant. */
static double self_margin(ctx_state *c)
{
  if (cf_field_is_const_in_s(c->q.crease.kappa) && cf_field_is_const_in_s(c->q.crease.tau)) {
    double k[3], t[3];
    cf_field_eval(c->q.crease.kappa, c->s[0], 0, 0, k);
    cf_field_eval(c->q.crease.tau, c->s[0], 0, 0, t);
    double w = hypot(k[0], t[0]), ell = fabs(k[0]) > 0 ? CF_PI / fabs(k[0]) : HUGE_VAL;
    if (!(w > 0) || ell >= c->len) return c->len;
    /* the chord's square is a^2 D^2 + b^2 sin^2(w D/2), an increasing parabola plus a wave: its
     * interior minima lie in [2 pi n/w - pi/w, 2 pi n/w] (n >= 1), one in each, after at most one
     * maximum; 16 samples of each such window, golden section around the least */
    double best = fmin(helix_chord(k[0], t[0], w, ell), helix_chord(k[0], t[0], w, c->len));
    if (!isfinite(w) || c->len * w / (2 * CF_PI) > 1e4) return 0.0; /* 10^4 turns: the crease is a coil */
    for (int n = 1; 2 * CF_PI * n / w - CF_PI / w < c->len; n++) {
      double lo = fmax(ell, 2 * CF_PI * n / w - CF_PI / w), hi = fmin(c->len, 2 * CF_PI * n / w);
      if (!(hi > lo)) continue;
      enum { NW = 16 };
      int ib = 0;
      double fb = HUGE_VAL;
      for (int i = 0; i <= NW; i++) {
        double fi = helix_chord(k[0], t[0], w, lo + (hi - lo) * i / NW);
        if (fi < fb) fb = fi, ib = i;
      }
      double a = lo + (hi - lo) * (ib > 0 ? ib - 1 : 0) / NW, b = lo + (hi - lo) * (ib < NW ? ib + 1 : NW) / NW;
      best = fmin(best, fmin(fb, golden_min(k[0], t[0], w, a, b)));
    }
    return best;
  }
  double kmax = 0, turn = 0, d[3], prev = 0;
  for (int i = 0; i < NSELF; i++) {
    cf_field_eval(c->q.crease.kappa, c->s[i], 0, 0, d);
    kmax = fmax(kmax, fabs(d[0]));
    if (i > 0) turn += 0.5 * (fabs(d[0]) + prev) * (c->s[i] - c->s[i - 1]);
    prev = fabs(d[0]);
  }
  double ell = kmax > 0 ? CF_PI / kmax : HUGE_VAL, best = c->len;
  /* a curve that turns by less than pi in all has chords of at least D cos(turn/2) for arcs of
   * length D: when that bound is far above any gap (10 % of the length), it is the answer,
   * without integrating the crease (the constraint is then inactive anyway) */
  if (turn < CF_PI && ell < c->len) {
    double bound = ell * cos(0.5 * turn);
    if (bound > 0.1 * c->len) return fmin(bound, c->len);
  }
  if (ell >= c->len) return c->len;
  if (cf_frame_solve(c->frame, 0.0, NSELF, c->s, c->fp) != CF_OK) return -1.0;
  /* for each i, the j > i (beyond half a turn) where the distance has a local minimum in j; those
   * within a search spacing of the least (the samples overestimate by up to one) refined, 16 at
   * most */
  /* the search runs over every SELF_STRIDE-th point (spacing H); the refinement on all of them */
  enum { SELF_STRIDE = 4 };
  double H = SELF_STRIDE * c->len / (NSELF - 1.0), sampled, best2 = best * best;
  int ci[16], cj[16], nc = 0;
  double cd[16];
  for (int i = 0; i < NSELF; i += SELF_STRIDE) {
    double dprev = HUGE_VAL, dcur = HUGE_VAL;
    for (int j = i + SELF_STRIDE; j <= NSELF - 1 + SELF_STRIDE; j += SELF_STRIDE) {
      double dn = HUGE_VAL;
      if (j < NSELF && c->s[j] - c->s[i] > ell) {
        double dx = c->fp[i].y[0] - c->fp[j].y[0], dy = c->fp[i].y[1] - c->fp[j].y[1], dz = c->fp[i].y[2] - c->fp[j].y[2];
        dn = dx * dx + dy * dy + dz * dz; /* squared until a candidate is kept */
        best2 = fmin(best2, dn);
      }
      /* j - STRIDE is a local minimum in j */
      if (j - SELF_STRIDE > i && isfinite(dcur) && dcur <= dprev && dcur <= dn) {
        int slot = nc < 16 ? nc++ : -1;
        if (slot < 0) { /* replace the farthest candidate */
          slot = 0;
          for (int k = 1; k < 16; k++)
            if (cd[k] > cd[slot]) slot = k;
          if (!(dcur < cd[slot])) slot = -1;
        }
        if (slot >= 0) ci[slot] = i, cj[slot] = j - SELF_STRIDE, cd[slot] = dcur;
      }
      dprev = dcur;
      dcur = dn;
    }
  }
  best = sampled = sqrt(best2);
  for (int k = 0; k < nc; k++) {
    cd[k] = sqrt(cd[k]);
    if (cd[k] <= sampled + H) best = fmin(best, refine_pair(c, c->s[ci[k]], c->s[cj[k]], ell, cd[k]));
  }
  return best;
}

/* the state x into the problem's Legendre fields and the plan (e gets the failure, if any) */
static cf_status state_set(ctx_state *c, const double *x, cf_energy *e)
{
  cf_field_set_coefs(c->q.crease.kappa, x);
  cf_field_set_coefs(c->q.crease.tau, x + c->mk);
  cf_status st = cf_plan_update(c->plan);
  c->evals++;
  if (st != CF_OK) {
    memset(e, 0, sizeof *e);
    e->status = st;
  }
  return st;
}

/* the energy and margins of a state */
static cf_status state_energy(ctx_state *c, const double *x, cf_energy *e)
{
  cf_status st = state_set(c, x, e);
  return st != CF_OK ? st : cf_plan_energy(c->plan, 0.0, e);
}

/* the kappa margin the constraints see: with a fold-angle bound A, also the room left below it,
 * (1 - cos(A/2)) - max_s (1 - |sin gamma|), shifted to the kappa margin's threshold */
static double kappa_margin_eff(const cf_path_opts *o, const cf_energy *e)
{
  double mk = e->margin_kappa;
  if (!isnan(o->max_fold_angle) && isfinite(e->margin_kappa_max))
    mk = fmin(mk, o->margin_kappa + (1 - cos(0.5 * o->max_fold_angle)) - e->margin_kappa_max);
  return mk;
}

/* the fold angle's bound holds (with a rounding's room) */
static int angle_ok(const cf_path_opts *o, const cf_energy *e)
{
  return isnan(o->max_fold_angle) || !isfinite(e->margin_kappa_max) ||
         e->margin_kappa_max <= 1 - cos(0.5 * o->max_fold_angle) + 1e-12;
}

/* the energy and its exact gradient in the state (src/gradient.c); where the gradient is not
 * defined by those formulas (design mode, sheet thickness fields) grad stays NULL-filled: the
 * caller falls back to central differences */
static cf_status state_energy_grad(ctx_state *c, const double *x, cf_energy *e, double *g, int *have)
{
  *have = 0;
  cf_status st = state_set(c, x, e);
  if (st != CF_OK) return st;
  st = cf_plan_energy_gradient(c->plan, 0.0, (size_t)c->mk, (size_t)c->mt, g, g + c->mk, e);
  if (st == CF_OK) {
    *have = 1;
    return st;
  }
  return cf_plan_energy(c->plan, 0.0, e);
}

/* The state of the problem's own kappa(s, t), tau(s, t) at time t, in the basis. */
static cf_status project_state(const cf_problem *p, double t, int mk, int mt, double *x, double *resid)
{
  double r1 = 0, r2 = 0;
  cf_status st = cf_field_project_legendre(p->crease.kappa, t, (size_t)mk, p->crease.s1, p->crease.s2, x, &r1);
  if (st == CF_OK)
    st = cf_field_project_legendre(p->crease.tau, t, (size_t)mt, p->crease.s1, p->crease.s2, x + mk, &r2);
  *resid = fmax(r1, r2);
  return st;
}

/* ---------------------------------------------------------------- the spline */
/* q(u) = sum_m w_m q_{i+m} on segment i = floor(u) of the n points q_0..q_{n-1}, Catmull-Rom
 * with end points reflected (q_{-1} = 2 q_0 - q_1).  idx/w/dw: up to 4 points and the weights of
 * q and of dq/du. */
static int spline_weights(double u, int n, int idx[4], double w[4], double dw[4])
{
  int i = (int)floor(u);
  if (i > n - 2) i = n - 2;
  if (i < 0) i = 0;
  double t = u - i, t2 = t * t, t3 = t2 * t;
  double cw[4] = {0.5 * (-t + 2 * t2 - t3), 0.5 * (2 - 5 * t2 + 3 * t3), 0.5 * (t + 4 * t2 - 3 * t3), 0.5 * (-t2 + t3)};
  double cd[4] = {0.5 * (-1 + 4 * t - 3 * t2), 0.5 * (-10 * t + 9 * t2), 0.5 * (1 + 8 * t - 9 * t2), 0.5 * (-2 * t + 3 * t2)};
  int k = 0;
  double W[64] = {0}, DW[64] = {0};
  int lo = i - 1 < 0 ? 0 : i - 1, hi = i + 2 > n - 1 ? n - 1 : i + 2;
  for (int m = 0; m < 4; m++) {
    int j = i - 1 + m;
    if (j < 0) { /* 2 q_0 - q_1 */
      W[0 - lo] += 2 * cw[m], DW[0 - lo] += 2 * cd[m];
      W[1 - lo] -= cw[m], DW[1 - lo] -= cd[m];
    } else if (j > n - 1) { /* 2 q_{n-1} - q_{n-2} */
      W[n - 1 - lo] += 2 * cw[m], DW[n - 1 - lo] += 2 * cd[m];
      W[n - 2 - lo] -= cw[m], DW[n - 2 - lo] -= cd[m];
    } else {
      W[j - lo] += cw[m], DW[j - lo] += cd[m];
    }
  }
  for (int j = lo; j <= hi; j++) {
    idx[k] = j;
    w[k] = W[j - lo];
    dw[k] = DW[j - lo];
    k++;
  }
  return k;
}

static void spline_eval(const double *pts, int n, int D, double u, double *q, double *dq)
{
  int idx[4];
  double w[4], dw[4];
  int k = spline_weights(u, n, idx, w, dw);
  for (int d = 0; d < D; d++) {
    q[d] = 0;
    if (dq) dq[d] = 0;
    for (int m = 0; m < k; m++) {
      q[d] += w[m] * pts[idx[m] * D + d];
      if (dq) dq[d] += dw[m] * pts[idx[m] * D + d];
    }
  }
}

/* |dq|_G: the L2 norm over the crease of (d kappa, d tau), sum c_k^2 (s2-s1)/(2k+1) */
static double metric_norm(const ctx_state *c, const double *dq, double *g)
{
  double n2 = 0;
  for (int d = 0; d < c->D; d++) {
    int k = d < c->mk ? d : d - c->mk;
    double wk = c->len / (2.0 * k + 1);
    n2 += wk * dq[d] * dq[d];
    if (g) g[d] = wk * dq[d];
  }
  double n = sqrt(n2);
  if (g)
    for (int d = 0; d < c->D; d++) g[d] = n > 0 ? g[d] / n : 0;
  return n;
}

/* ---------------------------------------------------------------- the optimisation problem */
typedef struct {
  ctx_state st;
  const cf_path_opts *o;
  int N, D, npts;        /* interior images, state size, points (N + 2) */
  double *pts;           /* (N + 2) x D: start, images, end */
  int nsamp;             /* samples per segment (Gauss nodes), all segments */
  double *su, *sw;       /* sample positions u and quadrature weights (in u) */
  double *E, *gE;        /* per sample: energy, its gradient in q */
  double *mr, *mk, *gmr, *gmk, *ms, *gms, *mt, *gmt;
  int *status;
  int barrier;
  cf_status fatal;
  double *xlast;         /* the x of the last sampling (objective and constraints share it) */
  int have_last, last_grad;
  /* the segment minima (dips) of each margin kind between the samples: per segment and kind, the
   * least value found, where, and its q-gradient there */
  int M;                 /* Gauss nodes per segment */
  double end_m[2][4];    /* the fixed ends' margins (the flat start's: none, +inf) */
  double *dip_v, *dip_u, *dip_g;
  int dips;              /* the dips are constraints (after a re-check found a violation between samples) */
} opt_ctx;
enum { NDIP = 4 };

static void unpack(opt_ctx *c, const double *x)
{
  memcpy(c->pts + c->D, x, (size_t)c->N * (size_t)c->D * sizeof *x);
}

static void sample_all(opt_ctx *c, int grad);
static void sample_dips(opt_ctx *c, int grad);

/* the samples at x: NLopt asks for the objective and the constraints at the same x one after the
 * other, and the integral's objective needs the same samples as the constraints */
static void sample_at(opt_ctx *c, const double *x, int grad)
{
  size_t nx = (size_t)c->N * (size_t)c->D;
  if (c->have_last && (c->last_grad || !grad) && memcmp(c->xlast, x, nx * sizeof *x) == 0) return;
  unpack(c, x);
  sample_all(c, grad);
  if (c->dips) sample_dips(c, grad);
  memcpy(c->xlast, x, nx * sizeof *x);
  c->have_last = 1;
  c->last_grad = grad;
}

/* energy and margins at every sample, with their q-gradients: the energy's exact (src/gradient.c),
 * the margins' by central differences (a minimum over s of 1 + q, of the kappa margin, the
 * crease's least self-distance: piecewise smooth, documented in cf_path_opts) */
static void sample_all(opt_ctx *c, int grad)
{
  int D = c->D;
  double q[64], qp[64];
  for (int j = 0; j < c->nsamp; j++) {
    spline_eval(c->pts, c->npts, D, c->su[j], q, NULL);
    cf_energy e;
    double gex[64];
    int have = 0;
    cf_status st = grad ? state_energy_grad(&c->st, q, &e, gex, &have) : state_energy(&c->st, q, &e);
    c->status[j] = st;
    c->E[j] = st == CF_OK ? e.total : 0.0;
    double mr = fmin(e.tile[0].margin_rulings, e.tile[1].margin_rulings);
    c->mr[j] = isfinite(mr) ? mr : (st == CF_OK ? 1.0 : -1.0);
    double mke = kappa_margin_eff(c->o, &e);
    c->mk[j] = isfinite(mke) ? mke : (st == CF_OK ? 1.0 : -1.0);
    if (st == CF_EMISS) c->mr[j] = -1.0; /* no margin is defined; count it as violated */
    c->ms[j] = self_margin(&c->st);
    int capped = 1;
    c->mt[j] = c->o->tile_gap >= 0 && st == CF_OK ? tile_margin_capped(&c->st, TILE_NS, TILE_NV, &capped) : 1.0;
    if (!grad) continue;
    /* the tile distance's derivative from its closest pair (the pair found at q, rebuilt at q +- h);
     * without a pair (crossing tiles: distance 0), whole meshes */
    int use_pair = c->o->tile_gap >= 0 && st == CF_OK && !capped && c->mt[j] > 0 && c->st.pair >= 0;
    int pair_saved = c->st.pair, pv_saved[4];
    memcpy(pv_saved, c->st.pv, sizeof pv_saved);
    for (int d = 0; d < D; d++) {
      double h = c->o->fd_step * fmax(1.0, fabs(q[d])), vals[2][5];
      for (int sgn = 0; sgn < 2; sgn++) {
        memcpy(qp, q, (size_t)D * sizeof *q);
        qp[d] += sgn ? -h : h;
        cf_energy ep;
        cf_status s2 = state_energy(&c->st, qp, &ep);
        double m2 = fmin(ep.tile[0].margin_rulings, ep.tile[1].margin_rulings);
        vals[sgn][0] = s2 == CF_OK ? ep.total : c->E[j];
        vals[sgn][1] = isfinite(m2) ? m2 : c->mr[j];
        double mkp = kappa_margin_eff(c->o, &ep);
        vals[sgn][2] = isfinite(mkp) ? mkp : c->mk[j];
        vals[sgn][3] = self_margin(&c->st);
        /* the tiles farther apart than the distance's cap: the capped value does not move under a
         * perturbation of 1e-6, so its derivative is 0 without another mesh.  Farther than
         * TILE_FD_NEAR (3 gaps + 5 % of the crease) the constraint is far from active and its
         * gradient is taken as 0 too (two meshes per state coordinate saved); the re-check and
         * its refinement guard the path between samples either way */
        if (use_pair) {
          c->st.pair = pair_saved;
          memcpy(c->st.pv, pv_saved, sizeof pv_saved);
          double dp = s2 == CF_OK ? pair_distance(&c->st) : -1;
          vals[sgn][4] = dp >= 0 ? dp : c->mt[j];
        } else {
          vals[sgn][4] = c->o->tile_gap >= 0 && s2 == CF_OK && !capped && c->mt[j] < TILE_FD_NEAR(c)
                             ? tile_margin(&c->st, TILE_NS, TILE_NV)
                             : c->mt[j];
        }
      }
      c->gE[j * D + d] = have ? gex[d] : (vals[0][0] - vals[1][0]) / (2 * h);
      c->gmr[j * D + d] = (vals[0][1] - vals[1][1]) / (2 * h);
      c->gmk[j * D + d] = (vals[0][2] - vals[1][2]) / (2 * h);
      c->gms[j * D + d] = (vals[0][3] - vals[1][3]) / (2 * h);
      c->gmt[j * D + d] = (vals[0][4] - vals[1][4]) / (2 * h);
    }
  }
}

/* one margin of a state: 0 rulings, 1 kappa (with the fold-angle bound), 2 the crease's distance,
 * 3 the tiles' */
static double margin_kind(opt_ctx *c, const double *q, int kind)
{
  cf_energy e;
  if (kind == 2) {
    cf_status st = state_set(&c->st, q, &e);
    return st == CF_OK ? self_margin(&c->st) : -1.0;
  }
  cf_status st = state_energy(&c->st, q, &e);
  if (kind == 0) {
    double m = fmin(e.tile[0].margin_rulings, e.tile[1].margin_rulings);
    return isfinite(m) ? m : (st == CF_OK ? 1.0 : -1.0);
  }
  if (kind == 1) {
    double m = kappa_margin_eff(c->o, &e);
    return isfinite(m) ? m : (st == CF_OK ? 1.0 : -1.0);
  }
  return st == CF_OK ? tile_margin(&c->st, TILE_NS, TILE_NV) : -1.0;
}

static double margin_at_u(opt_ctx *c, double u, int kind)
{
  double q[64];
  spline_eval(c->pts, c->npts, c->D, u, q, NULL);
  return margin_kind(c, q, kind);
}

/* The dips: on each segment and for each margin kind near its bound (within a quarter of the
 * bound's scale at a sample), the least value between the samples, by successive parabolas through
 * the least sample and its neighbours (to 1e-9 in u, at most 12 steps: a dip that moves with x must
 * not jump, or SLSQP's line search stalls), and its q-gradient there by central
 * differences.  As constraints they hold the path off an obstacle thinner than the sample spacing
 * (the re-check's segment test would find it afterwards; this keeps the optimiser from stepping
 * over it).  Far from the bound the dip is the least sample itself, with its gradient. */
static void sample_dips(opt_ctx *c, int grad)
{
  int D = c->D, M = c->M, segs = c->N + 1;
  double scale[NDIP] = {1.0, 1.0, c->st.len, c->st.len};
  for (int sg = 0; sg < segs; sg++)
    for (int kind = 0; kind < NDIP; kind++) {
      long slot = (long)sg * NDIP + kind;
      double *gq = c->dip_g + slot * D;
      if (kind == 3 && c->o->tile_gap < 0) {
        c->dip_v[slot] = 1.0, c->dip_u[slot] = sg + 0.5;
        memset(gq, 0, (size_t)D * sizeof *gq);
        continue;
      }
      /* the segment's values: its left end (an image or the start), M nodes, its right end */
      double uu[260] = {0}, vv[260] = {0}; /* M <= 256 (optimize_from) */
      int js[260], n = 0;
      int j0 = sg * (M + 1);
      for (int k = -1; k <= M; k++) {
        int j = j0 + k;
        double u, v;
        if (k == -1 && sg == 0) {
          u = 0, v = c->end_m[0][kind], j = -1;
        } else if (k == M && sg == segs - 1) {
          u = segs, v = c->end_m[1][kind], j = -1;
        } else {
          const double *arr = kind == 0 ? c->mr : kind == 1 ? c->mk : kind == 2 ? c->ms : c->mt;
          u = c->su[j], v = arr[j];
        }
        uu[n] = u, vv[n] = v, js[n] = j, n++;
      }
      int b = 0;
      for (int i = 1; i < n; i++)
        if (vv[i] < vv[b]) b = i;
      double bound = kind == 0 ? c->o->margin_rulings : kind == 1 ? c->o->margin_kappa
                   : kind == 2 ? c->o->self_gap : c->o->tile_gap;
      int near = vv[b] - bound < 0.25 * scale[kind] && b > 0 && b < n - 1 && js[b] >= 0;
      double ub = uu[b], vb = vv[b];
      if (near) {
        double a = uu[b - 1], fa = vv[b - 1], cc = uu[b + 1], fc = vv[b + 1];
        for (int it = 0; it < 12 && cc - a > 1e-9; it++) {
          double den = (ub - a) * (vb - fc) - (ub - cc) * (vb - fa);
          double x;
          if (fabs(den) > 1e-300)
            x = ub - 0.5 * ((ub - a) * (ub - a) * (vb - fc) - (ub - cc) * (ub - cc) * (vb - fa)) / den;
          else
            x = 0.5 * (a + cc);
          if (!(x > a && x < cc) || fabs(x - ub) < 1e-9) x = (ub - a > cc - ub) ? 0.5 * (a + ub) : 0.5 * (ub + cc);
          double fx = margin_at_u(c, x, kind);
          if (fx < vb) {
            if (x < ub) cc = ub, fc = vb;
            else a = ub, fa = vb;
            ub = x, vb = fx;
          } else {
            if (x < ub) a = x, fa = fx;
            else cc = x, fc = fx;
          }
        }
      }
      c->dip_v[slot] = vb;
      c->dip_u[slot] = ub;
      if (!grad) continue;
      if (!near || ub == uu[b]) {
        /* the sample itself: its gradient (the ends have none: fixed) */
        const double *garr = kind == 0 ? c->gmr : kind == 1 ? c->gmk : kind == 2 ? c->gms : c->gmt;
        if (js[b] >= 0) memcpy(gq, garr + (long)js[b] * D, (size_t)D * sizeof *gq);
        else memset(gq, 0, (size_t)D * sizeof *gq);
        continue;
      }
      double q[64], qp[64];
      spline_eval(c->pts, c->npts, D, ub, q, NULL);
      for (int d = 0; d < D; d++) {
        double h = c->o->fd_step * fmax(1.0, fabs(q[d]));
        memcpy(qp, q, (size_t)D * sizeof *q);
        qp[d] = q[d] + h;
        double fp = margin_kind(c, qp, kind);
        qp[d] = q[d] - h;
        double fm = margin_kind(c, qp, kind);
        gq[d] = (fp - fm) / (2 * h);
      }
    }
}

/* the derivative of q(u) with respect to image k (an interior point k + 1), and of q'(u) */
static double weight_of(double u, int npts, int point, double *dweight)
{
  int idx[4];
  double w[4], dw[4];
  int k = spline_weights(u, npts, idx, w, dw);
  *dweight = 0;
  for (int m = 0; m < k; m++)
    if (idx[m] == point) {
      *dweight = dw[m];
      return w[m];
    }
  return 0;
}

static double objective(unsigned n, const double *x, double *grad, void *data)
{
  opt_ctx *c = data;
  int D = c->D, nv = c->N * D;
  if (c->barrier) {
    if (grad) {
      memset(grad, 0, n * sizeof *grad);
      grad[nv] = 1.0;
    }
    return x[nv];
  }
  sample_at(c, x, grad != NULL);
  double J = 0, q[64], dq[64], gn[64];
  if (grad) memset(grad, 0, n * sizeof *grad);
  for (int j = 0; j < c->nsamp; j++) {
    spline_eval(c->pts, c->npts, D, c->su[j], q, dq);
    double len = metric_norm(&c->st, dq, gn);
    J += c->sw[j] * c->E[j] * len;
    if (!grad) continue;
    for (int im = 0; im < c->N; im++) {
      double dwt, wt = weight_of(c->su[j], c->npts, im + 1, &dwt);
      if (wt == 0 && dwt == 0) continue;
      for (int d = 0; d < D; d++)
        grad[im * D + d] += c->sw[j] * (c->gE[j * D + d] * wt * len + c->E[j] * gn[d] * dwt);
    }
  }
  return J;
}

#define SLACK 1e-3

/* constraints per sample: rulings margin, kappa margin, and (barrier) E - z <= 0 */
static void constraints(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data)
{
  opt_ctx *c = data;
  int D = c->D, per = c->barrier ? 5 : 4;
  sample_at(c, x, grad != NULL);
  if (grad) memset(grad, 0, (size_t)m * n * sizeof *grad);
  for (int j = 0; j < c->nsamp; j++) {
    /* a little slack inside the optimiser: between the samples a path that touches a
     * constraint at the samples can cross it by O(h^2); the re-check uses the exact margins */
    res[per * j] = c->o->margin_rulings + SLACK - c->mr[j];
    res[per * j + 1] = c->o->margin_kappa + SLACK * 1e-2 - c->mk[j];
    res[per * j + 2] = c->o->self_gap + SLACK * c->st.len - c->ms[j];
    res[per * j + 3] = c->o->tile_gap >= 0 ? c->o->tile_gap + SLACK * c->st.len - c->mt[j] : -1.0;
    /* a sample that is no fold never lowers the barrier: its constraint is violated, whatever the
     * epigraph variable (its energy 0 would otherwise let the peak fall through an obstacle) */
    if (c->barrier) res[per * j + 4] = c->status[j] == CF_OK ? c->E[j] - x[c->N * D] : 1.0;
    if (!grad) continue;
    for (int im = 0; im < c->N; im++) {
      double dwt, wt = weight_of(c->su[j], c->npts, im + 1, &dwt);
      if (wt == 0) continue;
      for (int d = 0; d < D; d++) {
        grad[(size_t)(per * j) * n + (size_t)(im * D + d)] = -c->gmr[j * D + d] * wt;
        grad[(size_t)(per * j + 1) * n + (size_t)(im * D + d)] = -c->gmk[j * D + d] * wt;
        grad[(size_t)(per * j + 2) * n + (size_t)(im * D + d)] = -c->gms[j * D + d] * wt;
        if (c->o->tile_gap >= 0) grad[(size_t)(per * j + 3) * n + (size_t)(im * D + d)] = -c->gmt[j * D + d] * wt;
        if (c->barrier && c->status[j] == CF_OK) grad[(size_t)(per * j + 4) * n + (size_t)(im * D + d)] = c->gE[j * D + d] * wt;
      }
    }
    if (c->barrier && c->status[j] == CF_OK) grad[(size_t)(per * j + 4) * n + (size_t)(c->N * D)] = -1.0;
  }
  /* the dips between the samples, with the same slack */
  double thr[NDIP] = {c->o->margin_rulings + SLACK, c->o->margin_kappa + SLACK * 1e-2, c->o->self_gap + SLACK * c->st.len,
                      c->o->tile_gap + SLACK * c->st.len};
  size_t base = (size_t)per * (size_t)c->nsamp;
  for (int sg = 0; sg <= c->N; sg++)
    for (int kind = 0; kind < NDIP; kind++) {
      size_t row = base + (size_t)sg * NDIP + (size_t)kind;
      long slot = (long)sg * NDIP + kind;
      int off = !c->dips || (kind == 3 && c->o->tile_gap < 0);
      res[row] = off ? -1.0 : thr[kind] - c->dip_v[slot];
      if (!grad || off) continue;
      for (int im = 0; im < c->N; im++) {
        double dwt, wt = weight_of(c->dip_u[slot], c->npts, im + 1, &dwt);
        if (wt == 0) continue;
        for (int d = 0; d < D; d++) grad[row * n + (size_t)(im * D + d)] = -c->dip_g[slot * D + d] * wt;
      }
    }
}

/* ---------------------------------------------------------------- checking a path */
/* the options with their derived defaults filled in */
static const cf_path_opts *resolved(const cf_problem *p, const cf_path_opts *o, cf_path_opts *copy)
{
  *copy = *o;
  if (copy->self_gap < 0) copy->self_gap = 0.01 * (p->crease.s2 - p->crease.s1);
  return copy;
}

/* ---------------------------------------------------------------- the segment test */
/* A state's distances to its constraints, v > 0 feasible: the rulings margin, the kappa margin,
 * the crease's and the tiles' distances (the tiles must not cross, and keep tile_gap when it is
 * set), the room below the fold-angle bound.  Not a fold: every v = -1. */
enum { NV = 5 };
typedef struct {
  double v[NV], E;
  double self, tiles; /* the two distances themselves */
  int status;
} probe;

/* want[2], want[3]: compute the crease's and the tiles' distances (else v[2], v[3] stay for the
 * caller to fill) */
static void probe_state_some(ctx_state *c, const cf_path_opts *o, const double *q, int flat, probe *pr,
                             cf_energy *eout, const int want[NV])
{
  cf_energy e;
  cf_status es = state_energy(c, q, &e);
  if (eout) *eout = e;
  pr->self = pr->tiles = HUGE_VAL;
  pr->status = flat ? CF_OK : es;
  pr->E = es == CF_OK ? e.total : 0.0;
  if (flat) {
    for (int i = 0; i < NV; i++) pr->v[i] = 1.0;
    return;
  }
  if (es != CF_OK) {
    for (int i = 0; i < NV; i++) pr->v[i] = -1.0;
    return;
  }
  double mr = fmin(e.tile[0].margin_rulings, e.tile[1].margin_rulings), mk = e.margin_kappa;
  pr->v[0] = isfinite(mr) ? mr - (o->margin_rulings - 1e-9) : 1.0;
  pr->v[1] = isfinite(mk) ? mk - (o->margin_kappa - 1e-12) : 1.0;
  pr->v[4] = isnan(o->max_fold_angle) || !isfinite(e.margin_kappa_max)
                 ? 1.0
                 : (1 - cos(0.5 * o->max_fold_angle)) + 1e-12 - e.margin_kappa_max;
  if (want[2]) {
    pr->self = self_margin(c);
    pr->v[2] = pr->self - o->self_gap;
    if (o->self_gap <= 0 && pr->v[2] <= 1e-12 * c->len) pr->v[2] = -1e-300; /* touching itself */
  }
  double need = o->tile_gap >= 0 ? o->tile_gap : 0;
  if (want[3]) {
    pr->tiles = tile_margin(c, TILE_NS, TILE_NV);
    pr->v[3] = pr->tiles - need;
    if (need == 0 && pr->v[3] == 0) pr->v[3] = -1e-300; /* crossing tiles */
  }
}

static void probe_state(ctx_state *c, const cf_path_opts *o, const double *q, int flat, probe *pr, cf_energy *eout)
{
  static const int all[NV] = {1, 1, 1, 1, 1};
  probe_state_some(c, o, q, flat, pr, eout, all);
}

/* the kind of a violated constraint, as a status */
static cf_status probe_failure(const probe *pr)
{
  if (pr->status != CF_OK) return pr->status;
  if (pr->v[0] <= 0) return CF_ECROSS;
  if (pr->v[1] <= 0) return CF_EKAPPA;
  if (pr->v[4] < 0) return CF_EANGLE;
  if (pr->v[2] < 0) return CF_ESELF;
  return CF_ETILES;
}

static int probe_ok(const probe *pr)
{
  return pr->status == CF_OK && pr->v[0] >= 0 && pr->v[1] > 0 && pr->v[2] >= 0 && pr->v[3] > 0 && pr->v[4] >= 0;
}

#define SEG_DEPTH 10   /* a re-check interval is halved at most 10 times (1/1024 of it) */
#define SEG_SAFETY 2.0 /* the slopes seen, doubled: the Lipschitz estimate of each distance */

typedef struct {
  ctx_state *c;
  const cf_path_opts *o;
  const cf_path *r;   /* the spline of r's points, u in [0, npts - 1]; or, with qa set, the line */
  const double *qa, *qb; /* from qa (u = 0) to qb (u = 1) */
  int D;
  int max_depth;      /* 0: SEG_DEPTH */
  long added;         /* states the test evaluated between the samples */
  int failed;
  double fail_u;      /* in [0, 1] */
  cf_status fail_status;
  double peak;        /* the largest energy seen */
} segtest;

static void probe_at(segtest *t, double u, probe *pr, const int want[NV])
{
  double q[64];
  if (t->qa)
    for (int d = 0; d < t->D; d++) q[d] = t->qa[d] + u * (t->qb[d] - t->qa[d]);
  else
    spline_eval(t->r->pts, t->r->npts, t->r->D, u, q, NULL);
  probe_state_some(t->c, t->o, q, 0, pr, NULL, want);
  t->added++;
  if (pr->status == CF_OK) t->peak = fmax(t->peak, pr->E);
}

/* Conservative advancement between two re-check samples: with L the Lipschitz estimate of a
 * distance v along u, v >= (v_a + v_b - L h)/2 on [a, b]; an interval whose bound is not positive
 * for some distance is halved (the slopes seen on the halves join L) until it is, or a state
 * violates a constraint, or SEG_DEPTH is reached. */
static void seg_interval(segtest *t, double a, double b, const probe *pa, const probe *pb, double L[NV], int depth)
{
  if (t->failed) return;
  double h = b - a, bound[NV];
  int clear = 1, want[NV];
  for (int i = 0; i < NV; i++) {
    bound[i] = 0.5 * (pa->v[i] + pb->v[i] - L[i] * h);
    want[i] = !(bound[i] > 0);
    if (want[i]) clear = 0;
  }
  if (clear) return;
  if (depth >= (t->max_depth ? t->max_depth : SEG_DEPTH)) {
    /* not proved clear at the finest interval: a crossing whose bottom no probe lands on (the
     * distances are unsigned: a crease passing through itself is a V touching 0) counts as one */
    t->failed = 1;
    t->fail_u = t->qa ? 0.5 * (a + b) : 0.5 * (a + b) / (double)(t->r->npts - 1);
    t->fail_status = CF_ESELF;
    for (int i = 0; i < NV; i++)
      if (!(bound[i] > 0)) {
        static const cf_status kinds[NV] = {CF_ECROSS, CF_EKAPPA, CF_ESELF, CF_ETILES, CF_EANGLE};
        t->fail_status = kinds[i];
        break;
      }
    return;
  }
  /* the distances whose bound holds on [a, b] are not computed at the middle: their bound stands
   * in for them (the costly ones: the crease's, and the tiles' mesh) */
  probe pm;
  want[0] = want[1] = want[4] = 1; /* from the energy, at no extra cost */
  for (int i = 2; i <= 3; i++) pm.v[i] = bound[i];
  probe_at(t, 0.5 * (a + b), &pm, want);
  if (!probe_ok(&pm)) {
    t->failed = 1;
    t->fail_u = t->qa ? 0.5 * (a + b) : 0.5 * (a + b) / (double)(t->r->npts - 1);
    t->fail_status = probe_failure(&pm);
    return;
  }
  double Ll[NV], Lr[NV];
  for (int i = 0; i < NV; i++) {
    Ll[i] = fmax(L[i], SEG_SAFETY * fabs(pm.v[i] - pa->v[i]) / (0.5 * h));
    Lr[i] = fmax(L[i], SEG_SAFETY * fabs(pb->v[i] - pm.v[i]) / (0.5 * h));
  }
  seg_interval(t, a, 0.5 * (a + b), pa, &pm, Ll, depth + 1);
  seg_interval(t, 0.5 * (a + b), b, &pm, pb, Lr, depth + 1);
}

/* the largest energy between samples k - 1 and k + 1 around the sampled peak k: golden section */
static void refine_peak(segtest *t, double a, double b)
{
  const double g = 0.38196601125010515;
  probe p1, p2;
  static const int energy_only[NV] = {1, 1, 0, 0, 1};
  double x1 = a + g * (b - a), x2 = b - g * (b - a);
  probe_at(t, x1, &p1, energy_only);
  probe_at(t, x2, &p2, energy_only);
  for (int it = 0; it < 24; it++) {
    if (p1.E > p2.E) {
      b = x2, x2 = x1, p2 = p1;
      x1 = a + g * (b - a);
      probe_at(t, x1, &p1, energy_only);
    } else {
      a = x1, x1 = x2, p1 = p2;
      x2 = b - g * (b - a);
      probe_at(t, x2, &p2, energy_only);
    }
  }
}

/* The composite rule of a segment's M + 1 equally spaced values (spacing 1/M): Simpson where M is
 * even, Simpson and the 3/8 rule on the last three intervals where it is odd, the trapezoid for
 * M = 1; fourth order in 1/M for the smooth integrand of a segment (the spline is a cubic there). */
static double segment_rule(const double *f, int M)
{
  double h = 1.0 / M, s = 0;
  if (M == 1) return 0.5 * h * (f[0] + f[1]);
  int simp = M % 2 == 0 ? M : M - 3;
  for (int i = 0; i + 2 <= simp; i += 2) s += h / 3 * (f[i] + 4 * f[i + 1] + f[i + 2]);
  if (simp < M) s += 3 * h / 8 * (f[simp] + 3 * f[simp + 1] + 3 * f[simp + 2] + f[simp + 3]);
  return s;
}

/* E(q(u)) |q'(u)|_G on segment sg, u in [0, 1] (0 where the state is no fold) */
typedef struct {
  ctx_state *c;
  const cf_path *r;
  int sg;
} integrand_ctx;

static double integrand_u(double u, void *data)
{
  integrand_ctx *ic = data;
  double q[64], dq[64];
  spline_eval(ic->r->pts, ic->r->npts, ic->r->D, ic->sg + u, q, dq);
  cf_energy e;
  if (state_energy(ic->c, q, &e) != CF_OK) return 0.0;
  return e.total * metric_norm(ic->c, dq, NULL);
}

cf_status cf_path_check(const cf_problem *p, cf_path *r, const cf_path_opts *o_in)
{
  cf_path_opts oc;
  const cf_path_opts *o = resolved(p, o_in, &oc);
  ctx_state c;
  cf_status st = state_open(&c, p, r->modes_kappa, r->modes_tau);
  if (st != CF_OK) {
    state_close(&c);
    return st;
  }
  int D = r->D, M = o->recheck >= 1 ? o->recheck : 32, segs = r->npts - 1;
  if (D < 2 || D > 32 || r->modes_kappa + r->modes_tau != D || segs < 1 || !r->pts) {
    state_close(&c);
    return CF_EINVAL;
  }
  long ns = (long)segs * M + 1;
  free(r->samples);
  r->samples = calloc((size_t)ns, sizeof *r->samples);
  probe *pr = calloc((size_t)ns, sizeof *pr);
  double *f = calloc((size_t)ns, sizeof *f);
  if (!r->samples || !pr || !f) {
    free(pr);
    free(f);
    state_close(&c);
    return CF_ENOMEM;
  }
  r->nsamples = ns;
  r->verified = 1;
  r->peak = 0;
  r->integral = 0;
  r->worst_margin_rulings = r->worst_margin_kappa = r->worst_margin_self = r->worst_margin_tiles = HUGE_VAL;
  long kpeak = 0;
  for (long k = 0; k < ns; k++) {
    cf_path_sample *sm = &r->samples[k];
    double u = (double)k / (double)M, q[64], dq[64];
    spline_eval(r->pts, r->npts, D, u, q, dq);
    sm->u = u / (double)segs;
    memcpy(sm->q, q, (size_t)D * sizeof *q);
    cf_energy e;
    /* the start may be the flat sheet: no energy, no rulings, a fold only in the limit */
    int flat_start = k == 0 && r->start_flat;
    probe_state(&c, o, q, flat_start, &pr[k], &e);
    sm->status = pr[k].status;
    sm->image = k % M == 0;
    if (e.status == CF_OK) {
      sm->E[0] = e.tile[0].energy, sm->E[1] = e.tile[1].energy, sm->E[2] = e.total;
    }
    sm->margin_rulings = fmin(e.tile[0].margin_rulings, e.tile[1].margin_rulings);
    sm->margin_kappa = e.margin_kappa;
    sm->margin_self = pr[k].self;
    sm->margin_tiles = pr[k].tiles;
    if (!flat_start) {
      if (!probe_ok(&pr[k])) {
        if (r->verified) {
          r->fail_u = sm->u;
          r->fail_status = probe_failure(&pr[k]);
        }
        r->verified = 0;
      }
      r->worst_margin_rulings = fmin(r->worst_margin_rulings, sm->margin_rulings);
      r->worst_margin_kappa = fmin(r->worst_margin_kappa, sm->margin_kappa);
      r->worst_margin_self = fmin(r->worst_margin_self, sm->margin_self);
      r->worst_margin_tiles = fmin(r->worst_margin_tiles, sm->margin_tiles);
    }
    if (sm->E[2] > r->peak) r->peak = sm->E[2], kpeak = k;
    f[k] = sm->E[2] * metric_norm(&c, dq, NULL);
  }
  /* the integral in u, segment by segment (the spline's derivative is continuous, its second is
   * not: one rule per segment); where the rule on every other sample disagrees by more than 1e-9
   * (a cusp of the path: |q'| = 0, a kink of |q'|), the segment is integrated adaptively instead
   * (Gauss-Kronrod 21, 1e-10 relative) */
  gsl_integration_workspace *ws = NULL;
  for (int sg = 0; sg < segs; sg++) {
    const double *fs = f + (long)sg * M;
    double S = segment_rule(fs, M);
    if (M >= 4 && M % 2 == 0) {
      double half[129];
      int Mh = M / 2;
      if (Mh <= 128) {
        for (int i = 0; i <= Mh; i++) half[i] = fs[2 * i];
        double S2 = segment_rule(half, Mh);
        if (fabs(S - S2) > 1e-9 * fabs(S) + 1e-300) {
          if (!ws) ws = gsl_integration_workspace_alloc(64);
          integrand_ctx ic = {&c, r, sg};
          gsl_function F = {integrand_u, &ic};
          double val, err;
          if (ws && gsl_integration_qag(&F, 0, 1, 0, 1e-10, 64, GSL_INTEG_GAUSS21, ws, &val, &err) == GSL_SUCCESS) S = val;
        }
      }
    }
    r->integral += S;
  }
  if (ws) gsl_integration_workspace_free(ws);
  /* between the samples: conservative advancement on every interval, then the peak refined */
  segtest t = {.c = &c, .o = o, .r = r, .peak = r->peak};
  for (long k = 0; r->verified && k + 1 < ns; k++) {
    double L[NV];
    for (int i = 0; i < NV; i++) {
      double s = 0;
      for (long j = k - 1; j <= k + 1; j++)
        if (j >= 0 && j + 1 < ns && !(j == 0 && r->start_flat)) s = fmax(s, fabs(pr[j + 1].v[i] - pr[j].v[i]) * M);
      L[i] = SEG_SAFETY * s;
    }
    if (k == 0 && r->start_flat) continue; /* the flat limit: no margins to interpolate from */
    seg_interval(&t, (double)k / M, (double)(k + 1) / M, &pr[k], &pr[k + 1], L, 0);
  }
  if (t.failed && r->verified) {
    r->verified = 0;
    r->fail_u = t.fail_u;
    r->fail_status = t.fail_status;
  }
  r->check_refined = t.added; /* the segment test's states (not the peak's) */
  if (kpeak > 0 && kpeak + 1 < ns) refine_peak(&t, (double)(kpeak - 1) / M, (double)(kpeak + 1) / M);
  r->peak = fmax(r->peak, t.peak);
  free(pr);
  free(f);
  r->check_evals = c.evals;
  state_close(&c);
  return CF_OK;
}

/* ---------------------------------------------------------------- set-up */
static cf_status endpoints(const cf_problem *p, const cf_path_opts *o, cf_path *r, cf_diag *d)
{
  int mk = o->modes_kappa, mt = o->modes_tau, D = mk + mt;
  double tend = isfinite(o->t_end) ? o->t_end : p->t, resid;
  if (cf_crease_two_sheets(&p->crease) && (!isnan(o->max_fold_angle) || o->progress == CF_PROGRESS_FOLD_ANGLE)) {
    /* the fold angle pi - 2|gamma| is one sheet's (both tiles at the same gamma) */
    snprintf(d->msg, sizeof d->msg, "the fold angle (--max-fold-angle, --progress fold-angle) is defined for one sheet; "
             "this crease joins two (tiles.right.reference); expected the other margins and --progress end-distance");
    return CF_EINVAL;
  }
  double *x0 = r->pts, *x1 = r->pts + (size_t)(r->npts - 1) * (size_t)D;
  cf_status st = project_state(p, tend, mk, mt, x1, &resid);
  if (st != CF_OK) return st;
  /* the end is the projection of the file's state on the basis: close enough, or refused */
  r->end_deviation = resid;
  if (resid > 1e-3) {
    snprintf(d->msg, sizeof d->msg, "the end state's kappa and tau are not represented by %d and %d Legendre "
             "coefficients (deviation %.3g > 1e-3); expected more modes (--modes-kappa, --modes-tau)", mk, mt, resid);
    return CF_EINVAL;
  }
  if (o->start_t_given) {
    st = project_state(p, o->t_start, mk, mt, x0, &resid);
    if (st != CF_OK) return st;
  } else {
    /* the flat sheet: kappa = kappa0(s), tau = 0 */
    if (!p->crease.kappa0) {
      snprintf(d->msg, sizeof d->msg, "design mode has no flat start (kappa0 depends on the fold); expected --start-t");
      return CF_EINVAL;
    }
    if (cf_crease_two_sheets(&p->crease)) {
      /* each sheet is flat at kappa = its own kappa0: no folded crease is flat for both */
      snprintf(d->msg, sizeof d->msg, "two sheets (tiles.right.reference) have no common flat start: the crease is "
               "flat on one sheet only where kappa = its kappa0; expected --start-t");
      return CF_EINVAL;
    }
    if (o->margin_kappa > 0) { /* the flat state's margin is 0: no path leaves it keeping more */
      snprintf(d->msg, sizeof d->msg, "--margin-kappa %g: the flat start has (|kappa| - |kappa0|)/|kappa| = 0, and the "
               "states next to it have less than %g; expected --start-t (a folded start) or --margin-kappa 0", o->margin_kappa,
               o->margin_kappa);
      return CF_EINVAL;
    }
    double r1 = 0;
    st = cf_field_project_legendre(p->crease.kappa0, 0, (size_t)mk, p->crease.s1, p->crease.s2, x0, &r1);
    if (st != CF_OK) return st;
    for (int k = 0; k < mt; k++) x0[mk + k] = 0;
    resid = r1;
    r->start_flat = 1;
  }
  r->start_deviation = resid;
  if (resid > 1e-3) {
    snprintf(d->msg, sizeof d->msg, "the start state is not represented by %d and %d Legendre coefficients "
             "(deviation %.3g > 1e-3); expected more modes", mk, mt, resid);
    return CF_EINVAL;
  }
  return CF_OK;
}

static cf_status check_state(const cf_problem *p, int mk, int mt, const double *x, const char *which,
                             const cf_path_opts *o, cf_diag *d)
{
  ctx_state c;
  cf_status st = state_open(&c, p, mk, mt);
  cf_energy e;
  memset(&e, 0, sizeof e);
  double ms = 1;
  if (st == CF_OK) st = state_energy(&c, x, &e);
  double mtl = 1;
  if (st == CF_OK) ms = self_margin(&c);
  if (st == CF_OK && o->tile_gap >= 0) mtl = tile_margin(&c, 2 * TILE_NS, 2 * TILE_NV);
  state_close(&c);
  if (st == CF_OK && o->tile_gap >= 0 && !(mtl > o->tile_gap)) {
    snprintf(d->msg, sizeof d->msg, "the %s state's tiles come within %.3g of each other (gap %.3g)", which, mtl, o->tile_gap);
    return CF_ETILES;
  }
  if (st == CF_OK && ms < o->self_gap) {
    snprintf(d->msg, sizeof d->msg, "the %s state's crease comes within %.3g of itself (gap %.3g)", which, ms, o->self_gap);
    return CF_ESELF;
  }
  if (st == CF_OK) {
    double m = fmin(e.tile[0].margin_rulings, e.tile[1].margin_rulings);
    if (m < o->margin_rulings) {
      snprintf(d->msg, sizeof d->msg, "the %s state violates the rulings margin (1 + q = %.3g < %.3g)", which, m,
               o->margin_rulings);
      return CF_ECROSS;
    }
    if (!(e.margin_kappa > o->margin_kappa - 1e-12)) { /* (the re-check's test, the ends too) */
      snprintf(d->msg, sizeof d->msg, "the %s state violates the kappa margin ((|kappa| - |kappa0|)/|kappa| = %.3g, "
               "expected > %.3g: --margin-kappa)", which, e.margin_kappa, o->margin_kappa);
      return CF_EKAPPA;
    }
    if (!angle_ok(o, &e)) {
      snprintf(d->msg, sizeof d->msg, "the %s state folds to %.6g degrees somewhere on the crease, beyond the bound %.6g",
               which, (CF_PI - 2 * asin(1 - e.margin_kappa_max)) * 180 / CF_PI, o->max_fold_angle * 180 / CF_PI);
      return CF_EANGLE;
    }
    return CF_OK;
  }
  snprintf(d->msg, sizeof d->msg, "the %s state is not an isometric fold: %s, in the %s tile at s=%.17g", which,
           cf_strerror(st), cf_side_name(e.fail_side), e.fail_s);
  return st;
}

void cf_path_clear(cf_path *r)
{
  free(r->pts);
  free(r->samples);
  free(r->ref_path);
  free(r->E);
  free(r->status);
  free(r->graph);
  memset(r, 0, sizeof *r);
}

/* a crease path's kind and the options it was asked with (as given: the writers resolve them
 * again where they need them, as they did when they were handed the caller's options) */
static void stamp(cf_path *r, const cf_path_opts *o_in)
{
  r->kind = CF_PATH_CREASE;
  if (o_in) r->opts = *o_in;
  else cf_path_opts_default(&r->opts);
}

/* The box of state coordinate k: the end points' box widened by their spread, by half their size,
 * and by at least 0.5; --kappa-range and --tau-range for the first coefficients */
static void state_bounds(const cf_path_opts *o, const double *x0, const double *x1, int k, double *L, double *U)
{
  double lo = fmin(x0[k], x1[k]), hi = fmax(x0[k], x1[k]), pad = fmax(fmax(hi - lo, 0.5 * fmax(fabs(lo), fabs(hi))), 0.5);
  *L = lo - pad, *U = hi + pad;
  if (k == 0 && isfinite(o->kappa_lo)) *L = o->kappa_lo;
  if (k == 0 && isfinite(o->kappa_hi)) *U = o->kappa_hi;
  if (k == o->modes_kappa && isfinite(o->tau_lo)) *L = o->tau_lo;
  if (k == o->modes_kappa && isfinite(o->tau_hi)) *U = o->tau_hi;
}

/* One NLopt run from the path in r->pts with M samples per segment, then the dense re-check. */
static cf_status run_opt(const cf_problem *p, const cf_path_opts *o, cf_path *r, int M, int dips, const double *x0,
                         const double *x1)
{
  int mk = o->modes_kappa, mt = o->modes_tau, D = mk + mt, N = o->images;
  cf_status st;
  opt_ctx c;
  memset(&c, 0, sizeof c);
  st = state_open(&c.st, p, mk, mt);
  if (st != CF_OK) {
    state_close(&c.st);
    return st;
  }
  c.o = o;
  c.N = N;
  c.D = D;
  c.npts = r->npts;
  c.pts = r->pts;
  c.barrier = o->objective == CF_PATH_BARRIER;
  /* samples: Gauss-Legendre nodes inside each segment (quadrature of the integral, and
   * constraints between images), plus the images themselves */
  int segs = N + 1;
  gsl_integration_glfixed_table *tb = gsl_integration_glfixed_table_alloc((size_t)M);
  c.nsamp = segs * M + N;
  c.su = malloc((size_t)c.nsamp * sizeof *c.su);
  c.sw = malloc((size_t)c.nsamp * sizeof *c.sw);
  c.E = malloc((size_t)c.nsamp * sizeof *c.E);
  c.mr = malloc((size_t)c.nsamp * sizeof *c.mr);
  c.mk = malloc((size_t)c.nsamp * sizeof *c.mk);
  c.gE = malloc((size_t)c.nsamp * (size_t)D * sizeof *c.gE);
  c.gmr = malloc((size_t)c.nsamp * (size_t)D * sizeof *c.gmr);
  c.gmk = malloc((size_t)c.nsamp * (size_t)D * sizeof *c.gmk);
  c.ms = malloc((size_t)c.nsamp * sizeof *c.ms);
  c.gms = malloc((size_t)c.nsamp * (size_t)D * sizeof *c.gms);
  c.mt = malloc((size_t)c.nsamp * sizeof *c.mt);
  c.gmt = malloc((size_t)c.nsamp * (size_t)D * sizeof *c.gmt);
  c.status = malloc((size_t)c.nsamp * sizeof *c.status);
  c.xlast = malloc((size_t)N * (size_t)D * sizeof *c.xlast);
  c.M = M;
  c.dips = dips;
  c.dip_v = malloc((size_t)(N + 1) * NDIP * sizeof *c.dip_v);
  c.dip_u = malloc((size_t)(N + 1) * NDIP * sizeof *c.dip_u);
  c.dip_g = malloc((size_t)(N + 1) * NDIP * (size_t)D * sizeof *c.dip_g);
  int nv = N * D + (c.barrier ? 1 : 0), per = c.barrier ? 5 : 4;
  double *x = malloc((size_t)nv * sizeof *x), *lb = malloc((size_t)nv * sizeof *lb), *ub = malloc((size_t)nv * sizeof *ub);
  double *tol = malloc((size_t)c.nsamp * (size_t)per * sizeof *tol);
  if (!tb || !c.su || !c.sw || !c.E || !c.mr || !c.mk || !c.gE || !c.gmr || !c.gmk || !c.ms || !c.gms || !c.mt || !c.gmt || !c.status || !c.xlast || !c.dip_v || !c.dip_u || !c.dip_g || !x || !lb || !ub || !tol) {
    st = CF_ENOMEM;
    goto out;
  }
  int j = 0;
  for (int sg = 0; sg < segs; sg++) {
    for (int m = 0; m < M; m++) {
      double xi, wi;
      gsl_integration_glfixed_point(0, 1, (size_t)m, &xi, &wi, tb);
      c.su[j] = sg + xi;
      c.sw[j] = wi;
      j++;
    }
    if (sg + 1 <= N) {
      c.su[j] = sg + 1;
      c.sw[j] = 0; /* an image: a constraint sample only */
      j++;
    }
  }
  memcpy(x, r->pts + D, (size_t)N * (size_t)D * sizeof *x);
  for (int k = 0; k < 2; k++)
    for (int kind = 0; kind < NDIP; kind++)
      c.end_m[k][kind] = (k == 0 && r->start_flat) || (kind == 3 && o->tile_gap < 0) ? HUGE_VAL
                                                                                      : margin_kind(&c, k ? x1 : x0, kind);
  /* bounds: the box of the end points, widened by their spread, by half their size, and by
   * at least 0.5 */
  for (int k = 0; k < D; k++) {
    double L, U;
    state_bounds(o, x0, x1, k, &L, &U);
    for (int i = 0; i < N; i++) {
      lb[i * D + k] = L;
      ub[i * D + k] = U;
      x[i * D + k] = fmin(fmax(x[i * D + k], L), U);
    }
  }
  if (c.barrier) {
    x[N * D] = r->peak > 0 ? r->peak * 1.01 : 1.0; /* the re-checked peak of the current path */
    /* a sound barrier: the peak of any path is at least the end states' energies (they are fixed),
     * so the epigraph variable never goes below them */
    double ends = 0;
    for (int k = 0; k < 2; k++) {
      cf_energy e;
      if (!(k == 0 && r->start_flat) && state_energy(&c.st, k ? x1 : x0, &e) == CF_OK) ends = fmax(ends, e.total);
    }
    lb[N * D] = ends;
    x[N * D] = fmax(x[N * D], ends);
    ub[N * D] = HUGE_VAL;
    if (!cf_nlopt_unboxed(o->algorithm)) ub[N * D] = 10 * (r->peak + 1); /* global algorithms need a finite box */
  }
  cf_nlopt_problem q = {.algorithm = o->algorithm, .local_algorithm = o->local_algorithm, .n = (unsigned)nv,
                        .m_ineq = (unsigned)(c.nsamp * per + (N + 1) * NDIP), .lb = lb, .ub = ub, .objective = objective,
                        .ineq = constraints, .data = &c, .ctol = 1e-10, .xtol_rel = o->xtol_rel,
                        .ftol_rel = o->ftol_rel, .maxeval = o->maxeval, .maxtime = o->maxtime,
                        .local_maxeval = o->maxeval / 4 + 1, .seeded = 1, .seed = o->seed};
  cf_nlopt_report rep = {0};
  double fmin_v = 0, t0 = cf_now_s();
  st = cf_nlopt_minimize(&q, x, &fmin_v, &rep);
  r->seconds += cf_now_s() - t0; /* over every refinement level */
  if (!rep.ran) goto out;
  int res = rep.result;
  r->nlopt_result = res;
  r->nlopt_message = rep.message;
  r->nlopt_evals = rep.evals;
  r->objective_value = fmin_v;
  if (res < 0 && res != CF_NLOPT_ROUNDOFF_LIMITED && res != CF_NLOPT_FORCED_STOP) r->verified = 0;
  unpack(&c, x);
  r->energy_evals = c.st.evals;
  /* independent dense re-check: NLopt 2.7.1 can report success with violated constraints */
  st = cf_path_check(p, r, o);
  /* the barrier's value is the path's peak: never below the largest energy the re-check found */
  if (st == CF_OK && c.barrier && r->objective_value < r->peak) r->objective_value = r->peak;
  if (st == CF_OK && res < 0 && res != CF_NLOPT_ROUNDOFF_LIMITED) r->verified = 0;
  r->algorithm = o->algorithm;
out:
  if (tb) gsl_integration_glfixed_table_free(tb);
  free(c.su);
  free(c.sw);
  free(c.E);
  free(c.mr);
  free(c.mk);
  free(c.gE);
  free(c.gmr);
  free(c.gmk);
  free(c.ms);
  free(c.gms);
  free(c.mt);
  free(c.gmt);
  free(c.status);
  free(c.xlast);
  free(c.dip_v);
  free(c.dip_u);
  free(c.dip_g);
  free(x);
  free(lb);
  free(ub);
  free(tol);
  state_close(&c.st);
  return st;
}


/* ---------------------------------------------------------------- the global phase: a roadmap */
/* With more than two parameters no grid covers the state space: when the straight path is not
 * feasible the first guesses come from a sampled roadmap (solve/roadmap.c).  Its nodes are the
 * start, the end, feasible states on the straight path and feasible states drawn uniformly from
 * the optimiser's box; each is joined to its RM_K nearest in the metric; an edge is a straight
 * segment in the state space, accepted when the segment test (conservative advancement, as in the
 * re-check) finds no violation along it, costed by its peak and its Simpson integral. */
#define RM_K 10
#define RM_DEPTH 6 /* an edge's quarter is halved at most 6 times */

typedef struct {
  ctx_state *c;
  const cf_path_opts *o;
  int D;
  double *q;   /* n x D states */
  probe *pr;   /* their probes */
  double w[64]; /* the metric's weights (s2 - s1)/(2k + 1) */
} rm_ctx;

/* a probe without the tiles' mesh unless the tiles' gap is a constraint (the re-check guards them) */
static void rm_probe(rm_ctx *m, const double *q, int flat, probe *pr)
{
  int want[NV] = {1, 1, 1, m->o->tile_gap >= 0, 1};
  pr->v[3] = 1.0;
  probe_state_some(m->c, m->o, q, flat, pr, NULL, want);
}

static double rm_dist(const rm_ctx *m, const double *a, const double *b)
{
  double s = 0;
  for (int k = 0; k < m->D; k++) s += m->w[k] * cf_sq(a[k] - b[k]);
  return sqrt(s);
}

static int rm_edge(void *data, int a, int b, double *peak, double *integral)
{
  rm_ctx *m = data;
  int D = m->D;
  const double *qa = m->q + (long)a * D, *qb = m->q + (long)b * D;
  probe p[5];
  p[0] = m->pr[a];
  p[4] = m->pr[b];
  for (int i = 1; i <= 3; i++) {
    double q[64];
    for (int k = 0; k < D; k++) q[k] = qa[k] + 0.25 * i * (qb[k] - qa[k]);
    rm_probe(m, q, 0, &p[i]);
    if (!probe_ok(&p[i])) return 0;
  }
  segtest t = {.c = m->c, .o = m->o, .qa = qa, .qb = qb, .D = D, .max_depth = RM_DEPTH};
  double L[NV] = {0};
  for (int i = 0; i < 4; i++)
    for (int v = 0; v < NV; v++) L[v] = fmax(L[v], SEG_SAFETY * 4 * fabs(p[i + 1].v[v] - p[i].v[v]));
  for (int i = 0; i < 4 && !t.failed; i++) seg_interval(&t, 0.25 * i, 0.25 * (i + 1), &p[i], &p[i + 1], L, 0);
  if (t.failed) return 0;
  double pk = t.peak;
  for (int i = 0; i < 5; i++) pk = fmax(pk, p[i].E);
  *peak = pk;
  *integral = rm_dist(m, qa, qb) / 12.0 * (p[0].E + 4 * p[1].E + 2 * p[2].E + 4 * p[3].E + p[4].E);
  return 1;
}

/* the node path as the N interior images, equally spaced in the metric along it */
static void rm_images(const rm_ctx *m, const int *nodes, int len, int N, double *pts)
{
  int D = m->D;
  double total = 0, acc = 0;
  for (int i = 0; i + 1 < len; i++) total += rm_dist(m, m->q + (long)nodes[i] * D, m->q + (long)nodes[i + 1] * D);
  int seg = 0;
  for (int im = 1; im <= N; im++) {
    double target = total * im / (N + 1.0);
    for (;;) {
      double l = rm_dist(m, m->q + (long)nodes[seg] * D, m->q + (long)nodes[seg + 1] * D);
      if (acc + l >= target || seg + 2 >= len) {
        double f = l > 0 ? fmin(1.0, fmax(0.0, (target - acc) / l)) : 0;
        for (int k = 0; k < D; k++)
          pts[im * D + k] = (1 - f) * m->q[(long)nodes[seg] * D + k] + f * m->q[(long)nodes[seg + 1] * D + k];
        break;
      }
      acc += l;
      seg++;
    }
  }
}

/* Up to two first guesses (ncand set): the roadmap's best path, and the best that avoids its
 * interior nodes (another way around an obstacle, or another route of the same class), each as
 * the N interior images into cand[c] (npts x D, ends included). */
static cf_status roadmap_starts(const cf_problem *p, const cf_path_opts *o, const cf_path *r, double *cand[2],
                                int *ncand, cf_diag *d)
{
  int D = r->D, N = r->images;
  const double *x0 = r->pts, *x1 = r->pts + (size_t)(r->npts - 1) * (size_t)D;
  *ncand = 0;
  ctx_state c;
  cf_status st = state_open(&c, p, r->modes_kappa, r->modes_tau);
  int want = D * 150 < 300 ? 300 : (D * 150 > 1500 ? 1500 : D * 150), n = 0;
  rm_ctx m = {.c = &c, .o = o, .D = D};
  m.q = malloc((size_t)want * (size_t)D * sizeof *m.q);
  m.pr = malloc((size_t)want * sizeof *m.pr);
  double *x = malloc((size_t)want * (size_t)D * sizeof *x);
  unsigned char *banned = calloc((size_t)want, 1);
  int *nodes = NULL, len = 0;
  cf_roadmap_plan *pl = NULL;
  if (st == CF_OK && (!m.q || !m.pr || !x || !banned)) st = CF_ENOMEM;
  if (st != CF_OK) goto out;
  for (int k = 0; k < D; k++) m.w[k] = c.len / (2.0 * (k < r->modes_kappa ? k : k - r->modes_kappa) + 1);
  /* the ends (nodes 0 and 1), the straight path's feasible states, then uniform draws in the box */
  memcpy(m.q, x0, (size_t)D * sizeof *x0);
  rm_probe(&m, x0, r->start_flat, &m.pr[0]);
  memcpy(m.q + D, x1, (size_t)D * sizeof *x1);
  rm_probe(&m, x1, 0, &m.pr[1]);
  n = 2;
  double lo[64], hi[64];
  for (int k = 0; k < D; k++) state_bounds(o, x0, x1, k, &lo[k], &hi[k]);
  unsigned long long rs = 0x9E3779B97F4A7C15ull ^ (unsigned long long)o->seed;
  for (long tries = 0; n < want && tries < 20L * want; tries++) {
    double *q = m.q + (long)n * D;
    if (tries < 2 * N) {
      for (int k = 0; k < D; k++) q[k] = x0[k] + (x1[k] - x0[k]) * (tries + 1.0) / (2 * N + 1.0);
    } else {
      for (int k = 0; k < D; k++) {
        rs ^= rs << 13, rs ^= rs >> 7, rs ^= rs << 17; /* xorshift64 */
        q[k] = lo[k] + (hi[k] - lo[k]) * (double)(rs >> 11) / 9007199254740992.0;
      }
    }
    rm_probe(&m, q, 0, &m.pr[n]);
    if (probe_ok(&m.pr[n])) n++;
  }
  for (long i = 0; i < (long)n * D; i++) x[i] = m.q[i] * sqrt(m.w[i % D]);
  cf_roadmap g = {.n = n, .D = D, .k = RM_K, .x = x, .edge = rm_edge, .data = &m,
                  .barrier = o->objective == CF_PATH_BARRIER, .E0 = m.pr[0].E};
  st = cf_roadmap_plan_alloc(&g, &pl);
  if (st != CF_OK) goto out;
  for (int pass = 0; pass < 2; pass++) {
    double value;
    free(nodes);
    nodes = NULL;
    if (cf_roadmap_search(&g, pl, 0, 1, pass ? banned : NULL, &value, &nodes, &len) != CF_OK) break;
    memcpy(cand[*ncand], r->pts, (size_t)r->npts * (size_t)D * sizeof *r->pts);
    rm_images(&m, nodes, len, N, cand[*ncand]);
    (*ncand)++;
    for (int i = 1; i + 1 < len; i++) banned[nodes[i]] = 1;
    if (len <= 2) break; /* the direct edge: nothing to avoid */
  }
  if (*ncand == 0) snprintf(d->msg, sizeof d->msg, "no feasible path on a roadmap of %d states", n);
out:
  cf_roadmap_plan_free(pl);
  free(nodes);
  free(banned);
  free(x);
  free(m.q);
  free(m.pr);
  state_close(&c);
  return st;
}

/* the corner cutting: where the dense re-check finds a violation between the samples, the
 * samples per segment are doubled and the optimisation resumes from the path it found */
static cf_status optimize_from(const cf_problem *p, const cf_path_opts *o, cf_path *r, const double *x0,
                               const double *x1)
{
  int M = o->samples;
  cf_status st = CF_OK;
  size_t sz = (size_t)r->npts * (size_t)r->D;
  double *first = malloc(sz * sizeof *first); /* the first guess, feasible or not */
  if (!first) return CF_ENOMEM;
  memcpy(first, r->pts, sz * sizeof *first);
  for (int level = 0; level < 4; level++, M *= 2) {
    /* from the second level on the dips between samples are constraints too */
    st = run_opt(p, o, r, M, level > 0, x0, x1);
    r->samples_used = M;
    if (st != CF_OK || r->verified || M * 2 > 256) break;
  }
  if (st == CF_OK && !r->verified) {
    /* the rounds may have cut through an obstacle: once more from the first guess, with the dips
     * from the start (its class), kept if it verifies */
    cf_path t = *r;
    t.samples = NULL;
    t.ref_path = NULL;
    t.pts = first;
    first = NULL;
    int M2 = 2 * o->samples > 64 ? 64 : 2 * o->samples;
    /* its own status: a failure here leaves r's (unverified) result standing */
    cf_status s2 = cf_path_check(p, &t, o);
    if (s2 == CF_OK) s2 = run_opt(p, o, &t, M2, 1, x0, x1);
    if (s2 == CF_ENOMEM) st = s2;
    if (s2 == CF_OK && t.verified) {
      t.samples_used = M2; /* t.seconds: r's and its own (run_opt adds to the copy) */
      t.ref_path = r->ref_path;
      r->ref_path = NULL;
      cf_path_clear(r);
      *r = t;
    } else {
      r->seconds = t.seconds;
      r->nlopt_evals += t.nlopt_evals;
      r->energy_evals += t.energy_evals;
      free(t.pts);
      free(t.samples);
    }
  }
  free(first);
  return st;
}

/* the better of two optimised paths: verified first, then the objective's value */
static int better(const cf_path *a, const cf_path *b, cf_path_objective obj)
{
  if (a->verified != b->verified) return a->verified > b->verified;
  double va = obj == CF_PATH_BARRIER ? a->peak : a->integral, vb = obj == CF_PATH_BARRIER ? b->peak : b->integral;
  return va < vb;
}

static cf_status path_optimize_run(const cf_problem *p, const cf_path_opts *o_in, cf_path *r, cf_diag *d)
{
  cf_path_opts ocopy;
  const cf_path_opts *o = resolved(p, o_in, &ocopy);
  memset(r, 0, sizeof *r);
  memset(d, 0, sizeof *d);
  int mk = o->modes_kappa, mt = o->modes_tau, D = mk + mt, N = o->images;
  if (mk < 1 || mt < 1 || D > 32 || N < 1 || N > CF_PATH_MAX_IMAGES || o->samples < 1 || o->samples > 64) {
    snprintf(d->msg, sizeof d->msg, "modes must be 1..16 each, images 1..1000, samples 1..64");
    return CF_EINVAL;
  }
  int aok = cf_nlopt_known(o->algorithm), lok = cf_nlopt_known(o->local_algorithm ? o->local_algorithm : "LD_MMA");
  if (!aok || !lok) {
    snprintf(d->msg, sizeof d->msg, "unknown NLopt algorithm \"%s\"; expected a name such as LD_SLSQP, LD_CCSAQ, "
             "LD_MMA, LN_COBYLA, AUGLAG, GN_ISRES, G_MLSL_LDS", aok ? o->local_algorithm : o->algorithm);
    return CF_EINVAL;
  }
  r->modes_kappa = mk;
  r->modes_tau = mt;
  r->D = D;
  r->images = N;
  r->npts = N + 2;
  r->pts = calloc((size_t)r->npts * (size_t)D, sizeof *r->pts);
  if (!r->pts) return CF_ENOMEM;
  cf_status st = endpoints(p, o, r, d);
  if (st != CF_OK) return st;
  double *x0 = r->pts, *x1 = r->pts + (size_t)(r->npts - 1) * (size_t)D;
  if (!r->start_flat && (st = check_state(p, mk, mt, x0, "start", o, d)) != CF_OK) return st;
  if ((st = check_state(p, mk, mt, x1, "end", o, d)) != CF_OK) return st;
  /* the first guess: the straight path, or the graph-search path when that is infeasible */
  for (int i = 1; i <= N; i++)
    for (int k = 0; k < D; k++) r->pts[i * D + k] = x0[k] + (x1[k] - x0[k]) * i / (N + 1.0);
  cf_path_opts oc = *o;
  st = cf_path_check(p, r, &oc);
  if (st != CF_OK) return st;
  r->initial = "straight";
  if (!r->verified && D == 2) {
    cf_path g;
    cf_diag gd;
    cf_path_opts go = *o;
    if (go.reference_n < 21) go.reference_n = 101;
    if (cf_path_graph(p, &go, &g, &gd) == CF_OK && g.ref_n > 1) {
      for (int i = 1; i <= N; i++) {
        double pos = (double)i / (N + 1.0) * (double)(g.ref_n - 1);
        int a = (int)floor(pos), b = a + 1 < g.ref_n ? a + 1 : a;
        double f = pos - a;
        for (int k = 0; k < D; k++) r->pts[i * D + k] = (1 - f) * g.ref_path[2 * a + k] + f * g.ref_path[2 * b + k];
      }
      r->initial = "graph search";
    }
    cf_path_clear(&g);
  }

  if (!r->verified && D > 2) {
    double *cand[2];
    size_t sz = (size_t)r->npts * (size_t)D;
    cand[0] = malloc(2 * sz * sizeof *cand[0]);
    if (!cand[0]) return CF_ENOMEM;
    cand[1] = cand[0] + sz;
    int nc = 0;
    cf_diag rd;
    memset(&rd, 0, sizeof rd);
    st = roadmap_starts(p, o, r, cand, &nc, &rd);
    if (st != CF_OK || nc == 0) {
      free(cand[0]);
      if (st != CF_OK) return st;
      /* no way on the roadmap: the optimiser starts from the straight path */
      return optimize_from(p, o, r, x0, x1);
    }
    /* every candidate optimised; the best verified kept */
    cf_path best;
    memset(&best, 0, sizeof best);
    double seconds = 0;
    int have = 0;
    for (int k = 0; k < nc && st == CF_OK; k++) {
      cf_path t = *r;
      t.samples = NULL;
      t.ref_path = NULL;
      t.pts = malloc(sz * sizeof *t.pts);
      if (!t.pts) {
        st = CF_ENOMEM;
        break;
      }
      memcpy(t.pts, cand[k], sz * sizeof *t.pts);
      t.initial = k == 0 ? "roadmap" : "roadmap (second route)";
      st = cf_path_check(p, &t, o);
      if (st == CF_OK) st = optimize_from(p, o, &t, t.pts, t.pts + sz - D);
      seconds += t.seconds;
      if (st == CF_OK && (!have || better(&t, &best, o->objective))) {
        cf_path_clear(&best);
        best = t;
        have = 1;
      } else {
        cf_path_clear(&t);
      }
      if (st != CF_OK && st != CF_ENOMEM && have) st = CF_OK; /* the first candidate's result stands */
    }
    free(cand[0]);
    if (st != CF_OK || !have) {
      cf_path_clear(&best);
      return st != CF_OK ? st : CF_ENOMEM;
    }
    cf_path_clear(r);
    *r = best;
    r->seconds = seconds;
    return CF_OK;
  }
  return optimize_from(p, o, r, x0, x1);
}

cf_status cf_path_optimize(const cf_problem *p, const cf_path_opts *o_in, cf_path *r, cf_diag *d)
{
  cf_status st = path_optimize_run(p, o_in, r, d);
  stamp(r, o_in);
  return st;
}

static cf_status graph_once(const cf_problem *p, const cf_path_opts *o, int n, cf_path *r, cf_diag *d);

/* The reference on n x n and on a grid of half the resolution: the barrier is the finer
 * value, the integral (first order in h) its Richardson extrapolation 2 T_n - T_{n/2}; the
 * difference of the two grids is the reference's error estimate. */
static cf_status path_graph_run(const cf_problem *p, const cf_path_opts *o_in, cf_path *r, cf_diag *d)
{
  cf_path_opts ocopy;
  const cf_path_opts *o = resolved(p, o_in, &ocopy);
  memset(r, 0, sizeof *r);
  memset(d, 0, sizeof *d);
  if (o->modes_kappa != 1 || o->modes_tau != 1) {
    snprintf(d->msg, sizeof d->msg, "the graph-search reference needs a two-parameter problem (one mode each)");
    return CF_EINVAL;
  }
  int n = o->reference_n > 2 ? o->reference_n : 201;
  if (n % 2 == 0) n++;
  cf_path coarse;
  cf_status st = graph_once(p, o, (n + 1) / 2, &coarse, d);
  if (st != CF_OK) return st;
  st = graph_once(p, o, n, r, d);
  if (st == CF_OK) {
    double fine = r->reference, c = coarse.reference;
    r->reference_err = fabs(fine - c);
    if (o->objective == CF_PATH_INTEGRAL) r->reference = 2 * fine - c;
    r->reference_fine = fine;
  }
  cf_path_clear(&coarse);
  return st;
}

cf_status cf_path_graph(const cf_problem *p, const cf_path_opts *o_in, cf_path *r, cf_diag *d)
{
  cf_status st = path_graph_run(p, o_in, r, d);
  stamp(r, o_in);
  return st;
}

/* ---------------------------------------------------------------- fixed paths */
static cf_status path_fixed_run(const cf_problem *p, double t0, double t1, int n, cf_path *r, cf_diag *d)
{
  memset(r, 0, sizeof *r);
  memset(d, 0, sizeof *d);
  if (n < 2 || !(t1 > t0)) return CF_EINVAL;
  cf_problem q;
  cf_status st = cf_problem_clone(p, &q);
  if (st != CF_OK) return st;
  cf_plan *plan;
  st = cf_plan_alloc(&q, &plan);
  if (st != CF_OK) {
    cf_problem_clear(&q);
    return st;
  }
  r->samples = calloc((size_t)n, sizeof *r->samples);
  if (!r->samples) {
    cf_plan_free(plan);
    cf_problem_clear(&q);
    return CF_ENOMEM;
  }
  r->nsamples = n;
  r->fixed = 1;
  r->verified = 1;
  r->worst_margin_rulings = r->worst_margin_kappa = HUGE_VAL;
  for (int k = 0; k < n; k++) {
    cf_path_sample *sm = &r->samples[k];
    double t = k == n - 1 ? t1 : t0 + (t1 - t0) * k / (n - 1.0);
    sm->u = (t - t0) / (t1 - t0);
    sm->t = t;
    sm->image = 1;
    cf_energy e;
    cf_plan_energy(plan, t, &e);
    sm->status = e.status;
    if (e.status == CF_OK) sm->E[0] = e.tile[0].energy, sm->E[1] = e.tile[1].energy, sm->E[2] = e.total;
    else if (e.status == CF_EFLAT && (k == 0 || k == n - 1)) sm->status = CF_OK; /* the flat end of a motion */
    else {
      if (r->verified) r->fail_u = sm->u, r->fail_status = e.status;
      r->verified = 0;
    }
    sm->margin_rulings = fmin(e.tile[0].margin_rulings, e.tile[1].margin_rulings);
    sm->margin_kappa = e.margin_kappa;
    r->peak = fmax(r->peak, sm->E[2]);
  }
  cf_plan_free(plan);
  cf_problem_clear(&q);
  r->algorithm = "fixed (the problem's kappa(s,t), tau(s,t))";
  return CF_OK;
}

cf_status cf_path_fixed(const cf_problem *p, double t0, double t1, int n, cf_path *r, cf_diag *d)
{
  cf_status st = path_fixed_run(p, t0, t1, n, r, d);
  stamp(r, NULL);
  return st;
}

/* ---------------------------------------------------------------- graph search (grid.c) */
/* The grid's edges are checked along their length by the segment test (as the re-check's and the
 * roadmap's): a node's distances and their largest change to a 4-neighbour give the Lipschitz
 * estimate; an edge is evaluated between its nodes only where that bound does not hold. */
typedef struct {
  ctx_state *c;
  const cf_path_opts *o;
  int n, s0, start_flat;
  double a[2], h[2];
  probe *pr;
  double *slope;      /* nn x NV */
  signed char *cache; /* nn x 25: the edge to (dx, dy) in [-2, 2]^2; 0 unknown, 1 feasible, -1 not */
} gr_ctx;

static int gr_edge_ok(void *data, int u, int v)
{
  gr_ctx *g = data;
  int n = g->n, dx = v % n - u % n, dy = v / n - u / n;
  if (abs(dx) > 2 || abs(dy) > 2) return 1;
  long cu = (long)u * 25 + (dx + 2) * 5 + (dy + 2), cv = (long)v * 25 + (-dx + 2) * 5 + (-dy + 2);
  if (g->cache[cu]) return g->cache[cu] > 0;
  int ok = 1;
  if (!(g->start_flat && (u == g->s0 || v == g->s0))) { /* the flat start: a limit, no distances */
    double qa[2] = {g->a[0] + g->h[0] * (u % n), g->a[1] + g->h[1] * (u / n)};
    double qb[2] = {g->a[0] + g->h[0] * (v % n), g->a[1] + g->h[1] * (v / n)};
    double L[NV];
    for (int i = 0; i < NV; i++)
      L[i] = SEG_SAFETY * fmax(g->slope[(long)u * NV + i], g->slope[(long)v * NV + i]) * (abs(dx) + abs(dy));
    segtest t = {.c = g->c, .o = g->o, .qa = qa, .qb = qb, .D = 2, .max_depth = 8};
    seg_interval(&t, 0, 1, &g->pr[u], &g->pr[v], L, 0);
    ok = !t.failed;
  }
  g->cache[cu] = g->cache[cv] = ok ? 1 : -1;
  return ok;
}

static cf_status graph_once(const cf_problem *p, const cf_path_opts *o, int n, cf_path *r, cf_diag *d)
{
  memset(r, 0, sizeof *r);
  cf_path ends;
  memset(&ends, 0, sizeof ends);
  ends.npts = 2;
  ends.D = 2;
  ends.pts = calloc(4, sizeof *ends.pts);
  if (!ends.pts) return CF_ENOMEM;
  cf_status st = endpoints(p, o, &ends, d);
  if (st != CF_OK) {
    cf_path_clear(&ends);
    return st;
  }
  double a[2], b[2];
  for (int k = 0; k < 2; k++) {
    double lo = fmin(ends.pts[k], ends.pts[2 + k]), hi = fmax(ends.pts[k], ends.pts[2 + k]), pad = fmax(fmax(hi - lo, 0.5 * fmax(fabs(lo), fabs(hi))), 0.5);
    a[k] = lo - pad;
    b[k] = hi + pad;
  }
  if (isfinite(o->kappa_lo)) a[0] = o->kappa_lo;
  if (isfinite(o->kappa_hi)) b[0] = o->kappa_hi;
  if (isfinite(o->tau_lo)) a[1] = o->tau_lo;
  if (isfinite(o->tau_hi)) b[1] = o->tau_hi;
  /* the grid passes through the start and the end exactly: a whole number of steps between
   * them in each coordinate, and the box shifted onto the start */
  double h[2] = {(b[0] - a[0]) / (n - 1), (b[1] - a[1]) / (n - 1)};
  for (int k = 0; k < 2; k++) {
    double span = ends.pts[2 + k] - ends.pts[k];
    if (fabs(span) > 0) {
      double m = fmax(1.0, round(fabs(span) / h[k]));
      h[k] = fabs(span) / m;
    }
    a[k] = ends.pts[k] - h[k] * round((ends.pts[k] - a[k]) / h[k]);
  }
  int s0 = (int)lround((ends.pts[0] - a[0]) / h[0]) + n * (int)lround((ends.pts[1] - a[1]) / h[1]);
  int s1 = (int)lround((ends.pts[2] - a[0]) / h[0]) + n * (int)lround((ends.pts[3] - a[1]) / h[1]);
  int start_flat = ends.start_flat;
  cf_path_clear(&ends);
  if (s0 < 0 || s0 >= n * n || s1 < 0 || s1 >= n * n) {
    snprintf(d->msg, sizeof d->msg, "the start or end lies outside the reference grid");
    return CF_EINVAL;
  }
  long nn = (long)n * n;
  gr_ctx gr;
  memset(&gr, 0, sizeof gr);
  double *E = malloc((size_t)nn * sizeof *E);
  int *ok = malloc((size_t)nn * sizeof *ok), *nodes = NULL, plen = 0;
  ctx_state c;
  st = state_open(&c, p, 1, 1);
  if (!E || !ok || st != CF_OK) {
    st = st != CF_OK ? st : CF_ENOMEM;
    goto out;
  }
  gr.pr = malloc((size_t)nn * sizeof *gr.pr);
  gr.slope = calloc((size_t)nn * NV, sizeof *gr.slope);
  gr.cache = calloc((size_t)nn * 25, 1);
  if (!gr.pr || !gr.slope || !gr.cache) {
    st = CF_ENOMEM;
    goto out;
  }
  gr.c = &c, gr.o = o, gr.n = n;
  memcpy(gr.a, a, sizeof a);
  memcpy(gr.h, h, sizeof h);
  for (long k = 0; k < nn; k++) {
    double q[2] = {a[0] + h[0] * (double)(k % n), a[1] + h[1] * (double)(k / n)};
    int want[NV] = {1, 1, 1, o->tile_gap >= 0, 1};
    gr.pr[k].v[3] = 1.0;
    probe_state_some(&c, o, q, start_flat && k == s0, &gr.pr[k], NULL, want);
    ok[k] = probe_ok(&gr.pr[k]);
    E[k] = gr.pr[k].E;
  }
  /* each node's largest change of each distance to a 4-neighbour: the slope per grid step that the
   * edges' Lipschitz estimates start from */
  for (long k = 0; k < nn; k++) {
    int kx = (int)(k % n), ky = (int)(k / n);
    const int dd[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int m = 0; m < 4; m++) {
      int x2 = kx + dd[m][0], y2 = ky + dd[m][1];
      if (x2 < 0 || y2 < 0 || x2 >= n || y2 >= n) continue;
      long k2 = x2 + (long)n * y2;
      /* every neighbour, feasible or not (no fold: v = -1): next to an obstacle the steepest
       * direction is the one into it */
      if (start_flat && (k == s0 || k2 == s0)) continue;
      for (int i = 0; i < NV; i++) gr.slope[k * NV + i] = fmax(gr.slope[k * NV + i], fabs(gr.pr[k2].v[i] - gr.pr[k].v[i]));
    }
  }
  gr.s0 = s0, gr.start_flat = start_flat;
  if (!ok[s0] || !ok[s1]) {
    snprintf(d->msg, sizeof d->msg, "the start or end node of the reference grid is not feasible");
    st = CF_EINVAL;
    goto out;
  }
  /* the metric is the L2 norm over the crease, sqrt(len) |dq| for one mode each */
  double wmet = sqrt(c.len), value;
  cf_grid g = {n, n, {wmet * h[0], wmet * h[1]}, E, ok, o->objective == CF_PATH_BARRIER, gr_edge_ok, &gr};
  st = cf_grid_search(&g, s0, s1, &value, &nodes, &plen, NULL);
  if (st == CF_ENOPATH) snprintf(d->msg, sizeof d->msg, "no feasible path from the start to the end on the reference grid");
  if (st != CF_OK) goto out;
  /* the graph path (the picture and the optimiser's first guess) and the grid, for both
   * objectives */
  r->ref_path = malloc((size_t)plen * 2 * sizeof *r->ref_path);
  if (!r->ref_path) {
    st = CF_ENOMEM;
    goto out;
  }
  r->ref_n = plen;
  for (int ii = 0; ii < plen; ii++) {
    r->ref_path[2 * ii] = a[0] + h[0] * (nodes[ii] % n);
    r->ref_path[2 * ii + 1] = a[1] + h[1] * (nodes[ii] / n);
  }
  r->ref_grid = n;
  r->ref_box[0] = a[0], r->ref_box[1] = a[0] + h[0] * (n - 1), r->ref_box[2] = a[1], r->ref_box[3] = a[1] + h[1] * (n - 1);
  r->reference = value;
  st = CF_OK;
out:
  free(E);
  free(ok);
  free(nodes);
  free(gr.pr);
  free(gr.slope);
  free(gr.cache);
  state_close(&c);
  return st;
}

/* ---------------------------------------------------------------- states as problems */
/* a key path's state: the keys' values between the nearest two re-check states, linearly */
static cf_status key_state(const cf_problem *p, const cf_path *r, double u, cf_problem *out, double *t)
{
  if (r->nsamples < 2) return CF_EINVAL;
  cf_status st = cf_problem_clone(p, out);
  if (st != CF_OK) return st;
  long j = 0;
  while (j < r->nsamples - 2 && r->samples[j + 1].u < u) j++;
  const cf_path_sample *a = &r->samples[j], *b = &r->samples[j + 1];
  double w = b->u > a->u ? (u - a->u) / (b->u - a->u) : 0;
  w = fmin(fmax(w, 0), 1);
  for (int k = 0; k < r->D && st == CF_OK; k++) st = cf_param_set(out, &r->prm[k], (1 - w) * a->q[k] + w * b->q[k]);
  if (st != CF_OK) cf_problem_clear(out);
  else if (t) *t = out->t;
  return st;
}

cf_status cf_path_state_problem(const cf_problem *p, const cf_path *r, double u, cf_problem *out, double *t)
{
  double tt;
  if (!t) t = &tt;
  if (r->kind == CF_PATH_KEYS) return key_state(p, r, u, out, t);
  cf_status st = cf_problem_clone(p, out);
  if (st != CF_OK) return st;
  if (r->fixed) {
    /* the problem's own motion: t runs over [t0, t1] with u */
    double t0 = r->samples[0].t, t1 = r->samples[r->nsamples - 1].t;
    *t = t0 + (t1 - t0) * u;
    return CF_OK;
  }
  double q[64];
  if (r->quasistatic) {
    /* the steps' states, linearly between the nearest two */
    double pos = u * (double)(r->nsamples - 1);
    long a = (long)floor(pos), b = a + 1 < r->nsamples ? a + 1 : a;
    if (a >= r->nsamples) a = b = r->nsamples - 1;
    double f = pos - (double)a;
    for (int k = 0; k < r->D; k++) q[k] = (1 - f) * r->samples[a].q[k] + f * r->samples[b].q[k];
  } else {
    spline_eval(r->pts, r->npts, r->D, u * (r->npts - 1), q, NULL);
  }
  cf_field *k, *ta;
  st = cf_field_legendre((size_t)r->modes_kappa, q, p->crease.s1, p->crease.s2, &k);
  if (st != CF_OK) {
    cf_problem_clear(out); /* the clone is not handed out (found by review) */
    return st;
  }
  st = cf_field_legendre((size_t)r->modes_tau, q + r->modes_kappa, p->crease.s1, p->crease.s2, &ta);
  if (st != CF_OK) {
    cf_field_free(k);
    cf_problem_clear(out);
    return st;
  }
  cf_field_free(out->crease.kappa);
  cf_field_free(out->crease.tau);
  out->crease.kappa = k;
  out->crease.tau = ta;
  *t = 0;
  return CF_OK;
}

cf_status cf_path_grid(const cf_problem *p, const cf_path_opts *o_in, const double box[4], int n, double *E, int *ok)
{
  cf_path_opts oc;
  const cf_path_opts *o = resolved(p, o_in, &oc);
  ctx_state c;
  cf_status st = state_open(&c, p, 1, 1);
  if (st != CF_OK) {
    state_close(&c);
    return st;
  }
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double q[2] = {box[0] + (box[1] - box[0]) * i / (n - 1.0), box[2] + (box[3] - box[2]) * j / (n - 1.0)};
      cf_energy e;
      cf_status es = state_energy(&c, q, &e);
      double m = fmin(e.tile[0].margin_rulings, e.tile[1].margin_rulings);
      ok[i + n * j] = es == CF_OK && m >= o->margin_rulings && e.margin_kappa > o->margin_kappa && angle_ok(o, &e);
      if (ok[i + n * j] == 0 && es == CF_OK) ok[i + n * j] = 2; /* a fold, but outside the margins */
      if (ok[i + n * j] == 1 && self_margin(&c) < o->self_gap) ok[i + n * j] = 3; /* the crease meets itself */
      if (ok[i + n * j] == 1 && o->tile_gap >= 0 && !(tile_margin(&c, TILE_NS, TILE_NV) > o->tile_gap))
        ok[i + n * j] = 4; /* the tiles meet */
      E[i + n * j] = es == CF_OK ? e.total : 0;
    }
  state_close(&c);
  return CF_OK;
}

/* ---------------------------------------------------------------- quasi-static actuation */
/* the progress coordinate of a state */
static double progress_of(ctx_state *c, const cf_path_opts *o, const double *q, int *ok)
{
  *ok = 1;
  if (o->progress == CF_PROGRESS_FOLD_ANGLE) {
    /* the angle between the tiles' normals at s: n1.n2 = sin^2 g - cos^2 g, so pi - 2|gamma| */
    cf_field_set_coefs(c->q.crease.kappa, q);
    cf_field_set_coefs(c->q.crease.tau, q + c->mk);
    cf_crease_point cp;
    cf_status st = cf_crease_eval(&c->q.crease, o->progress_s, 0, &cp);
    if (st == CF_EFLAT) return 0;
    if (st != CF_OK) {
      *ok = 0;
      return 0;
    }
    return 3.14159265358979323846 - 2 * fabs(cp.gamma);
  }
  /* the distance between the crease's end points */
  cf_field_set_coefs(c->q.crease.kappa, q);
  cf_field_set_coefs(c->q.crease.tau, q + c->mk);
  if (cf_frame_solve(c->frame, 0.0, NSELF, c->s, c->fp) != CF_OK) {
    *ok = 0;
    return 0;
  }
  const double *a = c->fp[0].y, *b = c->fp[NSELF - 1].y;
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

typedef struct {
  ctx_state st;
  const cf_path_opts *o;
  int D;
  double target;
} qs_ctx;

static double qs_obj(unsigned n, const double *x, double *grad, void *data)
{
  qs_ctx *c = data;
  cf_energy e;
  cf_status s = state_energy(&c->st, x, &e);
  double E = s == CF_OK ? e.total : 1e3;
  if (grad) {
    double xp[64];
    for (unsigned d = 0; d < n; d++) {
      double h = c->o->fd_step * fmax(1.0, fabs(x[d])), v[2];
      for (int sg = 0; sg < 2; sg++) {
        memcpy(xp, x, n * sizeof *x);
        xp[d] += sg ? -h : h;
        cf_energy ep;
        v[sg] = state_energy(&c->st, xp, &ep) == CF_OK ? ep.total : E;
      }
      grad[d] = (v[0] - v[1]) / (2 * h);
    }
  }
  return E;
}

static double qs_eq(unsigned n, const double *x, double *grad, void *data)
{
  qs_ctx *c = data;
  int ok;
  double v = progress_of(&c->st, c->o, x, &ok) - c->target;
  if (grad) {
    double xp[64];
    for (unsigned d = 0; d < n; d++) {
      double h = c->o->fd_step * fmax(1.0, fabs(x[d])), w[2];
      for (int sg = 0; sg < 2; sg++) {
        memcpy(xp, x, n * sizeof *x);
        xp[d] += sg ? -h : h;
        w[sg] = progress_of(&c->st, c->o, xp, &ok);
      }
      grad[d] = (w[0] - w[1]) / (2 * h);
    }
  }
  return v;
}

/* the progress constraint in the driver's vector form (m = 1) */
static void qs_eq_m(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data)
{
  (void)m;
  res[0] = qs_eq(n, x, grad, data);
}

static void qs_ineq(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data)
{
  qs_ctx *c = data;
  (void)m;
  double xp[64], vals[3][2];
  for (int pass = -1; pass < (grad ? (int)n : 0); pass++) {
    for (int sg = 0; sg < (pass < 0 ? 1 : 2); sg++) {
      memcpy(xp, x, n * sizeof *x);
      double h = pass >= 0 ? c->o->fd_step * fmax(1.0, fabs(x[pass])) : 0;
      if (pass >= 0) xp[pass] += sg ? -h : h;
      cf_energy e;
      cf_status s = state_energy(&c->st, xp, &e);
      double mr = fmin(e.tile[0].margin_rulings, e.tile[1].margin_rulings);
      double r0 = c->o->margin_rulings + SLACK - (isfinite(mr) ? mr : (s == CF_OK ? 1 : -1));
      double mke = kappa_margin_eff(c->o, &e);
      double r1 = c->o->margin_kappa + SLACK * 1e-2 - (isfinite(mke) ? mke : -1);
      double r2 = c->o->self_gap + SLACK * c->st.len - self_margin(&c->st);
      if (pass < 0) {
        res[0] = r0, res[1] = r1, res[2] = r2;
      } else {
        vals[0][sg] = r0, vals[1][sg] = r1, vals[2][sg] = r2;
      }
    }
    if (pass >= 0) {
      double h = c->o->fd_step * fmax(1.0, fabs(x[pass]));
      for (int k = 0; k < 3; k++) grad[(size_t)k * n + (size_t)pass] = (vals[k][0] - vals[k][1]) / (2 * h);
    }
  }
}

static cf_status path_quasistatic_run(const cf_problem *p, const cf_path_opts *o_in, int steps, cf_path *r, cf_diag *d)
{
  cf_path_opts oc;
  const cf_path_opts *o = resolved(p, o_in, &oc);
  memset(r, 0, sizeof *r);
  memset(d, 0, sizeof *d);
  int mk = o->modes_kappa, mt = o->modes_tau, D = mk + mt;
  if (steps < 2 || steps > 100000 || mk < 1 || mt < 1 || D > 32) return CF_EINVAL;
  r->modes_kappa = mk, r->modes_tau = mt, r->D = D, r->npts = 2;
  r->pts = calloc(2 * (size_t)D, sizeof *r->pts);
  if (!r->pts) return CF_ENOMEM;
  cf_status st = endpoints(p, o, r, d);
  if (st != CF_OK) return st;
  double *x0 = r->pts, *x1 = r->pts + D;
  if (!r->start_flat && (st = check_state(p, mk, mt, x0, "start", o, d)) != CF_OK) return st;
  if ((st = check_state(p, mk, mt, x1, "end", o, d)) != CF_OK) return st;
  qs_ctx c;
  memset(&c, 0, sizeof c);
  st = state_open(&c.st, p, mk, mt);
  if (st != CF_OK) {
    state_close(&c.st);
    return st;
  }
  c.o = o;
  c.D = D;
  int ok0, ok1;
  double c0 = progress_of(&c.st, o, x0, &ok0), c1 = progress_of(&c.st, o, x1, &ok1);
  r->samples = calloc((size_t)steps + 1, sizeof *r->samples);
  if (!r->samples || !ok0 || !ok1) {
    state_close(&c.st);
    if (!ok0 || !ok1) snprintf(d->msg, sizeof d->msg, "the progress coordinate is not defined at the start or end");
    return r->samples ? CF_EINVAL : CF_ENOMEM;
  }
  r->nsamples = steps + 1;
  r->verified = 1;
  r->quasistatic = 1;
  r->worst_margin_rulings = r->worst_margin_kappa = r->worst_margin_self = r->worst_margin_tiles = HUGE_VAL;
  double x[64], lb[64], ub[64];
  for (int k = 0; k < D; k++) {
    double lo = fmin(x0[k], x1[k]), hi = fmax(x0[k], x1[k]), pad = fmax(fmax(hi - lo, 0.5 * fmax(fabs(lo), fabs(hi))), 0.5);
    lb[k] = lo - pad, ub[k] = hi + pad;
  }
  const char *alg = o->algorithm ? o->algorithm : "LD_SLSQP";
  if (!cf_nlopt_known(alg) || !(cf_nlopt_same(alg, "LD_SLSQP") || cf_nlopt_same(alg, "LN_COBYLA") ||
                                cf_nlopt_same(alg, "AUGLAG_EQ") || cf_nlopt_same(alg, "AUGLAG"))) {
    /* (it was replaced by LD_SLSQP without a word: the path then said another algorithm ran) */
    state_close(&c.st);
    snprintf(d->msg, sizeof d->msg, "--algorithm %s: the quasi-static steps minimise under an equality (the progress "
             "coordinate), which %s; expected LD_SLSQP (default), LN_COBYLA, AUGLAG or AUGLAG_EQ", alg,
             cf_nlopt_known(alg) ? "it does not take" : "an unknown algorithm cannot");
    return CF_EINVAL;
  }
  double t0 = cf_now_s();
  long evals = 0;
  for (int k = 0; k <= steps; k++) {
    double lam = (double)k / steps;
    cf_path_sample *sm = &r->samples[k];
    sm->u = lam;
    c.target = c0 + (c1 - c0) * lam;
    sm->t = c.target; /* the progress coordinate */
    if (k == 0 || k == steps) {
      memcpy(x, k == 0 ? x0 : x1, (size_t)D * sizeof *x);
    } else {
      /* warm start from the previous step; the first step (and a step after a failure) starts
       * where the straight line from start to end reaches the target (bisection on the line) */
      if (k == 1 || !r->verified) {
        double lo = 0, hi = 1;
        for (int it = 0; it < 60; it++) {
          double mid = 0.5 * (lo + hi), xm[64];
          for (int j = 0; j < D; j++) xm[j] = x0[j] + (x1[j] - x0[j]) * mid;
          int okm;
          double pm = progress_of(&c.st, o, xm, &okm);
          if ((pm - c.target) * (c1 - c0) < 0) lo = mid;
          else hi = mid;
        }
        for (int j = 0; j < D; j++) x[j] = x0[j] + (x1[j] - x0[j]) * 0.5 * (lo + hi);
      }
      /* the local MMA of AUGLAG stops on xtol only (local_ftol_rel < 0) */
      cf_nlopt_problem q = {.algorithm = alg, .n = (unsigned)D, .m_ineq = 3, .m_eq = 1, .lb = lb, .ub = ub,
                            .objective = qs_obj, .ineq = qs_ineq, .eq = qs_eq_m, .data = &c, .ctol = 1e-10,
                            .xtol_rel = o->xtol_rel, .ftol_rel = o->ftol_rel, .maxeval = o->maxeval,
                            .local_ftol_rel = -1};
      cf_nlopt_report rep = {0};
      double fv;
      cf_status qs = cf_nlopt_minimize(&q, x, &fv, &rep);
      evals += rep.evals;
      if (!rep.ran) {
        state_close(&c.st);
        return qs;
      }
      if (rep.result < 0 && rep.result != CF_NLOPT_ROUNDOFF_LIMITED) r->verified = 0;
    }
    memcpy(sm->q, x, (size_t)D * sizeof *x);
    cf_energy e;
    cf_status es = state_energy(&c.st, x, &e);
    int flat = k == 0 && r->start_flat;
    sm->status = flat ? CF_OK : es;
    sm->image = 1;
    if (es == CF_OK) sm->E[0] = e.tile[0].energy, sm->E[1] = e.tile[1].energy, sm->E[2] = e.total;
    sm->margin_rulings = fmin(e.tile[0].margin_rulings, e.tile[1].margin_rulings);
    sm->margin_kappa = e.margin_kappa;
    sm->margin_self = self_margin(&c.st);
    sm->margin_tiles = es == CF_OK && !flat ? tile_margin(&c.st, TILE_NS, TILE_NV) : HUGE_VAL;
    int okp;
    double cp = progress_of(&c.st, o, x, &okp);
    /* the independent check of every step: a fold, the margins, the progress reached */
    if (!flat && (es != CF_OK || !(sm->margin_rulings >= o->margin_rulings - 1e-9) || !angle_ok(o, &e) ||
                  !(sm->margin_kappa > o->margin_kappa - 1e-12) || !(sm->margin_self >= o->self_gap) ||
                  !(sm->margin_tiles > 0) || !(fabs(cp - c.target) <= 1e-6 * (1 + fabs(c1 - c0))))) {
      if (r->verified) r->fail_u = lam, r->fail_status = es != CF_OK ? es : CF_ESTEP;
      r->verified = 0;
    }
    if (!flat) {
      r->worst_margin_rulings = fmin(r->worst_margin_rulings, sm->margin_rulings);
      r->worst_margin_kappa = fmin(r->worst_margin_kappa, sm->margin_kappa);
      r->worst_margin_self = fmin(r->worst_margin_self, sm->margin_self);
      r->worst_margin_tiles = fmin(r->worst_margin_tiles, sm->margin_tiles);
    }
    r->peak = fmax(r->peak, sm->E[2]);
  }
  /* the force dE/dc by central differences along the steps (one-sided at the ends) */
  for (int k = 0; k <= steps; k++) {
    int a = k > 0 ? k - 1 : 0, b = k < steps ? k + 1 : steps;
    double dc = r->samples[b].t - r->samples[a].t;
    r->samples[k].force = dc != 0 ? (r->samples[b].E[2] - r->samples[a].E[2]) / dc : 0;
  }
  r->nlopt_evals = (int)evals;
  r->energy_evals = c.st.evals;
  r->seconds = cf_now_s() - t0;
  r->algorithm = alg;
  r->progress_start = c0;
  r->progress_end = c1;
  state_close(&c.st);
  return CF_OK;
}

cf_status cf_path_quasistatic(const cf_problem *p, const cf_path_opts *o_in, int steps, cf_path *r, cf_diag *d)
{
  cf_status st = path_quasistatic_run(p, o_in, steps, r, d);
  stamp(r, o_in);
  return st;
}

cf_status cf_path_optimize_ref(const cf_problem *p, const cf_path_opts *o, cf_path *r, cf_diag *d, char *warn,
                               size_t wlen)
{
  if (warn && wlen) warn[0] = 0;
  cf_status st = cf_path_optimize(p, o, r, d);
  if (st != CF_OK || !(o->reference_n > 0 && o->modes_kappa == 1 && o->modes_tau == 1)) return st;
  cf_path g;
  cf_diag gd;
  if (cf_path_graph(p, o, &g, &gd) == CF_OK) {
    r->reference = g.reference;
    r->reference_err = g.reference_err;
    r->ref_grid = g.ref_grid;
    memcpy(r->ref_box, g.ref_box, sizeof r->ref_box);
    r->ref_path = g.ref_path;
    r->ref_n = g.ref_n;
    g.ref_path = NULL;
  } else if (warn && wlen) {
    cf_copy_str(warn, wlen, gd.msg);
  }
  cf_path_clear(&g);
  return CF_OK;
}
