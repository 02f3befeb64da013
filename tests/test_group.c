/* Group orbits, first layer: isometry products and powers against repeated products; screws and
 * their parameters; discrete helical groups close on themselves (g1^p* g2^q* = I) and the
 * non-discrete ones are refused; the curved Miura vertex condition P1 ... Pn = I (Theorem 5.1) and
 * odd n refused.  Tolerances: products of a few dozen rotations round to ~1e-14. */
#include "check.h"
#include "curvefold.h"

#include <string.h>

#define PI 3.14159265358979323846

int main(void)
{
  cf_isometry g, h, a, b;
  double e[3] = {0.3, -0.4, 0.866}, z[3] = {0.5, 1.0, -0.2};
  check_int(cf_screw(e, 0.7, 0.25, z, &g), CF_OK, "a screw is built");
  /* powers by squaring against repeated products, negative powers against the inverse */
  cf_isometry_identity(&a);
  for (int i = 0; i < 37; i++) cf_isometry_compose(&a, &g, &a);
  cf_isometry_power(&g, 37, &b);
  check_abs(cf_isometry_distance(&a, &b), 0, 1e-12, "g^37 by squaring equals 37 products (1e-12)");
  cf_isometry_power(&g, -5, &b);
  cf_isometry_power(&g, 5, &h);
  cf_isometry_compose(&b, &h, &a);
  cf_isometry id;
  cf_isometry_identity(&id);
  check_abs(cf_isometry_distance(&a, &id), 0, 1e-13, "g^-5 g^5 = I (1e-13)");
  /* a point on the axis moves by tau along it */
  double zp[3], y[3];
  double ne = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), ze = (z[0] * e[0] + z[1] * e[1] + z[2] * e[2]) / (ne * ne);
  for (int i = 0; i < 3; i++) zp[i] = z[i] - ze * e[i];
  cf_isometry_apply(&g, zp, y);
  double worst = 0;
  for (int i = 0; i < 3; i++) worst = fmax(worst, fabs(y[i] - zp[i] - 0.25 * e[i] / ne));
  check_abs(worst, 0, 1e-14, "the screw moves its axis by tau along it (1e-14)");
  /* parameters back */
  double e2[3], th, ta, z2[3];
  check_int(cf_screw_params(&g, e2, &th, &ta, z2), CF_OK, "the screw's parameters are found");
  check_rel(th, 0.7, 1e-13, "its angle (1e-13)");
  check_rel(ta, 0.25, 1e-13, "its pitch (1e-13)");
  worst = 0;
  for (int i = 0; i < 3; i++) worst = fmax(worst, fabs(e2[i] - e[i] / ne)) + fabs(z2[i] - zp[i]);
  check_abs(worst, 0, 1e-12, "its axis direction and point (1e-12)");
  cf_isometry refl;
  cf_isometry_identity(&refl);
  refl.Q[8] = -1;
  check_int(cf_screw_params(&refl, e2, &th, &ta, z2), CF_EINVAL, "a reflection is not a screw");

  /* helical groups: theta1 = 2 pi/7, tau1 = 0.3; close with (p*, q*) = (3, 2) */
  double th2, ta2;
  check_int(cf_helical_close(2 * PI / 7, 0.3, 3, 2, &th2, &ta2), CF_OK, "the second generator is solved for (3, 2)");
  cf_isometry g1, g2;
  cf_screw(e, 2 * PI / 7, 0.3, z, &g1);
  cf_screw(e, th2, ta2, z, &g2);
  int p, q;
  double resid;
  char msg[300];
  check_int(cf_helical_discrete(&g1, &g2, 12, 1e-12, &p, &q, &resid, msg, sizeof msg), CF_OK,
            "the helical group with those generators is discrete");
  cf_isometry gp, gq;
  cf_isometry_power(&g1, p, &gp);
  cf_isometry_power(&g2, q, &gq);
  cf_isometry_compose(&gp, &gq, &a);
  check_abs(cf_isometry_distance(&a, &id), 0, 1e-12, "g1^p* g2^q* = I: the structure closes on itself (1e-12)");
  /* the group is Abelian: g1 g2 = g2 g1 (what makes matching at two creases enough) */
  cf_isometry_compose(&g1, &g2, &a);
  cf_isometry_compose(&g2, &g1, &b);
  check_abs(cf_isometry_distance(&a, &b), 0, 1e-14, "screws about one axis commute (1e-14)");
  cf_screw(e, th2 + 1e-3, ta2, z, &g2);
  check_int(cf_helical_discrete(&g1, &g2, 12, 1e-12, &p, &q, &resid, msg, sizeof msg), CF_EINVAL,
            "a perturbed (non-discrete) helical group is refused");
  check_true(strstr(msg, "not discrete") != NULL, "with a message saying so");
  double e3[3] = {0, 0, 1};
  cf_screw(e3, th2, ta2, z, &g2);
  check_int(cf_helical_discrete(&g1, &g2, 12, 1e-12, &p, &q, &resid, msg, sizeof msg), CF_EINVAL,
            "generators about different axes are refused");

  /* Miura vertex: P1 P2 is the rotation by 2 angle(b1, b2) about b1 x b2; b3, b4 in the same plane
   * at the opposite angle undo it */
  double bb[4][3] = {{1, 0, 0}, {cos(0.4), sin(0.4), 0}, {cos(1.1), sin(1.1), 0}, {cos(0.7), sin(0.7), 0}};
  check_int(cf_miura_vertex(4, (const double(*)[3])bb, &resid, msg, sizeof msg), CF_OK, "a 4-crease vertex is checked");
  check_abs(resid, 0, 1e-14, "P1 P2 P3 P4 = I for binormals at angles 0, 0.4, 1.1, 0.7 (1e-14)");
  bb[3][0] = cos(0.8), bb[3][1] = sin(0.8);
  cf_miura_vertex(4, (const double(*)[3])bb, &resid, msg, sizeof msg);
  check_true(resid > 0.1, "a vertex whose reflections do not close has P1 ... P4 != I");
  check_int(cf_miura_vertex(3, (const double(*)[3])bb, &resid, msg, sizeof msg), CF_EINVAL, "an odd number of creases is refused");
  check_true(strstr(msg, "even number") != NULL, "with a message asking for an even number");
  return check_summary();
}
