/* The annulus closed form (docs/THEORY.md section 4, paper eq. Eeff): each tile's energy, both
 * branches, several kappa, tau and radii, through each integration path (the exact
 * constant-integrand path, Gauss-Legendre panels, GSL adaptive), to 1e-11 relative. */
#include "check.h"
#include "curvefold.h"

#include <stdio.h>
#include <string.h>

/* Requirement of the core-engine issue; the methods reach ~1e-15 (see bench/). */
#define RTOL_CLOSED 1e-11

static const char *annulus =
    "material: {modulus: 1.0, thickness: 1.0}\n"
    "crease:\n"
    "  s: [0, 1.5707963267948966]\n"
    "  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}\n"
    "  folded: {kappa: 2, tau: 0}\n"
    "tiles:\n"
    "  left:  {boundary: {circle: {center: [0, 0], radius: 0.5}}}\n"
    "  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}\n"
    "branch: A\n";

static void closed_form(double k, double tau, double r1, double r2, double Em, double h,
                        double *left, double *right)
{
  double K = k * k + tau * tau - 1, c = Em * h * h * h / 24 * 1.5707963267948966;
  *left = c * K / 2 * log((k * k - 1) / (r2 * r2 * K - tau * tau));
  *right = c * K / 2 * log((r1 * r1 * K - tau * tau) / (k * k - 1));
}

static int run(const char *kappa, const char *tau, double r1, double r2, const char *branch,
               const char *method, double Em, double h, cf_energy *e)
{
  char s[8][128];
  snprintf(s[0], sizeof s[0], "crease.folded.kappa=%s", kappa);
  snprintf(s[1], sizeof s[1], "crease.folded.tau=%s", tau);
  snprintf(s[2], sizeof s[2], "tiles.right.boundary.circle.radius=%.17g", r1);
  snprintf(s[3], sizeof s[3], "tiles.left.boundary.circle.radius=%.17g", r2);
  snprintf(s[4], sizeof s[4], "branch=%s", branch);
  snprintf(s[5], sizeof s[5], "quadrature={method: %s}", method);
  snprintf(s[6], sizeof s[6], "material.modulus=%.17g", Em);
  snprintf(s[7], sizeof s[7], "material.thickness=%.17g", h);
  const char *sets[8] = {s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]};
  cf_problem p;
  cf_diag d;
  cf_status st = cf_problem_parse(annulus, strlen(annulus), "annulus", sets, 8, &p, &d);
  if (st != CF_OK) {
    printf("parse: %s\n", d.msg);
    return -1;
  }
  cf_plan *plan;
  st = cf_plan_alloc(&p, &plan);
  if (st == CF_OK) {
    cf_plan_energy(plan, 0.0, e);
    cf_plan_free(plan);
  }
  cf_problem_clear(&p);
  return st == CF_OK ? 0 : -1;
}

int main(void)
{
  const double ks[] = {1.2, 1.5, 2.0, 3.0}, taus[] = {0.0, 0.3, -0.5, 1.0};
  const double radii[][2] = {{1.5, 0.5}, {2.0, 0.7}, {1.1, 0.2}};
  const char *branches[] = {"A", "B"};
  int cases = 0;
  for (size_t ik = 0; ik < 4; ik++)
    for (size_t it = 0; it < 4; it++)
      for (size_t ir = 0; ir < 3; ir++)
        for (int ib = 0; ib < 2; ib++)
          for (int im = 0; im < 3; im++) {
            double k = ks[ik], tau = taus[it], r1 = radii[ir][0], r2 = radii[ir][1];
            double K = k * k + tau * tau - 1;
            if (r2 * r2 * K <= tau * tau) continue; /* rulings cross: tested below */
            char kt[64], tt[64];
            /* "+ 0*s" keeps the value but makes the field depend on s: the panel path */
            snprintf(kt, sizeof kt, im == 0 ? "%.17g" : "%.17g + 0*s", k);
            snprintf(tt, sizeof tt, im == 0 ? "%.17g" : "%.17g + 0*s", tau);
            cf_energy e;
            double Em = 1.0 + ik, h = 0.5 + 0.25 * ir;
            if (run(kt, tt, r1, r2, branches[ib], im == 2 ? "adaptive" : "gauss", Em, h, &e) != 0) {
              check_true(0, "the annulus problem parses and plans");
              continue;
            }
            double L, R;
            closed_form(k, tau, r1, r2, Em, h, &L, &R);
            char what[200];
            snprintf(what, sizeof what, "annulus %s-branch left tile, kappa=%g tau=%g r2=%g, %s",
                     branches[ib], k, tau, r2, im == 0 ? "constant integrand" : im == 1 ? "gauss" : "adaptive");
            check_int(e.status, CF_OK, what);
            check_rel(e.tile[CF_LEFT].energy, L, RTOL_CLOSED, what);
            snprintf(what, sizeof what, "annulus %s-branch right tile, kappa=%g tau=%g r1=%g, %s",
                     branches[ib], k, tau, r1, im == 0 ? "constant integrand" : im == 1 ? "gauss" : "adaptive");
            check_rel(e.tile[CF_RIGHT].energy, R, RTOL_CLOSED, what);
            check_rel(e.total, L + R, RTOL_CLOSED, "the total is the sum of the tiles");
            check_true(e.abserr <= 1e-9 * e.total, "the error estimate is small for the annulus");
            cases++;
          }
  check_true(cases > 100, "more than 100 annulus cases were checked");

  /* the paper's number: kappa = 2, tau = 0, r1 = 3/2, r2 = 1/2: E_eff = (3/2) log 9 */
  cf_energy e;
  run("2", "0", 1.5, 0.5, "A", "gauss", 1, 1, &e);
  check_rel(e.total, 3.14159265358979323846 / 48 * 1.5 * log(9.0), RTOL_CLOSED,
            "total = (pi Em h^3/48) E_eff with E_eff = 1.5 log 9 (paper, Sec. 6.2)");

  /* rulings cross exactly when r2^2 K <= tau^2 (docs/THEORY.md section 4) */
  run("1.2", "1", 1.5, 0.5, "A", "gauss", 1, 1, &e);
  check_int(e.status, CF_ECROSS, "kappa=1.2, tau=1: rulings cross inside the left tile");
  check_int(e.fail_side, CF_LEFT, "the crossing is reported in the left tile");
  check_true(e.total == 0 && e.tile[0].energy == 0, "a failed state reports no energy");
  run("1.2 + 0*s", "1 + 0*s", 1.5, 0.5, "A", "gauss", 1, 1, &e);
  check_int(e.status, CF_ECROSS, "the panel path reports the same crossing");
  return check_summary();
}
