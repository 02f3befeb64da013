/* Euclidean isometries and the group conditions of the paper's group-orbit structures (Sec. 4-5):
 * composition and integer powers of g = (Q|c), x -> Q x + c, with (Q1|c1)(Q2|c2) = (Q1 Q2|c1 + Q1 c2);
 * screws (Q|tau e + (I - Q) z) and their decomposition; the discreteness of helical groups with
 * two generators (p* tau1 + q* tau2 = 0, p* theta1 + q* theta2 = 2 pi, eq. glob_comp), which makes
 * g1^p* g2^q* the identity: the structure closes on itself; and the curved Miura vertex condition
 * of Theorem 5.1, P1 P2 ... Pn = I with P_i = I - 2 b_i (x) b_i and n even. */
#include "orbit/orbit.h"

#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

void cf_isometry_identity(cf_isometry *g)
{
  memset(g, 0, sizeof *g);
  g->Q[0] = g->Q[4] = g->Q[8] = 1.0;
}

void cf_isometry_compose(const cf_isometry *a, const cf_isometry *b, cf_isometry *out)
{
  cf_isometry r;
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      double s = 0;
      for (int k = 0; k < 3; k++) s += a->Q[3 * i + k] * b->Q[3 * k + j];
      r.Q[3 * i + j] = s;
    }
    double s = a->c[i];
    for (int k = 0; k < 3; k++) s += a->Q[3 * i + k] * b->c[k];
    r.c[i] = s;
  }
  *out = r;
}

void cf_isometry_inverse(const cf_isometry *g, cf_isometry *out)
{
  /* (Q|c)^-1 = (Q^T| -Q^T c) */
  cf_isometry r;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) r.Q[3 * i + j] = g->Q[3 * j + i];
  for (int i = 0; i < 3; i++) {
    double s = 0;
    for (int k = 0; k < 3; k++) s -= r.Q[3 * i + k] * g->c[k];
    r.c[i] = s;
  }
  *out = r;
}

void cf_isometry_power(const cf_isometry *g, long p, cf_isometry *out)
{
  /* by squaring: |p| up to 10^6 copies cost 20 products, and the rounding grows like log |p| */
  cf_isometry base, acc;
  if (p < 0) cf_isometry_inverse(g, &base);
  else base = *g;
  unsigned long n = p < 0 ? (unsigned long)(-(p + 1)) + 1u : (unsigned long)p;
  cf_isometry_identity(&acc);
  while (n) {
    if (n & 1u) cf_isometry_compose(&acc, &base, &acc);
    cf_isometry_compose(&base, &base, &base);
    n >>= 1;
  }
  *out = acc;
}

void cf_isometry_apply(const cf_isometry *g, const double x[3], double y[3])
{
  double r[3];
  for (int i = 0; i < 3; i++) r[i] = g->Q[3 * i] * x[0] + g->Q[3 * i + 1] * x[1] + g->Q[3 * i + 2] * x[2] + g->c[i];
  memcpy(y, r, sizeof r);
}

double cf_isometry_distance(const cf_isometry *a, const cf_isometry *b)
{
  double d = 0;
  for (int i = 0; i < 9; i++) d = fmax(d, fabs(a->Q[i] - b->Q[i]));
  for (int i = 0; i < 3; i++) d = fmax(d, fabs(a->c[i] - b->c[i]));
  return d;
}

cf_status cf_screw(const double e_in[3], double theta, double tau, const double z[3], cf_isometry *g)
{
  double n = sqrt(e_in[0] * e_in[0] + e_in[1] * e_in[1] + e_in[2] * e_in[2]);
  if (!(n > 0) || !isfinite(theta) || !isfinite(tau)) return CF_EINVAL;
  double e[3] = {e_in[0] / n, e_in[1] / n, e_in[2] / n}, c = cos(theta), s = sin(theta);
  /* Rodrigues: R = c I + s [e]x + (1 - c) e e^T */
  double K[9] = {0, -e[2], e[1], e[2], 0, -e[0], -e[1], e[0], 0};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) g->Q[3 * i + j] = (i == j ? c : 0) + s * K[3 * i + j] + (1 - c) * e[i] * e[j];
  /* c = tau e + (I - R) z, z taken perpendicular to e */
  double ze = z[0] * e[0] + z[1] * e[1] + z[2] * e[2], zp[3];
  for (int i = 0; i < 3; i++) zp[i] = z[i] - ze * e[i];
  for (int i = 0; i < 3; i++) {
    double Rz = g->Q[3 * i] * zp[0] + g->Q[3 * i + 1] * zp[1] + g->Q[3 * i + 2] * zp[2];
    g->c[i] = tau * e[i] + zp[i] - Rz;
  }
  return CF_OK;
}

cf_status cf_screw_params(const cf_isometry *g, double e[3], double *theta, double *tau, double z[3])
{
  const double *Q = g->Q;
  double det = Q[0] * (Q[4] * Q[8] - Q[5] * Q[7]) - Q[1] * (Q[3] * Q[8] - Q[5] * Q[6]) + Q[2] * (Q[3] * Q[7] - Q[4] * Q[6]);
  if (!(fabs(det - 1) < 1e-9)) return CF_EINVAL; /* a reflection: not a screw */
  /* the axis from the skew part (theta in (0, pi)), or from (Q + I) near theta = pi */
  double w[3] = {Q[7] - Q[5], Q[2] - Q[6], Q[3] - Q[1]};
  double sw = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), tr = Q[0] + Q[4] + Q[8];
  double ct = 0.5 * (tr - 1), st = 0.5 * sw;
  if (sw > 1e-8) {
    for (int i = 0; i < 3; i++) e[i] = w[i] / sw;
  } else if (ct < 0) {
    /* theta = pi: Q + I = 2 e e^T; the largest column */
    int k = 0;
    for (int i = 1; i < 3; i++)
      if (Q[4 * i] > Q[4 * k]) k = i;
    double col[3] = {Q[k] + (k == 0), Q[3 + k] + (k == 1), Q[6 + k] + (k == 2)};
    double n = sqrt(col[0] * col[0] + col[1] * col[1] + col[2] * col[2]);
    for (int i = 0; i < 3; i++) e[i] = col[i] / n;
  } else {
    /* no rotation: a pure translation, the axis along c */
    double n = sqrt(g->c[0] * g->c[0] + g->c[1] * g->c[1] + g->c[2] * g->c[2]);
    if (!(n > 0)) {
      e[0] = 0, e[1] = 0, e[2] = 1;
    } else {
      for (int i = 0; i < 3; i++) e[i] = g->c[i] / n;
    }
  }
  *theta = atan2(st, ct);
  *tau = g->c[0] * e[0] + g->c[1] * e[1] + g->c[2] * e[2];
  /* (I - R) z = c - tau e on the plane perpendicular to e: solve by (I - R)^+ there */
  double r[3];
  for (int i = 0; i < 3; i++) r[i] = g->c[i] - *tau * e[i];
  if (fabs(*theta) < 1e-12) {
    z[0] = z[1] = z[2] = 0;
    return CF_OK;
  }
  /* on the plane, I - R acts as (1 - cos) I - sin [e]x, whose inverse is
   * ((1 - cos) I + sin [e]x) / (2 - 2 cos) */
  double c = cos(*theta), s = sin(*theta), ex[3] = {e[1] * r[2] - e[2] * r[1], e[2] * r[0] - e[0] * r[2], e[0] * r[1] - e[1] * r[0]};
  for (int i = 0; i < 3; i++) z[i] = ((1 - c) * r[i] + s * ex[i]) / (2 - 2 * c);
  return CF_OK;
}

cf_status cf_conformal_params(const cf_isometry *g, double *eta, double e[3], double *theta, double c[3])
{
  const double *Q = g->Q;
  double det = Q[0] * (Q[4] * Q[8] - Q[5] * Q[7]) - Q[1] * (Q[3] * Q[8] - Q[5] * Q[6]) + Q[2] * (Q[3] * Q[7] - Q[4] * Q[6]);
  if (!(det > 0)) return CF_EINVAL;
  double et = cbrt(det);
  cf_isometry r;
  for (int i = 0; i < 9; i++) r.Q[i] = Q[i] / et;
  /* R = Q/eta must be a rotation: R R^T = I to rounding */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double s = 0;
      for (int k = 0; k < 3; k++) s += r.Q[3 * i + k] * r.Q[3 * j + k];
      if (!(fabs(s - (i == j)) < 1e-9)) return CF_EINVAL;
    }
  if (!(fabs(et - 1) > 1e-12)) return CF_EINVAL;
  memset(r.c, 0, sizeof r.c);
  double tau, z[3];
  if (cf_screw_params(&r, e, theta, &tau, z) != CF_OK) return CF_EINVAL;
  /* c = (I - Q)^-1 t by Cramer's rule: I - eta R has eigenvalues 1 - eta e^(i phi), none zero */
  double A[9];
  for (int i = 0; i < 9; i++) A[i] = (i % 4 == 0) - Q[i];
  double dA = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) + A[2] * (A[3] * A[7] - A[4] * A[6]);
  if (!(fabs(dA) > 1e-300)) return CF_EINVAL;
  for (int k = 0; k < 3; k++) {
    double B[9];
    memcpy(B, A, sizeof B);
    for (int i = 0; i < 3; i++) B[3 * i + k] = g->c[i];
    c[k] = (B[0] * (B[4] * B[8] - B[5] * B[7]) - B[1] * (B[3] * B[8] - B[5] * B[6]) + B[2] * (B[3] * B[7] - B[4] * B[6])) / dA;
  }
  *eta = et;
  return CF_OK;
}

cf_status cf_helical_discrete(const cf_isometry *g1, const cf_isometry *g2, int maxpq, double tol, int *p_out, int *q_out,
                              double *resid, char *msg, size_t len)
{
  double e1[3], e2[3], z1[3], z2[3], th1, th2, ta1, ta2;
  if (cf_screw_params(g1, e1, &th1, &ta1, z1) != CF_OK || cf_screw_params(g2, e2, &th2, &ta2, z2) != CF_OK) {
    if (msg) snprintf(msg, len, "a generator is not a screw (det Q = -1)");
    return CF_EINVAL;
  }
  /* a common axis: parallel directions through a common line */
  double dot = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
  if (dot < 0) {
    for (int i = 0; i < 3; i++) e2[i] = -e2[i];
    th2 = -th2, ta2 = -ta2;
    dot = -dot;
  }
  double zd = 0;
  for (int i = 0; i < 3; i++) zd = fmax(zd, fabs(z1[i] - z2[i]));
  if (!(1 - dot < 1e-12) || (fabs(th1) > 1e-12 && fabs(th2) > 1e-12 && zd > 1e-9)) {
    if (msg) snprintf(msg, len, "the generators do not share an axis (directions at %.3g rad, axis points %.3g apart)",
                      acos(fmin(1.0, dot)), zd);
    return CF_EINVAL;
  }
  /* the smallest (p, q) with p theta1 + q theta2 in 2 pi Z \ {0} and p tau1 + q tau2 = 0: g1^p g2^q
   * is then the identity (the rolled-up sheet closes without a seam).  The angles are defined
   * modulo 2 pi, so the paper's "= 2 pi" is this up to the choice of theta1, theta2 */
  double best = INFINITY;
  int bp = 0, bq = 0, found = 0, fp = 0, fq = 0;
  for (int p = -maxpq; p <= maxpq; p++)
    for (int q = -maxpq; q <= maxpq; q++) {
      if (p == 0 && q == 0) continue;
      double tot = p * th1 + q * th2, turns = round(tot / (2 * CF_PI));
      if (turns == 0) continue; /* no turn about the axis: not a rolled-up closure */
      double rt = fabs(tot - 2 * CF_PI * turns), rs = fabs(p * ta1 + q * ta2);
      double r = fmax(rt, rs / fmax(fabs(ta1) + fabs(ta2), 1e-300));
      if (r < best - 1e-15) best = r, bp = p, bq = q;
      /* among the closing pairs the one of fewest copies (then p > 0) */
      if (r <= tol && (!found || abs(p) + abs(q) < abs(fp) + abs(fq) ||
                       (abs(p) + abs(q) == abs(fp) + abs(fq) && p > fp)))
        found = 1, fp = p, fq = q;
    }
  if (found) bp = fp, bq = fq;
  *p_out = bp;
  *q_out = bq;
  *resid = best;
  if (!found) {
    if (msg)
      snprintf(msg, len, "the helical group is not discrete: no |p|, |q| <= %d with p theta1 + q theta2 in 2 pi Z and "
               "p tau1 + q tau2 = 0 (best p = %d, q = %d misses by %.3g); expected generators that close",
               maxpq, bp, bq, best);
    return CF_EINVAL;
  }
  return CF_OK;
}

cf_status cf_helical_close(double theta1, double tau1, int p, int q, double *theta2, double *tau2)
{
  if (q == 0 || !isfinite(theta1) || !isfinite(tau1)) return CF_EINVAL;
  *theta2 = (2 * CF_PI - p * theta1) / q;
  *tau2 = -p * tau1 / q;
  return CF_OK;
}

cf_status cf_miura_vertex(size_t n, const double (*b)[3], double *resid, char *msg, size_t len)
{
  *resid = INFINITY;
  if (n < 2 || n % 2) {
    if (msg) snprintf(msg, len, "%zu creases meet at the vertex; expected an even number >= 2 (Theorem 5.1: a product of "
                      "reflections is a rotation only for even n)", n);
    return CF_EINVAL;
  }
  double M[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (size_t i = 0; i < n; i++) {
    double nb = sqrt(b[i][0] * b[i][0] + b[i][1] * b[i][1] + b[i][2] * b[i][2]);
    if (!(nb > 0)) {
      if (msg) snprintf(msg, len, "binormal %zu is zero; expected a unit vector", i + 1);
      return CF_EINVAL;
    }
    double u[3] = {b[i][0] / nb, b[i][1] / nb, b[i][2] / nb}, P[9], R[9];
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) P[3 * r + c] = (r == c) - 2 * u[r] * u[c];
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) {
        double s = 0;
        for (int k = 0; k < 3; k++) s += M[3 * r + k] * P[3 * k + c];
        R[3 * r + c] = s;
      }
    memcpy(M, R, sizeof M);
  }
  double r = 0;
  for (int i = 0; i < 9; i++) r = fmax(r, fabs(M[i] - (i % 4 == 0)));
  *resid = r;
  return CF_OK;
}

/* ---------------------------------------------------------------- plane helpers (structures, vertices) */
cf_status cf_plane_axes(const double a1[3], const double a2[3], double p1[3], double p2[3], double n[3], const char *what,
                        char *msg, size_t len)
{
  double n1 = sqrt(a1[0] * a1[0] + a1[1] * a1[1] + a1[2] * a1[2]);
  if (!(n1 > 0)) {
    if (msg) snprintf(msg, len, "the %s plane's first axis is zero", what);
    return CF_EINVAL;
  }
  for (int i = 0; i < 3; i++) p1[i] = a1[i] / n1;
  double pp = a2[0] * p1[0] + a2[1] * p1[1] + a2[2] * p1[2];
  for (int i = 0; i < 3; i++) p2[i] = a2[i] - pp * p1[i];
  double n2 = sqrt(p2[0] * p2[0] + p2[1] * p2[1] + p2[2] * p2[2]);
  if (!(n2 > 1e-12)) {
    if (msg) snprintf(msg, len, "the %s plane's axes are parallel; expected two directions spanning a plane", what);
    return CF_EINVAL;
  }
  for (int i = 0; i < 3; i++) p2[i] /= n2;
  n[0] = p1[1] * p2[2] - p1[2] * p2[1], n[1] = p1[2] * p2[0] - p1[0] * p2[2], n[2] = p1[0] * p2[1] - p1[1] * p2[0];
  return CF_OK;
}

void cf_planar_jet(const cf_field *X, const cf_field *Y, const double origin[3], const double p1[3], const double p2[3],
                   double s, double t, double y[3], double d1[3], double d2[3])
{
  double a[3], b[3];
  cf_field_eval(X, s, t, 2, a);
  cf_field_eval(Y, s, t, 2, b);
  for (int i = 0; i < 3; i++) {
    y[i] = origin[i] + a[0] * p1[i] + b[0] * p2[i];
    d1[i] = a[1] * p1[i] + b[1] * p2[i];
    d2[i] = a[2] * p1[i] + b[2] * p2[i];
  }
}
