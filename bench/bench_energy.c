/* Energy evaluations per second and relative error, per scene and quadrature method.
 * One machine-readable line per case:
 *   problem method evals seconds us_per_eval value rel_err
 * The reference value is the closed form (annulus) or the same scene at nodes = 32 and
 * rtol = 1e-14 (the others).  Run: make bench (never a timed test). */
#define _POSIX_C_SOURCE 200809L
#include "curvefold.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *annulus =
    "crease:\n"
    "  s: [0, 1.5707963267948966]\n"
    "  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}\n"
    "  folded: {kappa: \"1 + t\", tau: \"0.3*t\"}\n"
    "tiles:\n"
    "  left:  {boundary: {circle: {center: [0, 0], radius: 0.5}}}\n"
    "  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}\n";

static const char *wavy =
    "crease:\n"
    "  s: [0, 1.5]\n"
    "  reference: {kappa0: \"0.6 + 0.2*s\", start: [0, 0], heading_deg: 0}\n"
    "  folded: {kappa: \"1.5 + 0.3*sin(2*s) + 0.2*t\", tau: \"0.4*cos(s)*t\"}\n"
    "tiles:\n"
    "  left:  {boundary: {constant: {length: 0.3}}}\n"
    "  right: {boundary: {line: {point: [0, -0.5], direction: [1, 0.3]}}}\n";

static double run(const char *name, const char *method, const char *text, const char *const *sets,
                  size_t n, double t, double ref, double min_seconds)
{
  cf_problem p;
  cf_diag d;
  if (cf_problem_parse(text, strlen(text), name, sets, n, &p, &d) != CF_OK) {
    fprintf(stderr, "%s: %s\n", name, d.msg);
    return NAN;
  }
  cf_plan *plan;
  if (cf_plan_alloc(&p, &plan) != CF_OK) return NAN;
  cf_energy e;
  long evals = 0;
  double t0 = now(), el;
  do {
    for (int i = 0; i < 100; i++) cf_plan_energy(plan, t, &e);
    evals += 100;
    el = now() - t0;
  } while (el < min_seconds);
  if (e.status != CF_OK) fprintf(stderr, "%s %s: %s\n", name, method, cf_strerror(e.status));
  if (method)
    printf("%-10s %-28s %9ld %8.3f %10.3f %.17g %.3g\n", name, method, evals, el, 1e6 * el / (double)evals,
           e.total, isnan(ref) ? 0.0 : fabs(e.total - ref) / fabs(ref));
  cf_plan_free(plan);
  cf_problem_clear(&p);
  return e.total;
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  double secs = argc > 1 ? atof(argv[1]) : 0.3;
  printf("# problem  method  evals seconds us_per_eval value rel_err\n");
  /* annulus at t = 1: kappa = 2, tau = 0.3, closed form docs/THEORY.md section 4 */
  double k = 2, tau = 0.3, K = k * k + tau * tau - 1;
  double ref = 3.14159265358979323846 / 48 * K / 2 * log((2.25 * K - tau * tau) / (0.25 * K - tau * tau));
  run("annulus", "auto (constant integrand)", annulus, NULL, 0, 1.0, ref, secs);
  const char *g[] = {"crease.folded.kappa=1 + t + 0*s", "crease.folded.tau=0.3*t + 0*s"};
  char nodes[64];
  for (int nn = 4; nn <= 20; nn += 4) {
    const char *sets[4] = {g[0], g[1], "quadrature.rtol=1", nodes};
    snprintf(nodes, sizeof nodes, "quadrature.nodes=%d", nn);
    char m[64];
    snprintf(m, sizeof m, "gauss n=%d (1 panel)", nn);
    run("annulus", m, annulus, sets, 4, 1.0, ref, secs);
  }
  const double tols[] = {1e-6, 1e-10, 1e-13};
  for (int i = 0; i < 3; i++) {
    char rt[64], m[64];
    snprintf(rt, sizeof rt, "quadrature.rtol=%g", tols[i]);
    const char *sets[4] = {g[0], g[1], "quadrature.method=adaptive", rt};
    snprintf(m, sizeof m, "gsl qag rtol=%g", tols[i]);
    run("annulus", m, annulus, sets, 4, 1.0, ref, secs);
  }
  /* a smooth crease given by expressions in s */
  const char *tight[] = {"quadrature.nodes=32", "quadrature.rtol=1e-14"};
  double wref = run("wavy", NULL, wavy, tight, 2, 1.0, NAN, 0);
  run("wavy", "auto (gauss panels)", wavy, NULL, 0, 1.0, wref, secs);
  for (int nn = 8; nn <= 24; nn += 8) {
    snprintf(nodes, sizeof nodes, "quadrature.nodes=%d", nn);
    const char *sets[2] = {nodes, "quadrature.rtol=1e-10"};
    char m[64];
    snprintf(m, sizeof m, "gauss n=%d rtol=1e-10", nn);
    run("wavy", m, wavy, sets, 2, 1.0, wref, secs);
  }
  for (int i = 0; i < 3; i++) {
    char rt[64], m[64];
    snprintf(rt, sizeof rt, "quadrature.rtol=%g", tols[i]);
    const char *sets[2] = {"quadrature.method=adaptive", rt};
    snprintf(m, sizeof m, "gsl qag rtol=%g", tols[i]);
    run("wavy", m, wavy, sets, 2, 1.0, wref, secs);
  }
  /* a tabulated crease: the wavy crease's kappa sampled at 41 points (cubic spline) */
  char tab[4096] = "crease.folded.kappa={table: {s: [";
  for (int i = 0; i <= 40; i++) {
    char b[40];
    snprintf(b, sizeof b, "%s%.6f", i ? ", " : "", 1.5 * i / 40);
    strcat(tab, b);
  }
  strcat(tab, "], values: [");
  for (int i = 0; i <= 40; i++) {
    char b[40];
    double s = 1.5 * i / 40;
    snprintf(b, sizeof b, "%s%.15f", i ? ", " : "", 1.7 + 0.3 * sin(2 * s));
    strcat(tab, b);
  }
  strcat(tab, "]}}");
  const char *tset[3] = {tab, tight[0], tight[1]};
  double tref = run("table", NULL, wavy, tset, 3, 1.0, NAN, 0);
  const char *tdef[1] = {tab};
  run("table", "auto (gauss panels)", wavy, tdef, 1, 1.0, tref, secs);
  const char *tad[3] = {tab, "quadrature.method=adaptive", "quadrature.rtol=1e-10"};
  run("table", "gsl qag rtol=1e-10", wavy, tad, 3, 1.0, tref, secs);
  return 0;
}
