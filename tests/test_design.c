/* Thickness models and thickness design: Bernstein profiles and sheet fields against closed forms;
 * designs with analytic answers (cube roots); branch selection on a crease with gamma' != 0 checked
 * along the whole path by the engine; bounds and budget at the optimum for every algorithm; the
 * exact gradients against central differences; infeasible requests refused. */
#include "check.h"
#include "curvefold.h"

#include <stdlib.h>
#include <string.h>

static const char *annulus =
    "crease:\n"
    "  s: [0, 1.5707963267948966]\n"
    "  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}\n"
    "  folded: {kappa: \"1 + t\", tau: 0}\n"
    "tiles:\n"
    "  left:  {boundary: {circle: {center: [0, 0], radius: 0.5}}}\n"
    "  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}\n"
    "t: 1\n";

/* kappa varies along s, so gamma = asin(kappa0/kappa) does too (gamma' != 0) and the two branches
 * store different energies */
static const char *branchy =
    "crease:\n"
    "  s: [0, 1.5707963267948966]\n"
    "  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}\n"
    "  folded: {kappa: \"1 + t*(1 + 0.6*s)\", tau: \"0.6*t\"}\n"
    "tiles:\n"
    "  left:  {boundary: {circle: {center: [0, 0], radius: 0.6}}}\n"
    "  right: {boundary: {circle: {center: [0, 0], radius: 1.4}}}\n"
    "t: 1\n";

/* a straight crease folded into a circle, equal strips on both sides: equal tile energies */
static const char *strip =
    "crease:\n"
    "  s: [0, 2]\n"
    "  reference: {kappa0: 0}\n"
    "  folded: {kappa: \"0.8*t\", tau: 0}\n"
    "tiles:\n"
    "  left:  {boundary: {constant: {length: 0.5}}}\n"
    "  right: {boundary: {constant: {length: 0.5}}}\n"
    "t: 1\n";

static int load(const char *text, const char *const *sets, size_t n, cf_problem *p)
{
  cf_diag d;
  cf_status st = cf_problem_parse(text, strlen(text), "test", sets, n, p, &d);
  if (st != CF_OK) printf("parse: %s\n", d.msg);
  return st == CF_OK ? 0 : -1;
}

static double energy(const cf_problem *p, double t, cf_branch b, int tile)
{
  cf_problem q;
  if (cf_problem_clone(p, &q) != CF_OK) return NAN;
  q.branch = b;
  cf_plan *pl;
  cf_energy e;
  double v = NAN;
  if (cf_plan_alloc(&q, &pl) == CF_OK) {
    if (cf_plan_energy(pl, t, &e) == CF_OK) v = tile == 2 ? e.total : e.tile[tile].energy;
    cf_plan_free(pl);
  }
  cf_problem_clear(&q);
  return v;
}

static void test_bernstein(void)
{
  /* sum c_k B_k^3 with c = (1, 2, 0.5, 3) on [0, 2] equals its monomial form; derivatives
   * against that form's derivatives (1e-13: a few roundings) */
  double c[4] = {1, 2, 0.5, 3};
  cf_field *f;
  check_true(cf_field_bernstein(4, c, 0, 2, &f) == CF_OK, "a 4-term Bernstein field is built");
  double worst[3] = {0, 0, 0}, lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i <= 50; i++) {
    double s = 2.0 * i / 50, x = s / 2, y = 1 - x, d[3];
    cf_field_eval(f, s, 0, 2, d);
    double v = y * y * y + 2 * 3 * x * y * y + 0.5 * 3 * x * x * y + 3 * x * x * x;
    /* d/dx: 3 sum (c_{k+1} - c_k) B_k^2; d2/dx2: 6 sum Delta^2 c B^1 */
    double dv = 3 * ((2 - 1) * y * y + (0.5 - 2) * 2 * x * y + (3 - 0.5) * x * x) / 2;
    double ddv = 6 * ((0.5 - 4 + 1) * y + (3 - 1 + 2) * x) / 4;
    worst[0] = fmax(worst[0], fabs(d[0] - v));
    worst[1] = fmax(worst[1], fabs(d[1] - dv));
    worst[2] = fmax(worst[2], fabs(d[2] - ddv));
    lo = fmin(lo, d[0]);
    hi = fmax(hi, d[0]);
  }
  check_abs(worst[0], 0, 1e-13, "a Bernstein field equals its monomial form (1e-13)");
  check_abs(worst[1], 0, 1e-13, "its first s-derivative equals the monomial form's (1e-13)");
  check_abs(worst[2], 0, 1e-13, "its second s-derivative equals the monomial form's (1e-13)");
  check_true(lo >= 0.5 && hi <= 3, "a Bernstein field lies between its least and largest coefficient");
  cf_field *g = cf_field_clone(f);
  double d1[3], d2[3];
  cf_field_eval(f, 0.7, 0, 0, d1);
  cf_field_eval(g, 0.7, 0, 0, d2);
  check_true(g && d1[0] == d2[0], "a clone of a Bernstein field gives the same values");
  cf_field_free(f);
  cf_field_free(g);
  double big[65] = {0};
  check_true(cf_field_bernstein(65, big, 0, 1, &f) == CF_EINVAL, "65 Bernstein terms are refused (at most 64)");
}

static void test_thickness_models(void)
{
  cf_problem p;
  if (load(annulus, NULL, 0, &p)) return;
  double E0[2] = {energy(&p, 1, CF_BRANCH_A, 0), energy(&p, 1, CF_BRANCH_A, 1)};
  cf_problem_clear(&p);
  /* tau = 0: the rulings are radial, |a + d b v| = r, so a sheet thickness h = r gives
   * int r^3 dr/r over the ruling: E/E_const = (1 - r2^3)/(3 log(1/r2)) inside, (r1^3 - 1)/(3 log r1) outside */
  const char *sets[] = {"tiles.left.thickness={sheet: \"sqrt(x^2 + y^2)\"}", "tiles.right.thickness={sheet: \"sqrt(x^2 + y^2)\"}"};
  if (load(annulus, sets, 2, &p)) return;
  check_rel(energy(&p, 1, CF_BRANCH_A, 0), E0[0] * (1 - 0.125) / (3 * log(2.0)), 1e-12,
            "a sheet thickness h = r on the inner tile matches the closed form (1e-12)");
  check_rel(energy(&p, 1, CF_BRANCH_A, 1), E0[1] * (3.375 - 1) / (3 * log(1.5)), 1e-12,
            "a sheet thickness h = r on the outer tile matches the closed form (1e-12)");
  cf_problem_clear(&p);
  /* a sheet field constant along the radial rulings equals the profile h(s) it describes, and a
   * Bernstein profile [1, 2] equals the expression 1 + s/(pi/2) */
  const char *s2[] = {"tiles.left.thickness={sheet: \"1 + atan(y/(x + 1e-300))/1.5707963267948966\"}"};
  const char *s3[] = {"tiles.left.thickness=1 + s/1.5707963267948966"};
  const char *s4[] = {"tiles.left.thickness={bernstein: [1, 2]}"};
  double a = NAN, b = NAN, c = NAN;
  if (!load(annulus, s2, 1, &p)) a = energy(&p, 1, CF_BRANCH_A, 0), cf_problem_clear(&p);
  if (!load(annulus, s3, 1, &p)) b = energy(&p, 1, CF_BRANCH_A, 0), cf_problem_clear(&p);
  if (!load(annulus, s4, 1, &p)) c = energy(&p, 1, CF_BRANCH_A, 0), cf_problem_clear(&p);
  check_rel(a, b, 1e-13, "a sheet thickness constant along the rulings equals the profile h(s) (1e-13)");
  check_rel(c, b, 1e-14, "the Bernstein profile [1, 2] equals the expression 1 + s/(pi/2) (1e-14)");
}

static void opts_tile(cf_design_opts *o)
{
  cf_design_opts_default(o);
  o->path_n = 8;
}

static void test_analytic(void)
{
  cf_problem p;
  cf_design r;
  cf_diag d;
  cf_design_opts o;
  /* per-tile energy targets: h = (T/E_1)^(1/3) with E_1 the unit-thickness energy */
  if (load(annulus, NULL, 0, &p)) return;
  double E1[2] = {energy(&p, 1, CF_BRANCH_A, 0), energy(&p, 1, CF_BRANCH_A, 1)};
  opts_tile(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.ntargets = 2;
  o.targets[0] = (cf_design_target){0, 0, 1.0, 0.5};
  o.targets[1] = (cf_design_target){0, 1, 1.0, 0.1};
  cf_status st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_OK && r.verified, "energy targets per tile are met and verified");
  if (st == CF_OK) {
    check_rel(r.coef[0][0], cbrt(0.5 / E1[0]), 1e-8, "the left thickness is the cube root of target/unit energy (1e-8)");
    check_rel(r.coef[1][0], cbrt(0.1 / E1[1]), 1e-8, "the right thickness is the cube root of target/unit energy (1e-8)");
    check_abs(r.worst_residual, 0, 1e-8, "the worst target miss is below 1e-8");
  }
  cf_design_clear(&r);
  /* slope target dE/dt at t = 1 with the right tile kept: h_L^3 S_L + S_R = S */
  double dl = 1e-2, SL = (energy(&p, 1 + dl, CF_BRANCH_A, 0) - energy(&p, 1 - dl, CF_BRANCH_A, 0)) / (2 * dl);
  double SL2 = (energy(&p, 1 + dl / 2, CF_BRANCH_A, 0) - energy(&p, 1 - dl / 2, CF_BRANCH_A, 0)) / dl;
  SL = (4 * SL2 - SL) / 3; /* Richardson: error O(dl^4) ~ 1e-9 */
  double SR = (energy(&p, 1 + dl / 2, CF_BRANCH_A, 1) - energy(&p, 1 - dl / 2, CF_BRANCH_A, 1)) / dl;
  double SR1 = (energy(&p, 1 + dl, CF_BRANCH_A, 1) - energy(&p, 1 - dl, CF_BRANCH_A, 1)) / (2 * dl);
  SR = (4 * SR - SR1) / 3;
  opts_tile(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.tiles = 1;
  o.ntargets = 1;
  o.targets[0] = (cf_design_target){1, 2, 1.0, 2.0 * SL + SR};
  st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_OK && r.verified, "a slope target dE/dt is met and verified");
  if (st == CF_OK) check_rel(r.coef[0][0], cbrt(2.0), 1e-7, "the slope target gives h = 2^(1/3) (1e-7: the slopes' differences)");
  cf_design_clear(&r);
  /* landscape shaping, the left tile designed: E*(t) = 8 E_left(t) + E_right(t) gives h_left = 2 (the
   * total alone cannot tell the tiles apart when their energies keep one ratio, as here) */
  cf_problem_clear(&p);
  const char *sets[] = {"crease.folded.kappa=1 + t"};
  if (load(annulus, sets, 1, &p)) return;
  /* T§4 with tau = 0: E_left = pi/48 K/2 log(1/r2^2), E_right = pi/48 K/2 log(r1^2), K = kappa^2 - 1 */
  opts_tile(&o);
  o.goal = CF_GOAL_PROFILE;
  o.tiles = 1;
  o.profile = "3.14159265358979323846/48*((1+t)^2-1)/2*(8*log(4) + log(2.25))";
  st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_OK && r.verified, "a target energy profile is fitted and verified");
  if (st == CF_OK) {
    check_rel(r.coef[0][0], 2, 1e-8, "E*(t) = 8 E_left(t) + E_right(t) gives the left thickness 2 (1e-8)");
    check_abs(r.goal_after, 0, 1e-8, "the profile misfit is below 1e-8");
  }
  cf_design_clear(&r);
  cf_problem_clear(&p);
  /* equal strips: required energies E_L = rho E_R give h_L/h_R = rho^(1/3) */
  if (load(strip, NULL, 0, &p)) return;
  double EL = energy(&p, 1, CF_BRANCH_A, 0), ER = energy(&p, 1, CF_BRANCH_A, 1);
  check_rel(EL, ER, 1e-13, "the two equal strips store equal energies (1e-13)");
  opts_tile(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.ntargets = 2;
  o.targets[0] = (cf_design_target){0, 0, 1.0, 5.0 * EL};
  o.targets[1] = (cf_design_target){0, 1, 1.0, 1.0 * EL};
  st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_OK && r.verified, "an energy ratio of 5 between equal strips is met");
  if (st == CF_OK) check_rel(r.coef[0][0] / r.coef[1][0], cbrt(5.0), 1e-8, "the thickness ratio is the cube root of 5 (1e-8)");
  cf_design_clear(&r);
  cf_problem_clear(&p);
}

static void test_branch(void)
{
  cf_problem p;
  cf_design r;
  cf_diag d;
  cf_design_opts o;
  if (load(branchy, NULL, 0, &p)) return;
  /* branch B is dearer than A with a uniform sheet: design it to be preferred */
  double EA = energy(&p, 1, CF_BRANCH_A, 2), EB = energy(&p, 1, CF_BRANCH_B, 2);
  check_true(EB > EA * 1.01, "with a uniform sheet branch B stores more energy than branch A at t = 1");
  const cf_hmodel models[3] = {CF_HMODEL_TILE, CF_HMODEL_PROFILE, CF_HMODEL_SHEET};
  const char *names[3] = {"per-tile", "profile h(s)", "sheet h(x, y)"};
  const char *algs[3] = {"LD_SLSQP", "LD_MMA", "LD_CCSAQ"};
  for (int m = 0; m < 3; m++)
    for (int a = 0; a < 3; a++) {
      if (m == 2 && a > 0) continue; /* the sheet model's many bound constraints: SLSQP (MMA takes a minute) */
      cf_design_opts_default(&o);
      o.model = models[m];
      o.coefs = m == 1 ? 8 : m == 2 ? 2 : -1;
      o.target = CF_BRANCH_B;
      o.algorithm = algs[a];
      o.path_n = 12;
      char what[200];
      cf_status st = cf_design_run(&p, &o, &r, &d);
      snprintf(what, sizeof what, "%s design for branch B with %s succeeds and is verified", names[m], algs[a]);
      if (!check_true(st == CF_OK && r.verified, what)) {
        printf("  status %d: %s %s\n", st, d.msg, r.why);
        cf_design_clear(&r);
        continue;
      }
      snprintf(what, sizeof what, "%s / %s: the reported margin exceeds 1 and the start's is below 1", names[m], algs[a]);
      check_true(r.goal_after > 1 && r.goal_before < 1, what);
      snprintf(what, sizeof what, "%s / %s: exact gradients agree with central differences (1e-6)", names[m], algs[a]);
      check_abs(r.gradient_error, 0, 1e-6, what);
      snprintf(what, sizeof what, "%s / %s: the design model agrees with the engine (1e-9)", names[m], algs[a]);
      check_abs(r.model_error, 0, 1e-9, what);
      snprintf(what, sizeof what, "%s / %s: the fixed budget holds (1e-8)", names[m], algs[a]);
      check_rel(r.volume_after, r.volume_before, 1e-8, what);
      double h_min = 0.2, h_max = 5;
      int inb = 1;
      for (int k = 0; k < 2; k++) inb &= r.h_lo[k] >= h_min * (1 - 1e-12) && r.h_hi[k] <= h_max * (1 + 1e-12);
      snprintf(what, sizeof what, "%s / %s: the thickness stays within [0.2, 5] (dense check)", names[m], algs[a]);
      check_true(inb, what);
      /* the whole path, between the design's samples too, by the engine on the designed problem */
      cf_problem des;
      if (cf_design_apply(&p, &r, &des) == CF_OK) {
        double worst = INFINITY;
        for (int i = 1; i <= 64; i++) {
          double t = i / 64.0;
          worst = fmin(worst, energy(&des, t, CF_BRANCH_A, 2) / energy(&des, t, CF_BRANCH_B, 2));
        }
        snprintf(what, sizeof what, "%s / %s: branch B is cheaper than A at 64 states along the path (ratio %.4f)", names[m],
                 algs[a], worst);
        check_true(worst > 1, what);
        cf_problem_clear(&des);
      }
      cf_design_clear(&r);
    }
  cf_problem_clear(&p);
  /* the annulus: gamma' = 0 and tau = 0, both branches store the same energy: no thickness helps */
  if (load(annulus, NULL, 0, &p)) return;
  cf_design_opts_default(&o);
  o.path_n = 4;
  cf_status st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_EDESIGN && strstr(r.why, "not cheaper"), "a branch that no thickness can favour is reported (CF_EDESIGN)");
  cf_design_clear(&r);
  cf_problem_clear(&p);
}

static void test_infeasible(void)
{
  cf_problem p;
  cf_design r;
  cf_diag d;
  cf_design_opts o;
  if (load(annulus, NULL, 0, &p)) return;
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.ntargets = 1;
  o.targets[0] = (cf_design_target){0, 2, 1.0, 0.3};
  o.budget = CF_BUDGET_FIXED;
  o.volume = 0.1; /* the area is pi: h_min = 0.2 needs 0.63 */
  cf_status st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_EINVAL && strstr(d.msg, "below h_min"), "a budget below h_min x area is refused with a message");
  cf_design_clear(&r);
  o.volume = 100;
  st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_EINVAL && strstr(d.msg, "above h_max"), "a fixed budget above h_max x area is refused");
  cf_design_clear(&r);
  o.budget = CF_BUDGET_NONE;
  o.targets[0].value = 1e6; /* h_max = 5 gives 125 x 0.216 = 27 at most */
  st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_EDESIGN && strstr(r.why, "not reached"), "an energy no thickness within the bounds reaches is reported");
  check_rel(r.coef[0] ? r.coef[0][0] : 0, 5, 1e-9, "and the best try is the thickest sheet allowed");
  cf_design_clear(&r);
  o.h_min = 2, o.h_max = 1;
  st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_EINVAL && strstr(d.msg, "bounds"), "h_min > h_max is refused");
  cf_design_clear(&r);
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_STIFFNESS;
  st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_EINVAL && strstr(d.msg, "no targets"), "a stiffness goal without targets is refused");
  cf_design_clear(&r);
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_PROFILE;
  o.profile = "1 +* t";
  st = cf_design_run(&p, &o, &r, &d);
  check_true(st == CF_EINVAL && strstr(d.msg, "bad target profile"), "a malformed target profile is refused");
  cf_design_clear(&r);
  cf_design_opts_default(&o);
  o.t0 = -1; /* kappa = 1 + t < kappa0 before t = 0: no fold */
  st = cf_design_run(&p, &o, &r, &d);
  check_true(cf_status_is_domain(st) && strstr(d.msg, "is not a fold"), "a path through states that do not fold is reported with t and s");
  cf_design_clear(&r);
  cf_problem_clear(&p);
}

int main(void)
{
  test_bernstein();
  test_thickness_models();
  test_analytic();
  test_branch();
  test_infeasible();
  return check_summary();
}
