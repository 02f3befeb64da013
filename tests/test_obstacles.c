/* The obstacle suite (tests/obstacles.h): every fast case, both objectives, default flags.
 * Checked for each:
 *  - the path is verified, and feasible when re-checked on 10x denser samples (320 per segment);
 *  - the reported integral equals the one of the denser re-check to 1e-6 (relative): the re-check's
 *    Simpson rule is converged;
 *  - barrier: the objective is never below the path's own peak, nor below the end state's energy,
 *    and the denser re-check finds no higher peak (to 1e-6 relative);
 *  - the value is within 0.5 % of the reference plus the reference's own error estimate (a
 *    three-parameter case: at most its two-parameter reference, an upper bound, plus 0.5 %).
 * `test_obstacles all [PROBLEMS_DIR [CASE]]` runs every case (slow), with the structure case (the
 * curved Miura vertex over a crease's direction and the sheet's width, against its grid
 * reference), or the one named CASE. */
#include "check.h"
#include "obstacles.h"

#include <gsl/gsl_errno.h>
#include <stdlib.h>

static void run_case(const obstacle_case *c, cf_path_objective obj, int refn)
{
  const char *on = obj == CF_PATH_BARRIER ? "barrier" : "integral";
  char what[1024];
  cf_problem p;
  if (obstacle_problem(c, &p)) {
    check_true(0, "the case's problem parses");
    return;
  }
  cf_path_opts o;
  obstacle_opts(c, obj, &o);
  cf_path r;
  cf_diag d;
  double t0 = cf_now_s();
  cf_status st = cf_path_optimize(&p, &o, &r, &d);
  double secs = cf_now_s() - t0;
  snprintf(what, sizeof what, "%s %s: the optimiser returns a path (%s)", c->name, on, st == CF_OK ? "" : d.msg);
  check_true(st == CF_OK, what);
  if (st != CF_OK) {
    cf_path_clear(&r);
    cf_problem_clear(&p);
    return;
  }
  snprintf(what, sizeof what, "%s %s: the path is verified (first failure at u=%g, status %d)", c->name, on, r.fail_u,
           r.fail_status);
  check_true(r.verified, what);
  /* the denser re-check on a copy of the path */
  cf_path dense;
  memset(&dense, 0, sizeof dense);
  dense.modes_kappa = r.modes_kappa, dense.modes_tau = r.modes_tau, dense.D = r.D, dense.images = r.images;
  dense.npts = r.npts, dense.start_flat = r.start_flat;
  dense.pts = malloc((size_t)r.npts * (size_t)r.D * sizeof *dense.pts);
  memcpy(dense.pts, r.pts, (size_t)r.npts * (size_t)r.D * sizeof *dense.pts);
  cf_path_opts od = o;
  od.recheck = 320;
  st = cf_path_check(&p, &dense, &od);
  snprintf(what, sizeof what, "%s %s: feasible when re-checked on 320 samples per segment (failure at u=%g, status %d)",
           c->name, on, dense.fail_u, dense.fail_status);
  check_true(st == CF_OK && dense.verified, what);
  snprintf(what, sizeof what, "%s %s: the reported integral equals the 10x denser re-check's (1e-6)", c->name, on);
  check_rel(r.integral, dense.integral, 1e-6, what);
  if (obj == CF_PATH_BARRIER) {
    snprintf(what, sizeof what, "%s %s: the objective is at least the path's own peak", c->name, on);
    check_true(r.objective_value >= r.peak, what);
    snprintf(what, sizeof what, "%s %s: the denser re-check finds no higher peak (1e-6)", c->name, on);
    check_true(dense.peak <= r.objective_value * (1 + 1e-6), what);
    cf_energy e;
    cf_plan *plan;
    memset(&e, 0, sizeof e);
    if (cf_plan_alloc(&p, &plan) == CF_OK) {
      cf_plan_energy(plan, 1.0, &e);
      cf_plan_free(plan);
    }
    snprintf(what, sizeof what, "%s %s: the objective is at least the end state's energy", c->name, on);
    check_true(r.objective_value >= e.total * (1 - 1e-9), what);
  }
  double ref = 0, err = 0, value = obj == CF_PATH_BARRIER ? r.objective_value : r.integral;
  if (obstacle_reference(c, obj, refn, &ref, &err) == 0) {
    double rel = (value - ref) / ref;
    int three = c->modes_kappa + c->modes_tau > 2;
    if (c->ref_max > 0 && refn > c->ref_max) refn = c->ref_max;
    snprintf(what, sizeof what, "%s %s: within 0.5%% of the reference %.6g (grid %d, its error %.2g)%s", c->name, on,
             ref, refn, err, three ? ", at most the two-parameter reference" : "");
    if (three)
      check_true(value <= ref * 1.005 + err, what);
    else
      check_true(fabs(value - ref) <= 0.005 * ref + err, what);
    printf("%-10s %-8s value %.10g  reference %.10g (error %.2g, grid %d)  %+.3f%%  %s  %.2f s  (%s)\n", c->name, on,
           value, ref, err, refn, 100 * rel, r.verified ? "verified" : "NOT verified", secs, r.initial);
  } else {
    check_true(0, "the reference is computed");
  }
  cf_path_clear(&dense);
  cf_path_clear(&r);
  cf_problem_clear(&p);
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  setvbuf(stdout, NULL, _IOLBF, 0); /* a line per case as it ends */
  int all = argc > 1 && strcmp(argv[1], "all") == 0, refn = 401;
  size_t ncases = N_OBSTACLE_CASES;
#ifdef CF_OBSTACLES_QUICK
  ncases = 1, refn = 201; /* the sanitizer build: the instrumented code, not the suite */
#endif
  for (size_t k = 0; k < ncases; k++) {
    if (!all && !obstacle_cases[k].fast) continue;
    if (argc > 3 && strcmp(argv[3], obstacle_cases[k].name) != 0) continue; /* all PROBLEMS NAME: one case */
    run_case(&obstacle_cases[k], CF_PATH_BARRIER, refn);
    run_case(&obstacle_cases[k], CF_PATH_INTEGRAL, refn);
  }
  /* the structure case (slow: with `all`) */
  for (int ob = 0; all && argc <= 3 && ob < 2; ob++) {
    cf_path r;
    double secs = 0;
    memset(&r, 0, sizeof r);
    const char *on = ob ? "integral" : "barrier";
    char what[512];
    int ok = obstacle_structure(argc > 2 ? argv[2] : "problems", ob ? CF_PATH_INTEGRAL : CF_PATH_BARRIER, &r, &secs) == 0;
    snprintf(what, sizeof what, "miura-vertex %s: a verified path", on);
    check_true(ok && r.verified, what);
    snprintf(what, sizeof what, "miura-vertex %s: the grid has an infeasible region (%d of %d states valid)", on,
             r.feasible, r.nx * r.ny);
    check_true(ok && r.feasible < r.nx * r.ny, what);
    snprintf(what, sizeof what, "miura-vertex %s: within 0.5%% of the grid's reference %.6g (its error %.2g)", on,
             r.reference, r.reference_err);
    check_true(ok && fabs(r.value - r.reference) <= 0.005 * r.reference + r.reference_err, what);
    printf("%-12s %-8s value %.10g  reference %.10g (error %.2g)  %+.3f%%  %s  %.2f s\n", "miura-vertex", on, r.value,
           r.reference, r.reference_err, 100 * (r.value - r.reference) / r.reference, r.verified ? "verified" : "NOT verified",
           secs);
    cf_path_clear(&r);
  }
  return check_summary();
}
