/* Expressions in s and t with symbolic s-derivatives: the only file that touches libmatheval.
 *
 * libmatheval's parser keeps global state and is not thread-safe, so creation,
 * differentiation and destruction run under one lock; evaluation needs no lock because each
 * cf_expr owns its evaluators (one per thread through cf_expr_clone).  The lock is the one
 * mutable global of the library and exists only because of this. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <ctype.h>
#include <matheval.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static pthread_mutex_t parser_lock = PTHREAD_MUTEX_INITIALIZER;

/* ---------------------------------------------------------------- syntax check */
/* A recognizer for the grammar libmatheval accepts, run before it: libmatheval leaks its
 * partial tree on a syntax error and gives no position, so an invalid expression must never
 * reach it, and the message can name the column.  Grammar:
 *   expr := term (('+'|'-') term)*     term := unary (('*'|'/') unary)*
 *   unary := '-' unary | power         power := primary ('^' unary)?
 *   primary := number | variable | constant | function '(' expr ')' | '(' expr ')' */
static const char *const functions[] = {
    "exp", "log", "sqrt", "sin", "cos", "tan", "cot", "sec", "csc", "asin", "acos", "atan",
    "acot", "asec", "acsc", "sinh", "cosh", "tanh", "coth", "sech", "csch", "asinh", "acosh",
    "atanh", "acoth", "asech", "acsch", "abs", "step", "delta", "nandelta", "erf", NULL};
static const char *const constants[] = {"e", "log2e", "log10e", "ln2", "ln10", "pi", "pi_2",
                                        "pi_4", "1_pi", "2_pi", "2_sqrtpi", "sqrt2", "sqrt1_2",
                                        NULL};
#define MAX_NEST 100

typedef struct {
  const char *s, *vars;
  size_t i;
  int depth;
  char *err;
  size_t errlen;
  int bad;
} rec;

static void rec_fail(rec *r, const char *what)
{
  if (r->bad) return;
  r->bad = 1;
  if (r->err) {
    if (r->s[r->i])
      snprintf(r->err, r->errlen, "column %zu of \"%s\": %s at '%c'", r->i + 1, r->s, what, r->s[r->i]);
    else
      snprintf(r->err, r->errlen, "column %zu of \"%s\": %s at the end", r->i + 1, r->s, what);
  }
}

static void skip(rec *r)
{
  while (r->s[r->i] == ' ' || r->s[r->i] == '\t') r->i++;
}

static int in_list(const char *const *list, const char *w, size_t n)
{
  for (int k = 0; list[k]; k++)
    if (strlen(list[k]) == n && strncmp(list[k], w, n) == 0) return 1;
  return 0;
}

static void r_expr(rec *r);

static void r_primary(rec *r)
{
  skip(r);
  const char *s = r->s;
  size_t i = r->i;
  if (s[i] == '(') {
    r->i++;
    r_expr(r);
    skip(r);
    if (r->bad) return;
    if (s[r->i] != ')') {
      rec_fail(r, "expected ')'");
      return;
    }
    r->i++;
    return;
  }
  if (isdigit((unsigned char)s[i]) || s[i] == '.') {
    size_t j = i, digits = 0;
    while (isdigit((unsigned char)s[j])) j++, digits++;
    if (s[j] == '.') {
      j++;
      while (isdigit((unsigned char)s[j])) j++, digits++;
    }
    if (digits == 0) {
      rec_fail(r, "expected a number");
      return;
    }
    if (s[j] == 'e' || s[j] == 'E') {
      size_t k = j + 1;
      if (s[k] == '+' || s[k] == '-') k++;
      if (isdigit((unsigned char)s[k])) {
        while (isdigit((unsigned char)s[k])) k++;
        j = k;
      }
    }
    if (isalpha((unsigned char)s[j]) || s[j] == '_') {
      r->i = j;
      rec_fail(r, "a number runs into a name (write 2*s, not 2s)");
      return;
    }
    r->i = j;
    return;
  }
  if (isalpha((unsigned char)s[i]) || s[i] == '_') {
    size_t j = i;
    while (isalnum((unsigned char)s[j]) || s[j] == '_') j++;
    size_t n = j - i;
    size_t k = j;
    while (s[k] == ' ' || s[k] == '\t') k++;
    if (in_list(functions, s + i, n)) {
      if (s[k] != '(') {
        r->i = k;
        rec_fail(r, "expected '(' after a function name");
        return;
      }
      r->i = k + 1;
      r_expr(r);
      skip(r);
      if (r->bad) return;
      if (s[r->i] != ')') {
        rec_fail(r, "expected ')' closing the function argument");
        return;
      }
      r->i++;
      return;
    }
    if (in_list(constants, s + i, n) || (n == 1 && strchr(r->vars, s[i]))) {
      r->i = j;
      return;
    }
    r->i = i;
    char what[160], vl[24];
    size_t q = 0;
    for (const char *v = r->vars; *v && q + 3 < sizeof vl; v++) {
      if (q) vl[q++] = ',', vl[q++] = ' ';
      vl[q++] = *v;
    }
    vl[q] = 0;
    snprintf(what, sizeof what, "unknown variable \"%.*s\" (allowed: %s; constants like pi; functions like sin)",
             (int)(n < 40 ? n : 40), s + i, vl);
    rec_fail(r, what);
    return;
  }
  rec_fail(r, s[i] ? "unexpected character" : "expected a value");
}

static void r_unary(rec *r)
{
  skip(r);
  if (++r->depth > MAX_NEST) {
    rec_fail(r, "nested too deeply");
    return;
  }
  if (r->s[r->i] == '-') {
    r->i++;
    r_unary(r);
  } else {
    r_primary(r);
    skip(r);
    if (!r->bad && r->s[r->i] == '^') {
      r->i++;
      r_unary(r);
    }
  }
  r->depth--;
}

static void r_term(rec *r)
{
  r_unary(r);
  for (skip(r); !r->bad && (r->s[r->i] == '*' || r->s[r->i] == '/'); skip(r)) {
    r->i++;
    r_unary(r);
  }
}

static void r_expr(rec *r)
{
  if (++r->depth > MAX_NEST) {
    rec_fail(r, "nested too deeply");
    return;
  }
  r_term(r);
  for (skip(r); !r->bad && (r->s[r->i] == '+' || r->s[r->i] == '-'); skip(r)) {
    r->i++;
    r_term(r);
  }
  r->depth--;
}

static int recognize(const char *text, const char *vars, char *err, size_t errlen)
{
  rec r = {text, vars, 0, 0, err, errlen, 0};
  r_expr(&r);
  skip(&r);
  if (!r.bad && text[r.i]) rec_fail(&r, "unexpected text after the expression");
  return !r.bad;
}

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
  if (!recognize(e->text, e->vars, err, errlen)) return CF_EEXPR;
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
