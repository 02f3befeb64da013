/* Scalar fields f(s, t) with s-derivatives: numbers, expressions (expr.c) and tables
 * (GSL cubic splines).  Crease kinematics (T§1-2) are built from these. */
#include "core/core.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_spline.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* GSL's default error handler aborts the process; the library reads GSL's status codes instead
 * (quadrature that misses its tolerance is CF_EQUAD, ...).  The CLI turned the handler off in
 * main only, so a program embedding the library (the Python package) died on such an error (found
 * by a red-team helper: adaptive quadrature with max_panels 1).  When the library is loaded, the
 * default handler is turned off; a handler the host set before is kept (found by review). */
__attribute__((constructor)) static void gsl_quiet(void)
{
  gsl_error_handler_t *prev = gsl_set_error_handler_off();
  if (prev) gsl_set_error_handler(prev);
}

struct cf_field {
  cf_field_kind kind;
  double value;
  cf_expr *expr;
  size_t n;
  double *s, *v;
  gsl_spline *spline;
  gsl_interp_accel *acc; /* per field: a clone has its own, so clones are thread-safe */
  int uses_s;            /* expression: depends on s (else its s-derivatives vanish) */
  double ls1, ls2;       /* Legendre: the interval (coefficients in v, n of them) */
  int cached;            /* expression without s: the value at cache_t */
  double cache_t, cache_v;
  unsigned long long stamp; /* unique to this field and its present values (cf_field_stamp) */
};

/* a new stamp, never given before (fields are made and changed on many threads) */
static unsigned long long next_stamp(void)
{
  static unsigned long long counter;
  return __atomic_add_fetch(&counter, 1, __ATOMIC_RELAXED);
}

unsigned long long cf_field_stamp(const cf_field *f) { return f ? f->stamp : 0; }

cf_field *cf_field_const(double value)
{
  cf_field *f = calloc(1, sizeof *f);
  if (!f) return NULL;
  f->stamp = next_stamp();
  f->kind = CF_FIELD_CONST;
  f->value = value;
  return f;
}

cf_status cf_field_expr(const char *text, const char *vars, cf_field **out, char *err,
                        size_t errlen)
{
  return cf_field_expr_with(text, vars, NULL, out, err, errlen);
}

int cf_field_set_parameter(cf_field *f, const char *name, double v)
{
  if (!(f && f->kind == CF_FIELD_EXPR && cf_expr_set_param(f->expr, name, v))) return 0;
  f->cached = 0; /* the value kept for an expression without s is the old parameter's (found by review) */
  f->stamp = next_stamp();
  return 1;
}

cf_status cf_field_expr_with(const char *text, const char *vars, const cf_parameters *prm, cf_field **out, char *err,
                             size_t errlen)
{
  *out = NULL;
  cf_expr *e;
  cf_status st = cf_expr_alloc_with(text, vars, prm, &e, err, errlen);
  if (st != CF_OK) return st;
  cf_field *f = calloc(1, sizeof *f);
  if (!f) {
    cf_expr_free(e);
    return CF_ENOMEM;
  }
  f->stamp = next_stamp();
  f->kind = CF_FIELD_EXPR;
  f->expr = e;
  f->uses_s = cf_expr_uses(e, vars[0]);
  *out = f;
  return CF_OK;
}

cf_status cf_field_table(size_t n, const double *s, const double *values, cf_field **out,
                         char *err, size_t errlen)
{
  *out = NULL;
  if (n < 2) {
    if (err) snprintf(err, errlen, "a table needs at least 2 samples, got %zu", n);
    return CF_EINVAL;
  }
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(s[i]) || !isfinite(values[i])) {
      if (err) snprintf(err, errlen, "table sample %zu is not a finite number", i);
      return CF_EINVAL;
    }
    if (i > 0 && !(s[i] > s[i - 1])) {
      if (err) snprintf(err, errlen, "table abscissae must increase strictly (sample %zu)", i);
      return CF_EINVAL;
    }
  }
  cf_field *f = calloc(1, sizeof *f);
  if (!f) return CF_ENOMEM;
  f->stamp = next_stamp();
  f->kind = CF_FIELD_TABLE;
  f->n = n;
  f->s = malloc(n * sizeof *f->s);
  f->v = malloc(n * sizeof *f->v);
  const gsl_interp_type *type = n >= 3 ? gsl_interp_cspline : gsl_interp_linear;
  f->spline = gsl_spline_alloc(type, n);
  f->acc = gsl_interp_accel_alloc();
  if (!f->s || !f->v || !f->spline || !f->acc) {
    cf_field_free(f);
    return CF_ENOMEM;
  }
  for (size_t i = 0; i < n; i++) {
    f->s[i] = s[i];
    f->v[i] = values[i];
  }
  if (gsl_spline_init(f->spline, f->s, f->v, n) != GSL_SUCCESS) {
    cf_field_free(f);
    if (err) snprintf(err, errlen, "cannot build the spline of the table");
    return CF_EINVAL;
  }
  *out = f;
  return CF_OK;
}

cf_status cf_field_legendre(size_t n, const double *c, double s1, double s2, cf_field **out)
{
  *out = NULL;
  if (n < 1 || !(s1 < s2)) return CF_EINVAL;
  cf_field *f = calloc(1, sizeof *f);
  if (!f) return CF_ENOMEM;
  f->stamp = next_stamp();
  f->kind = CF_FIELD_LEGENDRE;
  f->n = n;
  f->ls1 = s1;
  f->ls2 = s2;
  f->v = malloc(n * sizeof *f->v);
  if (!f->v) {
    free(f);
    return CF_ENOMEM;
  }
  cf_field_set_coefs(f, c);
  *out = f;
  return CF_OK;
}

/* A Bernstein polynomial sum c_k B_k^{n-1}(x), x = (s - s1)/(s2 - s1): the thickness profiles of
 * `curvefold design`.  Chosen over Legendre for them because min c_k <= h <= max c_k on [s1, s2]
 * (the convex hull property): bounds on the coefficients are bounds on the thickness. */
cf_status cf_field_bernstein(size_t n, const double *c, double s1, double s2, cf_field **out)
{
  if (n > 64) {
    *out = NULL;
    return CF_EINVAL;
  }
  cf_status st = cf_field_legendre(n, c, s1, s2, out);
  if (st == CF_OK) (*out)->kind = CF_FIELD_BERNSTEIN;
  return st;
}

void cf_bernstein_basis(size_t n, double x, double *B)
{
  /* B_k^{n-1}(x) by the triangle of de Casteljau (stable for x in [0, 1]) */
  B[0] = 1.0;
  double y = 1.0 - x;
  for (size_t j = 1; j < n; j++) {
    double saved = 0.0;
    for (size_t k = 0; k < j; k++) {
      double tmp = B[k];
      B[k] = saved + y * tmp;
      saved = x * tmp;
    }
    B[j] = saved;
  }
}

/* value and derivatives by de Casteljau on the coefficients and their differences */
static void bernstein(const cf_field *f, double s, int order, double d[3])
{
  size_t n = f->n;
  double len = f->ls2 - f->ls1, x = (s - f->ls1) / len, y = 1.0 - x;
  double w[64];
  d[0] = d[1] = d[2] = 0.0;
  if (n > 64) return; /* cf_field_bernstein refuses more */
  for (int k = 0; k <= order && (size_t)k < n; k++) {
    /* the k-th forward differences, scaled: d^k/ds^k = (n-1)...(n-k) / len^k * sum Delta^k c B^{n-1-k} */
    size_t m = n - (size_t)k;
    for (size_t i = 0; i < m; i++) {
      double v = 0;
      /* Delta^k c_i = sum_j (-1)^{k-j} C(k, j) c_{i+j} */
      if (k == 0) v = f->v[i];
      else if (k == 1) v = f->v[i + 1] - f->v[i];
      else v = f->v[i + 2] - 2 * f->v[i + 1] + f->v[i];
      w[i] = v;
    }
    for (size_t j = 1; j < m; j++)
      for (size_t i = 0; i + j < m; i++) w[i] = y * w[i] + x * w[i + 1];
    double scale = 1.0;
    for (int j = 0; j < k; j++) scale *= (double)(n - 1 - (size_t)j) / len;
    d[k] = scale * w[0];
  }
}

void cf_field_set_coefs(cf_field *f, const double *c)
{
  if (f->kind != CF_FIELD_LEGENDRE && f->kind != CF_FIELD_BERNSTEIN) return;
  for (size_t k = 0; k < f->n; k++) f->v[k] = c[k];
  f->stamp = next_stamp();
}

/* sum c_k P_k and its derivatives by the three-term recurrence; order 0 skips the derivative
 * recurrences (the Magnus stepper and the projections need values only) */
static void legendre(const cf_field *f, double s, int order, double d[3])
{
  double h = 2.0 / (f->ls2 - f->ls1), x = (2 * s - f->ls1 - f->ls2) / (f->ls2 - f->ls1);
  const double *c = f->v;
  size_t n = f->n;
  double p0 = 1, p1 = x, v = c[0] + (n > 1 ? c[1] * x : 0);
  if (order == 0) {
    for (size_t k = 1; k + 1 < n; k++) {
      double p2 = ((2.0 * (double)k + 1) * x * p1 - (double)k * p0) / ((double)k + 1);
      v += c[k + 1] * p2;
      p0 = p1, p1 = p2;
    }
    d[0] = v;
    return;
  }
  double dp0 = 0, dp1 = 1, ddp0 = 0, ddp1 = 0, dv = n > 1 ? c[1] : 0, ddv = 0;
  for (size_t k = 1; k + 1 < n; k++) {
    double tk = 2.0 * (double)k + 1;
    double p2 = (tk * x * p1 - (double)k * p0) / ((double)k + 1);
    double dp2 = dp0 + tk * p1;
    double ddp2 = ddp0 + tk * dp1;
    v += c[k + 1] * p2;
    dv += c[k + 1] * dp2;
    ddv += c[k + 1] * ddp2;
    p0 = p1, p1 = p2, dp0 = dp1, dp1 = dp2, ddp0 = ddp1, ddp1 = ddp2;
  }
  d[0] = v;
  d[1] = dv * h;
  if (order >= 2) d[2] = ddv * h * h;
}

cf_status cf_field_project_legendre(const cf_field *f, double t, size_t n, double s1, double s2,
                                    double *c, double *resid)
{
  enum { NQ = 64 };
  gsl_integration_glfixed_table *tb = gsl_integration_glfixed_table_alloc(NQ);
  if (!tb) return CF_ENOMEM;
  double xs[NQ], ws[NQ], fs[NQ];
  for (int i = 0; i < NQ; i++) {
    gsl_integration_glfixed_point(-1, 1, (size_t)i, &xs[i], &ws[i], tb);
    double d[3];
    cf_field_eval(f, 0.5 * (s1 + s2) + 0.5 * (s2 - s1) * xs[i], t, 0, d);
    fs[i] = d[0];
    if (!isfinite(d[0])) {
      gsl_integration_glfixed_table_free(tb);
      return CF_ENONFINITE;
    }
  }
  gsl_integration_glfixed_table_free(tb);
  for (size_t k = 0; k < n; k++) c[k] = 0;
  for (int i = 0; i < NQ; i++) {
    double p0 = 1, p1 = xs[i];
    for (size_t k = 0; k < n; k++) {
      double pk = k == 0 ? 1 : (k == 1 ? xs[i] : 0);
      if (k >= 2) {
        pk = ((2.0 * (double)k - 1) * xs[i] * p1 - ((double)k - 1) * p0) / (double)k;
        p0 = p1;
        p1 = pk;
      }
      c[k] += (2.0 * (double)k + 1) / 2 * ws[i] * fs[i] * pk;
    }
  }
  cf_field *g;
  cf_status st = cf_field_legendre(n, c, s1, s2, &g);
  if (st != CF_OK) return st;
  double r = 0;
  for (int i = 0; i < NQ; i++) {
    double d[3];
    legendre(g, 0.5 * (s1 + s2) + 0.5 * (s2 - s1) * xs[i], 0, d);
    r = fmax(r, fabs(d[0] - fs[i]));
  }
  cf_field_free(g);
  if (resid) *resid = r;
  return CF_OK;
}

cf_field *cf_field_clone(const cf_field *f)
{
  if (!f) return NULL;
  cf_field *c = NULL;
  switch (f->kind) {
  case CF_FIELD_LEGENDRE:
    if (cf_field_legendre(f->n, f->v, f->ls1, f->ls2, &c) != CF_OK) return NULL;
    return c;
  case CF_FIELD_BERNSTEIN:
    if (cf_field_bernstein(f->n, f->v, f->ls1, f->ls2, &c) != CF_OK) return NULL;
    return c;
  case CF_FIELD_CONST:
    return cf_field_const(f->value);
  case CF_FIELD_EXPR: {
    cf_expr *e = cf_expr_clone(f->expr);
    if (!e) return NULL;
    c = calloc(1, sizeof *c);
    if (!c) {
      cf_expr_free(e);
      return NULL;
    }
    c->kind = CF_FIELD_EXPR;
    c->stamp = next_stamp();
    c->expr = e;
    c->uses_s = f->uses_s;
    return c;
  }
  case CF_FIELD_TABLE:
    if (cf_field_table(f->n, f->s, f->v, &c, NULL, 0) != CF_OK) return NULL;
    return c;
  }
  return NULL;
}

void cf_field_free(cf_field *f)
{
  if (!f) return;
  cf_expr_free(f->expr);
  if (f->spline) gsl_spline_free(f->spline);
  if (f->acc) gsl_interp_accel_free(f->acc);
  free(f->s);
  free(f->v);
  free(f);
}

cf_field_kind cf_field_get_kind(const cf_field *f) { return f->kind; }

size_t cf_field_coefs(const cf_field *f, const double **c, double *s1, double *s2)
{
  if (f->kind != CF_FIELD_LEGENDRE && f->kind != CF_FIELD_BERNSTEIN) return 0;
  *c = f->v;
  *s1 = f->ls1;
  *s2 = f->ls2;
  return f->n;
}

int cf_field_set_const(cf_field *f, double value)
{
  if (f->kind != CF_FIELD_CONST) return 0;
  f->value = value;
  return 1;
}

int cf_field_is_const_in_s(const cf_field *f)
{
  if (f->kind == CF_FIELD_CONST) return 1;
  if (f->kind == CF_FIELD_EXPR) return !f->uses_s;
  if (f->kind == CF_FIELD_LEGENDRE) {
    for (size_t k = 1; k < f->n; k++)
      if (f->v[k] != 0) return 0;
    return 1;
  }
  if (f->kind == CF_FIELD_BERNSTEIN) {
    for (size_t k = 1; k < f->n; k++)
      if (f->v[k] != f->v[0]) return 0;
    return 1;
  }
  return 0;
}

size_t cf_field_knots(const cf_field *f, const double **s)
{
  if (f->kind != CF_FIELD_TABLE) return 0;
  *s = f->s;
  return f->n;
}

void cf_field_eval(const cf_field *f, double s, double t, int order, double d[3])
{
  if (f->kind == CF_FIELD_EXPR && !f->uses_s) {
    /* constant in s: one evaluation per t, and no derivative evaluators (a plan evaluates
     * the same t at every node).  The cache makes a field single-threaded, like the
     * spline accelerator of tables: clone fields for other threads. */
    cf_field *m = (cf_field *)f;
    if (!m->cached || m->cache_t != t) {
      double v[3];
      cf_expr_eval(f->expr, s, t, 0, v);
      m->cache_v = v[0];
      m->cache_t = t;
      m->cached = 1;
    }
    d[0] = m->cache_v;
    if (order >= 1) d[1] = 0.0;
    if (order >= 2) d[2] = 0.0;
    return;
  }
  switch (f->kind) {
  case CF_FIELD_CONST:
    d[0] = f->value;
    if (order >= 1) d[1] = 0.0;
    if (order >= 2) d[2] = 0.0;
    return;
  case CF_FIELD_EXPR:
    cf_expr_eval(f->expr, s, t, order, d);
    return;
  case CF_FIELD_LEGENDRE: legendre(f, s, order, d); return;
  case CF_FIELD_BERNSTEIN: bernstein(f, s, order, d); return;
  case CF_FIELD_TABLE: {
    /* Outside the table the spline is extended by its end tangent (GSL would refuse). */
    double lo = f->s[0], hi = f->s[f->n - 1];
    double sc = s < lo ? lo : (s > hi ? hi : s);
    double y = gsl_spline_eval(f->spline, sc, f->acc);
    double dy = gsl_spline_eval_deriv(f->spline, sc, f->acc);
    d[0] = y + dy * (s - sc);
    if (order >= 1) d[1] = dy;
    if (order >= 2) d[2] = s == sc ? gsl_spline_eval_deriv2(f->spline, sc, f->acc) : 0.0;
    return;
  }
  }
}
