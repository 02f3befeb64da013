/* curvefold/group.h: group orbits (Sec. 4-5): isometries, screws, groups.  Layer: orbit (src/orbit); part of curvefold.h. */
#ifndef CURVEFOLD_GROUP_H
#define CURVEFOLD_GROUP_H

#include <stddef.h>
#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- group orbits (Sec. 4-5) */
/* The first layer of group-orbit structures (issue #7): Euclidean isometries g = (Q|c),
 * x -> Q x + c, their products (Q1|c1)(Q2|c2) = (Q1 Q2|c1 + Q1 c2) and integer powers; screws
 * (R|tau e + (I - R) z); the discreteness of helical groups; the curved Miura vertex condition. */
typedef struct {
  double Q[9]; /* row-major */
  double c[3];
} cf_isometry;
void cf_isometry_identity(cf_isometry *g);
void cf_isometry_compose(const cf_isometry *a, const cf_isometry *b, cf_isometry *out); /* a b: first b */
void cf_isometry_inverse(const cf_isometry *g, cf_isometry *out);
void cf_isometry_power(const cf_isometry *g, long p, cf_isometry *out);                 /* g^p, p in Z */
void cf_isometry_apply(const cf_isometry *g, const double x[3], double y[3]);
double cf_isometry_distance(const cf_isometry *a, const cf_isometry *b);                /* max |entry difference| */
/* The screw: rotation by theta about the axis along e through z, then tau along e. */
cf_status cf_screw(const double e[3], double theta, double tau, const double z[3], cf_isometry *g);
/* Its parameters back (theta in [0, pi], e oriented accordingly, z on the axis nearest the origin);
 * CF_EINVAL for a reflection (det Q = -1). */
cf_status cf_screw_params(const cf_isometry *g, double e[3], double *theta, double *tau, double z[3]);
/* A conformal map (eta R | t) (stored as a cf_isometry with Q = eta R, eta > 0, R in SO(3)):
 * eta = det(Q)^(1/3), R's axis e and angle theta in [0, pi], the fixed point c = (I - Q)^-1 t, so
 * that g = (eta R | (I - eta R) c) as in the paper.  CF_EINVAL when Q is not eta R or eta = 1.
 * (cf_isometry_inverse is for isometries only; powers p >= 0 and products hold for these too.) */
cf_status cf_conformal_params(const cf_isometry *g, double *eta, double e[3], double *theta, double c[3]);
/* A helical group with generators g1, g2 (screws about one axis) is discrete when integers
 * (p*, q*) give p* theta1 + q* theta2 = 2 pi and p* tau1 + q* tau2 = 0 (paper, eq. glob_comp): then
 * g1^p* g2^q* = I and the rolled-up structure closes without a seam.  Searches |p|, |q| <= maxpq;
 * CF_EINVAL with msg when none closes within tol (relative), or the axes differ. */
cf_status cf_helical_discrete(const cf_isometry *g1, const cf_isometry *g2, int maxpq, double tol, int *p, int *q,
                              double *resid, char *msg, size_t len);
/* The second generator's angle and pitch that close the group for a given (p*, q*), q* != 0. */
cf_status cf_helical_close(double theta1, double tau1, int p, int q, double *theta2, double *tau2);
/* Theorem 5.1 at a vertex where n creases meet: resid = max |P1 P2 ... Pn - I|, P_i = I - 2 b_i (x) b_i
 * (b_i the creases' binormals there, normalised here).  CF_EINVAL with msg for odd n or a zero b. */
cf_status cf_miura_vertex(size_t n, const double (*b)[3], double *resid, char *msg, size_t len);

#ifdef __cplusplus
}
#endif
#endif
