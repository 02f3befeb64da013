/* Scan throughput: points per second per core for the annulus (1000 x 1000) and a crease
 * given by expressions in s (200 x 200), on 1 and 2 threads.  One line per case:
 *   scene grid threads run_s collect_s points_per_s points_per_s_per_core
 * "run" computes every point and writes the chunk files; "collect" merges them into
 * scan.csv.  "grid" is cf_scan_grid: the same points into arrays in memory (what the Python
 * package calls; bench/bench_python.py times it from Python).  Run: make bench (never a timed test). */
#define _POSIX_C_SOURCE 200809L
#include "curvefold.h"

#include <gsl/gsl_errno.h>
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

static void run(const char *scene, const char *file, const char *k1, double a1, double b1, const char *k2,
                double a2, double b2, long n, int threads)
{
  cf_problem p;
  cf_diag d;
  if (cf_problem_load(file, NULL, 0, &p, &d) != CF_OK) {
    fprintf(stderr, "%s: %s\n", file, d.msg);
    return;
  }
  cf_axis ax[2];
  cf_param_resolve(&p, k1, &ax[0].param, &d);
  cf_param_resolve(&p, k2, &ax[1].param, &d);
  ax[0].a = a1, ax[0].b = b1, ax[0].n = n;
  ax[1].a = a2, ax[1].b = b2, ax[1].n = n;
  cf_scan_opts o;
  cf_scan_opts_default(&o);
  o.threads = threads;
  o.signature = scene;
  char dir[] = "/tmp/cf-bench-scan-XXXXXX";
  if (!mkdtemp(dir)) return;
  double t0 = now();
  cf_scan_run(&p, 2, ax, &o, dir, &d);
  double t1 = now();
  cf_scan r;
  cf_scan_collect(2, ax, &o, dir, &r, &d);
  double t2 = now();
  double pts = (double)n * (double)n;
  printf("%-8s %ldx%ld %d %8.3f %8.3f %12.4g %12.4g\n", scene, n, n, threads, t1 - t0, t2 - t1, pts / (t1 - t0),
         pts / (t1 - t0) / threads);
  cf_scan_clear(&r);
  cf_problem_clear(&p);
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) fprintf(stderr, "cannot remove %s\n", dir);
}

/* the in-memory scan of the same grid: compute only */
static void run_grid(const char *file, long n, int threads)
{
  cf_problem p;
  cf_diag d;
  if (cf_problem_load(file, NULL, 0, &p, &d) != CF_OK) return;
  cf_axis ax[2];
  cf_param_resolve(&p, "crease.folded.kappa", &ax[0].param, &d);
  cf_param_resolve(&p, "crease.folded.tau", &ax[1].param, &d);
  ax[0].a = 1, ax[0].b = 2, ax[0].n = n;
  ax[1].a = -1, ax[1].b = 1, ax[1].n = n;
  size_t N = (size_t)(n * n);
  double *E = malloc(3 * N * sizeof *E), *ae = malloc(N * sizeof *ae), *mg = malloc(3 * N * sizeof *mg),
         *fs = malloc(N * sizeof *fs);
  int *st = malloc(N * sizeof *st);
  if (E && ae && mg && fs && st) {
    double t0 = now();
    cf_scan_grid(&p, 2, ax, threads, E, ae, mg, fs, st);
    double t1 = now();
    printf("%-8s %ldx%ld %d %8.3f %8s %12.4g %12.4g   (cf_scan_grid, in memory)\n", "annulus", n, n, threads, t1 - t0,
           "-", (double)N / (t1 - t0), (double)N / (t1 - t0) / threads);
  }
  free(E), free(ae), free(mg), free(fs), free(st);
  cf_problem_clear(&p);
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const char *dir = argc > 1 ? argv[1] : "problems";
  char annulus[512], wavy[512];
  snprintf(annulus, sizeof annulus, "%s/annulus.yaml", dir);
  snprintf(wavy, sizeof wavy, "%s/wavy.yaml", dir);
  printf("# scene grid threads run_s collect_s points_per_s points_per_s_per_core\n");
  for (int th = 1; th <= 2; th++)
    run("annulus", annulus, "crease.folded.kappa", 1, 2, "crease.folded.tau", -1, 1, 1000, th);
  for (int th = 1; th <= 2; th++) run_grid(annulus, 1000, th);
  for (int th = 1; th <= 2; th++)
    run("wavy", wavy, "crease.folded.tau", -0.5, 0.5, "t", 0.5, 1, 200, th);
  return 0;
}
