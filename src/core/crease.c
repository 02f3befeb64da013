/* Crease kinematics (T§1-2, paper Theorem 3.1): gamma, alpha1, alpha2 in their robust atan2
 * forms and their s-derivatives, the ruling integral L of T§3, and the reference crease x0(s)
 * from theta0 = heading + int kappa0. */
#include "core/core.h"

#include <math.h>
#include <stdlib.h>

cf_status cf_crease_eval(const cf_crease *c, double s, double t, cf_crease_point *p)
{
  double k[3], tau[3];
  cf_field_eval(c->kappa, s, t, 2, k);
  cf_field_eval(c->tau, s, t, 1, tau);
  p->s = s;
  p->t = t;
  p->kappa = k[0];
  p->dkappa = k[1];
  p->ddkappa = k[2];
  p->tau = tau[0];
  p->dtau = tau[1];
  if (!isfinite(k[0]) || !isfinite(k[1]) || !isfinite(k[2]) || !isfinite(tau[0]) ||
      !isfinite(tau[1]))
    return CF_ENONFINITE;
  if (k[0] == 0.0) return CF_EINFLECT;
  if (c->gamma) {
    /* Design mode: gamma(s) is given, kappa0 = kappa sin(gamma) is derived (T§2). */
    double g[3];
    cf_field_eval(c->gamma, s, t, 2, g);
    if (!isfinite(g[0]) || !isfinite(g[1]) || !isfinite(g[2])) return CF_ENONFINITE;
    double cg = cos(g[0]), sg = sin(g[0]);
    /* kappa0 before the flat returns: the energy's kappa margin reads it for CF_EFLAT too (it read
     * what an earlier point left there: found by review) */
    p->kappa0 = k[0] * sg;
    if (fabs(g[0]) >= CF_PI / 2) return CF_EFLAT;
    if (cg < CF_FLAT_TOL) return CF_EFLAT;
    p->gamma = g[0];
    p->cg = cg;
    p->sg = sg;
    p->dgamma = g[1];
    p->ddgamma = g[2];
    p->dkappa0 = k[1] * sg + k[0] * cg * g[1];
    return CF_OK;
  }
  double k0[3];
  cf_field_eval(c->kappa0, s, t, 2, k0);
  if (!isfinite(k0[0]) || !isfinite(k0[1]) || !isfinite(k0[2])) return CF_ENONFINITE;
  p->kappa0 = k0[0];
  p->dkappa0 = k0[1];
  double ak = fabs(k[0]), ak0 = fabs(k0[0]);
  if (ak0 > ak * (1 + CF_FLAT_TOL)) return CF_EKAPPA;
  if (ak0 >= ak * (1 - CF_FLAT_TOL)) return CF_EFLAT;
  double u = k0[0] / k[0];
  double du = (k0[1] * k[0] - k0[0] * k[1]) / (k[0] * k[0]);
  double ddu = k0[2] / k[0] - 2 * k0[1] * k[1] / (k[0] * k[0]) - k0[0] * k[2] / (k[0] * k[0]) +
               2 * k0[0] * k[1] * k[1] / (k[0] * k[0] * k[0]);
  /* cos(gamma) = sqrt((|k| - |k0|)(|k| + |k0|))/|k|: the difference is exact near the flat
   * state (Sterbenz), whereas 1 - u with u = k0/k already carries the rounding of u */
  double root = sqrt((ak - ak0) * (ak + ak0));
  double cg = root / ak;
  p->cg = cg;
  p->sg = u;
  p->gamma = atan2(k[0] > 0 ? k0[0] : -k0[0], root);
  p->dgamma = du / cg;
  p->ddgamma = (ddu + u * p->dgamma * p->dgamma) / cg;
  return CF_OK;
}

void cf_crease_clear(cf_crease *c)
{
  cf_field_free(c->kappa);
  cf_field_free(c->tau);
  cf_field_free(c->kappa0);
  cf_field_free(c->gamma);
  cf_field_free(c->right.kappa0);
  cf_field_free(c->right.gamma);
  c->kappa = c->tau = c->kappa0 = c->gamma = c->right.kappa0 = c->right.gamma = NULL;
}

int cf_crease_two_sheets(const cf_crease *c) { return c->right.kappa0 != NULL || c->right.gamma != NULL; }

const cf_crease *cf_crease_side(const cf_crease *c, int side, cf_crease *view)
{
  if (side == 0 || !cf_crease_two_sheets(c)) return c;
  *view = *c;
  view->kappa0 = c->right.kappa0;
  view->gamma = c->right.gamma;
  if (c->right.own_start) view->start[0] = c->right.start[0], view->start[1] = c->right.start[1];
  if (c->right.own_heading) view->heading = c->right.heading;
  view->right.kappa0 = view->right.gamma = NULL;
  return view;
}

void cf_ruling_eval(const cf_crease_point *p, int surface, cf_ruling *r)
{
  double sig = p->kappa > 0 ? 1.0 : -1.0;
  double cg = p->cg, sg = p->sg;
  double dcgk = p->dkappa * cg - p->kappa * sg * p->dgamma; /* (kappa cos g)' */
  double X, Y, dX, dY, w;
  if (surface == 1) {
    Y = -sig * p->kappa * cg;
    X = -sig * (p->tau + p->dgamma);
    dY = -sig * dcgk;
    dX = -sig * (p->dtau + p->ddgamma);
    w = p->tau + p->dgamma;
  } else {
    Y = sig * p->kappa * cg;
    X = sig * (p->dgamma - p->tau);
    dY = sig * dcgk;
    dX = sig * (p->ddgamma - p->dtau);
    w = p->dgamma - p->tau;
  }
  double rr = X * X + Y * Y, rn = sqrt(rr);
  r->alpha = atan2(Y, X);
  r->dalpha = (X * dY - Y * dX) / rr;
  r->a = Y / rn;
  r->ca = X / rn;
  r->b = p->kappa0 - r->dalpha;
  r->nprime2 = p->kappa * p->kappa * cg * cg + w * w;
}

cf_status cf_ruling_length_integral(double a, double b, double d, double v1, double v2, double *L)
{
  double J1 = a + d * b * v1, J2 = a + d * b * v2;
  if (J1 == 0.0 && v1 == 0.0) return CF_ETANGENT;
  if (!(J1 * J2 > 0.0)) return CF_ECROSS;
  double dv = v2 - v1;
  double q = d * b * dv / J1; /* 1 + q = J2/J1 > 0 */
  /* log1p(q)/q: log(1+q)/b loses all digits as b -> 0, and q = 0 is the exact limit 1 */
  double g = q == 0.0 ? 1.0 : log1p(q) / q;
  *L = dv / fabs(J1) * g;
  return CF_OK;
}

/* ---------------------------------------------------------------- reference crease */
#define CHEB_N 16 /* Chebyshev degree per panel: analytic kappa0 on panels <= 1/8 long */

struct cf_refcrease {
  double costab[(CHEB_N + 1) * (CHEB_N + 1)]; /* cos(pi j k / N): the DCT of every panel */
  int closed;   /* constant kappa0: closed form */
  double s1, s2, start[2], heading, kappa0;
  size_t np;    /* panels */
  double hp;    /* panel length */
  double *coef; /* per panel: 3 x (CHEB_N + 1) coefficients of theta, x, y, offsets included */
};

/* Chebyshev coefficients of values at x_j = cos(j pi / N), in the convention
 * f = sum' c_k T_k (the k = 0 term halved). */
static void cheb_coef(const double *costab, const double *f, double *c)
{
  for (int k = 0; k <= CHEB_N; k++) {
    double sum = 0;
    for (int j = 0; j <= CHEB_N; j++) {
      double w = (j == 0 || j == CHEB_N) ? 0.5 : 1.0;
      sum += w * f[j] * costab[j * (CHEB_N + 1) + k];
    }
    c[k] = 2.0 * sum / CHEB_N;
  }
  c[CHEB_N] *= 0.5; /* the last coefficient of the interpolant is halved too */
}

static double cheb_eval(const double *c, double y)
{
  double b0 = 0, b1 = 0, b2 = 0;
  for (int k = CHEB_N; k >= 1; k--) {
    b2 = b1;
    b1 = b0;
    b0 = 2 * y * b1 - b2 + c[k];
  }
  return y * b0 - b1 + 0.5 * c[0];
}

/* Coefficients of the integral from y = -1 (panel half-length hl), plus `offset`. */
static void cheb_integrate(const double *c, double hl, double offset, double *ci)
{
  double cc[CHEB_N + 2];
  for (int k = 0; k <= CHEB_N; k++) cc[k] = c[k];
  cc[CHEB_N + 1] = 0;
  ci[0] = 0;
  for (int k = 1; k <= CHEB_N; k++) {
    double next = k + 1 <= CHEB_N ? cc[k + 1] : 0.0;
    ci[k] = hl * (cc[k - 1] - next) / (2.0 * k);
  }
  /* The degree-N+1 term is dropped: c_N is at rounding level for resolved panels. */
  double at_minus1 = 0, sgn = -1;
  for (int k = 1; k <= CHEB_N; k++, sgn = -sgn) at_minus1 += sgn * ci[k];
  ci[0] = 2.0 * (offset - at_minus1);
}

static cf_status ref_build(cf_refcrease *r, const cf_crease *c, double t)
{
  r->s1 = c->s1;
  r->s2 = c->s2;
  r->start[0] = c->start[0];
  r->start[1] = c->start[1];
  r->heading = c->heading;
  if (!c->gamma && cf_field_is_const_in_s(c->kappa0)) {
    double d[3];
    cf_field_eval(c->kappa0, c->s1, t, 0, d);
    if (!isfinite(d[0])) return CF_ENONFINITE;
    r->closed = 1;
    r->kappa0 = d[0];
    return CF_OK;
  }
  r->closed = 0;
  double len = c->s2 - c->s1;
  /* a length a file cannot give (crease.s is refused beyond it) may still come from a scan axis */
  if (!(len > 0 && len <= CF_CREASE_MAX_LENGTH)) return CF_EINVAL;
  size_t np = (size_t)ceil(len / 0.125);
  if (np < 4) np = 4;
  if (np != r->np) {
    free(r->coef);
    r->coef = malloc(np * 3 * (CHEB_N + 1) * sizeof *r->coef);
    if (!r->coef) {
      r->np = 0;
      return CF_ENOMEM;
    }
    r->np = np;
  }
  r->hp = len / (double)np;
  double theta = c->heading, x = c->start[0], y = c->start[1];
  for (size_t i = 0; i < np; i++) {
    double a = c->s1 + (double)i * r->hp, hl = 0.5 * r->hp, m = a + hl;
    double f[CHEB_N + 1], cf[CHEB_N + 1], cs[CHEB_N + 1];
    double *ct = r->coef + i * 3 * (CHEB_N + 1), *cx = ct + CHEB_N + 1, *cy = cx + CHEB_N + 1;
    for (int j = 0; j <= CHEB_N; j++) {
      double sj = m + hl * r->costab[j * (CHEB_N + 1) + 1];
      cf_crease_point p;
      if (c->gamma) {
        cf_status st = cf_crease_eval(c, sj, t, &p);
        /* kappa = 0 (an inflection or a straight segment): kappa0 = kappa sin(gamma) = 0 exactly */
        if (st == CF_EINFLECT) st = CF_OK, p.kappa0 = 0.0;
        if (st != CF_OK) return st;
        f[j] = p.kappa0;
      } else {
        double d[3];
        cf_field_eval(c->kappa0, sj, t, 0, d);
        f[j] = d[0];
      }
      if (!isfinite(f[j])) return CF_ENONFINITE;
    }
    cheb_coef(r->costab, f, cf);
    cheb_integrate(cf, hl, theta, ct);
    double fc[CHEB_N + 1], fs[CHEB_N + 1];
    for (int j = 0; j <= CHEB_N; j++) {
      double th = cheb_eval(ct, r->costab[j * (CHEB_N + 1) + 1]);
      fc[j] = cos(th);
      fs[j] = sin(th);
    }
    cheb_coef(r->costab, fc, cf);
    cheb_coef(r->costab, fs, cs);
    cheb_integrate(cf, hl, x, cx);
    cheb_integrate(cs, hl, y, cy);
    theta = cheb_eval(ct, 1.0);
    x = cheb_eval(cx, 1.0);
    y = cheb_eval(cy, 1.0);
  }
  return CF_OK;
}

cf_status cf_refcrease_alloc(const cf_crease *c, double t, cf_refcrease **out)
{
  *out = NULL;
  cf_refcrease *r = calloc(1, sizeof *r);
  if (!r) return CF_ENOMEM;
  for (int j = 0; j <= CHEB_N; j++)
    for (int k = 0; k <= CHEB_N; k++) r->costab[j * (CHEB_N + 1) + k] = cos(CF_PI * j * k / CHEB_N);
  cf_status st = ref_build(r, c, t);
  if (st != CF_OK) {
    cf_refcrease_free(r);
    return st;
  }
  *out = r;
  return CF_OK;
}

cf_status cf_refcrease_update(cf_refcrease *r, const cf_crease *c, double t)
{
  return ref_build(r, c, t);
}

/* A crease of constant kappa0: the chord form e^{i(h + k D/2)} D sinc(k D/2) (no 1/kappa0, exact for
 * straight creases); with dir, the unit tangent at the angle theta0 = (h + k D/2) + k D/2 by the
 * addition formulas from the chord's angle (no sine or cosine of theta0 of its own) */
static void ref_closed(const cf_refcrease *r, double s, double x0[2], double *theta0, double dir[2])
{
  double D = s - r->s1, half = 0.5 * r->kappa0 * D, sh = sin(half);
  double sinc = half == 0.0 ? 1.0 : sh / half;
  double ang = r->heading + half, sa = sin(ang), ca = cos(ang);
  x0[0] = r->start[0] + D * sinc * ca;
  x0[1] = r->start[1] + D * sinc * sa;
  *theta0 = r->heading + r->kappa0 * D;
  if (dir) {
    double chh = cos(half);
    dir[0] = ca * chh - sa * sh;
    dir[1] = sa * chh + ca * sh;
  }
}

void cf_refcrease_eval(const cf_refcrease *r, double s, double x0[2], double *theta0)
{
  if (r->closed) {
    ref_closed(r, s, x0, theta0, NULL);
    return;
  }
  double u = (s - r->s1) / r->hp;
  long i = (long)floor(u);
  if (i < 0) i = 0;
  if (i >= (long)r->np) i = (long)r->np - 1;
  double y = 2.0 * (u - (double)i) - 1.0;
  const double *ct = r->coef + (size_t)i * 3 * (CHEB_N + 1);
  *theta0 = cheb_eval(ct, y);
  x0[0] = cheb_eval(ct + CHEB_N + 1, y);
  x0[1] = cheb_eval(ct + 2 * (CHEB_N + 1), y);
}

void cf_refcrease_eval_dir(const cf_refcrease *r, double s, double x0[2], double *theta0, double dir[2])
{
  if (r->closed) {
    ref_closed(r, s, x0, theta0, dir);
    return;
  }
  cf_refcrease_eval(r, s, x0, theta0);
  dir[0] = cos(*theta0);
  dir[1] = sin(*theta0);
}

void cf_refcrease_free(cf_refcrease *r)
{
  if (!r) return;
  free(r->coef);
  free(r);
}
