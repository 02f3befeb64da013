/* Expressions: every value and both s-derivatives of the tape against libmatheval's
 * evaluator and its symbolic derivatives (an independent implementation), at many points;
 * parse errors with their columns; thread copies.  The piecewise functions beyond libmatheval
 * (min, max, comparisons, if, smoothstep) against the same function written in C and their
 * derivatives against central differences; an energy of a crease written with max against the
 * same crease written with abs. */
#include "check.h"
#include "core/core.h"

#include "curvefold.h"

#include <math.h>
#include <matheval.h>
#include <stdlib.h>
#include <string.h>

/* the piecewise functions, written out in C: the references of their tapes */
static double ref_piece(int k, double s, double t)
{
  double u;
  switch (k) {
  case 0: return fmax(s, 0.2) + fmin(s * s, 0.5);
  case 1: return s < 0.3 ? s * s : 0.09 + 0.6 * (s - 0.3);
  case 2: u = (s + 0.5) / 1.5; u = u < 0 ? 0 : u > 1 ? 1 : u; return u * u * (3 - 2 * u);
  case 3: return 1 + 2 * (s >= 0.1) - (s != 0.25) + (s <= t) * s;
  case 4: return pow(fmax(s, 0), 3) * t;
  case 5: u = (s - t) / (s * s + 1 - t); u = u < 0 ? 0 : u > 1 ? 1 : u; return u * u * (3 - 2 * u);
  case 6: return s > 0.5 ? (s == 0.6 ? 7 : sin(s)) : (s < -0.5 ? cos(s) : exp(s));
  }
  return NAN;
}
static const char *pieces[] = {"max(s, 0.2) + min(s^2, 0.5)", "if(s < 0.3, s^2, 0.09 + 0.6*(s - 0.3))",
                               "smoothstep(-0.5, 1, s)", "1 + 2*(s >= 0.1) - (s != 0.25) + (s <= t)*s",
                               "max(s, 0)^3*t", "smoothstep(t, s^2 + 1, s)",
                               "if(s > 0.5, if(s == 0.6, 7, sin(s)), if(s < -0.5, cos(s), exp(s)))", NULL};

/* libmatheval's unsimplified symbolic derivatives round differently from forward-mode
 * jets; both are exact up to a few hundred ulps of the terms involved */
#define RTOL 1e-12
#define ATOL 1e-12

static const char *exprs[] = {
    "1 + t", "1.5 + 0.3*sin(2*s) + 0.2*t", "0.4*cos(s)*t", "s^3 - 2*s^2 + s - 7", "s^-2 + s^0.5",
    "exp(-s^2)*t", "log(1 + s^2)", "sqrt(s + 2)", "tan(s/3)", "cot(s + 1)", "sec(s/2)",
    "csc(s + 1)", "asin(s/3)", "acos(s/3)", "atan(2*s)", "acot(s + 3)", "asec(s + 2)",
    "acsc(s + 2)", "sinh(s)", "cosh(s)", "tanh(s)", "coth(s + 1)", "sech(s)", "csch(s + 1)",
    "asinh(s)", "acosh(s + 2)", "atanh(s/3)", "acoth(s + 3)", "asech(s/3 + 0.1)", "acsch(s + 1)",
    "abs(s - 0.3)", "erf(s)", "(s + 1)^(s + 1)", "2^s", "s^t", "pi*s + e - 1_pi*2_pi + sqrt2*sqrt1_2",
    "-s^2", "-(s - 1)*(s + 2)/(s*s + 1)", "7*t^2*(t-1)^2 + 0*s", "1/(1 + exp(-10*(s - 0.5)))",
    NULL};

/* libmatheval 1.1.11 differentiates these wrongly (asinh as 1/sqrt(1 - x^2), acoth with the
 * wrong sign): for them the derivatives are checked against finite differences only, and
 * libmatheval's are shown to be off. */
static int matheval_wrong(const char *x) { return strstr(x, "asinh") || strstr(x, "acoth"); }

/* central differences, h = 1e-5: error ~ h^2 (third derivative) + eps/h ~ 1e-9 */
#define FD_TOL 1e-7

int main(void)
{
  const double ss[] = {0.05, 0.31, 0.77, 1.2, 1.9};
  const double ts[] = {0.25, 1.5};
  for (int k = 0; exprs[k]; k++) {
    cf_expr *e;
    char err[256];
    if (!check_int(cf_expr_alloc(exprs[k], "st", &e, err, sizeof err), CF_OK, exprs[k])) {
      printf("  %s\n", err);
      continue;
    }
    void *f = evaluator_create((char *)exprs[k]);
    void *f1 = evaluator_derivative(f, "s");
    void *f2 = evaluator_derivative(f1, "s");
    char *names[2] = {"s", "t"};
    for (int i = 0; i < 5; i++)
      for (int j = 0; j < 2; j++) {
        double v[2] = {ss[i], ts[j]}, d[3];
        cf_expr_eval(e, ss[i], ts[j], 2, d);
        double w0 = evaluator_evaluate(f, 2, names, v), w1 = evaluator_evaluate(f1, 2, names, v);
        double w2 = evaluator_evaluate(f2, 2, names, v);
        char what[200];
        snprintf(what, sizeof what, "%s: value at s=%g t=%g matches libmatheval", exprs[k], ss[i], ts[j]);
        check_abs(d[0], w0, ATOL + RTOL * fabs(w0), what);
        double p[3], m[3], h = 1e-5 * (0.1 + ss[i]); /* relative: s^-2 near 0 */
        cf_expr_eval(e, ss[i] + h, ts[j], 2, p);
        cf_expr_eval(e, ss[i] - h, ts[j], 2, m);
        snprintf(what, sizeof what, "%s: d/ds at s=%g matches finite differences", exprs[k], ss[i]);
        check_abs(d[1], (p[0] - m[0]) / (2 * h), FD_TOL * (1 + fabs(d[1])), what);
        snprintf(what, sizeof what, "%s: d2/ds2 at s=%g matches finite differences of d/ds", exprs[k], ss[i]);
        check_abs(d[2], (p[1] - m[1]) / (2 * h), FD_TOL * (1 + fabs(d[2])), what);
        if (matheval_wrong(exprs[k])) {
          snprintf(what, sizeof what, "%s: libmatheval's derivative is off at s=%g (its bug)", exprs[k], ss[i]);
          check_true(!(fabs(w1 - d[1]) <= 1e-6 * fabs(d[1])), what); /* NaN is off too */
          continue;
        }
        snprintf(what, sizeof what, "%s: d/ds at s=%g t=%g matches libmatheval's derivative", exprs[k], ss[i], ts[j]);
        check_abs(d[1], w1, ATOL + RTOL * fabs(w1), what);
        snprintf(what, sizeof what, "%s: d2/ds2 at s=%g t=%g matches libmatheval's derivative", exprs[k], ss[i], ts[j]);
        check_abs(d[2], w2, ATOL + RTOL * fabs(w2), what);
        double d0[3];
        cf_expr_eval(e, ss[i], ts[j], 0, d0);
        check_true(d0[0] == d[0], "the value-only path gives the same bits");
      }
    evaluator_destroy(f2);
    evaluator_destroy(f1);
    evaluator_destroy(f);
    cf_expr *c = cf_expr_clone(e);
    double a[3], b[3];
    cf_expr_eval(e, 0.4, 0.7, 2, a);
    cf_expr_eval(c, 0.4, 0.7, 2, b);
    check_true(memcmp(a, b, sizeof a) == 0, "a clone evaluates to the same bits");
    cf_expr_free(c);
    cf_expr_free(e);
  }

  /* variables used */
  cf_expr *e;
  cf_expr_alloc("3 + t*2", "st", &e, NULL, 0);
  check_true(!cf_expr_uses(e, 's') && cf_expr_uses(e, 't'), "an expression in t only does not use s");
  cf_expr_free(e);
  cf_expr_alloc("0.5*cos(u)", "u", &e, NULL, 0);
  double d[3];
  cf_expr_eval(e, 1.0, 99, 2, d);
  check_rel(d[1], -0.5 * sin(1.0), 1e-15, "a curve expression is differentiated in u");
  cf_expr_free(e);

  /* errors, with the column */
  struct {
    const char *text, *vars, *msg;
  } bad[] = {{"1 + * t", "st", "column 5 of"},
             {"2s", "st", "a number runs into a name"},
             {"sin(x)", "st", "unknown variable \"x\""},
             {"t", "s", "unknown variable \"t\" (allowed: s"},
             {"sin s", "st", "expected '(' after a function name"},
             {"(s + 1", "st", "expected ')'"},
             {"s + 1)", "st", "unexpected text after the expression"},
             {"", "st", "empty expression"},
             {"   ", "st", "empty expression"},
             {"s $ 2", "st", "unexpected text"},
             {"foo(s)", "st", "unknown variable \"foo\""},
             {NULL, NULL, NULL}};
  for (int k = 0; bad[k].text; k++) {
    char err[256] = "";
    cf_status st = cf_expr_alloc(bad[k].text, bad[k].vars, &e, err, sizeof err);
    char what[600];
    snprintf(what, sizeof what, "\"%s\" is refused", bad[k].text);
    check_int(st, CF_EEXPR, what);
    snprintf(what, sizeof what, "\"%s\": the message says \"%s\" (got \"%s\")", bad[k].text, bad[k].msg, err);
    check_true(strstr(err, bad[k].msg) != NULL, what);
  }
  /* named parameters: read from the expression's slots, set in place, kept by clones; the jet of
   * amp*sin(w*s) + amp^2*t against its closed form (1e-15 relative: a few roundings) */
  {
    cf_parameters prm = {2, {"amp", "w"}, {0.3, 2.0}};
    char perr[256] = "";
    cf_expr *pe = NULL;
    check_int(cf_expr_alloc_with("amp*sin(w*s) + amp^2*t", "st", &prm, &pe, perr, sizeof perr), CF_OK,
              "an expression with two named parameters compiles");
    if (pe) {
      double jd[3], s0 = 0.7, t0 = 0.4;
      cf_expr_eval(pe, s0, t0, 2, jd);
      check_rel(jd[0], 0.3 * sin(2 * s0) + 0.09 * t0, 1e-15, "a parameter's value is read: f");
      check_rel(jd[1], 0.6 * cos(2 * s0), 1e-15, "and the s-derivative treats it as a constant: f'");
      check_rel(jd[2], -1.2 * sin(2 * s0), 1e-15, "f''");
      check_true(cf_expr_set_param(pe, "amp", 0.5) && !cf_expr_set_param(pe, "beta", 1), "set_param reports whether the expression uses the name");
      cf_expr *pc = cf_expr_clone(pe);
      cf_expr_eval(pe, s0, t0, 0, jd);
      check_rel(jd[0], 0.5 * sin(2 * s0) + 0.25 * t0, 1e-15, "a set parameter changes the value in place");
      double dc[3];
      if (pc) cf_expr_eval(pc, s0, t0, 0, dc);
      check_true(pc && dc[0] == jd[0], "a clone keeps the parameters' current values, bit for bit");
      cf_expr_free(pc);
      cf_expr_free(pe);
    }
    check_int(cf_expr_alloc_with("amp*s", "st", NULL, &pe, perr, sizeof perr), CF_EEXPR, "without parameters a name is unknown");
    check_true(cf_expr_reserved("sin") && cf_expr_reserved("pi") && !cf_expr_reserved("amp"), "function and constant names are reserved");
  }
  /* the piecewise functions: values against C at 401 points of [-1, 1] (the same operations: 1e-15),
   * and where the point is 1e-3 from every switch, the jet against central differences of the values
   * with h = 1e-5 (truncation h^2 f(3)/6 ~ 1e-10 plus rounding 1e-16/h: 1e-8 for f'; truncation
   * h^2 f(4)/12 plus rounding 1e-16/h^2 ~ 1e-6: 1e-5 for f''); t = 0.35 */
  {
    const double sw[] = {0.2, -0.7071067811865476, 0.7071067811865476, 0.3, -0.5, 1, 0.1, 0.25, 0.35, 0,
                         -0.6513878188659973, 0.5, 0.6, -0.5};
    for (int k = 0; pieces[k]; k++) {
      cf_expr *pe = NULL;
      char perr[256] = "";
      char what[300];
      snprintf(what, sizeof what, "\"%s\" compiles", pieces[k]);
      if (!check_int(cf_expr_alloc(pieces[k], "st", &pe, perr, sizeof perr), CF_OK, what)) {
        printf("  %s\n", perr);
        continue;
      }
      double worst = 0, worst1 = 0, worst2 = 0, t0 = 0.35, h = 1e-5;
      int compared = 0;
      for (int i = 0; i <= 400; i++) {
        double s0 = -1 + i / 200.0, dj[3], d0[3];
        cf_expr_eval(pe, s0, t0, 2, dj);
        cf_expr_eval(pe, s0, t0, 0, d0);
        double want = ref_piece(k, s0, t0);
        worst = fmax(worst, fabs(dj[0] - want) / fmax(1, fabs(want)));
        worst = fmax(worst, fabs(d0[0] - dj[0]));
        int near = 0;
        for (size_t q = 0; q < sizeof sw / sizeof sw[0]; q++) near |= fabs(s0 - sw[q]) < 1e-3;
        if (near) continue;
        double fp[3], fm[3];
        cf_expr_eval(pe, s0 + h, t0, 0, fp);
        cf_expr_eval(pe, s0 - h, t0, 0, fm);
        worst1 = fmax(worst1, fabs(dj[1] - (fp[0] - fm[0]) / (2 * h)));
        worst2 = fmax(worst2, fabs(dj[2] - (fp[0] - 2 * dj[0] + fm[0]) / (h * h)));
        compared++;
      }
      snprintf(what, sizeof what, "\"%s\" equals the same function in C at 401 points (1e-15)", pieces[k]);
      check_abs(worst, 0, 1e-15, what);
      snprintf(what, sizeof what, "\"%s\": f' against central differences (1e-8, %d points)", pieces[k], compared);
      check_abs(worst1, 0, 1e-8, what);
      snprintf(what, sizeof what, "\"%s\": f'' against central differences (1e-5)", pieces[k]);
      check_abs(worst2, 0, 1e-5, what);
      cf_expr_free(pe);
    }
    /* NaN in, NaN out: a NaN condition picks no branch, min/max and comparisons do not hide it */
    const char *nans[] = {"min(s, sqrt(-1))", "max(sqrt(-1), s)", "if(sqrt(-1), 1, 2)", "sqrt(-1) < 1",
                          "smoothstep(0, 1, sqrt(-1))", "smoothstep(1, 1, s)", "smoothstep(2, 1, s)", NULL};
    for (int k = 0; nans[k]; k++) {
      cf_expr *pe = NULL;
      double dn[3] = {0, 0, 0};
      if (cf_expr_alloc(nans[k], "st", &pe, NULL, 0) == CF_OK) cf_expr_eval(pe, 0.5, 0, 2, dn);
      char what[200];
      snprintf(what, sizeof what, "\"%s\" is NaN (a bad argument is never a number)", nans[k]);
      check_true(pe && isnan(dn[0]), what);
      cf_expr_free(pe);
    }
    const struct {
      const char *text, *msg;
    } wrong[] = {{"min(s)", "min takes 2 arguments"},
                 {"max(s, 1, 2)", "max takes 2 arguments"},
                 {"if(s < 1, 2)", "if takes 3 arguments"},
                 {"smoothstep(0, 1)", "smoothstep takes 3 arguments"},
                 {"sin(s, 2)", "a function of one argument given more"},
                 {"s < t < 1", "one comparison at a time"},
                 {"min s", "expected '(' after a function name"},
                 {"s = 1", "unexpected text after the expression"}};
    for (size_t k = 0; k < sizeof wrong / sizeof wrong[0]; k++) {
      cf_expr *pe = NULL;
      char perr[256] = "", what[300];
      cf_status st = cf_expr_alloc(wrong[k].text, "st", &pe, perr, sizeof perr);
      snprintf(what, sizeof what, "\"%s\" is refused saying \"%s\" (got \"%s\")", wrong[k].text, wrong[k].msg, perr);
      check_true(st == CF_EEXPR && strstr(perr, wrong[k].msg) != NULL, what);
      cf_expr_free(pe);
    }
    check_true(cf_expr_reserved("min") && cf_expr_reserved("smoothstep") && cf_expr_reserved("if"),
               "the piecewise functions' names are reserved");
  }
  /* end to end: a crease whose curvature switches on with max() folds to the energy of the same crease
   * written with abs (the same function: equal to the quadrature's rounding, 1e-13) */
  {
    const char *forms[2] = {"1.2 + 0.5*max(sin(3*s), 0)", "1.2 + 0.25*(sin(3*s) + abs(sin(3*s)))"};
    double E[2] = {0, 0};
    for (int k = 0; k < 2; k++) {
      char text[600];
      snprintf(text, sizeof text,
               "crease:\n  s: [0, 2]\n  reference: {kappa0: 0.6, start: [0, 0], heading_deg: 0}\n"
               "  folded: {kappa: \"%s\", tau: 0.2}\n"
               "tiles:\n  left: {boundary: {constant: {length: 0.1}}}\n  right: {boundary: {constant: {length: 0.1}}}\n",
               forms[k]);
      cf_problem p;
      cf_diag dg;
      cf_plan *pl = NULL;
      cf_energy en;
      en.status = CF_EINVAL;
      if (cf_problem_parse(text, strlen(text), "max", NULL, 0, &p, &dg) == CF_OK) {
        if (cf_plan_alloc(&p, &pl) == CF_OK && cf_plan_update(pl) == CF_OK) cf_plan_energy(pl, p.t, &en);
        cf_plan_free(pl);
        cf_problem_clear(&p);
      }
      check_int(en.status, CF_OK, forms[k]);
      E[k] = en.total;
    }
    check_rel(E[0], E[1], 1e-13, "a crease written with max folds to the energy of the same crease written with abs");
  }
  char deep[400];
  memset(deep, '(', 300);
  strcpy(deep + 300, "s");
  char err[256];
  check_int(cf_expr_alloc(deep, "st", &e, err, sizeof err), CF_EEXPR, "deep nesting is refused, not a stack overflow");
  return check_summary();
}
