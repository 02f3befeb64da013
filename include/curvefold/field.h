/* curvefold/field.h: fields f(s, t): numbers, expressions, tables, Legendre and Bernstein series.  Layer: core (src/core); part of curvefold.h. */
#ifndef CURVEFOLD_FIELD_H
#define CURVEFOLD_FIELD_H

#include <stddef.h>
#include "status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- fields */
/* A scalar function f(s, t) with its first two s-derivatives: a number, an expression in
 * s and t (our own parser; derivatives in forward mode, src/core/expr.c), or a table of samples in s
 * (cubic spline, natural ends).  A field is used by one thread at a time (it caches):
 * cf_field_clone gives another thread its own. */
typedef struct cf_field cf_field;
typedef enum { CF_FIELD_CONST, CF_FIELD_EXPR, CF_FIELD_TABLE, CF_FIELD_LEGENDRE, CF_FIELD_BERNSTEIN } cf_field_kind;

cf_field *cf_field_const(double value);
/* `vars` lists the allowed variable names, e.g. "st" for s and t, "s" for s only, "u".
 * On failure *out is NULL and `err` (if not NULL) holds a message of at most errlen bytes. */
/* Named parameters of a problem file (`parameters: {amp: 0.1}`): every expression of the file may
 * use them; scans and paths set them as the keys parameters.NAME. */
#define CF_MAX_PARAMETERS 32
typedef struct {
  int n;
  char name[CF_MAX_PARAMETERS][32];
  double value[CF_MAX_PARAMETERS];
} cf_parameters;
/* An expression that may use the parameters prm (NULL: none). */
cf_status cf_field_expr_with(const char *text, const char *vars, const cf_parameters *prm, cf_field **out, char *err,
                             size_t errlen);
/* Set parameter `name` in an expression field; 1 when the field uses it (0 for other fields). */
int cf_field_set_parameter(cf_field *f, const char *name, double v);
cf_status cf_field_expr(const char *text, const char *vars, cf_field **out, char *err,
                        size_t errlen);
/* n >= 2 strictly increasing abscissae (n >= 3 gives a cubic spline, n = 2 a line). */
cf_status cf_field_table(size_t n, const double *s, const double *values, cf_field **out,
                         char *err, size_t errlen);
/* A Legendre series sum c_k P_k(x), x = (2s - s1 - s2)/(s2 - s1) in [-1, 1], n >= 1 terms:
 * the states of folding paths.  cf_field_set_coefs changes the coefficients in place. */
cf_status cf_field_legendre(size_t n, const double *c, double s1, double s2, cf_field **out);
void cf_field_set_coefs(cf_field *f, const double *c);
/* A Bernstein series sum c_k B_k^{n-1}(x), x = (s - s1)/(s2 - s1), 1 <= n <= 64 terms (thickness
 * profiles: min c <= f <= max c on [s1, s2]).  cf_field_set_coefs works on it too. */
cf_status cf_field_bernstein(size_t n, const double *c, double s1, double s2, cf_field **out);
/* The n Bernstein basis values B_k^{n-1}(x), k = 0..n-1, at x in [0, 1]. */
void cf_bernstein_basis(size_t n, double x, double *B);
/* The coefficients and interval of a Legendre or Bernstein field (their number; 0 for others). */
size_t cf_field_coefs(const cf_field *f, const double **c, double *s1, double *s2);
/* The first n Legendre coefficients of f(., t) on [s1, s2] (64-point Gauss projection) and the
 * largest deviation of the series from f at the nodes. */
cf_status cf_field_project_legendre(const cf_field *f, double t, size_t n, double s1, double s2,
                                    double *c, double *resid);
/* A deep copy (expressions get their own evaluators, so the copy can live on another thread). */
cf_field *cf_field_clone(const cf_field *f);
void cf_field_free(cf_field *f);
cf_field_kind cf_field_get_kind(const cf_field *f);
/* A number field takes a new value in place (returns 1); other kinds are left alone (0). */
int cf_field_set_const(cf_field *f, double value);
/* Nonzero when the field does not depend on s (a number, or an expression without s). */
int cf_field_is_const_in_s(const cf_field *f);
/* A number unique to this field and its present values: given at creation (a clone gets its own)
 * and anew by every change in place (cf_field_set_parameter, cf_field_set_coefs), so that what was
 * derived from a field can tell when it is stale.  0 for NULL. */
unsigned long long cf_field_stamp(const cf_field *f);
/* The abscissae of a table (the knots, where the spline's third derivative jumps: the plan
 * splits its quadrature there); 0 for other fields. */
size_t cf_field_knots(const cf_field *f, const double **s);
/* d[0] = f, d[1] = df/ds, d[2] = d2f/ds2 at (s, t).  `order` = 0, 1 or 2 says how many
 * derivatives are needed (the others are left untouched). */
void cf_field_eval(const cf_field *f, double s, double t, int order, double d[3]);

#ifdef __cplusplus
}
#endif
#endif
