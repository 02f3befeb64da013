/* Thickness design: time per model, goal and algorithm.  One line per case:
 *   scene model coefs goal algorithm states nodes evals seconds(record optimise total) goal_before goal_after verified
 * Cases: per-tile design of a two-tile crease, and Bernstein profiles h(s) with 4, 8 and 16
 * coefficients per tile, and the sheet model, on problems/two-branches.yaml (branch B preferred
 * along 16 states of the path); per-tile stiffness targets on the annulus.  Each case is run
 * `reps` times and the median total reported.  Run: make bench (never a timed test). */
#include "curvefold.h"

#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *branchy =
    "crease: {s: [0, 1.5707963267948966], reference: {kappa0: 1, start: [1, 0], heading_deg: 90},\n"
    "         folded: {kappa: \"1 + t*(1 + 0.6*s)\", tau: \"0.6*t\"}}\n"
    "tiles: {left: {boundary: {circle: {center: [0, 0], radius: 0.6}}},\n"
    "        right: {boundary: {circle: {center: [0, 0], radius: 1.4}}}}\nt: 1\n";
static const char *annulus =
    "crease: {s: [0, 1.5707963267948966], reference: {kappa0: 1, start: [1, 0], heading_deg: 90},\n"
    "         folded: {kappa: \"1 + t\", tau: 0}}\n"
    "tiles: {left: {boundary: {circle: {center: [0, 0], radius: 0.5}}},\n"
    "        right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}}\nt: 1\n";

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void run(const char *name, const char *text, const cf_design_opts *o)
{
  cf_problem p;
  cf_diag d;
  if (cf_problem_parse(text, strlen(text), name, NULL, 0, &p, &d) != CF_OK) {
    fprintf(stderr, "%s: %s\n", name, d.msg);
    return;
  }
  enum { REPS = 5 };
  double tt[REPS];
  cf_design r;
  memset(&r, 0, sizeof r);
  cf_status st = CF_OK;
  for (int i = 0; i < REPS; i++) {
    cf_design_clear(&r);
    st = cf_design_run(&p, o, &r, &d);
    tt[i] = r.seconds;
  }
  qsort(tt, REPS, sizeof *tt, cmp);
  const char *goal = o->goal == CF_GOAL_BRANCH ? "branch" : o->goal == CF_GOAL_STIFFNESS ? "stiffness" : "profile";
  printf("%-10s %-8s %2d %-9s %-9s %3d %6ld %5d %9.4f %9.4f %9.4f %12.6g %12.6g %s%s\n", name, r.model_name ? r.model_name : "-",
         r.nb, goal, o->algorithm, r.nstates, r.nodes, r.nlopt_evals, r.seconds_record, r.seconds_optimize, tt[REPS / 2],
         r.goal_before, r.goal_after, r.verified ? "true" : "false", st == CF_OK ? "" : " (status)");
  cf_design_clear(&r);
  cf_problem_clear(&p);
}

int main(void)
{
  gsl_set_error_handler_off();
  printf("%-10s %-8s %2s %-9s %-9s %3s %6s %5s %9s %9s %9s %12s %12s %s\n", "scene", "model", "nb", "goal", "algorithm",
         "st", "nodes", "evals", "record_s", "optim_s", "median_s", "goal_before", "goal_after", "verified");
  const char *algs[3] = {"LD_SLSQP", "LD_MMA", "LD_CCSAQ"};
  cf_design_opts o;
  for (int a = 0; a < 3; a++) {
    cf_design_opts_default(&o);
    o.target = CF_BRANCH_B;
    o.algorithm = algs[a];
    run("branches", branchy, &o);
  }
  const int nbs[3] = {4, 8, 16};
  for (int k = 0; k < 3; k++)
    for (int a = 0; a < 3; a++) {
      cf_design_opts_default(&o);
      o.model = CF_HMODEL_PROFILE;
      o.coefs = nbs[k];
      o.target = CF_BRANCH_B;
      o.algorithm = algs[a];
      run("branches", branchy, &o);
    }
  cf_design_opts_default(&o);
  o.model = CF_HMODEL_SHEET;
  o.coefs = 2;
  o.target = CF_BRANCH_B;
  run("branches", branchy, &o);
  cf_design_opts_default(&o);
  o.goal = CF_GOAL_STIFFNESS;
  o.ntargets = 2;
  o.targets[0] = (cf_design_target){0, 0, 1.0, 0.5};
  o.targets[1] = (cf_design_target){0, 1, 1.0, 0.1};
  run("annulus", annulus, &o);
  return 0;
}
