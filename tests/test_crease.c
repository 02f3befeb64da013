/* Crease kinematics (docs/THEORY.md section 2) against finite differences, and the reference
 * crease x0(s) (theta0 = heading + int kappa0) against closed forms and GSL quadrature. */
#include "check.h"
#include "curvefold.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <string.h>

/* Central differences with h = 1e-4: truncation h^2 f''' ~ 1e-8, rounding eps/h ~ 1e-12. */
#define H 1e-4
#define TOL_FD 1e-7

static double fresnel_cos(double s, void *p)
{
  (void)p;
  return cos(0.3 + 0.5 * s + 0.5 * s * s);
}
static double fresnel_sin(double s, void *p)
{
  (void)p;
  return sin(0.3 + 0.5 * s + 0.5 * s * s);
}

int main(void)
{
  gsl_set_error_handler_off();
  cf_crease c;
  memset(&c, 0, sizeof c);
  c.s1 = 0;
  c.s2 = 2;
  cf_field_expr("1.5 + 0.3*sin(2*s) + 0.1*t", "st", &c.kappa, NULL, 0);
  cf_field_expr("0.4*cos(s) - 0.2*s*t", "st", &c.tau, NULL, 0);
  cf_field_expr("0.5 + s/4", "s", &c.kappa0, NULL, 0);
  c.heading = 0.3;
  const double t = 0.7;
  for (double s = 0.2; s < 2; s += 0.35) {
    cf_crease_point p, pm, pp;
    check_int(cf_crease_eval(&c, s, t, &p), CF_OK, "the crease folds at this s");
    cf_crease_eval(&c, s - H, t, &pm);
    cf_crease_eval(&c, s + H, t, &pp);
    check_rel(sin(p.gamma), p.kappa0 / p.kappa, 1e-15, "kappa0 = kappa sin(gamma)");
    check_rel(p.cg, cos(p.gamma), 1e-14, "cos(gamma) is consistent with gamma");
    check_abs(p.dgamma, (pp.gamma - pm.gamma) / (2 * H), TOL_FD, "gamma' matches finite differences");
    check_abs(p.ddgamma, (pp.dgamma - pm.dgamma) / (2 * H), TOL_FD, "gamma'' matches finite differences");
    check_abs(p.dkappa, (pp.kappa - pm.kappa) / (2 * H), TOL_FD, "kappa' matches finite differences");
    for (int surface = 1; surface <= 2; surface++) {
      cf_ruling r, rm, rp;
      cf_ruling_eval(&p, surface, &r);
      cf_ruling_eval(&pm, surface, &rm);
      cf_ruling_eval(&pp, surface, &rp);
      check_abs(r.dalpha, (rp.alpha - rm.alpha) / (2 * H), TOL_FD, "alpha' matches finite differences");
      check_true(surface == 1 ? (r.alpha > -3.14159265358979 && r.alpha < 0) : (r.alpha > 0 && r.alpha < 3.14159265358979),
                 "alpha1 is in (-pi, 0) and alpha2 in (0, pi)");
      /* the paper's cot form: cot alpha1 = (rho1 + rho2)/cos g, cot alpha2 = (rho2 - rho1)/cos g */
      double rho1 = p.tau / p.kappa, rho2 = p.dgamma / p.kappa;
      double want = surface == 1 ? (rho1 + rho2) / p.cg : (rho2 - rho1) / p.cg;
      check_rel(cos(r.alpha) / sin(r.alpha), want, 1e-13, "the atan2 form equals the paper's cot form");
      check_rel(r.b, p.kappa0 - r.dalpha, 1e-15, "b = kappa0 - alpha'");
      double w = surface == 1 ? p.tau + p.dgamma : p.dgamma - p.tau;
      check_rel(r.nprime2, p.kappa * p.kappa * p.cg * p.cg + w * w, 1e-15, "|n'|^2 of T section 3");
    }
  }

  /* the reference crease: kappa0 = 0.5 + s, heading 0.3 -> theta0 = 0.3 + 0.5 s + s^2/2 */
  cf_field_free(c.kappa0);
  cf_field_expr("0.5 + s", "s", &c.kappa0, NULL, 0);
  c.start[0] = 1;
  c.start[1] = -1;
  cf_refcrease *r;
  check_int(cf_refcrease_alloc(&c, 0, &r), CF_OK, "the reference crease is built");
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(1000);
  for (double s = 0; s <= 2.0001; s += 0.25) {
    double x0[2], th, ix, iy, ex;
    cf_refcrease_eval(r, s, x0, &th);
    gsl_function fc = {fresnel_cos, NULL}, fs = {fresnel_sin, NULL};
    gsl_integration_qag(&fc, 0, s, 1e-15, 1e-14, 1000, GSL_INTEG_GAUSS61, ws, &ix, &ex);
    gsl_integration_qag(&fs, 0, s, 1e-15, 1e-14, 1000, GSL_INTEG_GAUSS61, ws, &iy, &ex);
    check_abs(th, 0.3 + 0.5 * s + 0.5 * s * s, 1e-14, "theta0 = heading + int kappa0 (Chebyshev)");
    check_abs(x0[0], 1 + ix, 1e-14, "x0 matches GSL quadrature of cos(theta0)");
    check_abs(x0[1], -1 + iy, 1e-14, "y0 matches GSL quadrature of sin(theta0)");
  }
  gsl_integration_workspace_free(ws);
  cf_refcrease_free(r);

  /* constant kappa0: the chord form equals the circle; kappa0 = 0: a straight line */
  cf_field_free(c.kappa0);
  c.kappa0 = cf_field_const(2.0);
  cf_refcrease_alloc(&c, 0, &r);
  for (double s = 0; s <= 2; s += 0.5) {
    double x0[2], th;
    cf_refcrease_eval(r, s, x0, &th);
    /* the circle of radius 1/2 through (1, -1) with tangent angle 0.3 there */
    double cx = 1 - 0.5 * sin(0.3), cy = -1 + 0.5 * cos(0.3);
    check_abs(hypot(x0[0] - cx, x0[1] - cy), 0.5, 1e-15, "constant kappa0: x0 lies on its circle");
    check_abs(atan2(x0[1] - cy, x0[0] - cx), atan2(sin(0.3 + 2 * s - 1.5707963267948966), cos(0.3 + 2 * s - 1.5707963267948966)),
              1e-14, "constant kappa0: x0 moves along the circle at unit speed");
  }
  cf_refcrease_free(r);
  cf_field_free(c.kappa0);
  c.kappa0 = cf_field_const(0.0);
  cf_refcrease_alloc(&c, 0, &r);
  double x0[2], th;
  cf_refcrease_eval(r, 2.0, x0, &th);
  check_abs(x0[0], 1 + 2 * cos(0.3), 1e-15, "kappa0 = 0: a straight line (x)");
  check_abs(x0[1], -1 + 2 * sin(0.3), 1e-15, "kappa0 = 0: a straight line (y)");
  cf_refcrease_free(r);
  cf_crease_clear(&c);

  /* statuses of the kinematics */
  cf_crease d;
  memset(&d, 0, sizeof d);
  d.s1 = 0;
  d.s2 = 1;
  d.kappa = cf_field_const(1.0);
  d.tau = cf_field_const(0.0);
  d.kappa0 = cf_field_const(1.5);
  cf_crease_point p;
  check_int(cf_crease_eval(&d, 0.5, 0, &p), CF_EKAPPA, "|kappa0| > |kappa| is CF_EKAPPA");
  cf_field_free(d.kappa0);
  d.kappa0 = cf_field_const(-1.0);
  check_int(cf_crease_eval(&d, 0.5, 0, &p), CF_EFLAT, "|kappa0| = |kappa| is the flat state");
  cf_field_free(d.kappa);
  d.kappa = cf_field_const(0.0);
  check_int(cf_crease_eval(&d, 0.5, 0, &p), CF_EINFLECT, "kappa = 0 is CF_EINFLECT");
  cf_crease_clear(&d);
  check_true(strcmp(cf_strerror(CF_ECROSS), "rulings cross inside the tile (1 + q <= 0)") == 0,
             "every status has a message");
  check_true(strcmp(cf_strerror((cf_status)1234), "unknown status") == 0, "an unknown status says so");
  return check_summary();
}
