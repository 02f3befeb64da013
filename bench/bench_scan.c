/* Scan throughput, what a scan costs beyond its energies.  Run: make bench (never a timed test).
 *
 * 1. The annulus, 1000 x 1000 over (kappa, tau), on 1 and 2 threads: the phases of one process's
 *    `curvefold scan` with its default outputs, in the CLI's order (the points into binary chunks,
 *    each chunk's points streamed into memory and into scan.nc as it is done; the maps started;
 *    scan.nc finished (its fsync) while they are drawn; scan.json; the maps finished; the chunks
 *    removed), against the same grid's energies computed into memory (cf_scan_grid, what the
 *    Python package calls) in the same run; then the whole CLI (`curvefold scan`, a process of its
 *    own: start, problem, points, files) when its path is given.  One line per thread count:
 *      annulus 1000x1000 THREADS grid_s run_s nc_end_s pictures_wait_s total_s total/grid csv_s cli_s cli/grid
 *    (csv_s: scan.csv written from the same arrays, --csv, not part of the default outputs)
 * 2. problems/wavy.yaml (an expression crease with a piecewise boundary), 200 x 200 over the folded
 *    crease's tau and t: the scan (cf_scan_run, chunks included) against the sum of its energy
 *    evaluations alone (each point's plan prepared untimed, then cf_plan_energy timed):
 *      wavy 200x200 THREADS scan_us_per_point energy_us_per_point ratio
 * Medians of 3 repetitions (the CLI's of 5).  Usage: bench_scan PROBLEMS_DIR [CURVEFOLD_CLI]
 * Measured (docs/SPEED.md, session 14; 2-core x86_64 VM, Debian 12, gcc 12, RelWithDebInfo, idle):
 * 2 threads grid 0.248 s, run 0.318, nc_end 0.037, pictures_wait 0.004, total 0.364 (1.47x), the
 * CLI 0.406 (1.64x); 1 thread 0.489 / 0.586 / 0.025 / 0.005 / 0.620 (1.27x), the CLI 0.674 (1.38x). */
#define _POSIX_C_SOURCE 200809L
#include "curvefold.h"

#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <sys/wait.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

#define REPS 3
static double median(double *v)
{
  qsort(v, REPS, sizeof *v, cmp);
  return v[REPS / 2];
}

static void rmrf(const char *dir)
{
  char cmd[256];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) fprintf(stderr, "cannot remove %s\n", dir);
}

static int axes2(cf_problem *p, cf_axis *ax, const char *k1, double a1, double b1, const char *k2, double a2, double b2,
                 long n)
{
  cf_diag d;
  if (cf_param_resolve(p, k1, &ax[0].param, &d) != CF_OK || cf_param_resolve(p, k2, &ax[1].param, &d) != CF_OK) {
    fprintf(stderr, "bench_scan: %s\n", d.msg);
    return 0;
  }
  ax[0].a = a1, ax[0].b = b1, ax[0].n = n;
  ax[1].a = a2, ax[1].b = b2, ax[1].n = n;
  return 1;
}

/* the CLI's sink: each chunk into scan.nc (the points computed into r: o.into) */
typedef struct {
  cf_scan *r;
  cf_scan_nc *nc;
  const char *file, *path;
  double t;
} sink;
static int sink_begin(void *data)
{
  sink *k = data;
  return cf_scan_nc_begin(k->r, k->file, NULL, NULL, 0, k->t, k->path, &k->nc, NULL, 0) != CF_OK;
}
static int sink_put(void *data, long first, long count, const int *status, const double *E, const double *abserr,
                    const double *margin, const double *fail_s)
{
  sink *k = data; /* (the points are in k->r already: o.into) */
  return cf_scan_nc_put(k->nc, first, count, status, E, abserr, margin, fail_s) != CF_OK;
}

#define CLI_REPS 5
static void annulus(const char *file, int threads, const char *cli)
{
  cf_problem p;
  cf_diag d;
  if (cf_problem_load(file, NULL, 0, &p, &d) != CF_OK) {
    fprintf(stderr, "%s: %s\n", file, d.msg);
    return;
  }
  cf_axis ax[2];
  long n = 1000;
  if (!axes2(&p, ax, "crease.folded.kappa", 1, 2, "crease.folded.tau", -1, 1, n)) return;
  size_t N = (size_t)(n * n);
  double *E = malloc(3 * N * sizeof *E), *ae = malloc(N * sizeof *ae), *mg = malloc(3 * N * sizeof *mg),
         *fs = malloc(N * sizeof *fs);
  int *stt = malloc(N * sizeof *stt);
  double tg[REPS], tr[REPS], tn[REPS], tp[REPS], tt[REPS], tc[REPS], tcli[CLI_REPS];
  for (int rep = 0; rep < REPS && E && ae && mg && fs && stt; rep++) {
    double t0 = now();
    cf_scan_grid(&p, 2, ax, threads, E, ae, mg, fs, stt);
    tg[rep] = now() - t0;
    cf_scan_opts o;
    cf_scan_opts_default(&o);
    o.threads = threads;
    o.signature = "bench annulus";
    char dir[] = "/tmp/cf-bench-scan-XXXXXX", path[256], ncpath[256];
    if (!mkdtemp(dir)) return;
    snprintf(ncpath, sizeof ncpath, "%s/scan.nc", dir);
    double a = now();
    cf_scan r;
    sink k = {&r, NULL, file, ncpath, p.t};
    if (cf_scan_alloc(2, ax, &r) != CF_OK) return;
    o.sink_begin = sink_begin, o.sink_put = sink_put, o.sink_data = &k, o.into = &r;
    if (cf_scan_run(&p, 2, ax, &o, dir, &d) != CF_OK) fprintf(stderr, "bench_scan: %s\n", d.msg);
    double b = now();
    cf_plot_job *job = NULL;
    cf_plot_scan_start(&r, dir, "bench", threads, &job);
    double c2 = now();
    cf_scan_nc_end(k.nc, 1, NULL, 0);
    snprintf(path, sizeof path, "%s/scan.json", dir);
    cf_write_scan_json(&r, file, NULL, 0, p.t, 0, 1, path);
    double e = now();
    if (cf_plot_scan_finish(job) != CF_OK) fprintf(stderr, "bench_scan: no pictures\n");
    double f = now();
    cf_scan_remove_chunks(2, ax, &o, dir);
    double g = now();
    snprintf(path, sizeof path, "%s/scan.csv", dir);
    cf_write_scan_csv(&r, path, threads);
    tc[rep] = now() - g;
    tr[rep] = b - a, tn[rep] = e - c2, tp[rep] = f - e, tt[rep] = g - a;
    cf_scan_clear(&r);
    rmrf(dir);
  }
  /* the CLI as a user runs it: its own process, its default outputs */
  double mcli = 0;
  for (int rep = 0; cli && rep < CLI_REPS; rep++) {
    char dir[] = "/tmp/cf-bench-scan-XXXXXX", cmd[1024];
    if (!mkdtemp(dir)) return;
    snprintf(cmd, sizeof cmd, "%s scan %s --x crease.folded.kappa=1:2:1000 --y crease.folded.tau=-1:1:1000 --threads %d --quiet --out %s > /dev/null",
             cli, file, threads, dir);
    double a = now();
    int rc = system(cmd);
    tcli[rep] = now() - a;
    if (rc != 0) fprintf(stderr, "bench_scan: %s failed\n", cmd);
    rmrf(dir);
  }
  if (cli) {
    qsort(tcli, CLI_REPS, sizeof *tcli, cmp);
    mcli = tcli[CLI_REPS / 2];
  }
  double mg_ = median(tg), mt = median(tt);
  printf("annulus  1000x1000 %d %8.3f %8.3f %8.3f %8.3f %8.3f %8.2f %8.3f %8.3f %8.2f\n", threads, mg_, median(tr), median(tn),
         median(tp), mt, mt / mg_, median(tc), mcli, mcli / mg_);
  free(E), free(ae), free(mg), free(fs), free(stt);
  cf_problem_clear(&p);
}

static void wavy(const char *file, int threads)
{
  cf_problem p;
  cf_diag d;
  if (cf_problem_load(file, NULL, 0, &p, &d) != CF_OK) {
    fprintf(stderr, "%s: %s\n", file, d.msg);
    return;
  }
  cf_axis ax[2];
  long n = 200;
  if (!axes2(&p, ax, "crease.folded.tau", -0.5, 0.5, "t", 0.5, 1, n)) return;
  double ts[REPS], te[REPS];
  long N = n * n;
  for (int rep = 0; rep < REPS; rep++) {
    cf_scan_opts o;
    cf_scan_opts_default(&o);
    o.threads = threads;
    o.signature = "bench wavy";
    char dir[] = "/tmp/cf-bench-scan-XXXXXX";
    if (!mkdtemp(dir)) return;
    double a = now();
    cf_scan_run(&p, 2, ax, &o, dir, &d);
    ts[rep] = now() - a;
    rmrf(dir);
    /* the energies alone: one thread's, so divided by the threads for the same measure */
    cf_problem q;
    cf_plan *pl = NULL;
    if (cf_problem_clone(&p, &q) != CF_OK || cf_plan_alloc(&q, &pl) != CF_OK) return;
    double sum = 0;
    for (long i = 0; i < N; i++) {
      cf_param_set(&q, &ax[0].param, cf_axis_value(&ax[0], i % n));
      cf_param_set(&q, &ax[1].param, cf_axis_value(&ax[1], i / n));
      if (cf_plan_update(pl) != CF_OK) continue;
      cf_energy e;
      double t0 = now();
      cf_plan_energy(pl, q.t, &e);
      sum += now() - t0;
    }
    te[rep] = sum / threads;
    cf_plan_free(pl);
    cf_problem_clear(&q);
  }
  double s = median(ts), e = median(te);
  printf("wavy     200x200   %d %10.2f %10.2f %8.2f\n", threads, 1e6 * s / (double)N * threads, 1e6 * e / (double)N * threads,
         s / e);
  cf_problem_clear(&p);
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const char *dir = argc > 1 ? argv[1] : "problems";
  char a[512], w[512];
  snprintf(a, sizeof a, "%s/annulus.yaml", dir);
  snprintf(w, sizeof w, "%s/wavy.yaml", dir);
  const char *cli = argc > 2 ? argv[2] : NULL;
  printf("# scene grid threads grid_s run_s nc_end_s pictures_wait_s total_s total/grid csv_s cli_s cli/grid (median of %d)\n",
         REPS);
  for (int th = 1; th <= 2; th++) annulus(a, th, cli);
  printf("# scene grid threads scan_us_per_point_core energy_us_per_point_core scan/energy (median of %d)\n", REPS);
  for (int th = 1; th <= 2; th++) wavy(w, th);
  return 0;
}
