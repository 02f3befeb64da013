/* curvefold/crease.h: the crease: kinematics and the reference crease.  Layer: core (src/core); part of curvefold.h. */
#ifndef CURVEFOLD_CREASE_H
#define CURVEFOLD_CREASE_H

#include <stddef.h>
#include "field.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- crease */
/* A crease: its arc-length interval, the folded curvature and torsion (T§1), and either the
 * reference curvature kappa0(s) (folding mode) or gamma(s) (design mode, T§2: the reference
 * crease is derived, kappa0 = kappa sin gamma).  The crease owns its fields. */
/* the longest crease (s2 - s1): the reference crease is tabulated on panels of 1/8 */
#define CF_CREASE_MAX_LENGTH 1e4
typedef struct {
  double s1, s2;            /* s1 < s2, s2 - s1 <= CF_CREASE_MAX_LENGTH */
  cf_field *kappa, *tau;    /* folded crease, functions of s and t */
  cf_field *kappa0;         /* reference curvature (folding mode), or NULL */
  cf_field *gamma;          /* design mode, or NULL */
  double start[2];          /* x0(s1) */
  double heading;           /* angle of x0'(s1) in radians */
  double y_start[3];        /* y0(s1) */
  double frame_T[3], frame_p[3]; /* right-handed initial frame; b = T x p */
  /* The right tile's own flat sheet (paper Fig. "general_case": two incompatible sheets whose
   * reference creases fold into the same space curve, T§2): its reference curvature or gamma
   * (exactly one), x0(s1) and heading on that sheet.  Both NULL: the tiles are cut from one sheet,
   * the reference above.  own_start, own_heading 0: that value is the reference's above, whatever
   * it becomes (a scan of crease.reference.start moves both sheets, as the file would) */
  struct {
    cf_field *kappa0, *gamma;
    double start[2], heading;
    int own_start, own_heading;
  } right;
} cf_crease;

/* The crease has two sheets (right.kappa0 or right.gamma given). */
int cf_crease_two_sheets(const cf_crease *c);
/* The crease as the tile of side 0 (left) or 1 (right) sees it: on a two-sheet crease the right
 * tile's reference (kappa0 or gamma, start, heading) in place of the left's, and no second sheet;
 * else c itself.  A shallow copy: its fields are c's (never cf_crease_clear it).  Returns c or view. */
const cf_crease *cf_crease_side(const cf_crease *c, int side, cf_crease *view);

/* Kinematics of the crease at one s (T§2). */
typedef struct {
  double s, t;
  double kappa, dkappa, ddkappa;
  double tau, dtau;
  double kappa0, dkappa0;
  double gamma, dgamma, ddgamma; /* gamma = asin(kappa0/kappa) and its s-derivatives */
  double cg, sg;                 /* cos(gamma) >= 0 and sin(gamma), accurate near the flat state */
} cf_crease_point;

/* Fills p; CF_EKAPPA when |kappa0| > |kappa| (1 + CF_FLAT_TOL), CF_EFLAT when
 * |kappa| - |kappa0| <= CF_FLAT_TOL |kappa| (cos(gamma) <= 1.4e-6: the two tiles coincide to
 * that angle and the rulings are undefined), CF_EINFLECT when kappa = 0, CF_ENONFINITE when a
 * field is not finite. */
#define CF_FLAT_TOL 1e-12
cf_status cf_crease_eval(const cf_crease *c, double s, double t, cf_crease_point *p);
void cf_crease_clear(cf_crease *c); /* frees the fields */

/* Ruling data of surface 1 or 2 at a crease point (T§2, T§3): alpha in the robust atan2
 * form, alpha' = d alpha/ds, a = x0'.e_perp = sin(alpha), ca = cos(alpha) (both from the atan2's
 * arguments, without a sine or cosine), b = e'.e_perp = kappa0 - alpha', and |n'|^2. */
typedef struct {
  double alpha, dalpha, a, b, nprime2, ca;
} cf_ruling;
void cf_ruling_eval(const cf_crease_point *p, int surface, cf_ruling *r);

/* L = int_{v1}^{v2} dv / |a + d b v| (T§3) with log1p and the b -> 0 limit.  CF_ECROSS when
 * a + d b v changes sign on [v1, v2] (1 + q <= 0), CF_ETANGENT when a = 0 and v1 = 0. */
cf_status cf_ruling_length_integral(double a, double b, double d, double v1, double v2,
                                    double *L);

/* ---------------------------------------------------------------- reference crease */
/* x0(s), x0'(s) = (cos theta0, sin theta0), theta0 = heading + int kappa0, evaluated in
 * closed form for constant kappa0 and by piecewise Chebyshev integration otherwise. */
typedef struct cf_refcrease cf_refcrease;
cf_status cf_refcrease_alloc(const cf_crease *c, double t, cf_refcrease **out);
/* Rebuild for another time t (only needed in design mode, where kappa0 depends on t). */
cf_status cf_refcrease_update(cf_refcrease *r, const cf_crease *c, double t);
void cf_refcrease_eval(const cf_refcrease *r, double s, double x0[2], double *theta0);
/* and the unit tangent x0' = (cos theta0, sin theta0); a crease of constant kappa0 has it from the
 * chord's angle by the addition formulas (no sine or cosine of theta0 of its own) */
void cf_refcrease_eval_dir(const cf_refcrease *r, double s, double x0[2], double *theta0, double dir[2]);
void cf_refcrease_free(cf_refcrease *r);

#ifdef __cplusplus
}
#endif
#endif
