/* The obstacle suite (tests/obstacles.h), every case and both objectives, with default flags:
 * the optimiser's value against the reference on an 801 x 801 grid of the case's box (its error
 * estimate: the difference to the 401 x 401 grid), whether the path is verified, and the median
 * wall time of 3 runs of cf_path_optimize.  One line per case:
 *   case objective value reference ref_error rel_diff verified median_seconds first_guess
 * Then the structure case (the curved Miura vertex, against its own grid reference).
 * Run: make bench (never a timed test); arguments: [REFERENCE_GRID [PROBLEMS_DIR]]. */
#include "obstacles.h"

#include <gsl/gsl_errno.h>
#include <stdlib.h>

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  setvbuf(stdout, NULL, _IOLBF, 0); /* a line per case as it ends */
  int refn = argc > 1 ? atoi(argv[1]) : 801;
  printf("# case objective value reference ref_error rel_diff verified median_seconds first_guess\n");
  for (size_t k = 0; k < N_OBSTACLE_CASES; k++) {
    const obstacle_case *c = &obstacle_cases[k];
    for (int ob = 0; ob < 2; ob++) {
      cf_path_objective obj = ob ? CF_PATH_INTEGRAL : CF_PATH_BARRIER;
      cf_problem p;
      if (obstacle_problem(c, &p)) return 1;
      cf_path_opts o;
      obstacle_opts(c, obj, &o);
      double t[3], value = NAN;
      int verified = 0;
      const char *initial = "";
      for (int run = 0; run < 3; run++) {
        cf_path r;
        cf_diag d;
        double t0 = cf_now_s();
        cf_status st = cf_path_optimize(&p, &o, &r, &d);
        t[run] = cf_now_s() - t0;
        if (st != CF_OK) fprintf(stderr, "%s: %s\n", c->name, d.msg);
        value = obj == CF_PATH_BARRIER ? r.objective_value : r.integral;
        verified = st == CF_OK && r.verified;
        initial = r.initial ? r.initial : "";
        cf_path_clear(&r);
      }
      qsort(t, 3, sizeof t[0], cmp);
      double ref = NAN, err = NAN;
      obstacle_reference(c, obj, refn, &ref, &err);
      printf("%-10s %-8s %.10g %.10g %.2g %+.3f%% %s %.2f %s%s\n", c->name, ob ? "integral" : "barrier", value, ref, err,
             100 * (value - ref) / ref, verified ? "verified" : "NOT-verified", t[1], initial,
             c->modes_kappa + c->modes_tau > 2 ? " (reference: the two-parameter restriction, an upper bound)" : "");
      fflush(stdout);
      cf_problem_clear(&p);
    }
  }
  for (int ob = 0; ob < 2; ob++) {
    double t[3] = {0}, value = NAN, ref = NAN, err = NAN;
    int verified = 0;
    for (int run = 0; run < 3; run++) {
      cf_path r;
      memset(&r, 0, sizeof r);
      int ok = obstacle_structure(argc > 2 ? argv[2] : "problems", ob ? CF_PATH_INTEGRAL : CF_PATH_BARRIER, &r, &t[run]) == 0;
      value = r.value, ref = r.reference, err = r.reference_err, verified = ok && r.verified;
      cf_path_clear(&r);
    }
    qsort(t, 3, sizeof t[0], cmp);
    printf("%-12s %-8s %.10g %.10g %.2g %+.3f%% %s %.2f grid search (the structure path module)\n", "miura-vertex",
           ob ? "integral" : "barrier", value, ref, err, 100 * (value - ref) / ref, verified ? "verified" : "NOT-verified",
           t[1]);
  }
  return 0;
}
