/* Curved Miura vertices whose rulings close into loops (paper Sec. 5, Theorem 5.1, Algorithm 6):
 * n creases meet at a vertex, the points of the creases with the same s are joined by the tiles'
 * straight rulings, the creases are space curves (not planar) and the tiles general developables.
 *
 * Unknowns.  Tile j (between creases j and j+1, mod n) has the unit normal N_j(s), the image of the
 * sheet's +z.  Crease k runs along T_k = sig_k (N_(k-1) x N_k)/|N_(k-1) x N_k| (it lies in both
 * tiles) at the speed c_k: y_k' = c_k T_k, y_k(0) = 0.  Tile j is the ruled surface (1 - v) y_j +
 * v y_(j+1); its ruling e_j = y_(j+1) - y_j stays in the tile (N_j.e_j = 0) and the tile is
 * developable (its normal is constant along the ruling) exactly when N_j'.e_j = 0, so N_j' = beta_j
 * m_j with m_j = N_j x r_j, r_j = e_j/|e_j|: the normal turns about the ruling.
 *
 * Crease developability (the paper's condition (N_k x N_(k-1)).(N_k' + N_(k-1)') = 0: the flat
 * crease is the same curve seen from both tiles) is beta_k T_k.m_k + beta_(k-1) T_k.m_(k-1) = 0:
 * beta_k = rho_k beta_(k-1), rho_k = -(T_k.m_(k-1))/(T_k.m_k), the ratio of the sines of the angles
 * the two rulings make with the crease.  The bending beta_0 = bend(s) is given and creases 1..n-1
 * fix the other tiles' rates; crease 0 is developable when the loop condition G = rho_0 rho_1 ...
 * rho_(n-1) = 1 holds.  For a convex loop every rho_k < 0, so G = 1 needs n even (Theorem 5.1's
 * even n).  On the tangent cone G = 1 for any loop (the law of sines in the triangles vertex, x_k,
 * x_(k+1): a Ceva identity).  On four creases the flow keeps it: with all four speeds given,
 * |G - 1| stays at rounding (1e-11 over the runs of test_loops; its first-order term vanishes
 * identically; we have no proof, so every build measures it and the validation demands <= 1e-9,
 * with the developability at crease 0 and Theorem 5.1 checked apart).  So the free data are the
 * four speeds (one of them a choice of parameter) and the bending, beside the tangent cone.  On
 * six creases G - 1 grows at first order, and no single speed removes that term: n = 4 only.
 *
 * Start.  At s = 0 the creases leave the vertex along the tangent cone: a degree-n vertex of
 * straight creases with the flat sector angles and n - 3 fold angles (the last crease solved on two
 * circles of the sphere: the branch).  The integration starts at s0 = 1e-7 length from the cone's
 * second-order Taylor state (error O(s0^3) in the creases, O(s0^2) in the normals).
 *
 * Energy, exactly (the log form): the tile's curvature is k = -beta_j/(X_s.m_j), X_s.m_j = (1 - v) a_j
 * + v b_j with a_j = c_j T_j.m_j, b_j = c_(j+1) T_(j+1).m_j, the area element |X_s.m_j| |e_j| ds dv,
 * so E_j = (Em h_j^3/24) int beta_j^2 |e_j| (ln|b_j| - ln|a_j|)/(|b_j| - |a_j|) ds, integrated with
 * the state (a CVODES quadrature component); a_j and b_j of opposite signs mean crossing rulings.
 *
 * The flat sheet is integrated beside it, from the creases' geodesic curvature seen from tile k:
 * x_k' = c_k (cos th_k, sin th_k), th_k' = T_k'.(N_k x T_k), th_k(0) = the sector angles' sums; the
 * check compares the tiles' first fundamental forms on both (an independent test of the isometry).
 *
 * A given flat sheet (lsheet).  Everything above is linear in the bending, so th_k' = beta_0 g_k
 * with g_k the rates at beta_0 = 1.  Given the flat creases' curvatures k_k(sigma) against their arc
 * lengths sigma_k (integrated with the state), beta_0 = k_0(s)/g_0 with c_0 = 1 and c_k = beta_0
 * g_k/k_k(sigma_k): the folded creases develop onto the given curves, and the fold of the tangent
 * cone moves this one sheet (its folding motion; the rulings move across it as it folds). */
#include "orbit/orbit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LMAX CF_MIURA_MAX
#define LNP 513 /* grid points in s */

/* (I - u u) a / d */
static void perp(const double u[3], const double a[3], double d, double o[3])
{
  double k = cf_dot3(u, a);
  for (int i = 0; i < 3; i++) o[i] = (a[i] - k * u[i]) / d;
}
/* Rodrigues: a rotated by angle about the unit axis u */
static void rotate(const double u[3], double angle, const double a[3], double o[3])
{
  double ua[3], c = cos(angle), s = sin(angle), k = cf_dot3(u, a);
  cf_cross3(u, a, ua);
  for (int i = 0; i < 3; i++) o[i] = c * a[i] + s * ua[i] + (1 - c) * k * u[i];
}
/* int_0^1 dv / ((1 - v) a + v b), a, b > 0 */
static double loglen(double a, double b)
{
  double d = (b - a) / a;
  return fabs(d) < 1e-300 ? 1 / a : log1p(d) / (b - a);
}

/* the state vector: y (3n), N (3n), flat x (2n), th (n), energy (n), arc length (n) */
#define OY(k) (3 * (k))
#define ON(n, j) (3 * (n) + 3 * (j))
#define OX(n, k) (6 * (n) + 2 * (k))
#define OT(n, k) (8 * (n) + (k))
#define OE(n, j) (9 * (n) + (j))
#define OS(n, k) (10 * (n) + (k)) /* the creases' arc lengths */
#define DIM(n) (11 * (n))

typedef struct {
  const cf_miura *m;
  int n;
  double sig[LMAX];
  double fail_s;
  cf_status code; /* why eval stopped: CF_EFLAT (a crease unfolds), CF_ECROSS (rulings meet), CF_EINVAL */
  char why[240];
} lctx;

typedef struct {
  double T[LMAX][3], r[LMAX][3], mm[LMAX][3], dN[LMAX][3], dT[LMAX][3], u[LMAX];
  double e[LMAX], rho[LMAX], beta[LMAX], c[LMAX], a[LMAX], b[LMAX], dth[LMAX];
  double num[LMAX], den[LMAX];
  double G, lam, density[LMAX];
} lstate;

static double field0(const cf_field *f, double s, double t, int order)
{
  double d[3] = {0, 0, 0};
  cf_field_eval(f, s, t, order, d);
  return d[order];
}

static int tile_rates(lctx *L, double s, lstate *S);

/* A given flat sheet (lsheet): the rates above were taken with beta_0 = 1, and everything is linear
 * in it, so th_k' = beta_0 g_k.  The flat creases' curvatures fix beta_0 = khat_0(s)/g_0 (c_0 = 1)
 * and the speeds c_k = beta_0 g_k/khat_k(sigma_k): the folded creases develop onto the given ones. */
static int sheet_rates(lctx *L, double s, const double *X, lstate *S)
{
  const cf_miura *m = L->m;
  int n = L->n;
  double kh[LMAX] = {0};
  for (int k = 0; k < n; k++) {
    double sig = X[OS(n, k)];
    kh[k] = field0(m->flatk[k], sig, m->t, 0);
    if (!(fabs(kh[k]) > 1e-12) || !isfinite(kh[k])) {
      snprintf(L->why, sizeof L->why, "vertex.loops.flat.%d = %.9g at arc length %.9g (s=%.9g); expected a curvature "
               "!= 0 (a straight piece of a flat crease leaves its speed undetermined)", k, kh[k], sig, s);
      L->code = CF_EINVAL;
      return 1;
    }
  }
  if (!(fabs(S->dth[0]) > 1e-300)) {
    snprintf(L->why, sizeof L->why, "crease 1 cannot curve at s=%.9g (its tiles do not bend it)", s);
    L->code = CF_EINVAL;
    return 1;
  }
  double lam = kh[0] / S->dth[0];
  S->lam = lam;
  for (int k = 0; k < n; k++) {
    S->beta[k] *= lam, S->dth[k] *= lam;
    for (int i = 0; i < 3; i++) S->dN[k][i] *= lam, S->dT[k][i] *= lam;
  }
  S->c[0] = 1;
  for (int k = 1; k < n; k++) {
    S->c[k] = S->dth[k] / kh[k];
    if (!(S->c[k] > 0) || !isfinite(S->c[k])) {
      snprintf(L->why, sizeof L->why, "the sheet cannot fold so at s=%.9g: crease %d would have to run backwards (its "
               "flat curvature %.6g has the other sign than the fold gives it: with crease 1's it must be %s)", s, k + 1,
               kh[k], S->dth[k] > 0 ? "positive" : "negative");
      L->code = CF_ECROSS;
      return 1;
    }
  }
  return tile_rates(L, s, S);
}

/* everything at the state X (s > 0; at s = 0 the cone at unit scale): 0, or 1 with L->why set */
static int eval(lctx *L, double s, const double *X, lstate *S)
{
  const cf_miura *m = L->m;
  int n = L->n;
  for (int k = 0; k < n; k++) {
    const double *Nm = X + ON(n, (k + n - 1) % n), *Nk = X + ON(n, k);
    double u[3];
    cf_cross3(Nm, Nk, u);
    S->u[k] = cf_norm3(u);
    if (!(S->u[k] > 1e-4)) { /* a fold below 1e-4 rad: the crease is gone (and the steps would shrink to nothing) */
      if (cf_dot3(Nm, Nk) > 0)
        snprintf(L->why, sizeof L->why, "crease %d unfolds at s=%.9g (its fold angle falls to 0)", k + 1, s);
      else
        snprintf(L->why, sizeof L->why, "crease %d folds flat at s=%.9g (its fold angle reaches 180 degrees: the tiles "
                 "lie on each other)", k + 1, s);
      L->code = CF_EFLAT;
      return 1;
    }
    for (int i = 0; i < 3; i++) S->T[k][i] = L->sig[k] * u[i] / S->u[k];
  }
  for (int j = 0; j < n; j++) {
    const double *y0 = X + OY(j), *y1 = X + OY((j + 1) % n);
    double e[3] = {y1[0] - y0[0], y1[1] - y0[1], y1[2] - y0[2]};
    S->e[j] = cf_norm3(e);
    if (!(S->e[j] > 0)) {
      snprintf(L->why, sizeof L->why, "the ruling of tile %d has no length at s=%.9g", j + 1, s);
      L->code = CF_EINVAL;
      return 1;
    }
    for (int i = 0; i < 3; i++) S->r[j][i] = e[i] / S->e[j];
    cf_cross3(X + ON(n, j), S->r[j], S->mm[j]);
  }
  S->G = 1;
  for (int k = 0; k < n; k++) {
    int km = (k + n - 1) % n;
    S->num[k] = cf_dot3(S->T[k], S->mm[km]);
    S->den[k] = cf_dot3(S->T[k], S->mm[k]);
    if (!(fabs(S->den[k]) > 1e-9) || !(fabs(S->num[k]) > 1e-9)) {
      snprintf(L->why, sizeof L->why, "a ruling runs along crease %d at s=%.9g (the loop is not transversal)", k + 1, s);
      L->code = CF_EINVAL;
      return 1;
    }
    S->rho[k] = -S->num[k] / S->den[k];
    S->G *= S->rho[k];
  }
  S->lam = m->lsheet ? 1 : m->lbscale * field0(m->bend, s, m->t, 0);
  if (!isfinite(S->lam)) {
    snprintf(L->why, sizeof L->why, "vertex.loops.bending is not finite at s=%.9g", s);
    L->code = CF_EINVAL;
    return 1;
  }
  S->beta[0] = S->lam;
  for (int k = 1; k < n; k++) S->beta[k] = S->rho[k] * S->beta[k - 1];
  for (int j = 0; j < n; j++)
    for (int i = 0; i < 3; i++) S->dN[j][i] = S->beta[j] * S->mm[j][i];
  for (int k = 0; k < n; k++) {
    int km = (k + n - 1) % n;
    double a1[3], a2[3], up[3];
    cf_cross3(S->dN[km], X + ON(n, k), a1);
    cf_cross3(X + ON(n, km), S->dN[k], a2);
    for (int i = 0; i < 3; i++) up[i] = L->sig[k] * (a1[i] + a2[i]);
    perp(S->T[k], up, S->u[k], S->dT[k]);
    double nt[3];
    cf_cross3(X + ON(n, k), S->T[k], nt);
    S->dth[k] = cf_dot3(S->dT[k], nt);
  }
  if (m->lsheet) return sheet_rates(L, s, X, S);
  for (int k = 0; k < n; k++) {
    S->c[k] = m->lscale[k] * field0(m->speedf[k], s, m->t, 0);
    if (!(S->c[k] > 0) || !isfinite(S->c[k])) {
      snprintf(L->why, sizeof L->why, "vertex.loops.speeds.%d = %.9g at s=%.9g; expected a speed > 0", k, S->c[k], s);
      L->code = CF_EINVAL;
      return 1;
    }
  }
  return tile_rates(L, s, S);
}

/* the tiles' X_s.m at both creases and the energy densities, once the speeds are known */
static int tile_rates(lctx *L, double s, lstate *S)
{
  int n = L->n;
  for (int j = 0; j < n; j++) {
    int j1 = (j + 1) % n;
    S->a[j] = S->c[j] * cf_dot3(S->T[j], S->mm[j]);
    S->b[j] = S->c[j1] * cf_dot3(S->T[j1], S->mm[j]);
    /* X_s.m_j vanishing inside the tile: the curvature -beta/(X_s.m) blows up there (the edge of
     * regression enters the tile); refused once it is 1e-4 of the speeds, before the steps shrink */
    double cmin = fmin(S->c[j], S->c[j1]) * 1e-4;
    if (!(S->a[j] * S->b[j] > 0) || !(fabs(S->a[j]) > cmin) || !(fabs(S->b[j]) > cmin)) {
      snprintf(L->why, sizeof L->why, "the rulings of tile %d meet at s=%.9g (the tile's curvature grows without bound "
               "there: the edge of regression reaches it); expected %s", j + 1, s,
               L->m->lsheet ? "other flat curvatures or a smaller fold" : "less bending or other speeds");
      L->code = CF_ECROSS;
      return 1;
    }
    double a = fabs(S->a[j]), b = fabs(S->b[j]);
    S->density[j] = S->beta[j] * S->beta[j] * S->e[j] * loglen(a, b);
  }
  return 0;
}

static int rhs(double s, const double *X, double *dX, void *data)
{
  lctx *L = data;
  lstate S;
  int n = L->n;
  if (eval(L, s, X, &S)) {
    L->fail_s = s;
    return 1;
  }
  for (int k = 0; k < n; k++) {
    for (int i = 0; i < 3; i++) dX[OY(k) + i] = S.c[k] * S.T[k][i], dX[ON(n, k) + i] = S.dN[k][i];
    double th = X[OT(n, k)];
    dX[OX(n, k)] = S.c[k] * cos(th), dX[OX(n, k) + 1] = S.c[k] * sin(th);
    dX[OT(n, k)] = S.dth[k];
    dX[OS(n, k)] = S.c[k];
    dX[OE(n, k)] = S.density[k];
  }
  return 0;
}

static double sec_scale(const cf_miura *m, int j)
{
  double h = m->hsec[j] > 0 ? m->hsec[j] : m->thickness;
  return m->modulus * h * h * h / 24.0;
}

/* The tangent cone: a degree-n vertex of straight creases T_k, tile normals N_j (tile 0 in the
 * plane z = 0 with crease 0 along x), the flat sector angles, folds lfold[1..n-3] about creases
 * 1..n-3, crease n-1 at its two angles from creases n-2 and 0 (the branch picks the side). */
static int cone(const cf_miura *m, double T[][3], double N[][3], char *msg, size_t len)
{
  int n = m->n;
  memset(T, 0, sizeof(double[3]) * (size_t)n);
  memset(N, 0, sizeof(double[3]) * (size_t)n);
  T[0][0] = 1, N[0][2] = 1;
  for (int k = 0; k + 1 <= n - 2; k++) {
    double nt[3];
    cf_cross3(N[k], T[k], nt);
    for (int i = 0; i < 3; i++) T[k + 1][i] = cos(m->sector[k]) * T[k][i] + sin(m->sector[k]) * nt[i];
    if (k + 1 <= n - 3) rotate(T[k + 1], m->lfold[k + 1], N[k], N[k + 1]);
  }
  const double *a = T[n - 2], *b = T[0];
  double g = cf_dot3(a, b), ca = cos(m->sector[n - 2]), cb = cos(m->sector[n - 1]), det = 1 - g * g;
  if (!(det > 1e-12)) {
    snprintf(msg, len, "vertex.loops: creases %d and 1 of the tangent cone are parallel; expected other folds", n - 1);
    return 1;
  }
  double p = (ca - g * cb) / det, q = (cb - g * ca) / det, w[3], axb[3];
  for (int i = 0; i < 3; i++) w[i] = p * a[i] + q * b[i];
  double r2 = 1 - cf_dot3(w, w);
  if (r2 < -1e-12) {
    snprintf(msg, len, "vertex.loops.fold: no tangent cone with this fold: crease %d cannot make its sector angles "
             "with creases %d and 1 (they are %.6g rad apart); expected a smaller fold or other sectors", n, n - 1,
             acos(fmax(-1, fmin(1, g))));
    return 1;
  }
  cf_cross3(a, b, axb);
  double an = cf_norm3(axb), rr = sqrt(fmax(0, r2)) * (m->lbranch < 0 ? -1 : 1);
  for (int i = 0; i < 3; i++) T[n - 1][i] = w[i] + rr * axb[i] / an;
  double t1[3], t2[3];
  cf_cross3(T[n - 2], T[n - 1], t1);
  cf_cross3(T[n - 1], T[0], t2);
  double l1 = cf_norm3(t1), l2 = cf_norm3(t2);
  for (int i = 0; i < 3; i++) N[n - 2][i] = t1[i] / l1, N[n - 1][i] = t2[i] / l2;
  return 0;
}

/* the signed fold angle at crease k: from N_(k-1) to N_k about T_k */
static double fold_angle(const double Nm[3], const double Nk[3], const double T[3])
{
  double u[3];
  cf_cross3(Nm, Nk, u);
  return atan2(cf_dot3(u, T), cf_dot3(Nm, Nk));
}

/* the Taylor state at s0 from the cone (S0: the cone's rates, its speeds in S0->c) */
static void taylor(const lctx *L, const double T[][3], const double N[][3], const lstate *S0, const double *dc,
                   double s0, double *X)
{
  const cf_miura *m = L->m;
  int n = L->n;
  double th0 = 0;
  for (int k = 0; k < n; k++) {
    double c = S0->c[k];
    for (int i = 0; i < 3; i++) {
      X[OY(k) + i] = s0 * c * T[k][i] + 0.5 * s0 * s0 * (dc[k] * T[k][i] + c * S0->dT[k][i]);
      X[ON(n, k) + i] = N[k][i] + s0 * S0->dN[k][i];
    }
    double l = cf_norm3(X + ON(n, k));
    for (int i = 0; i < 3; i++) X[ON(n, k) + i] /= l;
    double ct = cos(th0), st = sin(th0);
    X[OX(n, k)] = s0 * c * ct + 0.5 * s0 * s0 * (dc[k] * ct - c * S0->dth[k] * st);
    X[OX(n, k) + 1] = s0 * c * st + 0.5 * s0 * s0 * (dc[k] * st + c * S0->dth[k] * ct);
    X[OT(n, k)] = th0 + s0 * S0->dth[k];
    X[OE(n, k)] = 0;
    X[OS(n, k)] = s0 * c + 0.5 * s0 * s0 * dc[k];
    th0 += m->sector[k];
  }
}

/* a build's working state: the context, the tangent cone (T, N), the rates at the vertex (S0) and
 * at the last point evaluated (S), the integrated states (out, DIM(n) a grid point) and the energy
 * densities (dens, n a grid point) */
typedef struct {
  lctx L;
  double T[LMAX][3], N[LMAX][3];
  lstate S0, S;
  double *out, *dens;
} lbuild;

/* the data a vertex with loops needs: four creases, their speeds (or flat curvatures), the bending */
static cf_status loops_inputs(const cf_miura *m, char *msg, size_t len)
{
  int n = m->n;
  if (n != 4) {
    /* n odd: the loop cannot close (every rho_k < 0); n >= 6: the flow does not keep G = 1 (|G - 1|
     * = 0.28 on a six-crease vertex), one speed would have to be solved from it, singular at V */
    snprintf(msg, len, "vertex.loops: %d creases; expected 4 (a loop of an odd number cannot close; for six or more "
             "the loop condition fixes a speed, which is not built)", n);
    return CF_EINVAL;
  }
  for (int k = 0; k < n; k++)
    if (m->lsheet ? !m->flatk[k] : !m->speedf[k]) {
      snprintf(msg, len, "vertex.loops.%s has no entry %d; expected %d", m->lsheet ? "flat" : "speeds", k, n);
      return CF_EINVAL;
    }
  if (!m->lsheet && !m->bend) {
    snprintf(msg, len, "vertex.loops.bending is missing");
    return CF_EINVAL;
  }
  return CF_OK;
}

/* the flat sector angles: n - 1 given in (0, pi), the last the rest of 2 pi, also in (0, pi) */
static cf_status loops_sectors(cf_miura *m, char *msg, size_t len)
{
  int n = m->n;
  double sum = 0;
  for (int k = 0; k < n - 1; k++) {
    if (!(m->sector[k] > 0 && m->sector[k] < CF_PI)) {
      snprintf(msg, len, "vertex.loops.sectors.%d = %.9g; expected an angle in (0, pi)", k, m->sector[k]);
      return CF_EINVAL;
    }
    sum += m->sector[k];
  }
  m->sector[n - 1] = 2 * CF_PI - sum;
  if (!(m->sector[n - 1] > 1e-9 && m->sector[n - 1] < CF_PI)) {
    snprintf(msg, len, "vertex.loops.sectors sum to %.9g, which leaves %.9g rad for the last sector; expected it in (0, pi) "
             "(the sectors make 2 pi)", sum, m->sector[n - 1]);
    return CF_EINVAL;
  }
  return CF_OK;
}

/* the creases' length, one cell, and the fold now (as the folding time's function: t moves the
 * vertex) */
static cf_status loops_extent(cf_miura *m, char *msg, size_t len)
{
  if (!(m->length > 0) || !isfinite(m->length)) {
    snprintf(msg, len, "vertex.loops.length = %.9g; expected a finite length > 0", m->length);
    return CF_EINVAL;
  }
  if (m->copies != 1) {
    snprintf(msg, len, "vertex.copies = %d with loops; expected one cell (a vertex with loops does not stack)", m->copies);
    return CF_EINVAL;
  }
  if (m->foldf) {
    m->lfold[1] = field0(m->foldf, m->t, 0, 0); /* its one variable, t, is the first argument */
    if (!isfinite(m->lfold[1])) {
      snprintf(msg, len, "vertex.loops.fold is not finite at t=%.9g", m->t);
      return CF_EINVAL;
    }
  }
  return CF_OK;
}

/* the tangent cone, the creases' signs sig_k in it (every crease folded) and their fold angles */
static cf_status cone_folds(cf_miura *m, lbuild *B, char *msg, size_t len)
{
  int n = m->n;
  if (cone(m, B->T, B->N, msg, len)) return CF_EINVAL;
  memset(&B->L, 0, sizeof B->L);
  B->L.m = m, B->L.n = n;
  for (int k = 0; k < n; k++) {
    double u[3];
    cf_cross3(B->N[(k + n - 1) % n], B->N[k], u);
    if (!(cf_norm3(u) > 1e-6)) {
      snprintf(msg, len, "vertex.loops: crease %d is not folded in the tangent cone (its tiles are coplanar); expected "
               "every crease folded", k + 1);
      return CF_EINVAL;
    }
    B->L.sig[k] = cf_dot3(u, B->T[k]) > 0 ? 1 : -1;
    m->fold[k] = fold_angle(B->N[(k + n - 1) % n], B->N[k], B->T[k]);
  }
  return CF_OK;
}

/* the loop at unit scale, y_k = c_k T_k, into the state Xc */
static void loop_at(int n, const double T[][3], const double c[], double *Xc)
{
  for (int k = 0; k < n; k++)
    for (int i = 0; i < 3; i++) Xc[OY(k) + i] = c[k] * T[k][i];
}

/* the cone's rates for the loop in Xc into S0 */
static cf_status vertex_rates(lctx *L, const double *Xc, lstate *S0, char *msg, size_t len)
{
  if (eval(L, 0, Xc, S0)) {
    snprintf(msg, len, "vertex.loops: at the vertex: %s", L->why);
    return L->code;
  }
  return CF_OK;
}

/* the Jacobian of F(c) - c in c_1 .. c_(n-1) by forward differences (steps 1e-7 c_a) about the
 * loop c0 (in Xc, F0 its residual); nonzero when a neighbouring loop does not evaluate */
static int speed_jacobian(lbuild *B, double c0[], double *Xc, const double F0[], double J[][LMAX])
{
  int n = B->L.n, bad = 0;
  for (int a = 1; a < n && !bad; a++) {
    double h = 1e-7 * c0[a], cs = c0[a];
    c0[a] = cs + h;
    for (int i = 0; i < 3; i++) Xc[OY(a) + i] = c0[a] * B->T[a][i];
    lstate Sh;
    bad = eval(&B->L, 0, Xc, &Sh);
    c0[a] = cs;
    for (int i = 0; i < 3; i++) Xc[OY(a) + i] = c0[a] * B->T[a][i];
    if (!bad)
      for (int k = 1; k < n; k++) J[k - 1][a - 1] = (Sh.c[k] - c0[k] - (k == a ? h : 0) - F0[k]) / h;
  }
  return bad;
}

/* solve J x = r, the solution into r (Gauss with partial pivoting on the q x q system); nonzero
 * when J is singular */
static int gauss(int q, double J[][LMAX], double r[])
{
  for (int col = 0; col < q; col++) {
    int piv = col;
    for (int row = col + 1; row < q; row++)
      if (fabs(J[row][col]) > fabs(J[piv][col])) piv = row;
    if (!(fabs(J[piv][col]) > 1e-300)) return 1;
    for (int k = 0; k < q; k++) {
      double t = J[col][k];
      J[col][k] = J[piv][k], J[piv][k] = t;
    }
    double t = r[col];
    r[col] = r[piv], r[piv] = t;
    for (int row = col + 1; row < q; row++) {
      double f = J[row][col] / J[col][col];
      for (int k = col; k < q; k++) J[row][k] -= f * J[col][k];
      r[row] -= f * r[col];
    }
  }
  for (int row = q - 1; row >= 0; row--) {
    for (int k = row + 1; k < q; k++) r[row] -= J[row][k] * r[k];
    r[row] /= J[row][row];
  }
  return 0;
}

/* the Newton step r on c_1 .. c_(n-1), shortened to keep every speed positive (halved until it does) */
static void speed_step(int n, double c0[], const double r[])
{
  int q = n - 1;
  double step = 1;
  for (int k = 0; k < q; k++)
    while (c0[k + 1] + step * r[k] <= 0.1 * c0[k + 1] && step > 1e-6) step /= 2;
  for (int k = 0; k < q; k++) c0[k + 1] += step * r[k];
}

/* a given sheet: the speeds at the vertex are those of the loop they give (the cone's rates
 * depend on the loop's shape): a fixed point c = F(c) in c_1 .. c_(n-1) (c_0 = 1), found by Newton
 * with a finite-difference Jacobian (plain iteration cycles: F is nearly an involution); the loop
 * c0 in Xc, its rates in B->S0 */
static cf_status sheet_speeds(lbuild *B, double c0[], double *Xc, char *msg, size_t len)
{
  int n = B->L.n, q = n - 1;
  for (int it = 0; it < 50; it++) {
    double F0[LMAX], J[LMAX][LMAX], r[LMAX];
    for (int k = 1; k < n; k++) F0[k] = B->S0.c[k] - c0[k];
    double d = 0;
    for (int k = 1; k < n; k++) d = fmax(d, fabs(F0[k]) / c0[k]);
    if (d <= 1e-14) return CF_OK;
    if (speed_jacobian(B, c0, Xc, F0, J)) break; /* a neighbouring loop does not evaluate: no Newton step */
    /* solve J dc = -F0 */
    for (int k = 0; k < q; k++) r[k] = -F0[k + 1];
    if (gauss(q, J, r)) break;
    speed_step(n, c0, r);
    loop_at(n, (const double(*)[3])B->T, c0, Xc);
    cf_status st = vertex_rates(&B->L, Xc, &B->S0, msg, len);
    if (st != CF_OK) return st;
  }
  snprintf(msg, len, "vertex.loops: no loop at the vertex gives its own speeds for this sheet (the fixed point does not "
           "converge); expected other flat curvatures or folds");
  return CF_EINVAL;
}

/* the cone's rates at unit scale (y_k = c_k(0) T_k: the loop's shape at the vertex) into B->S0,
 * for the speeds given or those a given sheet's loop gives itself; dc the speeds' rates at 0 */
static cf_status vertex_speeds(const cf_miura *m, lbuild *B, double dc[], char *msg, size_t len)
{
  int n = m->n;
  double Xc[DIM(LMAX)], c0[LMAX];
  memset(Xc, 0, sizeof Xc);
  for (int k = 0; k < n; k++) {
    c0[k] = m->lsheet ? 1 : m->lscale[k] * field0(m->speedf[k], 0, m->t, 0);
    dc[k] = m->lsheet ? 0 : m->lscale[k] * field0(m->speedf[k], 0, m->t, 1);
    memcpy(Xc + ON(n, k), B->N[k], sizeof B->N[k]);
  }
  loop_at(n, (const double(*)[3])B->T, c0, Xc);
  cf_status st = vertex_rates(&B->L, Xc, &B->S0, msg, len);
  if (st != CF_OK || !m->lsheet) return st;
  return sheet_speeds(B, c0, Xc, msg, len);
}

/* the second-order Taylor state X at s0 from the cone, its rates in B->S, and the energies from the
 * vertex to s0 */
static cf_status start_state(lbuild *B, const double dc[], double s0, double *X, char *msg, size_t len)
{
  int n = B->L.n;
  taylor(&B->L, (const double(*)[3])B->T, (const double(*)[3])B->N, &B->S0, dc, s0, X);
  if (eval(&B->L, s0, X, &B->S)) {
    snprintf(msg, len, "vertex.loops: next to the vertex: %s", B->L.why);
    return B->L.code;
  }
  for (int j = 0; j < n; j++) X[OE(n, j)] = 0.5 * s0 * B->S.density[j];
  return CF_OK;
}

/* the grid (LNP points on [0, length]) and its arrays: m's, and B's states and densities */
static cf_status loops_grid(cf_miura *m, lbuild *B)
{
  int n = m->n;
  size_t np = LNP;
  m->np = np, m->kv = 0;
  m->u = malloc(np * sizeof *m->u);
  m->ly = malloc(np * 3 * (size_t)n * sizeof *m->ly);
  m->lN = malloc(np * 3 * (size_t)n * sizeof *m->lN);
  m->lx = malloc(np * 2 * (size_t)n * sizeof *m->lx);
  m->lth = malloc(np * (size_t)n * sizeof *m->lth);
  m->lc = malloc(np * (size_t)n * sizeof *m->lc);
  m->lbeta = malloc(np * (size_t)n * sizeof *m->lbeta);
  m->lG = malloc(np * sizeof *m->lG);
  m->lsig = malloc(np * (size_t)n * sizeof *m->lsig);
  m->lkap = malloc(np * (size_t)n * sizeof *m->lkap);
  B->out = malloc(np * (size_t)DIM(n) * sizeof *B->out), B->dens = malloc(np * (size_t)n * sizeof *B->dens);
  if (!m->u || !m->ly || !m->lN || !m->lx || !m->lth || !m->lc || !m->lbeta || !m->lG || !m->lsig || !m->lkap || !B->out ||
      !B->dens)
    return CF_ENOMEM;
  for (size_t i = 0; i < np; i++) m->u[i] = m->length * (double)i / (double)(np - 1);
  return CF_OK;
}

/* in the state Xf, the crease nearest to flat (|N_(k-1) x N_k| least, that into *fold) and whether
 * it folds flat rather than unfolds */
static int weakest_crease(int n, const double *Xf, double *fold, int *flat)
{
  int wc = -1;
  *fold = 10, *flat = 0;
  for (int k = 0; k < n; k++) {
    double u[3];
    cf_cross3(Xf + ON(n, (k + n - 1) % n), Xf + ON(n, k), u);
    if (cf_norm3(u) < *fold) *fold = cf_norm3(u), wc = k, *flat = cf_dot3(Xf + ON(n, (k + n - 1) % n), Xf + ON(n, k)) < 0;
  }
  return wc;
}

/* in the state Xf at s, the tile whose rulings come nearest to meeting (the least ratio of |a_j|
 * and |b_j|, below 1, into *worst), or -1 (also when the state does not evaluate) */
static int weakest_tile(lctx *L, double s, const double *Xf, double *worst)
{
  lstate Sf;
  int wt = -1;
  *worst = 1;
  if (!eval(L, s, Xf, &Sf))
    for (int j = 0; j < L->n; j++) {
      double q = fmin(fabs(Sf.a[j]), fabs(Sf.b[j])) / fmax(fabs(Sf.a[j]), fabs(Sf.b[j]));
      if (q < *worst) *worst = q, wt = j;
    }
  return wt;
}

/* why the integration stopped at s = fail: a failed evaluation there tells why (an earlier one was
 * a trial step CVODES recovered from); else the state where it stopped: which crease unfolds, or
 * which tile's rulings meet */
static cf_status stop_reason(const cf_miura *m, lbuild *B, double fail, char *msg, size_t len)
{
  int n = m->n;
  size_t np = m->np;
  if (B->L.why[0] && fabs(B->L.fail_s - fail) <= 1e-2 * m->length) {
    snprintf(msg, len, "vertex.loops: %s", B->L.why);
    return B->L.code;
  }
  size_t at = 1;
  while (at < np && m->u[at] <= fail) at++;
  const double *Xf = B->out + (at < np ? at : np - 1) * (size_t)DIM(n);
  double worst, fold;
  int flat, wc = weakest_crease(n, Xf, &fold, &flat);
  int wt = weakest_tile(&B->L, fail, Xf, &worst);
  cf_status code = wt >= 0 && worst < fold ? CF_ECROSS : CF_EFLAT;
  if (code == CF_ECROSS)
    snprintf(msg, len, "vertex.loops: the rulings of tile %d meet near s=%.9g (the tile's curvature grows without "
             "bound there: the edge of regression reaches it); expected %s", wt + 1, fail,
             m->lsheet ? "other flat curvatures or a smaller fold" : "less bending or other speeds");
  else
    snprintf(msg, len, "vertex.loops: crease %d %s near s=%.9g (its fold angle %s %.3g rad); expected %s", wc + 1,
             flat ? "folds flat" : "unfolds", fail, flat ? "comes within" : "falls to", asin(fmin(1, fold)),
             m->lsheet ? "other flat curvatures or folds" : "less bending or other folds");
  return code;
}

/* the integration from X at s0 over the grid (CVODES) into B->out; where it stops, why */
static cf_status integrate(const cf_miura *m, lbuild *B, double s0, const double *X, char *msg, size_t len)
{
  int n = m->n;
  double fail = 0;
  /* a regular vertex takes ~100 steps (114 for problems/miura-loops.yaml); past 5000 the solution
   * runs into a singularity, where a crease unfolds or a tile's rulings meet, like a square root */
  cf_status st = cf_cvodes_system(rhs, &B->L, DIM(n), s0, X, m->np - 1, m->u + 1, 1e-12, 1e-14 * m->length, 5000,
                                  B->out + DIM(n), &fail);
  return st != CF_OK ? stop_reason(m, B, fail, msg, len) : CF_OK;
}

/* the vertex itself, grid point 0: the cone */
static void cone_row(const cf_miura *m, lbuild *B)
{
  int n = m->n;
  double th0 = 0;
  memset(B->out, 0, sizeof(double) * (size_t)DIM(n));
  for (int k = 0; k < n; k++) {
    memcpy(B->out + ON(n, k), B->N[k], sizeof B->N[k]);
    B->out[OT(n, k)] = th0;
    th0 += m->sector[k];
  }
}

/* grid point i's state Xi and rates Si into m's arrays (and the density into dens); the largest
 * developability defect and |G - 1| so far */
static void store_point(cf_miura *m, double *dens, size_t i, const double *Xi, const lstate *Si)
{
  int n = m->n;
  for (int k = 0; k < n; k++) {
    memcpy(m->ly + (i * (size_t)n + (size_t)k) * 3, Xi + OY(k), 3 * sizeof(double));
    memcpy(m->lN + (i * (size_t)n + (size_t)k) * 3, Xi + ON(n, k), 3 * sizeof(double));
    memcpy(m->lx + (i * (size_t)n + (size_t)k) * 2, Xi + OX(n, k), 2 * sizeof(double));
    m->lth[i * (size_t)n + (size_t)k] = Xi[OT(n, k)];
    m->lsig[i * (size_t)n + (size_t)k] = Xi[OS(n, k)];
    m->lkap[i * (size_t)n + (size_t)k] = Si->dth[k] / Si->c[k];
    m->lc[i * (size_t)n + (size_t)k] = Si->c[k];
    m->lbeta[i * (size_t)n + (size_t)k] = Si->beta[k];
    dens[i * (size_t)n + (size_t)k] = i ? Si->density[k] : 0;
    /* the paper's developability condition T_k.(N_(k-1)' + N_k') = 0, relative to the rates (it
     * holds by construction at creases 1..n-1 and through G = 1 at crease 0; the flat curvatures
     * th' seen from both tiles differ by it over 1 + cos(fold), ill-conditioned near a flat fold) */
    int km = (k + n - 1) % n;
    double rate = cf_norm3(Si->dN[km]) + cf_norm3(Si->dN[k]);
    double dd = rate > 0 ? fabs(cf_dot3(Si->T[k], Si->dN[km]) + cf_dot3(Si->T[k], Si->dN[k])) / rate : 0;
    if (i && dd > m->ldev) m->ldev = dd;
  }
  m->lG[i] = Si->G;
  if (fabs(Si->G - 1) > m->closure) m->closure = fabs(Si->G - 1);
}

/* every grid point's state and rates into m (the vertex's rates are the cone's, B->S0); B->S ends
 * as the last point's */
static cf_status store_grid(cf_miura *m, lbuild *B, char *msg, size_t len)
{
  int n = m->n;
  m->closure = 0, m->ldev = 0;
  for (size_t i = 0; i < m->np; i++) {
    const double *Xi = B->out + i * (size_t)DIM(n);
    if (i && eval(&B->L, m->u[i], Xi, &B->S)) {
      snprintf(msg, len, "vertex.loops: %s", B->L.why);
      return B->L.code;
    }
    store_point(m, B->dens, i, Xi, i ? &B->S : &B->S0);
  }
  return CF_OK;
}

/* energies: the quadrature components, and Simpson on the grid for the error estimate; tile j on
 * side j % 2 */
static void loops_energies(cf_miura *m, const lbuild *B)
{
  int n = m->n;
  size_t np = m->np;
  const double *Xe = B->out + (np - 1) * (size_t)DIM(n);
  m->energy_err = 0;
  m->side_energy[0] = m->side_energy[1] = 0;
  double hgrid = m->length / (double)(np - 1);
  for (int j = 0; j < n; j++) {
    double sc = sec_scale(m, j), simp = 0;
    for (size_t i = 0; i < np; i++) simp += B->dens[i * (size_t)n + (size_t)j] * (i == 0 || i == np - 1 ? 1 : i % 2 ? 4 : 2);
    simp *= hgrid / 3;
    m->energy[j] = sc * Xe[OE(n, j)];
    m->energy_err += sc * fabs(simp - Xe[OE(n, j)]);
    m->sector_side[j][0] = m->sector_side[j][1] = 0;
    m->sector_side[j][j % 2] = m->energy[j];
    m->side_energy[j % 2] += m->energy[j];
  }
}

/* the creases as a vertex reports them: in order, one side, their directions on the sheet at the
 * vertex, valley and fold, and the binormal at the far end (where it curves) */
static void crease_outputs(cf_miura *m, const lbuild *B)
{
  int n = m->n;
  for (int j = 0; j < n; j++) {
    m->order[j] = j, m->side[j] = 1, m->dir[j] = B->out[OT(n, j)];
    m->valley[j] = m->fold[j] > 0;
    m->fold[j] = fabs(m->fold[j]);
    double b[3];
    cf_cross3(B->S.T[j], B->S.dT[j], b);
    double bl = cf_norm3(b);
    for (int i = 0; i < 3; i++) m->binormal[j][i] = bl > 0 ? b[i] / bl : 0;
  }
}

/* one vertex (a loop cell fits its speeds around this, src/orbit/lcell.c) */
cf_status cf_loops_build(cf_miura *m, char *msg, size_t len)
{
  char dummy[8];
  if (!msg || !len) msg = dummy, len = sizeof dummy;
  msg[0] = 0;
  cf_miura_clear(m);
  lbuild B;
  double X[DIM(LMAX)], dc[LMAX], s0 = 1e-7 * m->length; /* the integration's start */
  cf_status st;
  if ((st = loops_inputs(m, msg, len)) != CF_OK || (st = loops_sectors(m, msg, len)) != CF_OK ||
      (st = loops_extent(m, msg, len)) != CF_OK || (st = cone_folds(m, &B, msg, len)) != CF_OK ||
      (st = vertex_speeds(m, &B, dc, msg, len)) != CF_OK || (st = start_state(&B, dc, s0, X, msg, len)) != CF_OK)
    return st;
  /* from the grid on, a failure releases it */
  if ((st = loops_grid(m, &B)) == CF_OK && (st = integrate(m, &B, s0, X, msg, len)) == CF_OK) {
    cone_row(m, &B);
    st = store_grid(m, &B, msg, len);
  }
  if (st == CF_OK) {
    loops_energies(m, &B);
    crease_outputs(m, &B);
    memset(m->vertex, 0, sizeof m->vertex);
  } else cf_miura_clear(m);
  free(B.out), free(B.dens);
  return st;
}

/* the context of a built vertex (the cone's signs), and its state at grid point i */
static void context(const cf_miura *m, lctx *L)
{
  double T[LMAX][3], N[LMAX][3];
  char msg[8];
  memset(L, 0, sizeof *L);
  L->m = m, L->n = m->n;
  cone(m, T, N, msg, sizeof msg);
  for (int k = 0; k < m->n; k++) {
    double u[3];
    cf_cross3(N[(k + m->n - 1) % m->n], N[k], u);
    L->sig[k] = cf_dot3(u, T[k]) > 0 ? 1 : -1;
  }
}

static int point(const cf_miura *m, lctx *L, size_t i, lstate *S)
{
  int n = m->n;
  double X[DIM(LMAX)];
  memset(X, 0, sizeof X);
  for (int k = 0; k < n; k++) {
    memcpy(X + OY(k), m->ly + (i * (size_t)n + (size_t)k) * 3, 3 * sizeof(double));
    memcpy(X + ON(n, k), m->lN + (i * (size_t)n + (size_t)k) * 3, 3 * sizeof(double));
    X[OS(n, k)] = m->lsig[i * (size_t)n + (size_t)k];
    /* at the vertex the loop has no size: its shape is the cone's at unit scale */
    if (i == 0)
      for (int a = 0; a < 3; a++) X[OY(k) + a] = 0;
  }
  if (i == 0) {
    double T[LMAX][3], N[LMAX][3];
    char msg[8];
    cone(m, T, N, msg, sizeof msg);
    for (int k = 0; k < n; k++)
      for (int a = 0; a < 3; a++) X[OY(k) + a] = m->lc[(size_t)k] * T[k][a];
    return eval(L, 0, X, S);
  }
  return eval(L, m->u[i], X, S);
}

cf_status cf_loops_check(const cf_miura *m, cf_tcheck *r, double *thm)
{
  memset(r, 0, sizeof *r);
  if (thm) *thm = 0;
  if (m->np < 3 || !m->ly) return CF_EINVAL;
  int n = m->n;
  lctx L;
  context(m, &L);
  lstate S;
  double th = 0;
  for (size_t i = 1; i < m->np; i++) {
    if (point(m, &L, i, &S)) return CF_EINVAL;
    /* isometry: the tiles' first fundamental forms, folded (X_s, X_v) against flat (x_s, x_v) */
    for (int j = 0; j < n; j++) {
      int j1 = (j + 1) % n;
      const double *y0 = m->ly + (i * (size_t)n + (size_t)j) * 3, *y1 = m->ly + (i * (size_t)n + (size_t)j1) * 3;
      const double *x0 = m->lx + (i * (size_t)n + (size_t)j) * 2, *x1 = m->lx + (i * (size_t)n + (size_t)j1) * 2;
      double t0 = m->lth[i * (size_t)n + (size_t)j], t1 = m->lth[i * (size_t)n + (size_t)j1];
      double Xv[3] = {y1[0] - y0[0], y1[1] - y0[1], y1[2] - y0[2]}, xv[2] = {x1[0] - x0[0], x1[1] - x0[1]};
      for (int q = 0; q <= 2; q++) {
        double v = q / 2.0, Xs[3], xs[2];
        for (int a = 0; a < 3; a++) Xs[a] = (1 - v) * S.c[j] * S.T[j][a] + v * S.c[j1] * S.T[j1][a];
        xs[0] = (1 - v) * S.c[j] * cos(t0) + v * S.c[j1] * cos(t1);
        xs[1] = (1 - v) * S.c[j] * sin(t0) + v * S.c[j1] * sin(t1);
        double E3 = cf_dot3(Xs, Xs), F3 = cf_dot3(Xs, Xv), G3 = cf_dot3(Xv, Xv);
        double E2 = xs[0] * xs[0] + xs[1] * xs[1], F2 = xs[0] * xv[0] + xs[1] * xv[1], G2 = xv[0] * xv[0] + xv[1] * xv[1];
        double sc = E3 + G3 / (m->u[i] * m->u[i]);
        double d = fmax(fabs(E3 - E2), fmax(fabs(F3 - F2) / m->u[i], fabs(G3 - G2) / (m->u[i] * m->u[i]))) / sc;
        if (d > r->isometry) r->isometry = d;
      }
    }
    /* Theorem 5.1 where every crease curves: P_1 ... P_n = I on their binormals */
    double b[LMAX][3];
    int curved = 1;
    for (int k = 0; k < n; k++) {
      cf_cross3(S.T[k], S.dT[k], b[k]);
      double bl = cf_norm3(b[k]);
      if (!(bl > 2e-2 / m->length)) curved = 0; /* b's error is the state's over |T'| */
      for (int a = 0; a < 3; a++) b[k][a] /= bl > 0 ? bl : 1;
    }
    if (curved) {
      double t = 0;
      cf_miura_vertex((size_t)n, (const double(*)[3])b, &t, NULL, 0);
      if (t > th) th = t;
    }
  }
  r->position = m->ldev;
  r->closure = m->closure;
  r->developability = m->ldev;
  r->energy = cf_miura_energy(m);
  if (thm) *thm = th;
  return CF_OK;
}

/* ns rows along s (grid points), nv + 1 columns across each tile: one block per tile */
cf_status cf_loops_mesh(const cf_miura *m, size_t ns, size_t nv, cf_mesh *out, int normals)
{
  memset(out, 0, sizeof *out);
  int n = m->n;
  if (ns < 2 || nv < 1 || m->np < 3 || ns > m->np - 1) return CF_EINVAL;
  size_t per = (ns + 1) * (nv + 1);
  /* the first strip is a fan from the vertex (its row of points all sit there): nv triangles */
  cf_status st = cf_mesh_alloc_blocks(out, per * (size_t)n, (2 * ns - 1) * nv * (size_t)n, (size_t)n);
  if (st != CF_OK) return st;
  lctx L;
  context(m, &L);
  size_t v = 0, t = 0;
  for (int j = 0; j < n; j++) {
    int j1 = (j + 1) % n;
    double sc = sec_scale(m, j), h = m->hsec[j] > 0 ? m->hsec[j] : m->thickness;
    out->blk[3 * j] = v, out->blk[3 * j + 1] = ns + 1, out->blk[3 * j + 2] = nv + 1;
    size_t base = v;
    for (size_t r = 0; r <= ns; r++) {
      size_t i = (size_t)llround((double)r * (double)(m->np - 1) / (double)ns);
      lstate S;
      if (point(m, &L, i, &S)) {
        cf_mesh_clear(out);
        return CF_EINVAL;
      }
      const double *y0 = m->ly + (i * (size_t)n + (size_t)j) * 3, *y1 = m->ly + (i * (size_t)n + (size_t)j1) * 3;
      const double *x0 = m->lx + (i * (size_t)n + (size_t)j) * 2, *x1 = m->lx + (i * (size_t)n + (size_t)j1) * 2;
      for (size_t q = 0; q <= nv; q++, v++) {
        double w = (double)q / (double)nv;
        for (int a = 0; a < 3; a++) out->y[3 * v + a] = (1 - w) * y0[a] + w * y1[a];
        for (int a = 0; a < 2; a++) out->x[2 * v + a] = (1 - w) * x0[a] + w * x1[a];
        double k = fabs(S.beta[j]) / fabs((1 - w) * S.a[j] + w * S.b[j]);
        out->lambda[v] = k;
        out->density[v] = sc * k * k;
        out->h[v] = h;
      }
    }
    for (size_t r = 0; r < ns; r++)
      for (size_t q = 0; q < nv; q++) {
        int q00 = (int)(base + r * (nv + 1) + q), q10 = (int)(base + (r + 1) * (nv + 1) + q);
        int tri1[3] = {q00, q10, q10 + 1}, tri2[3] = {q00, q10 + 1, q00 + 1};
        memcpy(&out->tri[3 * t], tri1, sizeof tri1);
        out->tri_tile[t++] = j;
        if (r == 0) continue;
        memcpy(&out->tri[3 * t], tri2, sizeof tri2);
        out->tri_tile[t++] = j;
      }
  }
  if (normals) cf_mesh_normals(out);
  return CF_OK;
}

/* the flat tiles' areas: int |e_j| (|a_j| + |b_j|)/2 ds (Simpson on the grid) */
void cf_loops_areas(const cf_miura *m, double *A)
{
  lctx L;
  context(m, &L);
  int n = m->n;
  for (int j = 0; j < n; j++) A[j] = 0;
  double h = m->length / (double)(m->np - 1);
  for (size_t i = 1; i < m->np; i++) {
    lstate S;
    if (point(m, &L, i, &S)) return;
    double w = (i == m->np - 1 ? 1 : i % 2 ? 4 : 2) * h / 3;
    for (int j = 0; j < n; j++) A[j] += w * S.e[j] * (fabs(S.a[j]) + fabs(S.b[j])) / 2;
  }
}

cf_status cf_loops_validate(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len)
{
  double th = 0;
  cf_status st = cf_loops_check(m, r, &th);
  if (thm) *thm = th;
  if (st != CF_OK) {
    snprintf(msg, len, "vertex.loops: the built vertex cannot be checked");
    return CF_ECLOSE;
  }
  if (!(r->closure <= 1e-9) || !(r->developability <= 1e-8) || !(r->isometry <= 1e-7) || !(th <= 1e-6)) {
    snprintf(msg, len, "the vertex does not close: loop condition |G - 1| %.3g, crease developability %.3g, isometry %.3g, "
             "P1...Pn - I %.3g; expected <= 1e-9, 1e-8, 1e-7, 1e-6", r->closure, r->developability, r->isometry, th);
    return CF_ECLOSE;
  }
  /* the flat sheet winds once around the vertex: every flat tile turns positively from its first
   * crease to its second, and the turns make 2 pi */
  int n = m->n;
  for (size_t i = 1; i < m->np; i++) {
    double turn = 0;
    for (int j = 0; j < n; j++) {
      const double *a = m->lx + (i * (size_t)n + (size_t)j) * 2, *b = m->lx + (i * (size_t)n + (size_t)((j + 1) % n)) * 2;
      double cr = a[0] * b[1] - a[1] * b[0], dt = a[0] * b[0] + a[1] * b[1];
      if (!(cr > 0)) {
        snprintf(msg, len, "the flat sheet lies on itself at s=%.9g: tile %d turns backwards around the vertex there "
                 "(the creases curve too much); expected %s", m->u[i], j + 1,
                 m->lsheet ? "flat creases that curve less" : "less bending");
        return CF_EINVAL;
      }
      turn += atan2(cr, dt);
    }
    if (fabs(turn - 2 * CF_PI) > 1e-6) {
      snprintf(msg, len, "the flat sheet winds %.6g times around the vertex at s=%.9g; expected once", turn / (2 * CF_PI),
               m->u[i]);
      return CF_EINVAL;
    }
  }
  return CF_OK;
}
