/* curvefold/kpath.h: paths of structures and vertices over their numeric keys.  Layer: app (src/app); part of curvefold.h. */
#ifndef CURVEFOLD_KPATH_H
#define CURVEFOLD_KPATH_H

#include <stddef.h>
#include "path.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- paths of structures and vertices */
/* A folding path of a group-orbit structure or a Miura vertex through the states of one to six
 * of its numeric keys (cf_param: t, material.*, structure.cell.*, vertex.*), from `from` to `to`
 * (src/kpath.c).  A state is feasible when its cell builds and passes the checks of `energy`
 * (cf_scene_energy).  One key: the states on the segment (the only path).  Two keys: every state
 * of a grid over the box [lo, hi] (nodes per axis o->grid, laid so that the start and the end are
 * nodes an even number of steps apart), the least barrier (minimax Dijkstra) or the least
 * integral of E |dq| (fast marching, Richardson against the grid of every other node: the
 * reference and its error); the integral's path descends the arrival times from the end (the
 * Dijkstra node path when that fails).  Every path is re-checked by the engine at o->recheck
 * states per grid step: the path's value is the trapezoid sum over them (barrier: their max),
 * verified when all are feasible.  The metric |dq|^2 = sum (dq_k / scale_k)^2.  Three keys or
 * more: the string method (o->grid nodes from the straight line between the ends, which must be
 * valid; lo, hi may be NULL or infinite: no box): the integral by L-BFGS on the nodes with the
 * gradient of the trapezoid sum by central differences of the exact energies, re-spaced at equal
 * length between rounds; the barrier by the minimum-energy-path string (the nodes move against
 * the energy's gradient across the path, re-spaced every step). */
#define CF_KPATH_MAX 6     /* keys of a path: 1 (the segment), 2 (a grid), 3..6 (the string method) */
typedef struct {
  cf_path_objective objective;
  int grid;               /* nodes per axis (two keys; default 41), states on the segment (one key; default
                           * 201) or nodes on the string (three keys or more; default 17) */
  int recheck;            /* re-check states per grid step (default 4) */
  double scale[CF_KPATH_MAX]; /* the metric's units per key (default 1) */
  int iterations;         /* the string method's most optimiser evaluations (default 400) */
  int threads;            /* OpenMP threads for the grid (0: all) */
} cf_kpath_opts;
void cf_kpath_opts_default(cf_kpath_opts *o);
typedef struct {
  double u, q[CF_KPATH_MAX], E[3]; /* progress 0..1 (metric length), the keys' values, left/right/total */
  int status;
} cf_kpath_sample;
typedef struct {
  int D;
  cf_param prm[CF_KPATH_MAX];
  double from[CF_KPATH_MAX], to[CF_KPATH_MAX];
  /* the grid (two keys): nx x ny states at a + h (i, j), E (0 where infeasible), status */
  int nx, ny;
  double a[2], h[2];
  double *E;
  int *status;
  int feasible;           /* feasible grid states */
  /* the path: npts x D points from the start to the end, and its re-check */
  int npts;
  double *pts;
  int *graph;             /* the Dijkstra node path (ngraph nodes) */
  int ngraph;
  cf_kpath_sample *samples;
  long nsamples;
  double value, peak, length; /* the objective by the engine along the path; the highest energy; the metric length */
  double reference, reference_err; /* the grid's value (integral: extrapolated) and its error estimate */
  const char *method;     /* "segment", "minimax Dijkstra", "fast marching, descent of the arrival times", ... */
  int verified;
  double fail_u;          /* the first infeasible re-check state (when not verified) */
  int fail_status;
  char fail_why[300];
  long evals;
  double seconds;
} cf_kpath;
/* CF_EINVAL with d->msg for a request that cannot be made (no structure or vertex, keys that are
 * not numbers of it, a start or end outside the box); CF_ENOPATH with d->msg (the state that
 * fails and why) when the start or the end is infeasible or no feasible path joins them. */
cf_status cf_kpath_run(const cf_problem *p, int D, const char *const keys[], const double lo[], const double hi[],
                       const double from[], const double to[], const cf_kpath_opts *o, cf_kpath *r, cf_diag *d);
void cf_kpath_clear(cf_kpath *r);
/* A copy of p in the path's state at progress u (between the re-check states: linear). */
cf_status cf_kpath_state(const cf_problem *p, const cf_kpath *r, double u, cf_problem *out);

#ifdef __cplusplus
}
#endif
#endif
