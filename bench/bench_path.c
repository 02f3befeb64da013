/* Folding-path optimisation: evaluations and time per algorithm.  One line per case:
 *   scene objective algorithm images modes nlopt_evals energy_evals seconds value verified
 * Cases: the annulus from the flat sheet to (kappa, tau) = (2, 0.8) with 32 images
 * (two parameters), and a crease whose kappa(s), tau(s) have 8 Legendre coefficients each
 * with 24 images.  Run: make bench (never a timed test). */
#include "curvefold.h"

#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <string.h>

static const char *annulus =
    "crease: {s: [0, 1.5707963267948966], reference: {kappa0: 1, start: [1, 0], heading_deg: 90},\n"
    "         folded: {kappa: 2, tau: 0.8}}\n"
    "tiles: {left: {boundary: {circle: {center: [0, 0], radius: 0.5}}},\n"
    "        right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}}\n";
static const char *wavy =
    "crease: {s: [0, 1.5], reference: {kappa0: \"0.6 + 0.2*s\", start: [0, 0], heading_deg: 0},\n"
    "         folded: {kappa: \"1.5 + 0.3*sin(2*s)\", tau: \"0.4*cos(s)\"}}\n"
    "tiles: {left: {boundary: {constant: {length: 0.3}}}, right: {boundary: {constant: {length: 0.25}}}}\n";

static void run_gap(const char *name, const char *text, cf_path_objective obj, const char *alg, int images, int modes,
                    double gap)
{
  cf_problem p;
  cf_diag d;
  if (cf_problem_parse(text, strlen(text), name, NULL, 0, &p, &d) != CF_OK) {
    fprintf(stderr, "%s: %s\n", name, d.msg);
    return;
  }
  cf_path_opts o;
  cf_path_opts_default(&o);
  o.objective = obj;
  o.algorithm = alg;
  o.images = images;
  o.modes_kappa = o.modes_tau = modes;
  o.maxtime = 120;
  o.tile_gap = gap;
  cf_path r;
  cf_status st = cf_path_optimize(&p, &o, &r, &d);
  if (st != CF_OK) fprintf(stderr, "%s %s: %s\n", name, alg, d.msg);
  printf("%-8s %-8s %-10s %3d %2d %6d %10ld %8.3f %.10g %s%s\n", name, obj == CF_PATH_BARRIER ? "barrier" : "integral",
         alg, images, modes, r.nlopt_evals, r.energy_evals + r.check_evals, r.seconds,
         obj == CF_PATH_BARRIER ? r.peak : r.integral, r.verified ? "verified" : "NOT-verified",
         gap >= 0 ? " (tile-distance constraint)" : "");
  cf_path_clear(&r);
  cf_problem_clear(&p);
}

static void run(const char *name, const char *text, cf_path_objective obj, const char *alg, int images, int modes)
{
  run_gap(name, text, obj, alg, images, modes, -1);
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  printf("# scene objective algorithm images modes nlopt_evals energy_evals seconds value verified\n");
  int only_gap = argc > 1 && strcmp(argv[1], "gap") == 0; /* bench_path gap: the constraint cases only */
  if (!only_gap) {
  const char *algs[] = {"LD_SLSQP", "LD_MMA", "LD_CCSAQ", "LN_COBYLA", "AUGLAG"};
  for (int k = 0; k < 5; k++) run("annulus", annulus, CF_PATH_INTEGRAL, algs[k], 32, 1);
  for (int k = 0; k < 2; k++) run("annulus", annulus, CF_PATH_BARRIER, algs[k], 32, 1);
  run("wavy", wavy, CF_PATH_INTEGRAL, "LD_SLSQP", 24, 8);
  run("wavy", wavy, CF_PATH_BARRIER, "LD_SLSQP", 24, 8);
  }
  /* the non-intersection constraint in the optimiser: the tiles keep 0.01 apart at every sample */
  run_gap("annulus", annulus, CF_PATH_INTEGRAL, "LD_SLSQP", 32, 1, 0.01);
  run_gap("wavy", wavy, CF_PATH_INTEGRAL, "LD_SLSQP", 24, 8, 0.01);
  run_gap("wavy", wavy, CF_PATH_BARRIER, "LD_SLSQP", 24, 8, 0.01);
  return 0;
}
