/* curvefold/energy.h: plans and energies.  Layer: core (src/core); part of curvefold.h. */
#ifndef CURVEFOLD_ENERGY_H
#define CURVEFOLD_ENERGY_H

#include <stddef.h>
#include "problem.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- plans and energies */
typedef struct {
  cf_side side;
  int surface;
  double energy, abserr;
  int panels, evals;      /* quadrature work */
  size_t nkinks;          /* boundary switch points found */
  double margin_rulings;  /* min over the evaluated s of 1 + q (<= 0: rulings cross), or inf */
} cf_tile_energy;

/* The most straight segments (intervals where kappa = kappa0 = 0, planar tiles) a crease may have. */
#define CF_MAX_STRAIGHT 32
/* The largest angle (radians) by which the normals of a straight segment's planar tile, as the
 * curved parts on its two sides give them, may differ (their limits are extrapolated to ~1e-12). */
#define CF_STRAIGHT_TOL 1e-9

typedef struct {
  cf_tile_energy tile[2];
  double total, abserr;
  cf_status status;       /* CF_OK or the first failure */
  cf_side fail_side;      /* where it failed (when status != CF_OK) */
  double fail_s;
  const char *method;     /* "constant integrand (exact)", "gauss-legendre panels", "gsl qag" */
  double margin_kappa;    /* min over the evaluated s of (|kappa| - |kappa0|)/|kappa| (<= 0: no fold) */
  double margin_kappa_max;/* its max over the evaluated s: 1 - |sin gamma| there, so the largest fold
                           * angle pi - 2|gamma| is pi - 2 asin(1 - margin_kappa_max) */
  size_t nstraight;       /* straight segments of the crease: planar tiles there, energy 0 */
  double straight[CF_MAX_STRAIGHT][2]; /* their [s_a, s_b], increasing */
} cf_energy;

/* A plan owns everything one problem needs to be evaluated many times: quadrature tables,
 * the reference crease, scratch.  The problem must outlive the plan. */
typedef struct cf_plan cf_plan;
cf_status cf_plan_alloc(const cf_problem *p, cf_plan **out);
void cf_plan_free(cf_plan *plan);
/* After the problem changed (cf_param_set): rebuild what the plan derived from it. */
cf_status cf_plan_update(cf_plan *plan);
/* Energies at time t (T§3).  Never returns NaN or inf: a failure is a status in e->status
 * (also returned) with the side and s where it happened. */
cf_status cf_plan_energy(cf_plan *plan, double t, cf_energy *e);

/* The energy at t (into e) and its exact gradient with respect to perturbations of the folded
 * crease, kappa += c P_k(x) (gk, k < nk) and tau += c P_k(x) (gt, k < nt), P_k the Legendre
 * polynomials on [s1, s2] (the states of folding paths): the integrand's partials in kappa,
 * kappa', kappa'', tau, tau' by forward-mode differentiation, integrated on the engine's own
 * panels (src/gradient.c).  CF_EINVAL in design mode (gamma given), for sheet thickness fields,
 * at a state with a straight segment (not differentiable there: e is the energy), or nk, nt > 64. */
cf_status cf_plan_energy_gradient(cf_plan *plan, double t, size_t nk, size_t nt, double *gk, double *gt, cf_energy *e);

/* The integrand h^3 |n'|^2 L at one s (without Em/24), with vtilde, for tests and outputs. */
cf_status cf_plan_integrand(cf_plan *plan, cf_side side, double s, double t, double *f,
                            double *vt);

/* A point of a tile: reference position x = x0 + v d e and, when fr is not NULL (the folded
 * frame at s), the folded position y = y0 + v d t_sigma and normal n_sigma.  v in [0, vt].
 * On a straight segment (s in [s_a, s_b] of cf_energy.straight) the tile is planar: e is the
 * bounding ruling of the curved part next to it (interpolated in angle between the two bounding
 * rulings when there is a curved part on each side), n the normal of that ruling, constant along
 * the segment, and y = y0 + v d t the rigid motion continuous with the bounding ruling. */
typedef struct {
  double x[2], y[3], n[3];
  double vt;              /* ruling length at this s */
  double lambda2;         /* squared curvature of the tile at the point, Lambda^2 */
} cf_tile_point;
cf_status cf_plan_tile_point(cf_plan *plan, cf_side side, double s, double t, double vfrac,
                             const cf_frame_point *fr, cf_tile_point *out);
/* Whether s lies on a straight segment at t (on), and then the end s_end whose curved part fixes
 * the segment's planes.  On failure (a segment that cannot close: CF_ESTRAIGHT) on is the side and
 * s_end the s where it failed, as an energy's fail_side and fail_s. */
cf_status cf_plan_straight_at(cf_plan *plan, double s, double t, int *on, double *s_end);
/* cf_plan_tile_point on a straight segment with the frame at its end s_end (fr_end, from
 * cf_plan_straight_at) instead of the frame at s: y = y0(s_end) + (s - s_end) T + v d t, the
 * same rigid motion for every s of the segment (no frame solver's error between its points).
 * CF_EINVAL when s is on no straight segment. */
cf_status cf_plan_planar_point(cf_plan *plan, cf_side side, double s, double t, double vfrac,
                               const cf_frame_point *fr_end, cf_tile_point *out);

#ifdef __cplusplus
}
#endif
#endif
