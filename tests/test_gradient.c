/* Exact energy gradients (src/gradient.c) against central differences of the engine's energies,
 * in the Legendre coefficients of kappa(s) and tau(s): constant creases (against the closed form's
 * derivative), varying creases, both branches, boundaries of every kind (circles, lines with
 * switch points, polylines, parametric curves), thickness profiles. */
#include "check.h"
#include "curvefold.h"

#include <stdlib.h>
#include <string.h>

#define NK 6
#define NT 5
/* central differences with step 1e-5: truncation ~1e-10 E''', rounding ~1e-16/1e-5 relative; the
 * gradient is checked to 1e-6 of its largest component */
#define FD_H 1e-5
#define GRAD_TOL 1e-6

static void scene(const char *name, const char *text, const char *const *sets, size_t nsets)
{
  cf_problem p;
  cf_diag d;
  if (cf_problem_parse(text, strlen(text), name, sets, nsets, &p, &d) != CF_OK) {
    printf("parse %s: %s\n", name, d.msg);
    check_true(0, "the scene parses");
    return;
  }
  /* the state as Legendre series (the folding paths' states) */
  double ck[NK], ct[NT], rk, rt;
  cf_field_project_legendre(p.crease.kappa, p.t, NK, p.crease.s1, p.crease.s2, ck, &rk);
  cf_field_project_legendre(p.crease.tau, p.t, NT, p.crease.s1, p.crease.s2, ct, &rt);
  /* a constant state stays one (the plan's exact constant-integrand path and its gradient) */
  for (int k = 1; k < NK; k++)
    if (fabs(ck[k]) < 1e-14) ck[k] = 0;
  for (int k = 1; k < NT; k++)
    if (fabs(ct[k]) < 1e-14) ct[k] = 0;
  cf_field *fk, *ft;
  cf_field_legendre(NK, ck, p.crease.s1, p.crease.s2, &fk);
  cf_field_legendre(NT, ct, p.crease.s1, p.crease.s2, &ft);
  cf_field_free(p.crease.kappa);
  cf_field_free(p.crease.tau);
  p.crease.kappa = fk;
  p.crease.tau = ft;
  cf_plan *pl;
  if (cf_plan_alloc(&p, &pl) != CF_OK) {
    check_true(0, "the scene plans");
    cf_problem_clear(&p);
    return;
  }
  double gk[NK], gt[NT];
  cf_energy e;
  cf_status st = cf_plan_energy_gradient(pl, p.t, NK, NT, gk, gt, &e);
  char what[256];
  snprintf(what, sizeof what, "%s: the gradient is computed", name);
  if (!check_true(st == CF_OK, what)) {
    printf("  status %d\n", st);
    cf_plan_free(pl);
    cf_problem_clear(&p);
    return;
  }
  double fd[NK + NT], g[NK + NT], gmax = 0, worst = 0;
  for (int i = 0; i < NK + NT; i++) {
    double *c = i < NK ? ck : ct;
    int k = i < NK ? i : i - NK;
    cf_field *f = i < NK ? fk : ft;
    double v[2], c0 = c[k];
    for (int sg = 0; sg < 2; sg++) {
      c[k] = c0 + (sg ? -FD_H : FD_H);
      cf_field_set_coefs(f, c);
      cf_energy ep;
      cf_plan_update(pl);
      v[sg] = cf_plan_energy(pl, p.t, &ep) == CF_OK ? ep.total : (double)NAN;
    }
    c[k] = c0;
    cf_field_set_coefs(f, c);
    cf_plan_update(pl);
    fd[i] = (v[0] - v[1]) / (2 * FD_H);
    g[i] = i < NK ? gk[k] : gt[k];
    gmax = fmax(gmax, fabs(g[i]));
  }
  for (int i = 0; i < NK + NT; i++) worst = fmax(worst, fabs(g[i] - fd[i]));
  snprintf(what, sizeof what, "%s: exact gradient = central differences (%d kappa + %d tau coefficients, %.1e of the largest)",
           name, NK, NT, GRAD_TOL);
  check_abs(worst / gmax, 0, GRAD_TOL, what);
  cf_plan_free(pl);
  cf_problem_clear(&p);
}

static const char *annulus =
    "crease: {s: [0, 1.5707963267948966], reference: {kappa0: 1, start: [1, 0], heading_deg: 90},\n"
    "         folded: {kappa: 2, tau: 0.5}}\n"
    "tiles: {left: {boundary: {circle: {center: [0, 0], radius: 0.5}}},\n"
    "        right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}}\n";
static const char *wavy =
    "crease: {s: [0, 1.5], reference: {kappa0: \"0.6 + 0.2*s\"},\n"
    "         folded: {kappa: \"1.5 + 0.3*sin(2*s)\", tau: \"0.4*cos(s)\"}}\n"
    "tiles: {left: {boundary: {constant: {length: 0.3}}, thickness: \"1 + 0.2*s\"},\n"
    "        right: {boundary: {constant: {length: 0.25}}}}\n";
static const char *switching =
    "crease: {s: [0, 1.5707963267948966], reference: {kappa0: 1, start: [1, 0], heading_deg: 90},\n"
    "         folded: {kappa: \"2 + 0.3*s\", tau: \"0.4 - 0.2*s\"}}\n"
    "tiles: {left: {boundary: [{circle: {center: [0, 0], radius: 0.5}}, {line: {point: [0.45, 0.4], direction: [1, -1]}}]},\n"
    "        right: {boundary: {polyline: {points: [[1.6, -0.5], [1.5, 1.0], [0.8, 1.5], [-0.5, 1.6]]}}}}\n";
static const char *curve =
    "crease: {s: [0, 1.5707963267948966], reference: {kappa0: 1, start: [1, 0], heading_deg: 90},\n"
    "         folded: {kappa: \"1.8 + 0.2*s\", tau: \"0.3\"}}\n"
    "tiles: {left: {boundary: {curve: {x: \"0.55*cos(u)\", y: \"0.5*sin(u)\", u: [-0.5, 2.2]}}},\n"
    "        right: {boundary: {circle: {center: [0.05, 0], radius: 1.45}}}}\n";

/* two sheets at one crease: the right tile's kappa0 is its own sheet's (issue #22) */
static const char *sheets =
    "crease: {s: [0, 1.5], reference: {kappa0: \"0.6 + 0.2*s\"},\n"
    "         folded: {kappa: \"1.5 + 0.3*sin(2*s)\", tau: \"0.4*cos(s)\"}}\n"
    "tiles: {left: {boundary: {constant: {length: 0.3}}},\n"
    "        right: {reference: {kappa0: \"-0.5 + 0.3*s\", heading: 0.2}, boundary: {line: {point: [0, -0.4], direction: [1, 0.1]}}}}\n";

static double closed(double k, double tau)
{
  double K = k * k + tau * tau - 1;
  return 3.14159265358979323846 / 48 * K / 2 * log((2.25 * K - tau * tau) / (0.25 * K - tau * tau));
}

int main(void)
{
  /* the annulus: dE/dc_0 is dE/dkappa of the closed form (T§4, Em = h = 1: c = pi/48) */
  {
    cf_problem p;
    cf_diag d;
    cf_problem_parse(annulus, strlen(annulus), "annulus", NULL, 0, &p, &d);
    cf_plan *pl;
    cf_plan_alloc(&p, &pl);
    double gk[3], gt[3];
    cf_energy e;
    check_true(cf_plan_energy_gradient(pl, 0, 3, 3, gk, gt, &e) == CF_OK, "annulus: the gradient is computed");
    double h = 1e-5;
    double dk = (closed(2 + h, 0.5) - closed(2 - h, 0.5)) / (2 * h), dt = (closed(2, 0.5 + h) - closed(2, 0.5 - h)) / (2 * h);
    check_rel(gk[0], dk, 1e-9, "annulus: dE/dkappa equals the closed form's derivative (1e-9: the difference quotient)");
    check_rel(gt[0], dt, 1e-9, "annulus: dE/dtau equals the closed form's derivative (1e-9)");
    cf_plan_free(pl);
    cf_problem_clear(&p);
  }
  scene("annulus (constant integrand: the exact path)", annulus, NULL, 0);
  const char *sb[] = {"branch=B"};
  scene("annulus, branch B", annulus, sb, 1);
  scene("wavy crease with a thickness profile", wavy, NULL, 0);
  scene("wavy crease, branch B", wavy, sb, 1);
  scene("circle + line and polyline boundaries (switch points)", switching, NULL, 0);
  scene("switch points, branch B", switching, sb, 1);
  const char *sab[] = {"branch=AB"}, *sba[] = {"branch=BA"};
  scene("two sheets, branch A", sheets, NULL, 0);
  scene("two sheets, branch AB", sheets, sab, 1);
  scene("two sheets, branch BA", sheets, sba, 1);
  scene("a parametric curve boundary (hit by central differences in the angle)", curve, NULL, 0);
  /* refused where the gradient is not defined by these formulas */
  {
    cf_problem p;
    cf_diag d;
    const char *sh[] = {"tiles.left.thickness={sheet: \"1 + x\"}"};
    cf_problem_parse(annulus, strlen(annulus), "annulus", sh, 1, &p, &d);
    cf_plan *pl;
    cf_plan_alloc(&p, &pl);
    double gk[1], gt[1];
    cf_energy e;
    check_true(cf_plan_energy_gradient(pl, 0, 1, 1, gk, gt, &e) == CF_EINVAL, "a sheet thickness field is refused (CF_EINVAL)");
    cf_plan_free(pl);
    cf_problem_clear(&p);
  }
  return check_summary();
}
