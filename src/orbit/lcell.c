/* A curved Miura vertex with ruling loops as the unit cell of a doubly periodic sheet (paper Sec. 5,
 * Fig. 4fold_helical: "we apply the translation group to the reference unit cell and the helical
 * group to the deformed unit cell"; the details are not given there, so this is our construction).
 *
 * The cell is the vertex of src/loops.c up to its outer loop s = length: on the flat sheet the
 * quadrilateral x_0 x_1 x_2 x_3 of the creases' ends (0-based here; creases 1..4 to the user), the
 * tiles' outer rulings its sides.  The cells tile the plane by translations exactly when it is a
 * parallelogram, x_0 + x_2 = x_1 + x_3 (two equations); two speeds (lfit) are scaled by Newton
 * until it is.  Then t_A = x_3 - x_0 takes the side x_0 x_1 onto x_3 x_2 and t_B = x_1 - x_0 takes
 * x_0 x_3 onto x_1 x_2.
 *
 * Folded, the screws must do the same to the corners y_k: g_A y_0 = y_3, g_A y_1 = y_2, g_B y_0 =
 * y_1, g_B y_3 = y_2, and commute (one axis), so that copy (p, q) = g_A^p g_B^q (cell) is an orbit
 * of the group.  The tiles are isometric and their rulings straight, so the folded loop has equal
 * opposite sides; such a skew quadrilateral has a half-turn H (about the line h through the
 * midpoints of its diagonals, perpendicular to both) swapping y_0, y_2 and y_1, y_3.  A screw
 * about an axis d that meets h at right angles satisfies H g H = g^-1; with the corners y_0 and y_1
 * at one distance from d (so all four are, by H), the screw taking y_0 to y_3 takes y_1 = H y_3 to
 * H g^-1 y_3... = y_2, and likewise for g_B.  The distance condition is linear in the axis's place
 * on h: for the direction d (at the angle laxis about h from the side y_0 y_3) the point is
 *   P = M + alpha u,  alpha = (|y_0 - M|^2 - |y_1 - M|^2 - ((y_0 - M).d)^2 + ((y_1 - M).d)^2) / (2 u.(y_0 - y_1)),
 * M the loop's centre on h, u along h.  So the structures of a cell are one family, the angle
 * laxis; u.(y_0 - y_1) = 0 (the corners at one height along h: a flat loop) leaves no axis.  Every
 * relation is checked on the built generators (lgmap).
 *
 * The cells meet along the outer rulings: straight creases, each of one fold angle all along
 * (the tiles' tangent planes are constant on their rulings), reported in ledge (0: smooth).  At a
 * corner eight tiles of four cells meet; they close there because the group places them.  One
 * axis makes every side smooth (smooth_axis: the normal of the plane of the four binormals at
 * s = length); then the corners are Miura vertices of four curved creases, Theorem 5.1 checked. */
#include "orbit/orbit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double dist3(const double a[3], const double b[3])
{
  double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  return cf_norm3(d);
}

/* the outer loop: flat corners x, folded corners y, the tiles' normals N at s = length */
static void corners(const cf_miura *m, double x[4][2], double y[4][3], double N[4][3])
{
  size_t i = m->np - 1;
  for (int k = 0; k < 4; k++) {
    memcpy(x[k], m->lx + (i * 4 + (size_t)k) * 2, 2 * sizeof(double));
    memcpy(y[k], m->ly + (i * 4 + (size_t)k) * 3, 3 * sizeof(double));
    memcpy(N[k], m->lN + (i * 4 + (size_t)k) * 3, 3 * sizeof(double));
  }
}

static double perimeter(double x[4][2])
{
  double P = 0;
  for (int k = 0; k < 4; k++) P += hypot(x[(k + 1) % 4][0] - x[k][0], x[(k + 1) % 4][1] - x[k][1]);
  return P;
}

/* the parallelogram misfit (x_0 + x_2 - x_1 - x_3) / perimeter */
static void misfit(const cf_miura *m, double F[2])
{
  double x[4][2], y[4][3], N[4][3];
  corners(m, x, y, N);
  double P = perimeter(x);
  for (int a = 0; a < 2; a++) F[a] = (x[0][a] + x[2][a] - x[1][a] - x[3][a]) / P;
}

/* Newton on K <= 3 unknowns (slots), each residual f(m, R) a full build: the Jacobian by forward
 * differences (step 1e-6 max(1, |x|)), Gaussian elimination with partial pivoting, steps halved
 * (12 times at most) while the residual's norm does not fall, and three steps in a row that do not
 * halve it end the search (the root lies where the vertex fails).  *best: the norm reached; the
 * slots hold the best point, built.  CF_EINVAL with why (naming the slot) for a singular Jacobian
 * or a failed difference step. */
typedef cf_status (*resid_fn)(cf_miura *m, double *R, char *msg, size_t len);
static cf_status newton(cf_miura *m, int K, double *slot[], resid_fn f, double tol, double *best, int *singular, int *failed,
                        char *msg, size_t len)
{
  double R[3], x0[3];
  int stall = 0;
  *singular = *failed = -1;
  cf_status st = f(m, R, msg, len);
  if (st != CF_OK) return st;
  double nb = 0;
  for (int k = 0; k < K; k++) nb += R[k] * R[k];
  *best = sqrt(nb);
  for (int it = 0; it < 40 && *best > tol; it++) {
    double J[3][4];
    for (int c = 0; c < K; c++) x0[c] = *slot[c];
    for (int c = 0; c < K; c++) {
      double keep = *slot[c], h = 1e-6 * fmax(1.0, fabs(keep)), Rh[3];
      *slot[c] = keep + h;
      st = f(m, Rh, msg, len);
      *slot[c] = keep;
      if (st != CF_OK) {
        *failed = c;
        return st;
      }
      for (int k = 0; k < K; k++) J[k][c] = (Rh[k] - R[k]) / h;
    }
    for (int k = 0; k < K; k++) J[k][K] = -R[k];
    /* elimination with partial pivoting; singular when a pivot falls below 1e-10 of the row sums */
    double sc = 0;
    for (int k = 0; k < K; k++) {
      double rs = 0;
      for (int c = 0; c < K; c++) rs += fabs(J[k][c]);
      sc = fmax(sc, rs);
    }
    for (int c = 0; c < K; c++) {
      int pr = c;
      for (int k = c + 1; k < K; k++)
        if (fabs(J[k][c]) > fabs(J[pr][c])) pr = k;
      if (!(fabs(J[pr][c]) > 1e-10 * sc)) {
        *singular = c;
        f(m, R, NULL, 0); /* the slots' point, built again */
        return CF_EINVAL;
      }
      for (int q = 0; q <= K; q++) {
        double t = J[c][q];
        J[c][q] = J[pr][q], J[pr][q] = t;
      }
      for (int k = c + 1; k < K; k++) {
        double fk = J[k][c] / J[c][c];
        for (int q = c; q <= K; q++) J[k][q] -= fk * J[c][q];
      }
    }
    double dx[3];
    for (int c = K - 1; c >= 0; c--) {
      double v = J[c][K];
      for (int q = c + 1; q < K; q++) v -= J[c][q] * dx[q];
      dx[c] = v / J[c][c];
    }
    double lam = 1, now = INFINITY;
    for (int half = 0; half < 12; half++, lam /= 2) {
      for (int c = 0; c < K; c++) *slot[c] = x0[c] + lam * dx[c];
      if (f(m, R, NULL, 0) != CF_OK) continue;
      double nr = 0;
      for (int k = 0; k < K; k++) nr += R[k] * R[k];
      now = sqrt(nr);
      if (now < *best) break;
    }
    if (!(now < *best)) {
      for (int c = 0; c < K; c++) *slot[c] = x0[c];
      break;
    }
    stall = now > 0.5 * *best ? stall + 1 : 0;
    *best = now;
    if (stall >= 3) break;
  }
  return f(m, R, msg, len);
}

/* the fit's residual: the parallelogram misfit, and for a rectangle the cosine of its angle */
static cf_status fit_resid(cf_miura *m, double *R, char *msg, size_t len)
{
  for (int k = 0; k < 3; k++)
    if (m->lfit[k] >= 0 && !(m->lscale[m->lfit[k]] > 0)) {
      if (msg) snprintf(msg, len, "speed %d's factor %.9g is not positive", m->lfit[k], m->lscale[m->lfit[k]]);
      return CF_EINVAL;
    }
  cf_status st = cf_loops_build(m, msg, len);
  if (st != CF_OK) return st;
  misfit(m, R);
  if (m->lfit[2] >= 0) {
    double x[4][2], y[4][3], N[4][3];
    corners(m, x, y, N);
    double a[2] = {x[3][0] - x[0][0], x[3][1] - x[0][1]}, b[2] = {x[1][0] - x[0][0], x[1][1] - x[0][1]};
    R[2] = (a[0] * b[0] + a[1] * b[1]) / (hypot(a[0], a[1]) * hypot(b[0], b[1]));
  }
  return CF_OK;
}

/* the speeds' factors until the flat outer loop is a parallelogram (two speeds) or a rectangle
 * (three) */
static cf_status fit(cf_miura *m, char *msg, size_t len)
{
  int K = m->lfit[2] >= 0 ? 3 : 2, sing, failed;
  double *slot[3], best = (double)NAN; /* (newton sets it; -O3 cannot see that) */
  for (int c = 0; c < K; c++) slot[c] = &m->lscale[m->lfit[c]];
  char why[400];
  cf_status st = newton(m, K, slot, fit_resid, 1e-13, &best, &sing, &failed, why, sizeof why);
  char names[40];
  if (K == 3) snprintf(names, sizeof names, "%d, %d and %d", m->lfit[0], m->lfit[1], m->lfit[2]);
  else snprintf(names, sizeof names, "%d and %d", m->lfit[0], m->lfit[1]);
  if (sing >= 0) {
    snprintf(msg, len, "vertex.loops.cell.fit: speeds %s move the loop's corners alike (the Jacobian is singular); expected "
             "speeds whose scaling moves the corners apart, e.g. of neighbouring creases", names);
    return CF_EINVAL;
  }
  if (failed >= 0) {
    snprintf(msg, len, "vertex.loops.cell.fit: with speed %d scaled: %s", m->lfit[failed], why);
    return st;
  }
  if (st != CF_OK) {
    snprintf(msg, len, "%s", why);
    return st;
  }
  if (!(best <= 1e-11)) {
    snprintf(msg, len, "vertex.loops.cell.fit: scaling speeds %s leaves the outer loop %.3g from a %s (relative; factors "
             "%.9g, %.9g%s); expected other speeds to fit, or a vertex nearer to one", names, best,
             K == 3 ? "rectangle" : "parallelogram", *slot[0], *slot[1], K == 3 ? ", ..." : "");
    return CF_EINVAL;
  }
  return CF_OK;
}

/* the screw about (d, P) taking a to b: its angle about d and advance along it */
static void screw_to(const double d[3], const double P[3], const double a[3], const double b[3], double *theta, double *tau)
{
  double ra[3], rb[3], c[3];
  for (int i = 0; i < 3; i++) ra[i] = a[i] - P[i], rb[i] = b[i] - P[i];
  double ka = cf_dot3(ra, d), kb = cf_dot3(rb, d);
  for (int i = 0; i < 3; i++) ra[i] -= ka * d[i], rb[i] -= kb * d[i];
  cf_cross3(ra, rb, c);
  *theta = atan2(cf_dot3(c, d), cf_dot3(ra, rb));
  *tau = kb - ka;
}

/* v turned by g's rotation (its linear part: normals and binormals) */
static void turned(const cf_isometry *g, const double v[3], double out[3])
{
  cf_isometry r = *g;
  memset(r.c, 0, sizeof r.c);
  cf_isometry_apply(&r, v, out);
}

/* the fold across a cell's side from corner ya to yb: the signed angle from this cell's tile normal
 * Nin to the neighbour's, g's turn of the opposite tile's normal Nout, about the side */
static double side_fold(const cf_isometry *g, const double Nin[3], const double Nout[3], const double ya[3],
                        const double yb[3])
{
  double RN[3], e[3], c[3];
  turned(g, Nout, RN);
  for (int i = 0; i < 3; i++) e[i] = yb[i] - ya[i];
  double ne = cf_norm3(e);
  for (int i = 0; i < 3; i++) e[i] /= ne;
  cf_cross3(Nin, RN, c);
  return atan2(cf_dot3(c, e), cf_dot3(Nin, RN));
}

/* the folded outer loop's half-turn line h (unit u, through the centre M) and the frame a, w = u x
 * a across it (a: the side y_0 y_3 made perpendicular to h), from which the axis's angle counts */
static cf_status half_turn_frame(const cf_miura *m, double u[3], double M[3], double a[3], double w[3], char *msg, size_t len)
{
  double x[4][2], y[4][3], N[4][3];
  corners(m, x, y, N);
  double P = perimeter(x);
  /* h: perpendicular to both diagonals, through their midpoints */
  double d02[3], d13[3];
  for (int i = 0; i < 3; i++)
    d02[i] = y[2][i] - y[0][i], d13[i] = y[3][i] - y[1][i], M[i] = (y[0][i] + y[1][i] + y[2][i] + y[3][i]) / 4;
  cf_cross3(d02, d13, u);
  double nu = cf_norm3(u);
  if (!(nu > 1e-12 * P * P)) {
    snprintf(msg, len, "vertex.loops.cell: the folded outer loop's diagonals are parallel (the cell is degenerate); "
             "expected a vertex that is folded");
    return CF_EINVAL;
  }
  for (int i = 0; i < 3; i++) u[i] /= nu;
  for (int i = 0; i < 3; i++) a[i] = y[3][i] - y[0][i];
  double ka = cf_dot3(a, u);
  for (int i = 0; i < 3; i++) a[i] -= ka * u[i];
  double na = cf_norm3(a);
  if (!(na > 1e-9 * P)) {
    snprintf(msg, len, "vertex.loops.cell: the side from crease 1's end to crease 4's runs along the loop's half-turn line; "
             "no axis angle can be measured from it");
    return CF_EINVAL;
  }
  for (int i = 0; i < 3; i++) a[i] /= na;
  cf_cross3(u, a, w);
  return CF_OK;
}

static cf_status generators(cf_miura *m, char *msg, size_t len)
{
  char dummy[8];
  if (!msg || !len) msg = dummy, len = sizeof dummy;
  double x[4][2], y[4][3], N[4][3];
  corners(m, x, y, N);
  double P = perimeter(x), F[2];
  misfit(m, F);
  m->lpar = hypot(F[0], F[1]);
  for (int a = 0; a < 2; a++) m->ltrans[0][a] = x[3][a] - x[0][a], m->ltrans[1][a] = x[1][a] - x[0][a];
  double u[3], M[3], a[3], w[3], d[3];
  cf_status hs = half_turn_frame(m, u, M, a, w, msg, len);
  if (hs != CF_OK) return hs;
  for (int i = 0; i < 3; i++) d[i] = cos(m->laxis) * a[i] + sin(m->laxis) * w[i];
  double r0[3], r1[3];
  for (int i = 0; i < 3; i++) r0[i] = y[0][i] - M[i], r1[i] = y[1][i] - M[i];
  double den = 2 * (cf_dot3(u, r0) - cf_dot3(u, r1));
  double num = cf_dot3(r0, r0) - cf_dot3(r1, r1) - cf_dot3(r0, d) * cf_dot3(r0, d) + cf_dot3(r1, d) * cf_dot3(r1, d);
  if (!(fabs(den) > 1e-9 * P)) {
    snprintf(msg, len, "vertex.loops.cell: the folded outer loop is flat (its corners lie at one height along its half-turn "
             "line, %.3g apart): the cells tile a plane, no screw axis exists; expected a folded loop", fabs(den) / 2);
    return CF_EINVAL;
  }
  double alpha = num / den, Pt[3];
  for (int i = 0; i < 3; i++) Pt[i] = M[i] + alpha * u[i];
  memcpy(m->laxe, d, sizeof d);
  memcpy(m->lpoint, Pt, sizeof Pt);
  screw_to(d, Pt, y[0], y[3], &m->ltheta[0], &m->ltau[0]);
  screw_to(d, Pt, y[0], y[1], &m->ltheta[1], &m->ltau[1]);
  {
    double r[3];
    for (int i = 0; i < 3; i++) r[i] = y[0][i] - Pt[i];
    double k = cf_dot3(r, d);
    for (int i = 0; i < 3; i++) r[i] -= k * d[i];
    m->lradius = cf_norm3(r);
  }
  if (!isfinite(m->lradius) || cf_screw(d, m->ltheta[0], m->ltau[0], Pt, &m->lgen[0]) != CF_OK ||
      cf_screw(d, m->ltheta[1], m->ltau[1], Pt, &m->lgen[1]) != CF_OK) {
    snprintf(msg, len, "vertex.loops.cell: no screw axis at angle %.9g (the axis is not finite)", m->laxis);
    return CF_EINVAL;
  }
  /* the checks: all four corner maps and the commutator */
  double g[3], res = 0;
  const int from[4] = {0, 1, 0, 3}, to[4] = {3, 2, 1, 2};
  for (int c = 0; c < 4; c++) {
    cf_isometry_apply(&m->lgen[c / 2], y[from[c]], g);
    res = fmax(res, dist3(g, y[to[c]]) / P);
  }
  cf_isometry ab, ba;
  cf_isometry_compose(&m->lgen[0], &m->lgen[1], &ab);
  cf_isometry_compose(&m->lgen[1], &m->lgen[0], &ba);
  for (int i = 0; i < 9; i++) res = fmax(res, fabs(ab.Q[i] - ba.Q[i]));
  for (int i = 0; i < 3; i++) res = fmax(res, fabs(ab.c[i] - ba.c[i]) / P);
  m->lgmap = res;
  /* the folds across the cells' sides: tile 2 (0-based) at y_3 y_2 against g_A's tile 0, tile 1 at
   * y_1 y_2 against g_B's tile 3 */
  m->ledge[0] = side_fold(&m->lgen[0], N[2], N[0], y[3], y[2]);
  m->ledge[1] = side_fold(&m->lgen[1], N[1], N[3], y[1], y[2]);
  return CF_OK;
}

/* once a cell is built (not at each Newton or search step): Theorem 5.1 at its corners, and
 * whether the group closes */
static void cell_finish(cf_miura *m)
{
  /* the corners: with smooth sides four curved creases meet there (crease 3's end of this cell,
   * crease 2's of g_A's, crease 4's of g_B's, crease 1's of g_A g_B's, at y_2), a Miura vertex of
   * the assembled sheet: Theorem 5.1 on their binormals at s = length, in their order around it
   * on the flat sheet (each a reflection, so the sign of b does not matter) */
  m->lcorner = -1;
  if (fabs(m->ledge[0]) < 1e-9 && fabs(m->ledge[1]) < 1e-9) {
    cf_isometry ab2;
    cf_isometry_compose(&m->lgen[0], &m->lgen[1], &ab2);
    const cf_isometry *g4[4] = {NULL, &m->lgen[0], &m->lgen[1], &ab2};
    const int crease[4] = {2, 1, 3, 0};
    double ang[4], b[4][3], bs[4][3];
    int idx[4] = {0, 1, 2, 3};
    for (int c = 0; c < 4; c++) {
      double th = m->lth[(m->np - 1) * 4 + (size_t)crease[c]];
      ang[c] = atan2(-sin(th), -cos(th)); /* the crease leaving the corner on the flat sheet */
      if (!g4[c]) memcpy(b[c], m->binormal[crease[c]], sizeof b[c]);
      else turned(g4[c], m->binormal[crease[c]], b[c]);
    }
    for (int a2 = 1; a2 < 4; a2++)
      for (int c = a2; c > 0 && ang[idx[c]] < ang[idx[c - 1]]; c--) {
        int t = idx[c];
        idx[c] = idx[c - 1], idx[c - 1] = t;
      }
    for (int c = 0; c < 4; c++) memcpy(bs[c], b[idx[c]], sizeof bs[c]);
    double resid;
    if (cf_miura_vertex(4, (const double(*)[3])bs, &resid, NULL, 0) == CF_OK) m->lcorner = resid;
  }
  /* a closing group: g_A^p* g_B^q* = I */
  int p = 0, q = 0;
  double resid;
  char m2[200];
  m->lpq[0] = m->lpq[1] = 0;
  if (cf_helical_discrete(&m->lgen[0], &m->lgen[1], 50, 1e-9, &p, &q, &resid, m2, sizeof m2) == CF_OK) m->lpq[0] = p, m->lpq[1] = q;
}

/* axis: smooth where the binormals fail (a crease straight at its end): 64 samples of [0, pi) (the
 * angles phi and phi + pi give one axis), each sign change of ledge[0] between folds below pi/2
 * (not its wrap at +-pi) bisected to 1e-15; of the roots, the one with the least fold across the
 * other sides */
static cf_status smooth_axis_search(cf_miura *m, char *msg, size_t len)
{
  enum { NS = 64 };
  double f[NS + 1], best = INFINITY, phi = (double)NAN;
  int ok[NS + 1];
  char probe[512]; /* the probes' messages, unread (a buffer, not NULL: gcc -O3 warns of truncation into NULL) */
  for (int i = 0; i <= NS; i++) {
    m->laxis = CF_PI * i / NS;
    ok[i] = generators(m, probe, sizeof probe) == CF_OK;
    f[i] = ok[i] ? m->ledge[0] : (double)NAN;
  }
  for (int i = 0; i < NS; i++) {
    if (!ok[i] || !ok[i + 1] || !(fabs(f[i]) < CF_PI / 2) || !(fabs(f[i + 1]) < CF_PI / 2) || (f[i] > 0) == (f[i + 1] > 0))
      continue;
    double lo = CF_PI * i / NS, hi = CF_PI * (i + 1) / NS, flo = f[i];
    for (int it = 0; it < 60 && hi - lo > 1e-15; it++) {
      m->laxis = (lo + hi) / 2;
      if (generators(m, probe, sizeof probe) != CF_OK) break;
      if ((m->ledge[0] > 0) == (flo > 0)) lo = m->laxis, flo = m->ledge[0];
      else hi = m->laxis;
    }
    m->laxis = (lo + hi) / 2;
    if (generators(m, probe, sizeof probe) == CF_OK && fabs(m->ledge[1]) < best) best = fabs(m->ledge[1]), phi = m->laxis;
  }
  if (!isfinite(phi)) {
    snprintf(msg, len, "vertex.loops.cell.axis: smooth: no axis angle makes the cells meet smoothly across the side of "
             "creases 4 and 3; expected an angle (rad) instead");
    return CF_EINVAL;
  }
  m->laxis = phi;
  return generators(m, msg, len);
}

/* axis: smooth in closed form.  Theorem 5.1 on four creases, P_0 P_3 P_2 P_1 = I, is P_0 P_3 = P_1 P_2:
 * two rotations about b_0 x b_3 and b_1 x b_2, so the four binormals at s = length lie in one plane,
 * of normal e, and every P_i P_j turns about e.  Across a side the cells' deformation gradients
 * are F_2 = R_A F_0 (smooth across g_A's side), i.e. R_A = P_2 P_1 (F_2 = P_2 P_1 F_0): the axis is
 * e.  Then R_B turns about e too, and across g_B's side the fold S_B = P_1 P_0 R_B^-1 (F_1 = P_1 P_0
 * F_3 by Theorem 5.1) turns about e and about the side's ruling at once: S_B = I, that side is
 * smooth as well.  So the smooth axis is e, and both sides are smooth (measured: 1e-13 rad).  When
 * the binormals are not defined (a crease straight at its end) or e does not cross h at right
 * angles (not a cell of this family), the angle is searched for instead. */
static cf_status smooth_axis(cf_miura *m, char *msg, size_t len)
{
  double e[3] = {0, 0, 0}, best = 0;
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++) {
      double c[3];
      cf_cross3(m->binormal[i], m->binormal[j], c);
      if (cf_norm3(c) > best) best = cf_norm3(c), memcpy(e, c, sizeof c);
    }
  double u[3], M[3], a[3], w[3];
  if (best > 1e-6 && half_turn_frame(m, u, M, a, w, NULL, 0) == CF_OK) {
    for (int i = 0; i < 3; i++) e[i] /= best;
    if (fabs(cf_dot3(e, u)) < 1e-8) {
      m->laxis = atan2(cf_dot3(e, w), cf_dot3(e, a));
      if (m->laxis < 0) m->laxis += CF_PI; /* e and -e: one axis; the angle in [0, pi) as the search gives it */
      if (m->laxis >= CF_PI) m->laxis -= CF_PI;
      cf_status st = generators(m, msg, len);
      if (st == CF_OK && fabs(m->ledge[0]) < 1e-9) return CF_OK;
    }
  }
  return smooth_axis_search(m, msg, len);
}


const char *cf_lvary_name(int code)
{
  static const char *names[] = {NULL, "fold", "bending", "length", "axis", "sectors.0", "sectors.1", "sectors.2"};
  return code >= 1 && code <= CF_LVARY_SECTOR2 ? names[code] : NULL;
}

static double *vary_slot(cf_miura *m, int code)
{
  switch (code) {
  case CF_LVARY_FOLD: return &m->lfold[1];
  case CF_LVARY_BENDING: return &m->lbscale;
  case CF_LVARY_LENGTH: return &m->length;
  case CF_LVARY_AXIS: return &m->laxis;
  case CF_LVARY_SECTOR0: return &m->sector[0];
  case CF_LVARY_SECTOR1: return &m->sector[1];
  default: return &m->sector[2];
  }
}

/* one cell: the fit, then the axis */
static cf_status cell_once(cf_miura *m, char *msg, size_t len)
{
  /* the fit starts from the last factors (near, when the closure's Newton calls); a failed fit
   * puts them back, so that the next call starts from factors that served */
  double keep[CF_MIURA_MAX];
  memcpy(keep, m->lscale, sizeof keep);
  int nfit = m->lfit[0] >= 0;
  cf_status st = nfit ? fit(m, msg, len) : cf_loops_build(m, msg, len);
  if (st == CF_OK) st = m->lsmooth ? smooth_axis(m, msg, len) : generators(m, msg, len);
  if (st != CF_OK) memcpy(m->lscale, keep, sizeof keep);
  return st;
}

/* the closure's residual: (p theta_A + q theta_B - 2 pi k)/(2 pi), (p tau_A + q tau_B)/perimeter */
static void closure_residual(const cf_miura *m, int k, double R[2])
{
  double x[4][2], y[4][3], N[4][3];
  corners(m, x, y, N);
  int p = m->lcpq[0], q = m->lcpq[1];
  R[0] = (p * m->ltheta[0] + q * m->ltheta[1] - 2 * CF_PI * k) / (2 * CF_PI);
  R[1] = (p * m->ltau[0] + q * m->ltau[1]) / perimeter(x);
}

/* the closure's residual after a cell build, for the turn k = lclose_k */
static cf_status close_resid(cf_miura *m, double *R, char *msg, size_t len)
{
  cf_status st = cell_once(m, msg, len);
  if (st != CF_OK) return st;
  closure_residual(m, m->lclose_k, R);
  return CF_OK;
}

/* Newton on the two varied quantities until the group closes (to 1e-12; accepted at 1e-10) */
static cf_status close_cell(cf_miura *m, char *msg, size_t len)
{
  double *slot[2] = {vary_slot(m, m->lvary[0]), vary_slot(m, m->lvary[1])};
  cf_status st = cell_once(m, msg, len);
  if (st != CF_OK) return st;
  double turn = (m->lcpq[0] * m->ltheta[0] + m->lcpq[1] * m->ltheta[1]) / (2 * CF_PI);
  int k = (int)lround(turn);
  if (k == 0) k = turn >= 0 ? 1 : -1;
  m->lclose_k = k;
  double best;
  int sing, failed;
  char why[400];
  st = newton(m, 2, slot, close_resid, 1e-12, &best, &sing, &failed, why, sizeof why);
  m->lvary_to[0] = *slot[0], m->lvary_to[1] = *slot[1];
  if (sing >= 0) {
    snprintf(msg, len, "vertex.loops.cell.close: %s and %s change the screws alike (the Jacobian is singular); expected two "
             "other quantities to vary", cf_lvary_name(m->lvary[0]), cf_lvary_name(m->lvary[1]));
    return CF_EINVAL;
  }
  if (failed >= 0) {
    snprintf(msg, len, "vertex.loops.cell.close: with %s = %.9g: %s", cf_lvary_name(m->lvary[failed]), *slot[failed], why);
    return st;
  }
  if (st != CF_OK) {
    snprintf(msg, len, "%s", why);
    return st;
  }
  if (!(best <= 1e-10)) {
    snprintf(msg, len, "vertex.loops.cell.close: varying %s (%.9g -> %.9g) and %s (%.9g -> %.9g) leaves g_A^%d g_B^%d %.3g "
             "from I (turn %d x 2 pi); expected other quantities to vary, or other (p*, q*)", cf_lvary_name(m->lvary[0]),
             m->lvary_from[0], *slot[0], cf_lvary_name(m->lvary[1]), m->lvary_from[1], *slot[1], m->lcpq[0], m->lcpq[1],
             best, k);
    return CF_EINVAL;
  }
  return CF_OK;
}

/* |g_A^p g_B^q - I|, the translation relative to the loop's perimeter */
static double closure_misfit(const cf_miura *m)
{
  double x[4][2], y[4][3], N[4][3];
  corners(m, x, y, N);
  cf_isometry a, b, g;
  cf_isometry_power(&m->lgen[0], m->lcpq[0], &a);
  cf_isometry_power(&m->lgen[1], m->lcpq[1], &b);
  cf_isometry_compose(&a, &b, &g);
  double r = 0, P = perimeter(x);
  for (int i = 0; i < 9; i++) r = fmax(r, fabs(g.Q[i] - (i % 4 == 0)));
  for (int i = 0; i < 3; i++) r = fmax(r, fabs(g.c[i]) / P);
  return r;
}

cf_status cf_lcell_build(cf_miura *m, char *msg, size_t len)
{
  char dummy[8];
  if (!msg || !len) msg = dummy, len = sizeof dummy;
  msg[0] = 0;
  if (m->lsheet) {
    cf_miura_clear(m);
    snprintf(msg, len, "vertex.loops.cell needs a vertex designed by its speeds and bending; a given flat sheet's loops "
             "move across it as it folds, so its outer loop is no fixed cell");
    return CF_EINVAL;
  }
  if (m->lcopies[0] < 1 || m->lcopies[1] < 1) {
    cf_miura_clear(m);
    snprintf(msg, len, "vertex.loops.cell.copies = [%d, %d]; expected at least one cell along each generator", m->lcopies[0],
             m->lcopies[1]);
    return CF_EINVAL;
  }
  if (!isfinite(m->laxis)) {
    cf_miura_clear(m);
    snprintf(msg, len, "vertex.loops.cell.axis is not finite; expected an angle (rad)");
    return CF_EINVAL;
  }
  int nfit = (m->lfit[0] >= 0) + (m->lfit[1] >= 0) + (m->lfit[2] >= 0), badfit = nfit == 1 || (m->lfit[2] >= 0 && nfit < 3);
  for (int a = 0; a < 3; a++) {
    if (m->lfit[a] > 3) badfit = 1;
    for (int b = a + 1; b < 3; b++)
      if (m->lfit[a] >= 0 && m->lfit[a] == m->lfit[b]) badfit = 1;
  }
  if (badfit) {
    cf_miura_clear(m);
    snprintf(msg, len, "vertex.loops.cell.fit = [%d, %d%s]; expected two different speeds among 0..3 (the entries of "
             "vertex.loops.speeds) to scale, or three for a rectangle", m->lfit[0], m->lfit[1], m->lfit[2] >= 0 ? ", ..." : "");
    return CF_EINVAL;
  }
  if (m->lclose) {
    if ((m->lcpq[0] == 0 && m->lcpq[1] == 0) || !cf_lvary_name(m->lvary[0]) || !cf_lvary_name(m->lvary[1]) ||
        m->lvary[0] == m->lvary[1] || (m->lsmooth && (m->lvary[0] == CF_LVARY_AXIS || m->lvary[1] == CF_LVARY_AXIS)) ||
        (m->foldf && (m->lvary[0] == CF_LVARY_FOLD || m->lvary[1] == CF_LVARY_FOLD))) {
      cf_miura_clear(m);
      snprintf(msg, len, "vertex.loops.cell.close = [%d, %d] with vary: expected (p*, q*) != (0, 0) and two different "
               "quantities among fold (a number), bending, length, axis (not with axis: smooth), sectors.0..2",
               m->lcpq[0], m->lcpq[1]);
      return CF_EINVAL;
    }
  }
  for (int k = 0; k < CF_MIURA_MAX; k++) m->lscale[k] = 1; /* every build fits afresh: equal inputs, equal cells */
  /* a closing cell starts every build from the given quantities (kept in lvary_from at the first
   * build); the solved ones stay in their places, so that check and mesh see the built state */
  if (m->lclose) {
    if (!m->lvary_init)
      for (int c = 0; c < 2; c++) m->lvary_from[c] = *vary_slot(m, m->lvary[c]);
    m->lvary_init = 1;
    for (int c = 0; c < 2; c++) *vary_slot(m, m->lvary[c]) = m->lvary_from[c];
  }
  cf_status st = m->lclose ? close_cell(m, msg, len) : cell_once(m, msg, len);
  if (m->lclose) m->lclosure = st == CF_OK ? closure_misfit(m) : (double)INFINITY;
  if (st == CF_OK) cell_finish(m);
  if (st != CF_OK) cf_miura_clear(m);
  return st;
}

cf_status cf_lcell_validate(const cf_miura *m, char *msg, size_t len)
{
  if (!(m->lpar <= 1e-9)) {
    snprintf(msg, len, "vertex.loops.cell: the flat outer loop is %.3g from a parallelogram (relative to its perimeter), so "
             "its translations do not tile the sheet; expected <= 1e-9 (give vertex.loops.cell.fit: two speeds to scale)",
             m->lpar);
    return CF_EINVAL;
  }
  if (!(m->lgmap <= 1e-9)) {
    snprintf(msg, len, "vertex.loops.cell: the screws place the corners %.3g off (or do not commute; relative); expected "
             "<= 1e-9", m->lgmap);
    return CF_ECLOSE;
  }
  if (m->lcorner >= 0 && !(m->lcorner <= 1e-6)) {
    snprintf(msg, len, "vertex.loops.cell: at the cells' corners the four curved creases do not close: P1 P2 P3 P4 - I is "
             "%.3g; expected <= 1e-6 (Theorem 5.1, as at the vertex)", m->lcorner);
    return CF_ECLOSE;
  }
  if (m->lclose && !(m->lclosure <= 1e-9)) {
    snprintf(msg, len, "vertex.loops.cell.close: g_A^%d g_B^%d is %.3g from I; expected <= 1e-9", m->lcpq[0], m->lcpq[1],
             m->lclosure);
    return CF_ECLOSE;
  }
  /* a closing group places cell (p, q) and (p + k p*, q + k q*) at one place: the copies' box
   * holds such a pair exactly when k = 1 fits, |p*| < copies[0] and |q*| < copies[1] */
  if ((m->lpq[0] || m->lpq[1]) && abs(m->lpq[0]) < m->lcopies[0] && abs(m->lpq[1]) < m->lcopies[1]) {
    snprintf(msg, len, "vertex.loops.cell.copies = [%d, %d] places a cell twice: the group closes, g_A^%d g_B^%d = I; "
             "expected at most |p*| = %d cells along g_A or at most |q*| = %d along g_B", m->lcopies[0], m->lcopies[1],
             m->lpq[0], m->lpq[1], abs(m->lpq[0]), abs(m->lpq[1]));
    return CF_EINVAL;
  }
  return CF_OK;
}

/* the cell's mesh (cf_loops_mesh), then copy (p, q): g_A^p g_B^q on the folded, + p t_A + q t_B on
 * the flat sheet, copy index q copies[0] + p */
cf_status cf_lcell_mesh(const cf_miura *m, size_t ns, size_t nv, const int copies[2], cf_mesh *out, int normals)
{
  memset(out, 0, sizeof *out);
  if (copies[0] < 1 || copies[1] < 1) return CF_EINVAL;
  cf_mesh cell;
  cf_status st = cf_loops_mesh(m, ns, nv, &cell, 0); /* (the copies' normals are made below) */
  if (st != CF_OK) return st;
  size_t nc = (size_t)copies[0] * (size_t)copies[1], np1 = cell.np, nt1 = cell.nt, nb = cell.nblock;
  st = cf_mesh_alloc_blocks(out, np1 * nc, nt1 * nc, nb * nc);
  if (st != CF_OK) {
    cf_mesh_clear(&cell);
    return st;
  }
  cf_isometry gq;
  cf_isometry_identity(&gq);
  for (int q = 0; q < copies[1]; q++) {
    cf_isometry g = gq;
    for (int p = 0; p < copies[0]; p++) {
      size_t c = (size_t)q * (size_t)copies[0] + (size_t)p, ov = np1 * c, ot = nt1 * c;
      for (size_t k = 0; k < np1; k++) {
        cf_isometry_apply(&g, &cell.y[3 * k], &out->y[3 * (ov + k)]);
        for (int a = 0; a < 2; a++) out->x[2 * (ov + k) + a] = cell.x[2 * k + a] + p * m->ltrans[0][a] + q * m->ltrans[1][a];
        out->lambda[ov + k] = cell.lambda[k], out->density[ov + k] = cell.density[k], out->h[ov + k] = cell.h[k];
      }
      for (size_t t = 0; t < nt1; t++) {
        for (int a = 0; a < 3; a++) out->tri[3 * (ot + t) + a] = cell.tri[3 * t + a] + (int)ov;
        out->tri_tile[ot + t] = cell.tri_tile[t];
      }
      for (size_t b = 0; b < nb; b++) {
        size_t d = nb * c + b;
        out->blk[3 * d] = cell.blk[3 * b] + ov, out->blk[3 * d + 1] = cell.blk[3 * b + 1], out->blk[3 * d + 2] = cell.blk[3 * b + 2];
      }
      cf_isometry next;
      cf_isometry_compose(&m->lgen[0], &g, &next);
      g = next;
    }
    cf_isometry next;
    cf_isometry_compose(&m->lgen[1], &gq, &next);
    gq = next;
  }
  cf_mesh_clear(&cell);
  if (normals) cf_mesh_normals(out);
  /* 1e-9 rad: as the report calls the sides smooth; the chords next to a side still meet at the
   * strips' own turn, which is no crease */
  if (fabs(m->ledge[0]) < 1e-9 && fabs(m->ledge[1]) < 1e-9) out->cell_tris = nt1;
  return CF_OK;
}
