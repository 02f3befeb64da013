/* curvefold/design.h: thickness design.  Layer: app (src/app); part of curvefold.h. */
#ifndef CURVEFOLD_DESIGN_H
#define CURVEFOLD_DESIGN_H

#include <stddef.h>
#include "kpath.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- thickness design */
/* Choose the tiles' thickness so that the sheet prefers a folding (T§3: E is linear in h^3 at
 * every quadrature node, so the energies of every state are recorded once as nodes, and each
 * design evaluation is a sum over them with exact gradients).
 *   tile:    one thickness per designed tile;
 *   profile: h(s) = sum c_k B_k(x), Bernstein of `coefs` terms on the crease, constant along each
 *            ruling of the state evaluated (bounds on c are bounds on h);
 *   sheet:   h(x, y) = sum c_ij X^i Y^j, i + j <= `coefs`, X, Y the flat sheet's coordinates
 *            scaled to [-1, 1] over the tile's box (bounds enforced at check points).
 * Goals:
 *   branch:    maximise min over the path of E_other / E_target (or E_other - E_target);
 *   stiffness: least squares of (M_i - T_i)/T_i over targets: the energy (of a tile or the total)
 *              at t_i, or its slope dE/dt (a 4-point central difference, step 1e-3 max(1, |t|));
 *   profile:   least squares of E(t_k) - E*(t_k) along the path, relative to sum E*^2.
 * Budget: the volume int h dA of the designed tiles over the rulings of the state at t1 (target
 * branch), fixed or bounded. */
typedef enum { CF_HMODEL_TILE, CF_HMODEL_PROFILE, CF_HMODEL_SHEET } cf_hmodel;
typedef enum { CF_GOAL_BRANCH, CF_GOAL_STIFFNESS, CF_GOAL_PROFILE } cf_design_goal;
typedef enum { CF_BUDGET_DEFAULT = -1, CF_BUDGET_NONE = 0, CF_BUDGET_FIXED = 1, CF_BUDGET_MAX = 2 } cf_budget;
#define CF_DESIGN_MAX_TARGETS 32
typedef struct {
  int slope;              /* 0: the energy at t, 1: dE/dt at t */
  int tile;               /* 0 left, 1 right, 2 total */
  double t, value;
} cf_design_target;
typedef struct {
  cf_hmodel model;
  int coefs;              /* profile: Bernstein terms per tile (1..64, default 4); sheet: degree (0..6, default 2) */
  int tiles;              /* designed tiles: bit 0 left, bit 1 right (default both) */
  double h_min, h_max;    /* bounds (NaN: 0.2 and 5 times material.thickness) */
  cf_budget budget;       /* DEFAULT: fixed for the branch goal, none for the others */
  double volume;          /* NaN: the volume of the file's thickness */
  cf_design_goal goal;
  int target;             /* the branch to prefer (branch goal) and of the targets: CF_BRANCH_A, B, or -1: the file's */
  int difference;         /* branch goal: 0 ratio (default), 1 difference */
  double t0, t1;          /* the path: the problem's motion at t0 + (t1 - t0) k/n, k = 1..n */
  int path_n;             /* (t1 NaN: the problem's t; default t0 = 0, n = 16) */
  int ntargets;
  cf_design_target targets[CF_DESIGN_MAX_TARGETS];
  const char *profile;    /* E*(t), an expression in t */
  const char *algorithm;  /* LD_SLSQP (default), LD_MMA, LD_CCSAQ (a fixed budget: one coefficient eliminated) */
  double xtol_rel, ftol_rel, goal_tol;
  int maxeval;
  int nodes;              /* Gauss-Legendre nodes per panel of the recording (0: from the model) */
  double tol;             /* re-check: model and engine agree to tol, relative (default 1e-9) */
} cf_design_opts;
void cf_design_opts_default(cf_design_opts *o);

typedef struct {
  double t;
  cf_branch branch;
  int role;               /* 0 target branch, 1 competing branch, 2 slope helper, 3 energy target */
  double before[3], after[3], model[3]; /* left, right, total: file, designed (engine), design model */
} cf_design_state;

typedef struct {
  const char *model_name, *goal_name;
  int nb;                 /* coefficients per designed tile */
  int designed[2];
  double *coef[2];        /* nb coefficients per designed tile (tile: the thickness) */
  double box[2][4];       /* sheet: cx, rx, cy, ry of X = (x - cx)/rx, Y = (y - cy)/ry */
  char *set[2];           /* the designed thickness as a --set value of tiles.SIDE.thickness */
  double volume_before, volume_after, volume_target;
  double h_lo[2], h_hi[2];/* least and largest designed thickness (dense check) */
  double goal_before, goal_after;  /* branch: the margin; stiffness/profile: the rms relative residual */
  double worst_residual;  /* stiffness: max |M_i - T_i|/|T_i| after */
  double target_model[CF_DESIGN_MAX_TARGETS], target_after[CF_DESIGN_MAX_TARGETS], target_before[CF_DESIGN_MAX_TARGETS];
  cf_design_state *states;
  int nstates;
  double model_error;     /* max relative difference model - engine over the states */
  double gradient_error;  /* exact gradient against central differences at the optimum (relative) */
  int verified;
  char why[512];          /* when not verified, or when the goal is not reached */
  int nlopt_result, nlopt_evals;
  const char *nlopt_message, *algorithm;
  long nodes;             /* recorded quadrature nodes over all states */
  double seconds, seconds_record, seconds_optimize;
} cf_design;

/* CF_EINVAL with d->msg for a request that is infeasible on its face (bounds, budget, targets);
 * CF_EDESIGN when the optimum misses the goal (a branch that stays dearer, a target not reached);
 * a state of the path that is not a fold: its status, with d->msg naming t, the branch and s. */
cf_status cf_design_run(const cf_problem *p, const cf_design_opts *o, cf_design *r, cf_diag *d);
/* A copy of p with the designed thickness. */
cf_status cf_design_apply(const cf_problem *p, const cf_design *r, cf_problem *out);
void cf_design_clear(cf_design *r);

/* Thickness design of a structure or a Miura vertex (src/tdesign.c): one thickness per tile of the
 * unit cell (every copy; scaled conformal copies eta^p thicker) or per sector of the vertex, goals
 * stiffness (o->targets; TILE left = the cell's tile 1 / the sheet left of the vertex, right = tile
 * 2 / right of it) or profile (E*(t) = o->profile at o->t0 + (t1 - t0) k/path_n, the misfit as
 * cf_design_run's), bounds o->h_min/h_max, budget none (default)/fixed/max on sum_k h_k A_k over
 * the designed tiles (A_k: tile k's flat area over the structure); E is exactly linear in h_k^3,
 * so it is cf_design_run's tile model (one point per state and tile, built once with unit
 * thickness) and the same optimiser runs on it, from the file's thickness; the result is rebuilt
 * by the engine (model vs engine <= o->tol, 1e-9).
 * CF_EINVAL with d->msg for a request that cannot be made (a branch goal, another model, no
 * targets), CF_EDESIGN when a state does not build or the targets are not reached. */
typedef struct {
  double t;
  int slope, tile;        /* energy or dE/dt; tile 0, 1 or 2 (total) */
  double target, before, model, after;
} cf_tdesign_row;
typedef struct {
  int K;                  /* designed tiles: a structure's 2 cell tiles, a vertex's n sectors */
  double h[16];           /* their thickness (16 = CF_MIURA_MAX) */
  int nrows;
  cf_tdesign_row *rows;
  double goal_before, goal_after, worst; /* rms relative misfit before/after; the worst after */
  double volume_before, volume_after, volume_target;
  double model_error, gradient_error;
  int verified, evals;
  const char *algorithm, *nlopt_message;
  char why[512];
} cf_tdesign;
cf_status cf_tdesign_run(const cf_problem *p, const cf_design_opts *o, cf_tdesign *r, cf_diag *d);
void cf_tdesign_clear(cf_tdesign *r);
/* the designed thicknesses as "h1, h2, ..." */
void cf_tdesign_list(const cf_tdesign *r, char *out, size_t len);

/* A design option by its CLI name without the dashes ("model", "target-branch", "h-range", "target"
 * (repeatable), ..., as `curvefold design --help` lists them) and its value as text ("profile:8",
 * "B", "0.5:2", "energy:left@1=0.5"; NULL for "no-budget"): CF_EINVAL with msg saying what is wrong.
 * The strings of "profile" and "algorithm" are kept, not copied: they must outlive o.
 * cf_design_opt_known: 0 not a design option, 1 one without a value (no-budget), 2 one with. */
cf_status cf_design_opts_set(cf_design_opts *o, const char *name, const char *value, char *msg, size_t msglen);
int cf_design_opt_known(const char *name);

#ifdef __cplusplus
}
#endif
#endif
