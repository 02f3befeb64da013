/* Plans and tile energies (T§3, paper Sec. 6): E = (Em/24) int h^3 |n'|^2 L ds per tile, by
 * Gauss-Legendre panels (adaptive bisection, split at the s where a ruling switches boundary
 * pieces) or GSL's adaptive qag; a constant integrand (constant kappa, tau, kappa0 and a
 * boundary concentric with the crease, like the annulus) is integrated exactly from one
 * evaluation: model no more than the scene needs. */
#include "internal.h"

#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_KINKS 256
#define BISECT_STACK 64

struct cf_plan {
  const cf_problem *p;
  cf_refcrease *ref;
  int ref_depends_on_t;
  double ref_t;
  int n, m; /* Gauss-Legendre orders: value and (coarser) error estimate */
  double *xn, *wn, *xm, *wm;
  gsl_integration_workspace *ws;
  int closed[2];      /* constant integrand */
  int multi[2];       /* more than one piece, or pieces whose hit can switch: find kinks */
  double kinks[MAX_KINKS + 2];
  /* context of the current evaluation (the GSL callback has only a void pointer) */
  double t;
  cf_side side;
  cf_status st;
  double fail_s;
  int evals;
};

void cf_quad_opts_default(cf_quad_opts *o)
{
  o->method = CF_QUAD_GAUSS;
  o->nodes = 16;
  o->rtol = 1e-10;
  o->atol = 1e-300;
  o->max_panels = 4096;
  o->kink_samples = 64;
}

int cf_side_surface(cf_branch branch, cf_side side)
{
  return (branch == CF_BRANCH_A) == (side == CF_LEFT) ? 1 : 2;
}

double cf_side_direction(cf_branch branch, cf_side side)
{
  (void)side;
  return branch == CF_BRANCH_A ? 1.0 : -1.0;
}

const char *cf_side_name(cf_side side) { return side == CF_LEFT ? "left" : "right"; }

void cf_problem_init(cf_problem *p)
{
  memset(p, 0, sizeof *p);
  p->modulus = 1.0;
  p->tile[0].thickness = p->tile[1].thickness = 1.0;
  p->crease.frame_T[0] = 1.0;
  p->crease.frame_p[1] = 1.0;
  cf_quad_opts_default(&p->quad);
  cf_frame_opts_default(&p->frame);
}

void cf_problem_clear(cf_problem *p)
{
  cf_crease_clear(&p->crease);
  for (int i = 0; i < 2; i++) {
    cf_boundary_clear(&p->tile[i].boundary);
    cf_field_free(p->tile[i].h);
    p->tile[i].h = NULL;
  }
}

/* ---------------------------------------------------------------- the integrand */
static cf_status ruling_at(cf_plan *pl, cf_side side, double s, double t, cf_crease_point *cp,
                           cf_ruling *r, double x0[2], double e[2], double *vt, size_t *piece)
{
  const cf_problem *p = pl->p;
  cf_status st = cf_crease_eval(&p->crease, s, t, cp);
  if (st != CF_OK) return st;
  int surface = cf_side_surface(p->branch, side);
  double d = cf_side_direction(p->branch, side);
  cf_ruling_eval(cp, surface, r);
  double th;
  cf_refcrease_eval(pl->ref, s, x0, &th);
  double ct = cos(th), sn = sin(th), ca = cos(r->alpha), sa = sin(r->alpha);
  /* e = cos(a) x0' - sin(a) p0 with x0' = (cos th, sin th), p0 = (-sin th, cos th) */
  e[0] = ca * ct + sa * sn;
  e[1] = ca * sn - sa * ct;
  double w[2] = {d * e[0], d * e[1]};
  st = cf_boundary_hit(&p->tile[side].boundary, x0, w, vt, piece);
  /* a ruling that meets the envelope of the rulings (a + d b v = 0 at v > 0) before any
   * boundary: the rulings cross inside the tile, which is the cause to report */
  if (st == CF_EMISS && r->b != 0.0 && -r->a / (d * r->b) > 0) st = CF_ECROSS;
  return st;
}

static cf_status integrand(cf_plan *pl, cf_side side, double s, double t, double *f, double *vt,
                           size_t *piece)
{
  cf_crease_point cp;
  cf_ruling r;
  double x0[2], e[2], v;
  cf_status st = ruling_at(pl, side, s, t, &cp, &r, x0, e, &v, piece);
  if (st != CF_OK) return st;
  double L;
  st = cf_ruling_length_integral(r.a, r.b, cf_side_direction(pl->p->branch, side), 0.0, v, &L);
  if (st != CF_OK) return st;
  const cf_tile *tl = &pl->p->tile[side];
  double h = tl->thickness;
  if (tl->h) {
    double hd[3];
    cf_field_eval(tl->h, s, t, 0, hd);
    h = hd[0];
    if (!(h > 0)) return h <= 0 ? CF_EINVAL : CF_ENONFINITE;
  }
  double val = h * h * h * r.nprime2 * L;
  if (!isfinite(val)) return CF_ENONFINITE;
  *f = val;
  if (vt) *vt = v;
  pl->evals++;
  return CF_OK;
}

cf_status cf_plan_integrand(cf_plan *plan, cf_side side, double s, double t, double *f,
                            double *vt)
{
  return integrand(plan, side, s, t, f, vt, NULL);
}

/* ---------------------------------------------------------------- planning */
static int field_const(const cf_field *f) { return !f || cf_field_is_const_in_s(f); }

/* Constant kappa, tau, kappa0 (or gamma), thickness, and a boundary that keeps vtilde
 * constant: one circle concentric with the circular crease, a line parallel to a straight
 * crease, or a constant length.  Then the integrand does not depend on s. */
static int integrand_is_constant(const cf_problem *p, cf_side side)
{
  const cf_crease *c = &p->crease;
  const cf_tile *tl = &p->tile[side];
  if (!field_const(c->kappa) || !field_const(c->tau) || !field_const(c->kappa0) ||
      !field_const(c->gamma) || !field_const(tl->h) || tl->boundary.n != 1)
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
      (!p->crease.kappa0) == (!p->crease.gamma) || q->nodes < 2 || q->nodes > 64 ||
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
  pl->m = q->nodes / 2 > 1 ? q->nodes / 2 : 1;
  cf_status st = gl_table(pl->n, &pl->xn, &pl->wn);
  if (st == CF_OK) st = gl_table(pl->m, &pl->xm, &pl->wm);
  if (st == CF_OK && q->method == CF_QUAD_ADAPTIVE) {
    pl->ws = gsl_integration_workspace_alloc((size_t)q->max_panels);
    if (!pl->ws) st = CF_ENOMEM;
  }
  /* in design mode kappa0 = kappa sin(gamma) moves with t when kappa does */
  pl->ref_depends_on_t = p->crease.gamma != NULL;
  pl->ref_t = p->t;
  if (st == CF_OK) st = cf_refcrease_alloc(&p->crease, p->t, &pl->ref);
  if (st != CF_OK) {
    cf_plan_free(pl);
    return st;
  }
  for (int i = 0; i < 2; i++) {
    pl->closed[i] = integrand_is_constant(p, (cf_side)i);
    pl->multi[i] = needs_kinks(p, (cf_side)i);
  }
  *out = pl;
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
  free(pl);
}

/* ---------------------------------------------------------------- kinks */
static cf_status piece_at(cf_plan *pl, cf_side side, double s, size_t *piece)
{
  double f, vt;
  return integrand(pl, side, s, pl->t, &f, &vt, piece);
}

/* Sample s, and where the hit piece changes, bisect to the switch point. */
static cf_status find_kinks(cf_plan *pl, cf_side side, size_t *nk)
{
  const cf_crease *c = &pl->p->crease;
  int K = pl->p->quad.kink_samples;
  size_t n = 0, prev = 0;
  double sprev = c->s1;
  for (int i = 0; i <= K; i++) {
    double s = i == K ? c->s2 : c->s1 + (c->s2 - c->s1) * i / K;
    size_t pc;
    cf_status st = piece_at(pl, side, s, &pc);
    if (st != CF_OK) {
      pl->fail_s = s;
      return st;
    }
    if (i > 0 && pc != prev && n < MAX_KINKS) {
      double a = sprev, b = s;
      for (int it = 0; it < 200 && b - a > 4e-16 * (fabs(a) + fabs(b)); it++) {
        double mid = 0.5 * (a + b);
        size_t pm;
        st = piece_at(pl, side, mid, &pm);
        if (st != CF_OK) {
          pl->fail_s = mid;
          return st;
        }
        if (pm == prev)
          a = mid;
        else
          b = mid;
      }
      pl->kinks[++n] = 0.5 * (a + b);
    }
    prev = pc;
    sprev = s;
  }
  *nk = n;
  return CF_OK;
}

/* ---------------------------------------------------------------- quadrature */
static cf_status gl(cf_plan *pl, cf_side side, double a, double b, int n, const double *x,
                    const double *w, double *q)
{
  double hl = 0.5 * (b - a), m = 0.5 * (a + b), sum = 0;
  for (int i = 0; i < n; i++) {
    double f, s = m + hl * x[i];
    cf_status st = integrand(pl, side, s, pl->t, &f, NULL, NULL);
    if (st != CF_OK) {
      pl->fail_s = s;
      return st;
    }
    sum += w[i] * f;
  }
  *q = hl * sum;
  return CF_OK;
}

/* Adaptive Gauss-Legendre panels on [a, b]: accept a panel when the n- and n/2-point rules
 * agree to rtol (relative to the panel) or atol; else bisect.  The reported error is the
 * sum of |Q_n - Q_{n/2}|, an upper estimate: for analytic integrands Q_n converges
 * geometrically, so its error is far below that of Q_{n/2}. */
static cf_status gauss_adaptive(cf_plan *pl, cf_side side, double a, double b, double *res,
                                double *err, int *panels)
{
  const cf_quad_opts *o = &pl->p->quad;
  double stack[BISECT_STACK][2];
  int top = 0;
  stack[top][0] = a;
  stack[top][1] = b;
  top++;
  *res = *err = 0;
  while (top > 0) {
    top--;
    double lo = stack[top][0], hi = stack[top][1], qn, qm;
    cf_status st = gl(pl, side, lo, hi, pl->n, pl->xn, pl->wn, &qn);
    if (st == CF_OK) st = gl(pl, side, lo, hi, pl->m, pl->xm, pl->wm, &qm);
    if (st != CF_OK) return st;
    double e = fabs(qn - qm);
    int accept = e <= fmax(o->rtol * fabs(qn), o->atol * (hi - lo) / (b - a));
    if (!accept && (top + 2 > BISECT_STACK || *panels + 2 > o->max_panels ||
                    hi - lo < 1e-12 * (fabs(lo) + fabs(hi) + 1))) {
      accept = 1; /* cannot split further: keep the value, report the error honestly */
      pl->st = CF_EQUAD;
    }
    if (accept) {
      *res += qn;
      *err += e;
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

static double gsl_cb(double s, void *data)
{
  cf_plan *pl = data;
  if (pl->st != CF_OK) return 0.0;
  double f;
  cf_status st = integrand(pl, pl->side, s, pl->t, &f, NULL, NULL);
  if (st != CF_OK) {
    pl->st = st;
    pl->fail_s = s;
    return 0.0;
  }
  return f;
}

static cf_status tile_energy(cf_plan *pl, cf_side side, cf_tile_energy *te, const char **method)
{
  const cf_problem *p = pl->p;
  const cf_crease *c = &p->crease;
  double len = c->s2 - c->s1, scale = p->modulus / 24.0;
  te->side = side;
  te->surface = cf_side_surface(p->branch, side);
  te->energy = te->abserr = 0;
  te->panels = te->evals = 0;
  te->nkinks = 0;
  pl->evals = 0;
  pl->side = side;
  pl->st = CF_OK;
  if (pl->closed[side]) {
    double f, s = c->s1 + 0.5 * len;
    cf_status st = integrand(pl, side, s, pl->t, &f, NULL, NULL);
    if (st != CF_OK) {
      pl->fail_s = s;
      return st;
    }
    te->energy = scale * f * len;
    te->abserr = 8 * 2.220446049250313e-16 * te->energy; /* rounding of a few operations */
    te->panels = 1;
    te->evals = 1;
    *method = "constant integrand (exact)";
    return CF_OK;
  }
  size_t nk = 0;
  pl->kinks[0] = c->s1;
  if (pl->multi[side]) {
    cf_status st = find_kinks(pl, side, &nk);
    if (st != CF_OK) return st;
  } else {
    /* the ends are outside every Gauss node: check that the fold exists there too */
    size_t pc;
    cf_status st = piece_at(pl, side, c->s1, &pc);
    if (st != CF_OK) {
      pl->fail_s = c->s1;
      return st;
    }
    st = piece_at(pl, side, c->s2, &pc);
    if (st != CF_OK) {
      pl->fail_s = c->s2;
      return st;
    }
  }
  pl->kinks[nk + 1] = c->s2;
  te->nkinks = nk;
  double sum = 0, err = 0;
  for (size_t i = 0; i <= nk; i++) {
    double a = pl->kinks[i], b = pl->kinks[i + 1], r = 0, e = 0;
    if (!(b > a)) continue;
    if (p->quad.method == CF_QUAD_ADAPTIVE) {
      gsl_function F = {gsl_cb, pl};
      int gs = gsl_integration_qag(&F, a, b, p->quad.atol, p->quad.rtol, (size_t)p->quad.max_panels,
                                   GSL_INTEG_GAUSS21, pl->ws, &r, &e);
      if (pl->st != CF_OK) return pl->st;
      if (gs != 0) pl->st = CF_EQUAD;
      te->panels += (int)pl->ws->size;
      *method = "gsl qag (Gauss-Kronrod 21)";
    } else {
      cf_status st = gauss_adaptive(pl, side, a, b, &r, &e, &te->panels);
      if (st != CF_OK) return st;
      *method = "gauss-legendre panels";
    }
    sum += r;
    err += e;
  }
  te->energy = scale * sum;
  te->abserr = scale * err;
  te->evals = pl->evals;
  if (!isfinite(te->energy) || !isfinite(te->abserr)) return CF_ENONFINITE;
  return pl->st; /* CF_OK, or CF_EQUAD when a panel could not reach the tolerance */
}

cf_status cf_plan_energy(cf_plan *pl, double t, cf_energy *e)
{
  memset(e, 0, sizeof *e);
  e->method = "none";
  if (!isfinite(t)) {
    e->status = CF_EINVAL;
    return e->status;
  }
  pl->t = t;
  if (pl->ref_depends_on_t && t != pl->ref_t) {
    cf_status st = cf_refcrease_update(pl->ref, &pl->p->crease, t);
    if (st != CF_OK) {
      e->status = st;
      e->fail_s = pl->p->crease.s1;
      return st;
    }
    pl->ref_t = t;
  }
  for (int i = 0; i < 2; i++) {
    pl->fail_s = pl->p->crease.s1;
    cf_status st = tile_energy(pl, (cf_side)i, &e->tile[i], &e->method);
    if (st != CF_OK) {
      e->status = st;
      e->fail_side = (cf_side)i;
      e->fail_s = pl->fail_s;
      e->tile[0].energy = e->tile[1].energy = e->total = 0; /* never a half-valid result */
      e->tile[0].abserr = e->tile[1].abserr = e->abserr = 0;
      return st;
    }
  }
  e->total = e->tile[0].energy + e->tile[1].energy;
  e->abserr = e->tile[0].abserr + e->tile[1].abserr;
  e->status = CF_OK;
  return CF_OK;
}

cf_status cf_plan_tile_point(cf_plan *pl, cf_side side, double s, double t, double vfrac,
                             const cf_frame_point *fr, cf_tile_point *out)
{
  if (pl->ref_depends_on_t && t != pl->ref_t) {
    cf_status st = cf_refcrease_update(pl->ref, &pl->p->crease, t);
    if (st != CF_OK) return st;
    pl->ref_t = t;
  }
  cf_crease_point cp;
  cf_ruling r;
  double x0[2], e[2], vt;
  cf_status st = ruling_at(pl, side, s, t, &cp, &r, x0, e, &vt, NULL);
  if (st != CF_OK) return st;
  double d = cf_side_direction(pl->p->branch, side), v = vfrac * vt;
  double J = r.a + d * r.b * v;
  if (J == 0.0 || (r.a + d * r.b * vt) * r.a <= 0) return r.a == 0 ? CF_ETANGENT : CF_ECROSS;
  out->vt = vt;
  out->x[0] = x0[0] + v * d * e[0];
  out->x[1] = x0[1] + v * d * e[1];
  out->lambda2 = r.nprime2 / (J * J);
  if (fr) {
    int surface = cf_side_surface(pl->p->branch, side);
    double cg = cp.cg, sg = cp.sg, ca = cos(r.alpha), sa = sin(r.alpha);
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
