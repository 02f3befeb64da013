/* Boundaries whose ruling length switches between pieces (a kink in the integrand), and the
 * piece kinds: polyline (closed form by area), parametric curve (against the circle's
 * closed form), circle + line (against an independent Simpson integration split at the
 * analytic switch points). */
#include "check.h"
#include "curvefold.h"
#include "scene.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <string.h>

/* the rest of an annulus scene (problems/annulus.yaml's placement and tiles) after its reference's
 * kappa0 or gamma, with the folded kappa and tau */
#define ANNULUS_REST(kappa, tau)                                                                               \
  "start: [1, 0], heading_deg: 90},\n         folded: {kappa: \"" #kappa "\", tau: " #tau "}}\n"               \
  "tiles: {left: {boundary: {circle: {center: [0, 0], radius: 0.5}}},\n"                                        \
  "        right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}}\n"


static const char *straight =
    "crease:\n"
    "  s: [0, 2]\n"
    "  reference: {kappa0: 0, start: [0, 0], heading_deg: 0}\n"
    "  folded: {kappa: 1.5, tau: 0}\n"
    "tiles:\n"
    "  left:  {boundary: {polyline: {points: [[-1, 1.5], [1, 1], [3, 2]]}}}\n"
    "  right: {boundary: {constant: {length: 0.5}}}\n";

static const char *annulus =
    "crease:\n"
    "  s: [0, 1.5707963267948966]\n"
    "  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}\n"
    "  folded: {kappa: 2, tau: 0}\n"
    "tiles:\n"
    "  left:  {boundary: {circle: {center: [0, 0], radius: 0.5}}}\n"
    "  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}\n";

static cf_plan *corner_plan;
static double corner_f(double s, void *data)
{
  (void)data;
  double f, vt;
  return cf_plan_integrand(corner_plan, CF_LEFT, s, 0, &f, &vt) == CF_OK ? f : 0.0;
}

static double f_line(double s) { return log(fmin(1.5, 1.6 / (cos(s) + sin(s)))); }

static double simpson(double a, double b, int n)
{
  double h = (b - a) / n, sum = f_line(a) + f_line(b);
  for (int i = 1; i < n; i++) sum += (i % 2 ? 4 : 2) * f_line(a + i * h);
  return sum * h / 3;
}

/* text parsed, its key resolved and a plan made (each step a check) */
static int keyed_plan(const char *text, const char *key, cf_problem *p, cf_param *prm, cf_plan **pl)
{
  cf_diag d;
  char what[160];
  snprintf(what, sizeof what, "the problem with the key %s parses", key);
  if (!check_int(cf_problem_parse(text, strlen(text), key, NULL, 0, p, &d), CF_OK, what)) return 0;
  snprintf(what, sizeof what, "%s is a key of it", key);
  if (!check_int(cf_param_resolve(p, key, prm, &d), CF_OK, what)) return 0;
  return check_int(cf_plan_alloc(p, pl), CF_OK, "its plan is made");
}

int main(void)
{
  cf_energy e;
  const char *methods[2] = {"quadrature.method=gauss", "quadrature.method=adaptive"};
  for (int m = 0; m < 2; m++) {
    /* perpendicular rulings (gamma = 0, tau = 0), b = 0: E = (Em h^3/24) kappa^2 int vt ds, and
     * int vt ds = 2.375 is the area under the polyline, with a kink at s = 1 */
    const char *sets[1] = {methods[m]};
    cf_status st = scene_energy(straight, sets, 1, 0, &e);
    check_int(st, CF_OK, "the polyline tile folds");
    check_rel(e.tile[0].energy, 2.25 * 2.375 / 24, 1e-13, "polyline boundary: energy = kappa^2 area/24");
    check_rel(e.tile[1].energy, 2.25 * 0.5 * 2 / 24, 1e-13, "constant ruling length: energy = kappa^2 vt len/24");
    check_int((long)e.tile[0].nkinks, 1, "one switch between polyline segments is found");
  }

  /* a curve as the graph y = 1 + s^2/2 over the straight crease: int vt ds = 2 + 4/3 (the
   * hit moves across root brackets; those are split like kinks and must not cost accuracy) */
  {
    const char *sets[1] = {"tiles.left.boundary={curve: {x: \"u\", y: \"1 + 0.5*u^2\", u: [-1, 3], samples: 16}}"};
    cf_status st = scene_energy(straight, sets, 1, 0, &e);
    check_int(st, CF_OK, "the curve boundary over a straight crease folds");
    check_rel(e.tile[0].energy, 2.25 * (2 + 4.0 / 3) / 24, 1e-12, "curve boundary y = 1 + s^2/2: energy = kappa^2 area/24");
  }

  /* a parametric curve that is the inner circle: the closed form of the annulus */
  {
    const char *sets[1] = {"tiles.left.boundary={curve: {x: \"0.5*cos(u)\", y: \"0.5*sin(u)\", u: [-0.5, 2.2]}}"};
    cf_status st = scene_energy(annulus, sets, 1, 0, &e);
    check_int(st, CF_OK, "the curve boundary folds");
    double K = 3, c = 1.5707963267948966 / 24;
    check_rel(e.tile[0].energy, c * K / 2 * log(3 / (0.25 * K)), 1e-12,
              "a parametric-curve boundary equal to the circle gives the circle's energy");
  }

  /* circle + line: the outer tile is cut by x + y = 1.6; radial rulings (tau = 0) switch at
   * sin(s + pi/4) = 1.6/(1.5 sqrt 2); E = (kappa^2 - 1)/24 int log(r_hit) ds */
  for (int m = 0; m < 2; m++) {
    const char *sets[2] = {"tiles.right.boundary=[{circle: {center: [0, 0], radius: 1.5}}, "
                           "{line: {point: [0.8, 0.8], direction: [1, -1]}}]",
                           methods[m]};
    cf_status st = scene_energy(annulus, sets, 2, 0, &e);
    check_int(st, CF_OK, "the circle + line tile folds");
    double s1 = asin(1.6 / (1.5 * sqrt(2.0))) - 0.78539816339744831, s2 = 1.5707963267948966 - s1;
    double I = simpson(0, s1, 20000) + simpson(s1, s2, 20000) + simpson(s2, 1.5707963267948966, 20000);
    check_rel(e.tile[1].energy, 3.0 / 24 * I, 1e-12,
              "circle + line boundary matches Simpson split at the analytic switch points");
    check_int((long)e.tile[1].nkinks, 2, "both switches between the circle and the line are found");
    /* the switch points by regula falsi on the two pieces' gap: 65 samples, 84 Gauss nodes on the
     * three panels and 5 steps per switch (159 in all; bisection to rounding took 47 each: 243) */
    if (m == 0) check_true(e.tile[1].evals <= 170, "the circle + line tile costs at most 170 evaluations (switch points by regula falsi)");
  }

  /* a jump: the ruling x = s (perpendicular to the straight crease) hits the segment y = 1 for s < 1
   * and the line y = 2 beyond its end, so vtilde jumps from 1 to 2 at s = 1 and E = kappa^2 (1 + 2)/24
   * exactly; an end of the panel off by d would show as 2.25 d/24 in the energy (the switch must be
   * found to rounding: the gap between the pieces is not defined past the segment's end, so this is
   * the bisection's case) */
  {
    const char *sets[1] = {"tiles.left.boundary=[{polyline: {points: [[-1, 1], [1, 1]]}}, {line: {point: [0, 2], direction: [1, 0]}}]"};
    cf_status st = scene_energy(straight, sets, 1, 0, &e);
    check_int(st, CF_OK, "the segment + line tile folds");
    check_rel(e.tile[0].energy, 2.25 * 3 / 24, 1e-14, "a ruling length that jumps at s = 1: energy = kappa^2 (1 + 2)/24 (1e-14: the switch to rounding)");
    check_int((long)e.tile[0].nkinks, 1, "the jump is found as one switch");
  }

  /* the crease point kept within one evaluation (fields constant in s) does not outlive it: the
   * problem's kappa changed between two evaluations of one plan gives the new closed form */
  {
    cf_problem p;
    cf_plan *pl = NULL;
    cf_param prm;
    keyed_plan(annulus, "crease.folded.kappa", &p, &prm, &pl);
    double Ek[2];
    for (int k = 0; k < 2; k++) {
      double kap = k ? 1.5 : 2, K = kap * kap - 1, c = 1.5707963267948966 / 24;
      cf_param_set(&p, &prm, kap);
      cf_plan_energy(pl, 0, &e);
      Ek[k] = e.tile[1].energy;
      check_rel(e.tile[1].energy, c * K * log(1.5), 1e-13, /* (kappa^2 - 1)/24 int log(1.5) ds, radial rulings */
                k ? "after kappa = 1.5 is set, the same plan gives its closed form (1e-13)"
                  : "kappa = 2: the outer tile's closed form (1e-13)");
    }
    check_true(Ek[0] != Ek[1], "the two evaluations differ");
    cf_plan_free(pl);
    cf_problem_clear(&p);
  }

  /* a named parameter in an expression without s: a changed parameter is seen by the next
   * evaluation (the expression's value kept for its t was the old parameter's: a scan over
   * parameters.k gave the first point's energy everywhere; found by review) */
  {
    static const char *pk = "parameters: {k: 2}\n"
                            "crease: {s: [0, 1.5707963267948966], reference: {kappa0: 1, " ANNULUS_REST(k + 0*t, 0);
    cf_problem p;
    cf_plan *pl = NULL;
    cf_param prm;
    keyed_plan(pk, "parameters.k", &p, &prm, &pl);
    for (int k = 0; k < 3; k++) {
      double kap = 2 + 0.5 * k, c = 1.5707963267948966 / 24;
      cf_param_set(&p, &prm, kap);
      cf_plan_update(pl);
      cf_plan_energy(pl, 0, &e);
      char what[160];
      snprintf(what, sizeof what, "parameters.k = %g: the outer tile's closed form (kappa^2 - 1)/24 int log 1.5 ds (1e-13)", kap);
      check_rel(e.tile[1].energy, c * (kap * kap - 1) * log(1.5), 1e-13, what);
    }
    cf_plan_free(pl);
    cf_problem_clear(&p);
  }

  /* the reference crease follows what it is built from: a parameter in kappa0's expression, and in
   * design mode (kappa0 = kappa sin(gamma)) kappa itself.  Each state of one plan, changed by
   * cf_param_set and cf_plan_update as a scan changes it, against a fresh parse of the same state
   * (the same code from scratch: equal to the bit); the reference crease was kept by the
   * expression's address, so a scan gave the first state's geometry (found by review) */
  {
    static const char *texts[2] = {
        "parameters: {a: 0.6}\n"
        "crease: {s: [0, 1], reference: {kappa0: \"a*(1 + 0.2*s)\", start: [0, 0], heading_deg: 0},\n"
        "         folded: {kappa: \"1.2*(1 + 0.2*s)\", tau: 0.3}}\n"
        "tiles: {left: {boundary: {line: {point: [0, 0.5], direction: [1, 0]}}},\n"
        "        right: {boundary: {line: {point: [0, -0.5], direction: [1, 0]}}}}\n",
        "crease: {s: [0, 1], reference: {gamma: \"0.5 + 0.1*s\", start: [0, 0], heading_deg: 0},\n"
        "         folded: {kappa: 1.2, tau: 0.3}}\n"
        "tiles: {left: {boundary: {line: {point: [0, 0.5], direction: [1, 0]}}},\n"
        "        right: {boundary: {line: {point: [0, -0.5], direction: [1, 0]}}}}\n"};
    static const char *keys[2] = {"parameters.a", "crease.folded.kappa"};
    static const double vals[2][3] = {{0.3, 0.9, 0.6}, {1.0, 1.4, 1.2}};
    for (int m = 0; m < 2; m++) {
      cf_problem p;
      cf_plan *pl = NULL;
      cf_param prm;
      if (!keyed_plan(texts[m], keys[m], &p, &prm, &pl)) continue;
      cf_energy e0;
      cf_plan_energy(pl, 0, &e0);
      for (int k = 0; k < 3; k++) {
        cf_param_set(&p, &prm, vals[m][k]);
        cf_plan_update(pl);
        cf_plan_energy(pl, 0, &e);
        char set[64], what[200];
        snprintf(set, sizeof set, "%s=%.17g", keys[m], vals[m][k]);
        const char *sets[1] = {set};
        cf_energy ef;
        scene_energy(texts[m], sets, 1, 0, &ef);
        snprintf(what, sizeof what, "%s = %g set on a plan: the energy of a fresh parse of that state, to the bit", keys[m], vals[m][k]);
        check_true(e.status == CF_OK && ef.status == CF_OK && e.total == ef.total, what);
      }
      cf_plan_free(pl);
      cf_problem_clear(&p);
    }
  }

  /* a tile corner at the crease's start with a rectangle's side through it: a straight crease
   * entering the rectangle [0, 3] x [-1, 2] at 30 degrees, perpendicular rulings, so E = kappa^2
   * area/24 (the areas by Simpson split at the corner's switch: 0.2165063509461094 and
   * 0.3247595264191646 at kappa = 1.5).  The side x = 0 ties with the hit pieces at s = 0 (a hit
   * just behind a ruling's start counts as v = 0): that switch is no switch, and splitting there
   * left a sliver that failed as a quadrature error (found by review) */
  {
    static const char *rect = "crease: {s: [0, 2], reference: {kappa0: 0, start: [0, 0], heading_deg: 30}, folded: {kappa: 1.5, tau: 0}}\n"
                              "tiles: {left:  {boundary: {polyline: {points: [[0, -1], [3, -1], [3, 2], [0, 2], [0, -1]]}}},\n"
                              "        right: {boundary: {polyline: {points: [[0, -1], [3, -1], [3, 2], [0, 2], [0, -1]]}}}}\n";
    cf_status st = scene_energy(rect, NULL, 0, 0, &e);
    check_int(st, CF_OK, "a crease entering a rectangle at its side folds (no quadrature failure at the corner)");
    check_rel(e.tile[0].energy, 0.2165063509461094, 1e-12, "the rectangle's left part: kappa^2 area/24 (1e-12)");
    check_rel(e.tile[1].energy, 0.3247595264191646, 1e-12, "the rectangle's right part: kappa^2 area/24 (1e-12)");
  }

  /* design mode: a gamma so near pi/2 that the tiles coincide is CF_EFLAT, and its kappa margin is
   * that state's 1 - |sin gamma| (about 0), not an earlier state's */
  {
    static const char *gm = "crease: {s: [0, 1.5707963267948966], reference: {gamma: 1, " ANNULUS_REST(2, 0);
    cf_problem p;
    cf_plan *pl = NULL;
    cf_param prm;
    keyed_plan(gm, "crease.reference.gamma", &p, &prm, &pl);
    cf_plan_energy(pl, 0, &e);
    check_rel(e.margin_kappa, 1 - sin(1.0), 1e-12, "gamma = 1: the kappa margin is 1 - sin(1)");
    cf_param_set(&p, &prm, 1.5707963267945);
    cf_plan_update(pl);
    check_int(cf_plan_energy(pl, 0, &e), CF_EFLAT, "gamma = pi/2 - 4e-13: the tiles coincide (CF_EFLAT)");
    check_abs(e.margin_kappa, 0, 1e-12, "and its kappa margin is that state's, 1 - |sin gamma| (1e-12)");
    cf_plan_free(pl);
    cf_problem_clear(&p);
  }
  /* a tile corner: the inner boundary circle passes through the crease's end x0(pi/2) = (0, 1),
   * so vtilde -> 0 like a square root there; tanh-sinh on the end segment against GSL's qags
   * (which extrapolates endpoint singularities) at 2e-13 */
  {
    const char *sets[3] = {"crease.folded.tau=0.3", "tiles.left.boundary.circle.center=[0, 0.25]",
                           "tiles.left.boundary.circle.radius=0.75"};
    cf_problem p;
    cf_diag d;
    cf_problem_parse(annulus, strlen(annulus), "corner", sets, 3, &p, &d);
    cf_plan_alloc(&p, &corner_plan);
    cf_plan_energy(corner_plan, 0, &e);
    check_int(e.status, CF_OK, "a tile with a corner on the crease folds");
    check_true(strstr(e.method, "tanh-sinh") != NULL, "the corner is integrated by tanh-sinh");
    gsl_set_error_handler_off();
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
    gsl_function F = {corner_f, NULL};
    double r, er;
    gsl_integration_qags(&F, 0, 1.5707963267948966, 0, 2e-13, 1000, w, &r, &er);
    gsl_integration_workspace_free(w);
    check_rel(e.tile[0].energy, r / 24, 1e-12, "the corner tile's energy matches GSL qags to 1e-12");
    cf_plan_free(corner_plan);
    cf_problem_clear(&p);
  }
  return check_summary();
}
