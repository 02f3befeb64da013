/* curvefold/scan.h: scans of energy landscapes.  Layer: app (src/app); part of curvefold.h. */
#ifndef CURVEFOLD_SCAN_H
#define CURVEFOLD_SCAN_H

#include <stddef.h>
#include "problem_file.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- scans */
/* An axis: a numeric key (cf_param) taking n values a + (b - a) i/(n - 1), the last exactly b. */
typedef struct {
  cf_param param;
  double a, b;
  long n;
} cf_axis;
#define CF_SCAN_MAX_AXES 6
/* the caps of a scan (docs/LIMITS.md): OpenMP threads, and points (68 bytes each in the chunks, 68 +
 * 8 per axis in memory, 65 in scan.nc, about 150 as a scan.csv row) */
#define CF_SCAN_MAX_THREADS 1024
#define CF_SCAN_MAX_POINTS 50000000L

typedef struct {
  int threads;            /* OpenMP threads (0: the OpenMP default) */
  long chunk;             /* points per chunk file (0: chosen from the grid) */
  int resume;             /* keep the finished chunks of an interrupted scan */
  int rank, size;         /* this process computes the chunks c with c % size == rank */
  const char *signature;  /* identifies the scan (problem and axes); checked on resume */
  /* called from one thread now and then with the points done so far by this process */
  void (*progress)(void *data, long done, long total);
  void *progress_data;
  /* A copy of the points as they come, for a host that writes its files while the scan runs (NULL:
   * none; curvefold scan streams scan.nc so).  sink_begin: once, when this process's chunks are
   * known and the folder is cleared of an earlier scan's results, before any point; sink_put: each
   * of this process's chunks, its points [first, first + count) in cf_scan's layout, from the
   * thread that computed it (so from several at once), or, on resume, for a chunk kept.  A
   * nonzero return fails the scan (CF_EIO; d says that the sink failed). */
  int (*sink_begin)(void *data);
  /* with into (made by cf_scan_alloc for these axes; NULL: none), the points are computed into its
   * arrays and the chunks written from there, the kept ones copied in (no merge needed after a
   * one-process scan); sink_put's arrays then point into it */
  int (*sink_put)(void *data, long first, long count, const int *status, const double *E, const double *abserr,
                  const double *margin, const double *fail_s);
  void *sink_data;
  struct cf_scan *into;
} cf_scan_opts;
void cf_scan_opts_default(cf_scan_opts *o);

/* The result of a scan, point i = i0 + n0 (i1 + n1 (i2 + ...)): first axis fastest. */
typedef struct cf_scan {
  size_t naxes;
  cf_axis axes[CF_SCAN_MAX_AXES];
  long npoints;
  double *x;              /* npoints x naxes axis values */
  int *status;            /* cf_status per point */
  double *energy;         /* npoints x 3: left, right, total (NaN where status != CF_OK) */
  double *abserr;         /* npoints (NaN where status != CF_OK) */
  double *margin;         /* npoints x 3: 1 + q left, right, (|kappa| - |kappa0|)/|kappa| (inf or NaN:
                             not defined) */
  double *fail_s;         /* npoints: where it failed (NaN where a fold, or no s) */
} cf_scan;

/* The value of axis k at index i. */
double cf_axis_value(const cf_axis *ax, long i);
/* Compute this process's chunks of the grid into DIR/chunks/ (binary files chunk-NNNNNNN.bin, each
 * written atomically, with its scan's identity and a CRC-32; with resume, intact chunks of the same
 * signature are kept). */
cf_status cf_scan_run(const cf_problem *p, size_t naxes, const cf_axis *axes, const cf_scan_opts *o,
                      const char *dir, cf_diag *d);
/* Read every chunk back (all ranks' chunks must exist) into r: a copy, no parsing, o->threads
 * chunks at a time.  CF_EIO with d->msg when a chunk is missing, damaged or another scan's.  The
 * files (cf_write_scan_nc, cf_write_scan_csv, ...) are written from r. */
cf_status cf_scan_collect(size_t naxes, const cf_axis *axes, const cf_scan_opts *o, const char *dir,
                          cf_scan *r, cf_diag *d);
/* Remove the scan's chunk files (and chunks/ when it is then empty): after its outputs are
 * written, unless the user keeps them (curvefold scan --keep-chunks). */
void cf_scan_remove_chunks(size_t naxes, const cf_axis *axes, const cf_scan_opts *o, const char *dir);
void cf_scan_clear(cf_scan *r);
/* r's arrays for the grid of the axes (uninitialised; CF_ENOMEM, r cleared, when they cannot be had),
 * and the points [first, first + count) copied into them with their axis values (what
 * cf_scan_collect does per chunk; a sink_put may call it from several threads, for distinct ranges) */
cf_status cf_scan_alloc(size_t naxes, const cf_axis *axes, cf_scan *r);
void cf_scan_put(cf_scan *r, long first, long count, const int *status, const double *E, const double *abserr,
                 const double *margin, const double *fail_s);

/* A scan's lock on its folder (DIR/.curvefold.lock, flock): a second scan into the same folder
 * gets CF_EINVAL with d saying so, at once.  Hold it from before cf_scan_run to after
 * cf_scan_collect and the writers (under MPI: rank 0); the kernel drops it if the process dies. */
cf_status cf_scan_lock(const char *dir, int *fd, cf_diag *d);
void cf_scan_unlock(int fd);

/* The grid of the axes in memory, for a host program (no chunks, no files): N = the product of the
 * axes' n points, the first axis fastest (scan.csv's order), each as cf_scan_run computes it (the
 * same bits).  Caller-owned arrays: E (3 N: left, right, total; NaN where no fold), abserr (N),
 * margin (3 N: rulings left, right, kappa; inf where not defined), fail_s (N; NaN where a fold),
 * status (N).  threads <= 0: all cores. */
cf_status cf_scan_grid(const cf_problem *p, size_t naxes, const cf_axis *axes, int threads, double *E, double *abserr,
                       double *margin, double *fail_s, int *status);

#ifdef __cplusplus
}
#endif
#endif
