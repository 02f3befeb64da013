/* Scalar fields f(s, t) with s-derivatives: numbers, expressions (expr.c) and tables
 * (GSL cubic splines).  Crease kinematics (T§1-2) are built from these. */
#include "internal.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

struct cf_field {
  cf_field_kind kind;
  double value;
  cf_expr *expr;
  size_t n;
  double *s, *v;
  gsl_spline *spline;
  gsl_interp_accel *acc; /* per field: a clone has its own, so clones are thread-safe */
  int uses_s;            /* expression: depends on s (else its s-derivatives vanish) */
  int cached;            /* expression without s: the value at cache_t */
  double cache_t, cache_v;
};

cf_field *cf_field_const(double value)
{
  cf_field *f = calloc(1, sizeof *f);
  if (!f) return NULL;
  f->kind = CF_FIELD_CONST;
  f->value = value;
  return f;
}

cf_status cf_field_expr(const char *text, const char *vars, cf_field **out, char *err,
                        size_t errlen)
{
  *out = NULL;
  cf_expr *e;
  cf_status st = cf_expr_alloc(text, vars, &e, err, errlen);
  if (st != CF_OK) return st;
  cf_field *f = calloc(1, sizeof *f);
  if (!f) {
    cf_expr_free(e);
    return CF_ENOMEM;
  }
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

cf_field *cf_field_clone(const cf_field *f)
{
  if (!f) return NULL;
  cf_field *c = NULL;
  switch (f->kind) {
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
