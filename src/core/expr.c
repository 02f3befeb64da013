/* Expressions in s (or u) and t, compiled to a tape and evaluated with their first two
 * s-derivatives by forward-mode differentiation: each value carries its jet (f, f', f'')
 * through the chain rule, which is exact up to rounding, like a symbolic derivative, but
 * without its expression swell.
 *
 * Why not libmatheval here, as the design first had it: its parser leaks on every syntax
 * error and gives no position, it keeps global state (one lock for every thread), it prints
 * derivatives with 6 digits, and its unsimplified second derivative of 1.5 + 0.3*sin(2*s)
 * costs 430 ns against about 40 ns for the whole jet here.  The grammar, functions and
 * constants are libmatheval's, and tests/test_expr.c checks every value and both
 * derivatives against libmatheval's symbolic ones.  No globals: a tape is immutable after
 * compilation except its scratch stack, so one cf_expr per thread (cf_expr_clone). */
#define _POSIX_C_SOURCE 200809L
#include "core/core.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- the tape */
enum { OP_CONST, OP_VAR0, OP_VAR1, OP_PARAM, OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_POW, OP_NEG, OP_FUNC,
       OP_MIN, OP_MAX, OP_CMP, OP_IF, OP_SMOOTH };
/* the comparisons (OP_CMP's fn): 1 where true, 0 where false, NaN where an operand is NaN */
enum { C_LT, C_LE, C_GT, C_GE, C_EQ, C_NE };
/* beyond libmatheval's grammar: functions of several arguments (piecewise definitions: a straight
 * stretch of a crease, a thickness that changes at a point), in the tape as OP_MIN .. OP_SMOOTH */
static const char *const multi[] = {"min", "max", "if", "smoothstep", NULL};
static const int multi_op[] = {OP_MIN, OP_MAX, OP_IF, OP_SMOOTH};
static const int multi_arity[] = {2, 2, 3, 3};
enum {
  F_EXP, F_LOG, F_SQRT, F_SIN, F_COS, F_TAN, F_COT, F_SEC, F_CSC, F_ASIN, F_ACOS, F_ATAN, F_ACOT,
  F_ASEC, F_ACSC, F_SINH, F_COSH, F_TANH, F_COTH, F_SECH, F_CSCH, F_ASINH, F_ACOSH, F_ATANH,
  F_ACOTH, F_ASECH, F_ACSCH, F_ABS, F_STEP, F_DELTA, F_NANDELTA, F_ERF
};
static const char *const functions[] = {
    "exp", "log", "sqrt", "sin", "cos", "tan", "cot", "sec", "csc", "asin", "acos", "atan",
    "acot", "asec", "acsc", "sinh", "cosh", "tanh", "coth", "sech", "csch", "asinh", "acosh",
    "atanh", "acoth", "asech", "acsch", "abs", "step", "delta", "nandelta", "erf", NULL};
static const char *const constants[] = {"e", "log2e", "log10e", "ln2", "ln10", "pi", "pi_2",
                                        "pi_4", "1_pi", "2_pi", "2_sqrtpi", "sqrt2", "sqrt1_2",
                                        NULL};
static const double constant_values[] = {
    2.7182818284590452354, 1.4426950408889634074, 0.43429448190325182765, 0.69314718055994530942,
    2.30258509299404568402, 3.14159265358979323846, 1.57079632679489661923, 0.78539816339744830962,
    0.31830988618379067154, 0.63661977236758134308, 1.12837916709551257390, 1.41421356237309504880,
    0.70710678118654752440};

typedef struct {
  int op, fn;
  double c;
} ins;

struct cf_expr {
  char *text;
  char vars[8];
  cf_parameters used;  /* the named parameters the tape reads (OP_PARAM c = index), with their values */
  ins *tape;
  int n, cap, depth, maxdepth;
  int uses[2];   /* the tape reads variable 0 (s or u) / variable 1 (t) */
  double *stack; /* 3 x maxdepth scratch: values, first and second derivatives */
};

/* ---------------------------------------------------------------- parsing */
/* A recursive-descent parser of libmatheval's grammar that emits the tape (postfix) and
 * names the column of the first error.  Grammar:
 *   expr := term (('+'|'-') term)*     term := unary (('*'|'/') unary)*
 *   unary := '-' unary | power         power := primary ('^' unary)?
 *   primary := number | variable | constant | function '(' expr ')' | '(' expr ')' */
#define MAX_NEST 100

typedef struct {
  const char *s, *vars;
  const cf_parameters *prm; /* the names the expression may use, or NULL */
  size_t i;
  int nest;
  char *err;
  size_t errlen;
  int bad;
  cf_expr *e;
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

static void emit(rec *r, int op, int fn, double c)
{
  if (r->bad) return;
  cf_expr *e = r->e;
  /* fold operations on constants at compile time */
  if (op >= OP_ADD && op <= OP_POW && e->n >= 2 && e->tape[e->n - 1].op == OP_CONST &&
      e->tape[e->n - 2].op == OP_CONST) {
    double a = e->tape[e->n - 2].c, b = e->tape[e->n - 1].c;
    double v = op == OP_ADD ? a + b : op == OP_SUB ? a - b : op == OP_MUL ? a * b : op == OP_DIV ? a / b : pow(a, b);
    e->n -= 1;
    e->tape[e->n - 1].c = v;
    e->depth -= 1;
    return;
  }
  if (op == OP_NEG && e->n >= 1 && e->tape[e->n - 1].op == OP_CONST) {
    e->tape[e->n - 1].c = -e->tape[e->n - 1].c;
    return;
  }
  if (e->n == e->cap) {
    int nc = e->cap ? 2 * e->cap : 16;
    ins *t = realloc(e->tape, (size_t)nc * sizeof *t);
    if (!t) {
      rec_fail(r, "out of memory");
      return;
    }
    e->tape = t;
    e->cap = nc;
  }
  e->tape[e->n].op = op;
  e->tape[e->n].fn = fn;
  e->tape[e->n].c = c;
  e->n++;
  if (op == OP_CONST || op == OP_VAR0 || op == OP_VAR1 || op == OP_PARAM) e->depth++;
  else if ((op >= OP_ADD && op <= OP_POW) || op == OP_MIN || op == OP_MAX || op == OP_CMP) e->depth--;
  else if (op == OP_IF || op == OP_SMOOTH) e->depth -= 2;
  if (e->depth > e->maxdepth) e->maxdepth = e->depth;
  if (op == OP_VAR0) e->uses[0] = 1;
  if (op == OP_VAR1) e->uses[1] = 1;
}

static void skip(rec *r)
{
  while (r->s[r->i] == ' ' || r->s[r->i] == '\t') r->i++;
}

static int find(const char *const *list, const char *w, size_t n)
{
  for (int k = 0; list[k]; k++)
    if (strlen(list[k]) == n && strncmp(list[k], w, n) == 0) return k;
  return -1;
}

static void r_expr(rec *r);
static void r_cmp(rec *r);
static void r_unary(rec *r);

static void r_primary(rec *r)
{
  skip(r);
  const char *s = r->s;
  size_t i = r->i;
  if (s[i] == '(') {
    r->i++;
    r_cmp(r);
    skip(r);
    if (r->bad) return;
    if (s[r->i] != ')') {
      rec_fail(r, "expected ')'");
      return;
    }
    r->i++;
    return;
  }
  /* a whole name token first: the constants 1_pi, 2_pi, 2_sqrtpi start with a digit */
  size_t j = i;
  while (isalnum((unsigned char)s[j]) || s[j] == '_') j++;
  int k = find(constants, s + i, j - i);
  if (j > i && k >= 0) {
    r->i = j;
    emit(r, OP_CONST, 0, constant_values[k]);
    return;
  }
  if (isdigit((unsigned char)s[i]) || s[i] == '.') {
    size_t q = i, digits = 0;
    while (isdigit((unsigned char)s[q])) q++, digits++;
    if (s[q] == '.') {
      q++;
      while (isdigit((unsigned char)s[q])) q++, digits++;
    }
    if (digits == 0) {
      rec_fail(r, "expected a number");
      return;
    }
    if (s[q] == 'e' || s[q] == 'E') {
      size_t m = q + 1;
      if (s[m] == '+' || s[m] == '-') m++;
      if (isdigit((unsigned char)s[m])) {
        while (isdigit((unsigned char)s[m])) m++;
        q = m;
      }
    }
    if (isalpha((unsigned char)s[q]) || s[q] == '_') {
      r->i = q;
      rec_fail(r, "a number runs into a name (write 2*s, not 2s)");
      return;
    }
    char buf[64];
    size_t len = q - i < sizeof buf - 1 ? q - i : sizeof buf - 1;
    memcpy(buf, s + i, len);
    buf[len] = 0;
    r->i = q;
    emit(r, OP_CONST, 0, strtod(buf, NULL));
    return;
  }
  if (isalpha((unsigned char)s[i]) || s[i] == '_') {
    size_t n = j - i, m = j;
    while (s[m] == ' ' || s[m] == '\t') m++;
    int mf = find(multi, s + i, n);
    if (mf >= 0) { /* name '(' cmp (',' cmp)* ')' with exactly its arity */
      if (s[m] != '(') {
        r->i = m;
        rec_fail(r, "expected '(' after a function name");
        return;
      }
      r->i = m + 1;
      for (int a = 0; a < multi_arity[mf] && !r->bad; a++) {
        if (a > 0) {
          skip(r);
          if (s[r->i] != ',') {
            char what[96];
            snprintf(what, sizeof what, "expected ',': %s takes %d arguments", multi[mf], multi_arity[mf]);
            rec_fail(r, what);
            return;
          }
          r->i++;
        }
        r_cmp(r);
      }
      skip(r);
      if (r->bad) return;
      if (s[r->i] != ')') {
        char what[96];
        snprintf(what, sizeof what, "expected ')': %s takes %d arguments", multi[mf], multi_arity[mf]);
        rec_fail(r, what);
        return;
      }
      r->i++;
      emit(r, multi_op[mf], 0, 0);
      return;
    }
    int fn = find(functions, s + i, n);
    if (fn >= 0) {
      if (s[m] != '(') {
        r->i = m;
        rec_fail(r, "expected '(' after a function name");
        return;
      }
      r->i = m + 1;
      r_cmp(r);
      skip(r);
      if (r->bad) return;
      if (s[r->i] != ')') {
        rec_fail(r, s[r->i] == ',' ? "a function of one argument given more" : "expected ')' closing the function argument");
        return;
      }
      r->i++;
      emit(r, OP_FUNC, fn, 0);
      return;
    }
    if (n == 1 && strchr(r->vars, s[i])) {
      r->i = j;
      emit(r, s[i] == r->vars[0] ? OP_VAR0 : OP_VAR1, 0, 0);
      return;
    }
    for (int pk = 0; r->prm && pk < r->prm->n; pk++)
      if (strlen(r->prm->name[pk]) == n && strncmp(r->prm->name[pk], s + i, n) == 0) {
        /* a named parameter: a slot of this expression, set by cf_expr_set_param */
        cf_parameters *u = &r->e->used;
        int slot = -1;
        for (int um = 0; um < u->n; um++)
          if (strcmp(u->name[um], r->prm->name[pk]) == 0) slot = um;
        if (slot < 0) {
          slot = u->n++;
          strcpy(u->name[slot], r->prm->name[pk]);
          u->value[slot] = r->prm->value[pk];
        }
        r->i = j;
        emit(r, OP_PARAM, 0, (double)slot);
        return;
      }
    char what[160], vl[24];
    size_t q = 0;
    for (const char *v = r->vars; *v && q + 3 < sizeof vl; v++) {
      if (q) vl[q++] = ',', vl[q++] = ' ';
      vl[q++] = *v;
    }
    vl[q] = 0;
    snprintf(what, sizeof what, "unknown variable \"%.*s\" (allowed: %s%s; constants like pi; functions like sin)",
             (int)(n < 40 ? n : 40), s + i, vl, r->prm && r->prm->n ? " and the file's parameters" : "");
    rec_fail(r, what);
    return;
  }
  rec_fail(r, s[i] ? "unexpected character" : "expected a value");
}

static void r_unary(rec *r)
{
  skip(r);
  if (++r->nest > MAX_NEST) {
    rec_fail(r, "nested too deeply");
    return;
  }
  if (r->s[r->i] == '-') {
    r->i++;
    r_unary(r);
    emit(r, OP_NEG, 0, 0);
  } else {
    r_primary(r);
    skip(r);
    if (!r->bad && r->s[r->i] == '^') {
      r->i++;
      r_unary(r);
      emit(r, OP_POW, 0, 0);
    }
  }
  r->nest--;
}

static void r_term(rec *r)
{
  r_unary(r);
  for (skip(r); !r->bad && (r->s[r->i] == '*' || r->s[r->i] == '/'); skip(r)) {
    int op = r->s[r->i] == '*' ? OP_MUL : OP_DIV;
    r->i++;
    r_unary(r);
    emit(r, op, 0, 0);
  }
}

static void r_expr(rec *r)
{
  if (++r->nest > MAX_NEST) {
    rec_fail(r, "nested too deeply");
    return;
  }
  r_term(r);
  for (skip(r); !r->bad && (r->s[r->i] == '+' || r->s[r->i] == '-'); skip(r)) {
    int op = r->s[r->i] == '+' ? OP_ADD : OP_SUB;
    r->i++;
    r_term(r);
    emit(r, op, 0, 0);
  }
  r->nest--;
}

/* cmp := expr (('<' | '<=' | '>' | '>=' | '==' | '!=') expr)?  (one comparison: a < b < c is refused,
 * as its meaning differs between languages) */
static void r_cmp(rec *r)
{
  r_expr(r);
  skip(r);
  if (r->bad) return;
  const char *c = r->s + r->i;
  int op = -1, len = 1;
  if (c[0] == '<') op = c[1] == '=' ? (len = 2, C_LE) : C_LT;
  else if (c[0] == '>') op = c[1] == '=' ? (len = 2, C_GE) : C_GT;
  else if (c[0] == '=' && c[1] == '=') op = C_EQ, len = 2;
  else if (c[0] == '!' && c[1] == '=') op = C_NE, len = 2;
  if (op < 0) return;
  r->i += (size_t)len;
  r_expr(r);
  skip(r);
  if (!r->bad && (r->s[r->i] == '<' || r->s[r->i] == '>' || (r->s[r->i] == '=' && r->s[r->i + 1] == '=') ||
                  (r->s[r->i] == '!' && r->s[r->i + 1] == '='))) {
    rec_fail(r, "one comparison at a time (write if(a < b, if(b < c, 1, 0), 0) for a < b < c)");
    return;
  }
  emit(r, OP_CMP, op, 0);
}

static cf_status compile(cf_expr *e, const cf_parameters *prm, char *err, size_t errlen)
{
  rec r = {e->text, e->vars, prm, 0, 0, err, errlen, 0, e};
  r_cmp(&r);
  skip(&r);
  if (!r.bad && e->text[r.i]) rec_fail(&r, "unexpected text after the expression");
  if (r.bad) return CF_EEXPR;
  e->stack = malloc(3 * (size_t)(e->maxdepth > 0 ? e->maxdepth : 1) * sizeof *e->stack);
  return e->stack ? CF_OK : CF_ENOMEM;
}

/* ---------------------------------------------------------------- jets */
/* f(x), f'(x), f''(x) of a function of the grammar (libmatheval's definitions) */
static void fjet(int fn, double x, double f[3])
{
  double a, b, h;
  switch (fn) {
  case F_EXP: a = exp(x); f[0] = f[1] = f[2] = a; return;
  case F_LOG: f[0] = log(x); f[1] = 1 / x; f[2] = -1 / (x * x); return;
  case F_SQRT: a = sqrt(x); f[0] = a; f[1] = 0.5 / a; f[2] = -0.25 / (a * x); return;
  case F_SIN: f[0] = sin(x); f[1] = cos(x); f[2] = -f[0]; return;
  case F_COS: f[0] = cos(x); f[1] = -sin(x); f[2] = -f[0]; return;
  case F_TAN: a = tan(x); f[0] = a; f[1] = 1 + a * a; f[2] = 2 * a * f[1]; return;
  case F_COT: a = 1 / tan(x); f[0] = a; f[1] = -(1 + a * a); f[2] = 2 * a * (1 + a * a); return;
  case F_SEC: a = 1 / cos(x); b = tan(x); f[0] = a; f[1] = a * b; f[2] = a * (b * b + a * a); return;
  case F_CSC: a = 1 / sin(x); b = 1 / tan(x); f[0] = a; f[1] = -a * b; f[2] = a * (b * b + a * a); return;
  case F_ASIN: h = 1 - x * x; f[0] = asin(x); f[1] = 1 / sqrt(h); f[2] = x / (h * sqrt(h)); return;
  case F_ACOS: h = 1 - x * x; f[0] = acos(x); f[1] = -1 / sqrt(h); f[2] = -x / (h * sqrt(h)); return;
  case F_ATAN: h = 1 + x * x; f[0] = atan(x); f[1] = 1 / h; f[2] = -2 * x / (h * h); return;
  case F_ACOT: h = 1 + x * x; f[0] = atan(1 / x); f[1] = -1 / h; f[2] = 2 * x / (h * h); return;
  case F_ASEC: h = x * x * (x * x - 1); f[0] = acos(1 / x); f[1] = 1 / sqrt(h); f[2] = -(2 * x * x * x - x) / (h * sqrt(h)); return;
  case F_ACSC: h = x * x * (x * x - 1); f[0] = asin(1 / x); f[1] = -1 / sqrt(h); f[2] = (2 * x * x * x - x) / (h * sqrt(h)); return;
  case F_SINH: f[0] = sinh(x); f[1] = cosh(x); f[2] = f[0]; return;
  case F_COSH: f[0] = cosh(x); f[1] = sinh(x); f[2] = f[0]; return;
  case F_TANH: a = tanh(x); f[0] = a; f[1] = 1 - a * a; f[2] = -2 * a * f[1]; return;
  case F_COTH: a = 1 / tanh(x); f[0] = a; f[1] = 1 - a * a; f[2] = -2 * a * f[1]; return;
  case F_SECH: a = 1 / cosh(x); b = tanh(x); f[0] = a; f[1] = -a * b; f[2] = a * (b * b - a * a); return;
  case F_CSCH: a = 1 / sinh(x); b = 1 / tanh(x); f[0] = a; f[1] = -a * b; f[2] = a * (b * b + a * a); return;
  case F_ASINH: h = x * x + 1; f[0] = asinh(x); f[1] = 1 / sqrt(h); f[2] = -x / (h * sqrt(h)); return;
  case F_ACOSH: h = x * x - 1; f[0] = acosh(x); f[1] = 1 / sqrt(h); f[2] = -x / (h * sqrt(h)); return;
  case F_ATANH: h = 1 - x * x; f[0] = atanh(x); f[1] = 1 / h; f[2] = 2 * x / (h * h); return;
  case F_ACOTH: h = 1 - x * x; f[0] = 0.5 * log((x + 1) / (x - 1)); f[1] = 1 / h; f[2] = 2 * x / (h * h); return;
  case F_ASECH: h = x * x * (1 - x * x); f[0] = log((1 + sqrt(1 - x * x)) / x); f[1] = -1 / sqrt(h); f[2] = (x - 2 * x * x * x) / (h * sqrt(h)); return;
  case F_ACSCH: h = x * x * (1 + x * x); f[0] = log((1 + sqrt(1 + x * x)) / x); f[1] = -1 / sqrt(h); f[2] = (x + 2 * x * x * x) / (h * sqrt(h)); return;
  case F_ABS: f[0] = fabs(x); f[1] = x > 0 ? 1 : (x < 0 ? -1 : 0); f[2] = 0; return;
  case F_STEP: f[0] = x < 0 ? 0 : 1; f[1] = f[2] = 0; return;
  case F_DELTA: f[0] = x == 0 ? HUGE_VAL : 0; f[1] = f[2] = 0; return;
  case F_NANDELTA: f[0] = x == 0 ? NAN : 0; f[1] = f[2] = 0; return;
  case F_ERF: f[0] = erf(x); f[1] = 1.12837916709551257390 * exp(-x * x); f[2] = -2 * x * f[1]; return;
  }
  f[0] = f[1] = f[2] = NAN;
}

/* value only: the cheap path for order 0 */
static double fval(int fn, double x)
{
  switch (fn) {
  case F_EXP: return exp(x);
  case F_LOG: return log(x);
  case F_SQRT: return sqrt(x);
  case F_SIN: return sin(x);
  case F_COS: return cos(x);
  default: {
    double f[3];
    fjet(fn, x, f);
    return f[0];
  }
  }
}

/* d(f(u)) from the jet of u: (f, f' u', f'' u'^2 + f' u'') */
static void chain(const double f[3], double *u0, double *u1, double *u2)
{
  double a1 = *u1, a2 = *u2;
  *u0 = f[0];
  /* 0 * inf must stay 0: a zero derivative of u contributes nothing */
  *u1 = a1 != 0 ? f[1] * a1 : 0.0;
  *u2 = (a1 != 0 ? f[2] * a1 * a1 : 0.0) + (a2 != 0 ? f[1] * a2 : 0.0);
}

/* The piecewise operations on the jets of their arguments (argument a: v0[a], v1[a], v2[a]); the
 * result's jet in [0].  min and max take the jet of the argument they pick (at a tie the first);
 * a comparison is 0 or 1 with zero derivatives; if(c, a, b) the jet of a where c != 0, else of b;
 * smoothstep(a, b, x) = u^2 (3 - 2 u), u = (x - a)/(b - a) clamped to [0, 1] (C^1: 0 below a, 1
 * above b), NaN unless a < b.  A NaN argument gives NaN (a NaN condition picks no branch). */
static void piecewise(int op, int fn, double *v0, double *v1, double *v2)
{
  int pick = 0;
  switch (op) {
  case OP_MIN:
  case OP_MAX:
    if (isnan(v0[0]) || isnan(v0[1])) break;
    pick = op == OP_MIN ? (v0[1] < v0[0]) : (v0[1] > v0[0]);
    v0[0] = v0[pick], v1[0] = v1[pick], v2[0] = v2[pick];
    return;
  case OP_CMP: {
    double a = v0[0], b = v0[1];
    if (isnan(a) || isnan(b)) break;
    int r = fn == C_LT ? a < b : fn == C_LE ? a <= b : fn == C_GT ? a > b : fn == C_GE ? a >= b : fn == C_EQ ? a == b : a != b;
    v0[0] = r, v1[0] = v2[0] = 0;
    return;
  }
  case OP_IF:
    if (isnan(v0[0])) break;
    pick = v0[0] != 0 ? 1 : 2;
    v0[0] = v0[pick], v1[0] = v1[pick], v2[0] = v2[pick];
    return;
  case OP_SMOOTH: {
    double a0 = v0[0], a1 = v1[0], a2 = v2[0], b0 = v0[1], b1 = v1[1], b2 = v2[1];
    if (!(a0 < b0) || isnan(v0[2])) break;
    /* u = (x - a)/(b - a) by the quotient rule on the jets */
    double n0 = v0[2] - a0, n1 = v1[2] - a1, n2 = v2[2] - a2, d0 = b0 - a0, d1 = b1 - a1, d2 = b2 - a2;
    double u0 = n0 / d0, u1 = (n1 - u0 * d1) / d0, u2 = (n2 - 2 * u1 * d1 - u0 * d2) / d0;
    if (u0 <= 0 || u0 >= 1) {
      v0[0] = u0 <= 0 ? 0 : 1, v1[0] = v2[0] = 0;
      return;
    }
    double f[3] = {u0 * u0 * (3 - 2 * u0), 6 * u0 * (1 - u0), 6 - 12 * u0};
    chain(f, &u0, &u1, &u2);
    v0[0] = u0, v1[0] = u1, v2[0] = u2;
    return;
  }
  }
  v0[0] = v1[0] = v2[0] = NAN;
}

void cf_expr_eval(const cf_expr *e, double s, double t, int order, double d[3])
{
  double *v0 = e->stack, *v1 = v0 + e->maxdepth, *v2 = v1 + e->maxdepth;
  int sp = 0;
  if (order == 0) {
    for (int k = 0; k < e->n; k++) {
      const ins *in = &e->tape[k];
      switch (in->op) {
      case OP_CONST: v0[sp++] = in->c; break;
      case OP_VAR0: v0[sp++] = s; break;
      case OP_VAR1: v0[sp++] = t; break;
      case OP_PARAM: v0[sp++] = e->used.value[(int)in->c]; break;
      case OP_ADD: sp--; v0[sp - 1] += v0[sp]; break;
      case OP_SUB: sp--; v0[sp - 1] -= v0[sp]; break;
      case OP_MUL: sp--; v0[sp - 1] *= v0[sp]; break;
      case OP_DIV: sp--; v0[sp - 1] /= v0[sp]; break;
      case OP_POW: sp--; v0[sp - 1] = pow(v0[sp - 1], v0[sp]); break;
      case OP_NEG: v0[sp - 1] = -v0[sp - 1]; break;
      case OP_FUNC: v0[sp - 1] = fval(in->fn, v0[sp - 1]); break;
      default: { /* the piecewise operations: their jets' values */
        double j0[3], j1[3], j2[3];
        int na = in->op == OP_IF || in->op == OP_SMOOTH ? 3 : 2;
        sp -= na - 1;
        for (int a = 0; a < na; a++) j0[a] = v0[sp - 1 + a], j1[a] = j2[a] = 0;
        piecewise(in->op, in->fn, j0, j1, j2);
        v0[sp - 1] = j0[0];
        break;
      }
      }
    }
    d[0] = v0[0];
    return;
  }
  for (int k = 0; k < e->n; k++) {
    const ins *in = &e->tape[k];
    switch (in->op) {
    case OP_CONST: v0[sp] = in->c, v1[sp] = 0, v2[sp] = 0, sp++; break;
    case OP_VAR0: v0[sp] = s, v1[sp] = 1, v2[sp] = 0, sp++; break;
    case OP_VAR1: v0[sp] = t, v1[sp] = 0, v2[sp] = 0, sp++; break;
    case OP_PARAM: v0[sp] = e->used.value[(int)in->c], v1[sp] = 0, v2[sp] = 0, sp++; break;
    case OP_ADD: sp--; v0[sp - 1] += v0[sp], v1[sp - 1] += v1[sp], v2[sp - 1] += v2[sp]; break;
    case OP_SUB: sp--; v0[sp - 1] -= v0[sp], v1[sp - 1] -= v1[sp], v2[sp - 1] -= v2[sp]; break;
    case OP_MUL: {
      sp--;
      double a0 = v0[sp - 1], a1 = v1[sp - 1], a2 = v2[sp - 1], b0 = v0[sp], b1 = v1[sp], b2 = v2[sp];
      v0[sp - 1] = a0 * b0;
      v1[sp - 1] = a1 * b0 + a0 * b1;
      v2[sp - 1] = a2 * b0 + 2 * a1 * b1 + a0 * b2;
      break;
    }
    case OP_DIV: {
      sp--;
      double a1 = v1[sp - 1], a2 = v2[sp - 1], b0 = v0[sp], b1 = v1[sp], b2 = v2[sp];
      double q0 = v0[sp - 1] / b0, q1 = (a1 - q0 * b1) / b0;
      v0[sp - 1] = q0;
      v1[sp - 1] = q1;
      v2[sp - 1] = (a2 - 2 * q1 * b1 - q0 * b2) / b0;
      break;
    }
    case OP_POW: {
      sp--;
      double a0 = v0[sp - 1], b0 = v0[sp], b1 = v1[sp], b2 = v2[sp];
      if (b1 == 0 && b2 == 0) {
        /* a constant exponent c: (a^c)' = c a^(c-1) a', (a^c)'' = c (c-1) a^(c-2) a'^2 + c a^(c-1) a'' */
        double f[3] = {pow(a0, b0), b0 * pow(a0, b0 - 1), b0 * (b0 - 1) * pow(a0, b0 - 2)};
        if (b0 == 0) f[1] = f[2] = 0;
        if (b0 == 1) f[2] = 0;
        chain(f, &v0[sp - 1], &v1[sp - 1], &v2[sp - 1]);
      } else {
        /* a^b = exp(b log a) */
        double l[3];
        fjet(F_LOG, a0, l);
        double l0 = v0[sp - 1], l1 = v1[sp - 1], l2 = v2[sp - 1];
        chain(l, &l0, &l1, &l2);
        double m1 = b1 * l0 + b0 * l1, m2 = b2 * l0 + 2 * b1 * l1 + b0 * l2; /* (b log a)', '' */
        double ex = pow(a0, b0);
        v0[sp - 1] = ex;
        v1[sp - 1] = ex * m1;
        v2[sp - 1] = ex * (m2 + m1 * m1);
      }
      break;
    }
    case OP_NEG: v0[sp - 1] = -v0[sp - 1], v1[sp - 1] = -v1[sp - 1], v2[sp - 1] = -v2[sp - 1]; break;
    case OP_FUNC: {
      double f[3];
      fjet(in->fn, v0[sp - 1], f);
      chain(f, &v0[sp - 1], &v1[sp - 1], &v2[sp - 1]);
      break;
    }
    default: {
      int na = in->op == OP_IF || in->op == OP_SMOOTH ? 3 : 2;
      sp -= na - 1;
      piecewise(in->op, in->fn, &v0[sp - 1], &v1[sp - 1], &v2[sp - 1]);
      break;
    }
    }
  }
  d[0] = v0[0];
  d[1] = v1[0];
  if (order >= 2) d[2] = v2[0];
}

/* ---------------------------------------------------------------- objects */
cf_status cf_expr_alloc(const char *text, const char *vars, cf_expr **out, char *err, size_t errlen)
{
  return cf_expr_alloc_with(text, vars, NULL, out, err, errlen);
}

cf_status cf_expr_alloc_with(const char *text, const char *vars, const cf_parameters *prm, cf_expr **out, char *err,
                             size_t errlen)
{
  *out = NULL;
  if (!text || !vars || strlen(vars) == 0 || strlen(vars) > 2) return CF_EINVAL;
  size_t tl = strlen(text);
  while (tl > 0 && isspace((unsigned char)text[tl - 1])) tl--;
  if (tl == 0) {
    if (err) snprintf(err, errlen, "empty expression");
    return CF_EEXPR;
  }
  cf_expr *e = calloc(1, sizeof *e);
  if (!e) return CF_ENOMEM;
  e->text = malloc(tl + 1);
  if (!e->text) {
    free(e);
    return CF_ENOMEM;
  }
  memcpy(e->text, text, tl);
  e->text[tl] = 0;
  strcpy(e->vars, vars);
  cf_status st = compile(e, prm, err, errlen);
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
  /* recompiled with the parameters' current values: the same tape */
  cf_parameters u = e->used;
  if (cf_expr_alloc_with(e->text, e->vars, &u, &c, NULL, 0) != CF_OK) return NULL;
  return c;
}

void cf_expr_free(cf_expr *e)
{
  if (!e) return;
  free(e->text);
  free(e->tape);
  free(e->stack);
  free(e);
}

int cf_expr_uses(const cf_expr *e, char var)
{
  if (var == e->vars[0]) return e->uses[0];
  if (e->vars[1] && var == e->vars[1]) return e->uses[1];
  return 0;
}

int cf_expr_set_param(cf_expr *e, const char *name, double v)
{
  for (int m = 0; m < e->used.n; m++)
    if (strcmp(e->used.name[m], name) == 0) {
      e->used.value[m] = v;
      return 1;
    }
  return 0;
}

int cf_expr_reserved(const char *name)
{
  size_t n = strlen(name);
  return find(functions, name, n) >= 0 || find(multi, name, n) >= 0 || find(constants, name, n) >= 0;
}
