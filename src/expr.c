/* Expressions in s and t with symbolic s-derivatives: the only file that touches libmatheval.
 *
 * libmatheval's parser keeps global state and is not thread-safe, so creation,
 * differentiation and destruction run under one lock; evaluation needs no lock because each
 * cf_expr owns its evaluators (one per thread through cf_expr_clone).  The lock is the one
 * mutable global of the library and exists only because of this. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <matheval.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static pthread_mutex_t parser_lock = PTHREAD_MUTEX_INITIALIZER;

struct cf_expr {
  char *text;
  char vars[8];
  void *ev[3]; /* f, df/ds, d2f/ds2 (NULL until needed: derivatives are built on demand) */
  int first;   /* name of the first variable ("s" or "u") */
};

static int var_allowed(const char *vars, const char *name)
{
  return strlen(name) == 1 && strchr(vars, name[0]) != NULL;
}

/* The first allowed variable is the differentiation variable ("s", or "u" for curves). */
static cf_status build(cf_expr *e, char *err, size_t errlen)
{
  pthread_mutex_lock(&parser_lock);
  e->ev[0] = evaluator_create(e->text);
  cf_status st = CF_OK;
  if (!e->ev[0]) {
    if (err) snprintf(err, errlen, "cannot parse expression \"%s\"", e->text);
    st = CF_EEXPR;
  } else {
    char **names;
    int count;
    evaluator_get_variables(e->ev[0], &names, &count);
    for (int i = 0; i < count; i++) {
      if (!var_allowed(e->vars, names[i])) {
        if (err)
          snprintf(err, errlen, "unknown variable \"%s\" in expression \"%s\" (allowed: %s)",
                   names[i], e->text, e->vars);
        st = CF_EEXPR;
        break;
      }
    }
    if (st == CF_OK) {
      char v[2] = {e->vars[0], 0};
      e->ev[1] = evaluator_derivative(e->ev[0], v);
      e->ev[2] = e->ev[1] ? evaluator_derivative(e->ev[1], v) : NULL;
      if (!e->ev[1] || !e->ev[2]) {
        if (err) snprintf(err, errlen, "cannot differentiate expression \"%s\"", e->text);
        st = CF_EEXPR;
      }
    }
  }
  pthread_mutex_unlock(&parser_lock);
  return st;
}

cf_status cf_expr_alloc(const char *text, const char *vars, cf_expr **out, char *err,
                        size_t errlen)
{
  *out = NULL;
  if (!text || !vars || strlen(vars) == 0 || strlen(vars) >= sizeof(((cf_expr *)0)->vars))
    return CF_EINVAL;
  if (strlen(text) == 0) {
    if (err) snprintf(err, errlen, "empty expression");
    return CF_EEXPR;
  }
  cf_expr *e = calloc(1, sizeof *e);
  if (!e) return CF_ENOMEM;
  e->text = malloc(strlen(text) + 1);
  if (!e->text) {
    free(e);
    return CF_ENOMEM;
  }
  strcpy(e->text, text);
  strcpy(e->vars, vars);
  cf_status st = build(e, err, errlen);
  if (st != CF_OK) {
    cf_expr_free(e);
    return st;
  }
  *out = e;
  return CF_OK;
}

cf_expr *cf_expr_clone(const cf_expr *e)
{
  cf_expr *c = NULL;
  if (cf_expr_alloc(e->text, e->vars, &c, NULL, 0) != CF_OK) return NULL;
  return c;
}

void cf_expr_free(cf_expr *e)
{
  if (!e) return;
  pthread_mutex_lock(&parser_lock);
  for (int i = 0; i < 3; i++)
    if (e->ev[i]) evaluator_destroy(e->ev[i]);
  pthread_mutex_unlock(&parser_lock);
  free(e->text);
  free(e);
}

int cf_expr_uses(const cf_expr *e, char var)
{
  char **names;
  int count;
  evaluator_get_variables(e->ev[0], &names, &count);
  for (int i = 0; i < count; i++)
    if (names[i][0] == var && names[i][1] == 0) return 1;
  return 0;
}

void cf_expr_eval(const cf_expr *e, double s, double t, int order, double d[3])
{
  /* libmatheval binds by name; the first allowed variable carries s (or u). */
  char n0[2] = {e->vars[0], 0};
  char *names[2] = {n0, "t"};
  double values[2] = {s, t};
  for (int i = 0; i <= order && i < 3; i++) d[i] = evaluator_evaluate(e->ev[i], 2, names, values);
}
