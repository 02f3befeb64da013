/* Frames of the folded crease (docs/THEORY.md section 1): the closed-form helix against CVODES and
 * the Magnus stepper at their tolerances, the Magnus stepper's 4th order, and the drift of
 * orthonormality over a long crease. */
#include "check.h"
#include "curvefold.h"

#include <stdlib.h>
#include <string.h>

static cf_crease make(const char *kappa, const char *tau, double s2)
{
  cf_crease c;
  memset(&c, 0, sizeof c);
  c.s1 = 0;
  c.s2 = s2;
  cf_field_expr(kappa, "st", &c.kappa, NULL, 0);
  cf_field_expr(tau, "st", &c.tau, NULL, 0);
  c.kappa0 = cf_field_const(0.5);
  /* a tilted right-handed initial frame and start point */
  double a = 0.3, b = -0.7;
  double T[3] = {cos(a) * cos(b), sin(a) * cos(b), sin(b)};
  double P[3] = {-sin(a), cos(a), 0};
  memcpy(c.frame_T, T, sizeof T);
  memcpy(c.frame_p, P, sizeof P);
  c.y_start[0] = 1;
  c.y_start[1] = -2;
  c.y_start[2] = 0.5;
  return c;
}

static double dist(const cf_frame_point *a, const cf_frame_point *b)
{
  double m = 0;
  for (int i = 0; i < 3; i++) {
    m = fmax(m, fabs(a->y[i] - b->y[i]));
    m = fmax(m, fabs(a->T[i] - b->T[i]));
    m = fmax(m, fabs(a->p[i] - b->p[i]));
    m = fmax(m, fabs(a->b[i] - b->b[i]));
  }
  return m;
}

static double ortho(const cf_frame_point *f)
{
  const double *v[3] = {f->T, f->p, f->b};
  double m = 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double d = v[i][0] * v[j][0] + v[i][1] * v[j][1] + v[i][2] * v[j][2];
      m = fmax(m, fabs(d - (i == j)));
    }
  return m;
}

static void solve(const cf_crease *c, cf_frame_method m, double rtol, double h, size_t n, const double *s,
                  cf_frame_point *out, long *steps)
{
  cf_frame_opts o;
  cf_frame_opts_default(&o);
  o.method = m;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  o.magnus_h = h;
  o.max_steps = 10000000;
  cf_frame *f;
  cf_status st = cf_frame_alloc(c, &o, &f);
  check_int(st, CF_OK, "the frame solver is created");
  if (st != CF_OK) return;
  st = cf_frame_solve(f, 0.0, n, s, out);
  check_int(st, CF_OK, "the frame is solved");
  if (steps) *steps = cf_frame_get_steps(f);
  cf_frame_free(f);
}

int main(void)
{
  enum { N = 9 };
  double s[N];
  cf_frame_point ref[N], got[N];
  for (int i = 0; i < N; i++) s[i] = 3.0 * i / (N - 1);

  /* constant kappa, tau: the helix is exact; the initial frame is honoured */
  cf_crease c = make("1.7 + 0*s", "-0.6 + 0*s", 3.0);
  cf_crease cc = c;
  cc.kappa = cf_field_const(1.7);
  cc.tau = cf_field_const(-0.6);
  solve(&cc, CF_FRAME_HELIX, 1e-12, 1e-3, N, s, ref, NULL);
  check_abs(fabs(ref[0].y[0] - 1) + fabs(ref[0].y[1] + 2) + fabs(ref[0].y[2] - 0.5), 0, 1e-15,
            "the helix starts at y_start");
  check_abs(fabs(ref[0].T[0] - c.frame_T[0]) + fabs(ref[0].p[1] - c.frame_p[1]), 0, 1e-15,
            "the helix starts with the given frame");
  /* the helix radius kappa/omega^2 and pitch: |y(s) - axis| is constant; check via closed
   * form distance between s = 0 and s: chord^2 = (tau s/omega)^2 + (2 kappa/omega^2 sin(omega s/2))^2 */
  double om = sqrt(1.7 * 1.7 + 0.36);
  for (int i = 1; i < N; i++) {
    double d2 = 0;
    for (int q = 0; q < 3; q++) d2 += (ref[i].y[q] - ref[0].y[q]) * (ref[i].y[q] - ref[0].y[q]);
    double want = pow(0.6 * s[i] / om, 2) + pow(2 * 1.7 / (om * om) * sin(om * s[i] / 2), 2);
    check_rel(d2, want, 1e-13, "the helix chord length matches the helix of paper Sec. 6.2");
    check_abs(ortho(&ref[i]), 0, 1e-14, "the helix frame is orthonormal to rounding");
  }
  const double rtols[] = {1e-6, 1e-8, 1e-10, 1e-12};
  for (int k = 0; k < 4; k++) {
    long steps = 0;
    solve(&c, CF_FRAME_CVODES, rtols[k], 1e-3, N, s, got, &steps);
    double e = 0;
    for (int i = 0; i < N; i++) e = fmax(e, dist(&got[i], &ref[i]));
    printf("cvodes rtol %.0e: max error %.3g, %ld steps\n", rtols[k], e, steps);
    /* global error of a non-stiff Adams solve over 3 arc lengths: within 100 rtol */
    check_abs(e, 0, 100 * rtols[k], "CVODES agrees with the helix within 100 rtol");
  }
  const double hs[] = {0.1, 0.05, 0.025};
  double em[3];
  for (int k = 0; k < 3; k++) {
    solve(&c, CF_FRAME_MAGNUS, 1e-12, hs[k], N, s, got, NULL);
    em[k] = 0;
    for (int i = 0; i < N; i++) em[k] = fmax(em[k], dist(&got[i], &ref[i]));
    printf("magnus h %.3g: max error vs helix %.3g\n", hs[k], em[k]);
  }
  /* constant generator: the frame is exact, the Simpson position is 4th order */
  check_abs(em[2], 0, 1e-7, "Magnus with h = 0.025 agrees with the helix to 1e-7");
  check_abs(log2(em[1] / em[2]), 4.0, 0.3, "Magnus converges at 4th order on the helix");

  /* varying kappa and tau: Magnus order against a tight CVODES reference */
  cf_crease v = make("1.2 + 0.5*sin(3*s)", "0.4*cos(2*s) - 0.1", 3.0);
  solve(&v, CF_FRAME_CVODES, 1e-13, 1e-3, N, s, ref, NULL);
  for (int k = 0; k < 3; k++) {
    solve(&v, CF_FRAME_MAGNUS, 1e-12, hs[k], N, s, got, NULL);
    em[k] = 0;
    for (int i = 0; i < N; i++) em[k] = fmax(em[k], dist(&got[i], &ref[i]));
    printf("magnus h %.3g: max error vs cvodes(1e-13) %.3g\n", hs[k], em[k]);
  }
  check_abs(log2(em[0] / em[1]), 4.0, 0.3, "Magnus converges at 4th order (h 0.1 -> 0.05)");
  check_abs(log2(em[1] / em[2]), 4.0, 0.3, "Magnus converges at 4th order (h 0.05 -> 0.025)");

  /* a long crease (10^3 arc lengths): orthonormality drift */
  cf_crease lg = make("1.2 + 0.5*sin(3*s)", "0.4*cos(2*s) - 0.1", 1000.0);
  double sl[2] = {0, 1000};
  cf_frame_point fl[2];
  solve(&lg, CF_FRAME_MAGNUS, 1e-12, 1e-2, 2, sl, fl, NULL);
  double dm = ortho(&fl[1]);
  solve(&lg, CF_FRAME_CVODES, 1e-8, 1e-3, 2, sl, fl, NULL);
  double dc = ortho(&fl[1]);
  printf("orthonormality drift over 1000 arc lengths: magnus %.3g, cvodes(rtol 1e-8) %.3g\n", dm, dc);
  check_abs(dm, 0, 1e-12, "the Magnus frame stays orthonormal to 1e-12 over 1000 arc lengths");
  check_true(dc > dm, "CVODES drifts more than the Lie-group stepper (measured)");

  cf_crease_clear(&c);
  cf_field_free(cc.kappa);
  cf_field_free(cc.tau);
  cf_crease_clear(&v);
  cf_crease_clear(&lg);
  return check_summary();
}
