/* curvefold/path.h: folding paths of a crease.  Layer: app (src/app); part of curvefold.h. */
#ifndef CURVEFOLD_PATH_H
#define CURVEFOLD_PATH_H

#include <stddef.h>
#include "scan.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- folding paths */
/* A path of folded-crease states from a start (the flat sheet unless t_start is given) to the
 * end state (the problem's kappa, tau at t_end, default the problem's t): N interior images
 * joined by a Catmull-Rom spline in the state space; a state is the first modes_kappa and
 * modes_tau Legendre coefficients of kappa(s) and tau(s) on [s1, s2].
 *   barrier:  min z  s.t.  E(q(u_j)) <= z at every sample u_j (epigraph form);
 *   integral: min sum_j w_j E(q(u_j)) |q'(u_j)|_G, Gauss-Legendre nodes in every segment,
 *             |dq|_G^2 = int_{s1}^{s2} (d kappa^2 + d tau^2) ds = sum_k (s2 - s1)/(2k + 1) dc_k^2;
 * subject at every sample (the Gauss nodes of every segment and the images) to
 *   1 + q >= margin_rulings on both tiles,  (|kappa| - |kappa0|)/|kappa| > margin_kappa,
 *   the crease's self-distance >= self_gap, (tile_gap >= 0) the tiles' distance >= tile_gap,
 * and, once a re-check has found a violation between samples, to the same bounds on each margin's
 * least value on each segment (its dip).  A barrier sample that is no fold violates its constraint
 * whatever z; z >= the end states' energies.  When the straight path is infeasible the first guess
 * is a graph search (two parameters) or a sampled roadmap's two best routes (more; the better
 * verified result is kept).  Every result is re-checked at `recheck` samples per segment with
 * conservative advancement between them (cf_path_check).
 * Gradients: the energy's exact (cf_plan_energy_gradient), the margins' by central differences in
 * the state (step fd_step, relative), carried to the images through the spline weights exactly. */
typedef enum { CF_PATH_BARRIER, CF_PATH_INTEGRAL } cf_path_objective;
/* Progress coordinates of quasi-static actuation: the distance between the crease's end
 * points, or the fold angle pi - 2|gamma(s)| (the angle between the tiles' normals) at s. */
typedef enum { CF_PROGRESS_END_DISTANCE, CF_PROGRESS_FOLD_ANGLE } cf_progress;
/* the caps of a path: interior images (the optimiser's variables), and frames of its motion (a VTK
 * and an OBJ file each) */
#define CF_PATH_MAX_IMAGES 1000
#define CF_PATH_MAX_FRAMES 2000
typedef struct {
  cf_path_objective objective;
  int images, modes_kappa, modes_tau, samples;
  double margin_rulings, margin_kappa;
  double self_gap;        /* the crease keeps this distance from itself (negative: 1 % of its length) */
  double tile_gap;        /* >= 0: the tiles, away from the crease, keep this distance at every
                           * sample (an optimiser constraint, costly: a mesh per evaluation);
                           * negative (default): only the re-check, which always requires that
                           * the tiles do not cross */
  const char *algorithm, *local_algorithm; /* NLopt names: LD_SLSQP, LD_CCSAQ, LD_MMA, LN_COBYLA, AUGLAG, GN_ISRES, ... */
  double xtol_rel, ftol_rel, maxtime;
  int maxeval;
  unsigned long seed;
  int recheck;            /* dense re-check: samples per segment (default 32) */
  double fd_step;
  int reference_n;        /* graph-search grid (n x n), two-parameter problems */
  double kappa_lo, kappa_hi, tau_lo, tau_hi; /* bounds on the first coefficients (NaN: derived) */
  int start_t_given;
  double t_start, t_end;  /* t_end NaN: the problem's t */
  cf_progress progress;   /* quasi-static actuation */
  double progress_s;      /* the s of the fold angle */
  double max_fold_angle;  /* a bound on the fold angle pi - 2|gamma(s)| at every s and sample, radians
                           * (NaN: none); in the constraints it joins the kappa margin as
                           * min(margin, margin_kappa + (1 - cos(A/2)) - margin_kappa_max) */
} cf_path_opts;
void cf_path_opts_default(cf_path_opts *o);

/* The options of a path of a structure or a vertex over its keys (cf_kpath_run, kpath.h). */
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

/* One result type for every folding path: a crease's path through its Legendre states
 * (CF_PATH_CREASE: cf_path_optimize, cf_path_fixed, cf_path_quasistatic) and a structure's or
 * vertex's path through the values of its keys (CF_PATH_KEYS: cf_kpath_run).  Both are a polyline
 * pts from the start to the end, re-checked by the engine into samples; cf_path_state_problem
 * gives the problem at any progress u of either, cf_write_path_files writes either, and
 * cf_path_clear frees either. */
typedef enum { CF_PATH_CREASE, CF_PATH_KEYS } cf_path_kind;

typedef struct {
  double u;               /* progress 0..1 along the path (key paths: of its metric length) */
  double t;               /* fixed paths: the folding time */
  double q[32];           /* the state (key paths: the D keys' values) */
  double E[3];            /* left, right, total (0 where status != CF_OK) */
  double margin_rulings, margin_kappa, margin_self, margin_tiles; /* crease paths */
  double force;           /* quasi-static: dE/dc along the steps */
  int status, image;
} cf_path_sample;

typedef struct {
  cf_path_kind kind;
  /* ---- both kinds */
  int D, npts;            /* the state's dimension; the polyline's points */
  double *pts;            /* npts x D: start, (images,) end */
  cf_path_sample *samples;/* the engine's re-check along pts */
  long nsamples;
  int verified;           /* every re-checked sample is feasible (crease paths: with the margins) */
  double fail_u;          /* the first infeasible re-check sample (when not verified) */
  int fail_status;
  double peak;            /* the highest re-checked energy */
  double reference, reference_err; /* the graph search's value and its error estimate */
  long energy_evals;      /* engine evaluations */
  double seconds;
  /* ---- crease paths (CF_PATH_CREASE) */
  cf_path_opts opts;      /* the options it was found with (a copy; its strings are the caller's) */
  int modes_kappa, modes_tau, images;
  int start_flat, fixed, quasistatic;
  double progress_start, progress_end;
  double start_deviation, end_deviation; /* max |state - its Legendre projection| */
  double integral, worst_margin_rulings, worst_margin_kappa, worst_margin_self, worst_margin_tiles;
  /* the optimiser */
  const char *algorithm, *initial, *nlopt_message;
  int nlopt_result, nlopt_evals;
  long check_evals;
  long check_refined;     /* states the re-check's segment test added between its samples */
  double objective_value;
  int samples_used;       /* samples per segment after refinement */
  /* the graph-search reference: barrier minimax Dijkstra, integral fast marching, extrapolated;
   * reference_err its difference to the grid of half the resolution */
  double reference_fine;  /* the value on the finest grid */
  double *ref_path;       /* ref_n x 2 */
  int ref_n, ref_grid;
  double ref_box[4];
  /* ---- paths of structures and vertices over their keys (CF_PATH_KEYS) */
  cf_kpath_opts kopts;    /* the options it was found with (a copy) */
  cf_param prm[CF_KPATH_MAX];
  double from[CF_KPATH_MAX], to[CF_KPATH_MAX];
  /* the grid (two keys): nx x ny states at a + h (i, j), E (0 where infeasible), status */
  int nx, ny;
  double a[2], h[2];
  double *E;
  int *status;
  int feasible;           /* feasible grid states */
  int *graph;             /* the Dijkstra node path (ngraph nodes) */
  int ngraph;
  double value, length;   /* the objective by the engine along the path; the metric length */
  const char *method;     /* "segment", "minimax Dijkstra", "fast marching, descent of the arrival times", ... */
  char fail_why[300];
} cf_path;

cf_status cf_path_optimize(const cf_problem *p, const cf_path_opts *o, cf_path *r, cf_diag *d);
/* Re-check r->pts densely (o->recheck samples per segment) into r->samples: every interval between
 * two samples tested by conservative advancement (a Lipschitz bound from the slopes seen, halved up
 * to 10 times), the peak refined by golden section, the integral by Simpson's rule per segment. */
cf_status cf_path_check(const cf_problem *p, cf_path *r, const cf_path_opts *o);
/* The problem's own motion kappa(s, t), tau(s, t) for t in [t0, t1] at n samples. */
cf_status cf_path_fixed(const cf_problem *p, double t0, double t1, int n, cf_path *r, cf_diag *d);
/* The exact reference of a two-parameter problem on an n x n grid (o->reference_n):
 * minimax Dijkstra for the barrier, Dijkstra with trapezoid edge costs on 16 neighbours for
 * the integral; r->reference and r->ref_path. */
cf_status cf_path_graph(const cf_problem *p, const cf_path_opts *o, cf_path *r, cf_diag *d);
/* frees either kind */
void cf_path_clear(cf_path *r);
/* Quasi-static actuation: the progress coordinate o->progress is stepped from its value at the
 * start to its value at the end in `steps` steps; at each step the energy is minimised over the
 * state under the constraints and c(q) = c_k (NLopt SLSQP, COBYLA or AUGLAG; warm started from
 * the previous step).  samples[k].t is c_k, .force is dE/dc (central differences along the
 * steps): the curve an experiment would measure. */
cf_status cf_path_quasistatic(const cf_problem *p, const cf_path_opts *o, int steps, cf_path *r, cf_diag *d);
/* A copy of p in the state of the path at progress u in [0, 1] (a fixed path: p itself, at *t; a
 * key path: between its re-check states linear, *t the copy's t).  t may be NULL. */
cf_status cf_path_state_problem(const cf_problem *p, const cf_path *r, double u, cf_problem *out, double *t);
/* The total energy on an n x n grid of (kappa, tau) over box = {k_lo, k_hi, t_lo, t_hi}; ok: 1
 * feasible, 0 not a fold, 2 a fold outside the margins, 3 the crease meets itself. */
cf_status cf_path_grid(const cf_problem *p, const cf_path_opts *o, const double box[4], int n, double *E, int *ok);

/* cf_path_optimize, and with o->reference_n > 0 on a two-parameter problem the graph-search
 * reference merged into r (what `path --reference N` reports); a reference that cannot be computed
 * leaves warn (wlen bytes) saying why and the path as it is. */
cf_status cf_path_optimize_ref(const cf_problem *p, const cf_path_opts *o, cf_path *r, cf_diag *d, char *warn,
                               size_t wlen);

#ifdef __cplusplus
}
#endif
#endif
