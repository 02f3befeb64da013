/* Scans: the annulus grid against the closed form (docs/THEORY.md section 4), the same bits for 1
 * and 2 threads and for 2 processes splitting the chunks, resuming after lost chunks, and
 * axes over boundary keys. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "curvefold.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define RTOL_CLOSED 1e-11

static const char *annulus =
    "crease:\n"
    "  s: [0, 1.5707963267948966]\n"
    "  reference: {kappa0: 1, start: [1, 0], heading_deg: 90}\n"
    "  folded: {kappa: \"1 + t\", tau: 0}\n"
    "tiles:\n"
    "  left:  {boundary: {circle: {center: [0, 0], radius: 0.5}}}\n"
    "  right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}\n";

static char *slurp(const char *path, size_t *len)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  *len = fread(b, 1, (size_t)n, f);
  b[*len] = 0;
  fclose(f);
  return b;
}

static int same_file(const char *a, const char *b)
{
  size_t la, lb;
  char *x = slurp(a, &la), *y = slurp(b, &lb);
  int same = x && y && la == lb && memcmp(x, y, la) == 0;
  free(x);
  free(y);
  return same;
}

int main(void)
{
  char base[] = "/tmp/cf-test-scan-XXXXXX";
  if (!mkdtemp(base)) return 1;
  char d1[256], d2[256], d3[256], path[300], path2[300];
  snprintf(d1, sizeof d1, "%s/one", base);
  snprintf(d2, sizeof d2, "%s/two", base);
  snprintf(d3, sizeof d3, "%s/ranks", base);

  cf_problem p;
  cf_diag d;
  cf_problem_parse(annulus, strlen(annulus), "annulus", NULL, 0, &p, &d);
  cf_axis ax[2];
  check_int(cf_param_resolve(&p, "crease.folded.kappa", &ax[0].param, &d), CF_OK, "kappa is an axis key");
  check_int(cf_param_resolve(&p, "crease.folded.tau", &ax[1].param, &d), CF_OK, "tau is an axis key");
  ax[0].a = 1.0;
  ax[0].b = 2.5;
  ax[0].n = 31;
  ax[1].a = -1.2;
  ax[1].b = 1.2;
  ax[1].n = 25;
  cf_scan_opts o;
  cf_scan_opts_default(&o);
  o.threads = 1;
  o.chunk = 37; /* chunks that do not divide the grid */
  o.signature = "test";
  check_int(cf_scan_run(&p, 2, ax, &o, d1, &d), CF_OK, "a 2-D scan runs on one thread");
  cf_scan r;
  check_int(cf_scan_collect(2, ax, &o, d1, &r, &d), CF_OK, "the chunks are collected");
  snprintf(path, sizeof path, "%s/scan.csv", d1);
  check_int(cf_write_scan_csv(&r, path, 1), CF_OK, "scan.csv is written from the collected scan");
  long ok = 0, cross = 0, flat = 0;
  double worst = 0;
  for (long i = 0; i < r.npoints; i++) {
    double k = r.x[2 * i], tau = r.x[2 * i + 1], K = k * k + tau * tau - 1;
    if (k == 1.0) {
      flat += r.status[i] == CF_EFLAT;
      continue;
    }
    if (fabs(0.25 * K - tau * tau) < 1e-12) continue; /* on the crossing boundary: rounding decides */
    if (0.25 * K <= tau * tau) {
      cross += r.status[i] == CF_ECROSS;
      continue;
    }
    if (r.status[i] != CF_OK) continue;
    ok++;
    double c = 1.5707963267948966 / 24;
    double L = c * K / 2 * log((k * k - 1) / (0.25 * K - tau * tau));
    double R = c * K / 2 * log((2.25 * K - tau * tau) / (k * k - 1));
    worst = fmax(worst, fabs(r.energy[3 * i] - L) / L);
    worst = fmax(worst, fabs(r.energy[3 * i + 1] - R) / R);
    worst = fmax(worst, fabs(r.energy[3 * i + 2] - (L + R)) / (L + R));
  }
  long want_ok = 0, want_cross = 0;
  for (long i = 0; i < r.npoints; i++) {
    double k = r.x[2 * i], tau = r.x[2 * i + 1], K = k * k + tau * tau - 1;
    if (k == 1.0 || fabs(0.25 * K - tau * tau) < 1e-12) continue;
    if (0.25 * K <= tau * tau) want_cross++;
    else want_ok++;
  }
  printf("annulus grid: %ld feasible, %ld crossing, %ld flat; worst relative error %.3g\n", ok, cross, flat, worst);
  check_int(ok, want_ok, "every state with r2^2 K > tau^2 folds");
  check_int(cross, want_cross, "every state with r2^2 K <= tau^2 is reported as rulings crossing");
  check_int(flat, 25, "the column kappa = 1 is the flat state");
  check_abs(worst, 0, RTOL_CLOSED, "the annulus grid matches the closed form to 1e-11");
  check_true(r.x[0] == 1.0 && r.x[2 * 30] == 2.5 && r.x[2 * (r.npoints - 1) + 1] == 1.2,
             "the axes run from A to B exactly, the first axis fastest");

  /* the same bits on 2 threads, and split between 2 processes (ranks 0 and 1 in turn) */
  o.threads = 2;
  check_int(cf_scan_run(&p, 2, ax, &o, d2, &d), CF_OK, "the scan runs on two threads");
  cf_scan r2;
  cf_scan_collect(2, ax, &o, d2, &r2, &d);
  snprintf(path, sizeof path, "%s/scan.csv", d1);
  snprintf(path2, sizeof path2, "%s/scan.csv", d2);
  cf_write_scan_csv(&r2, path2, 2);
  check_true(same_file(path, path2), "1 and 2 threads write identical CSV files (rows formatted on 1 and 2 threads)");
  check_true(memcmp(r.energy, r2.energy, (size_t)r.npoints * 3 * sizeof(double)) == 0,
             "1 and 2 threads give the same bits");
  cf_scan_clear(&r2);
  o.threads = 1;
  o.size = 2;
  for (int rank = 0; rank < 2; rank++) {
    o.rank = rank;
    check_int(cf_scan_run(&p, 2, ax, &o, d3, &d), CF_OK, "one process's share of the chunks runs");
  }
  o.size = 1;
  o.rank = 0;
  cf_scan_collect(2, ax, &o, d3, &r2, &d);
  snprintf(path2, sizeof path2, "%s/scan.csv", d3);
  cf_write_scan_csv(&r2, path2, 2);
  check_true(same_file(path, path2), "two processes sharing the chunks write the identical CSV");
  cf_scan_clear(&r2);

  /* lose two chunks: collect refuses, resume recomputes just those, the result is identical */
  snprintf(path2, sizeof path2, "%s/chunks/chunk-0000003.bin", d2);
  unlink(path2);
  snprintf(path2, sizeof path2, "%s/chunks/chunk-0000010.bin", d2);
  unlink(path2);
  snprintf(path2, sizeof path2, "%s/chunks/chunk-0000000.bin", d2);
  struct stat before, after;
  stat(path2, &before);
  check_int(cf_scan_collect(2, ax, &o, d2, &r2, &d), CF_EIO, "a scan with missing chunks is not collected");
  check_true(strstr(d.msg, "is incomplete or damaged (missing)") != NULL, "the message names the missing chunk");
  o.resume = 1;
  check_int(cf_scan_run(&p, 2, ax, &o, d2, &d), CF_OK, "the scan resumes");
  stat(path2, &after);
  check_true(before.st_ino == after.st_ino && before.st_mtime == after.st_mtime,
             "resuming keeps a finished chunk untouched");
  check_int(cf_scan_collect(2, ax, &o, d2, &r2, &d), CF_OK, "the resumed scan is collected");
  snprintf(path2, sizeof path2, "%s/scan.csv", d2);
  cf_write_scan_csv(&r2, path2, 2);
  check_true(same_file(path, path2), "the resumed scan equals the uninterrupted one");
  cf_scan_clear(&r2);
  /* a damaged chunk (a truncated file that still has the right header) is never taken */
  snprintf(path2, sizeof path2, "%s/chunks/chunk-0000001.bin", d2);
  FILE *f = fopen(path2, "r+b");
  if (f) {
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fclose(f);
    truncate(path2, n / 2);
  }
  check_int(cf_scan_collect(2, ax, &o, d2, &r2, &d), CF_EIO, "a truncated chunk is detected");
  check_true(strstr(d.msg, "chunk-0000001.bin is incomplete or damaged (it has ") != NULL &&
                 strstr(d.msg, "bytes; expected") != NULL,
             "the message names the chunk and its size against the expected size");
  o.signature = "another scan";
  check_int(cf_scan_run(&p, 2, ax, &o, d2, &d), CF_EINVAL, "resuming with another scan's chunks is refused");
  check_true(strstr(d.msg, "of another scan or damaged: its header is not this scan") != NULL, "the message says the chunk is another scan's");

  /* a boundary key and t as axes */
  cf_axis bx[2];
  check_int(cf_param_resolve(&p, "tiles.left.boundary.circle.radius", &bx[0].param, &d), CF_OK,
            "a circle radius is an axis key");
  check_int(cf_param_resolve(&p, "t", &bx[1].param, &d), CF_OK, "t is an axis key");
  bx[0].a = 0.3;
  bx[0].b = 0.9;
  bx[0].n = 4;
  bx[1].a = 0.5;
  bx[1].b = 1.0;
  bx[1].n = 3;
  o.resume = 0;
  o.signature = "radius";
  snprintf(path, sizeof path, "%s/radius", base);
  cf_scan_run(&p, 2, bx, &o, path, &d);
  cf_scan_collect(2, bx, &o, path, &r2, &d);
  for (long i = 0; i < r2.npoints; i++) {
    double r2v = r2.x[2 * i], k = 1 + r2.x[2 * i + 1], K = k * k - 1, c = 1.5707963267948966 / 24;
    check_rel(r2.energy[3 * i], c * K / 2 * log(1 / (r2v * r2v)), RTOL_CLOSED,
              "scanning the inner radius and t matches the closed form");
  }
  cf_scan_clear(&r2);

  /* keys that cannot be axes */
  cf_param prm;
  check_int(cf_param_resolve(&p, "branch", &prm, &d), CF_EINVAL, "branch is not numeric");
  check_int(cf_param_resolve(&p, "crease.folded.kapa", &prm, &d), CF_EINVAL, "an unknown key is refused");
  check_int(cf_param_resolve(&p, "tiles.left.boundary.line.point.0", &prm, &d), CF_EINVAL,
            "a key of a piece the problem does not have is refused");
  check_int(cf_param_resolve(&p, "tiles.left.boundary.circle.center.2", &prm, &d), CF_EINVAL,
            "an index out of range is refused");
  cf_param_resolve(&p, "tiles.left.boundary.circle.radius", &prm, &d);
  check_int(cf_param_check(&prm, -1, NULL, 0), CF_EINVAL, "a negative radius is refused before any work");

  /* the in-memory grid (the Python package's scan) holds the chunks' bits, NaN for NaN */
  {
    size_t N = (size_t)r.npoints;
    double *E = malloc(3 * N * sizeof *E), *ae = malloc(N * sizeof *ae), *mg = malloc(3 * N * sizeof *mg),
           *fs = malloc(N * sizeof *fs);
    int *stt = malloc(N * sizeof *stt);
    check_int(cf_scan_grid(&p, 2, ax, 2, E, ae, mg, fs, stt), CF_OK, "the grid is computed in memory");
    check_true(memcmp(E, r.energy, 3 * N * sizeof *E) == 0 && memcmp(ae, r.abserr, N * sizeof *ae) == 0 &&
                   memcmp(mg, r.margin, 3 * N * sizeof *mg) == 0 && memcmp(fs, r.fail_s, N * sizeof *fs) == 0 &&
                   memcmp(stt, r.status, N * sizeof *stt) == 0,
               "cf_scan_grid gives the same bytes as the collected chunks, every column");
    free(E), free(ae), free(mg), free(fs), free(stt);
  }
  /* a finished scan's chunks go, and chunks/ with them; a user's file there stays */
  o.signature = "test";
  o.chunk = 37;
  cf_scan_remove_chunks(2, ax, &o, d1);
  snprintf(path, sizeof path, "%s/chunks", d1);
  struct stat cs;
  check_true(stat(path, &cs) != 0, "removing a finished scan's chunks removes chunks/");
  cf_scan_opts o3 = o;
  o3.size = 1, o3.rank = 0, o3.resume = 0, o3.threads = 1;
  cf_scan_run(&p, 2, ax, &o3, d1, &d);
  snprintf(path, sizeof path, "%s/chunks/notes.txt", d1);
  FILE *nf = fopen(path, "w");
  if (nf) fputs("mine\n", nf), fclose(nf);
  cf_scan_remove_chunks(2, ax, &o3, d1);
  check_true(stat(path, &cs) == 0, "a user's file in chunks/ stays (and so does the folder)");
  snprintf(path, sizeof path, "%s/chunks/chunk-0000000.bin", d1);
  check_true(stat(path, &cs) != 0, "while the chunks go");

  cf_scan_clear(&r);
  cf_problem_clear(&p);
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", base);
  if (system(cmd) != 0) printf("note: could not remove %s\n", base);
  return check_summary();
}
