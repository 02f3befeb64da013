/* Curved Miura vertices whose rulings close into loops (Algorithm 6, src/loops.c): the loop
 * condition holds along the creases, each crease is developable seen from both tiles, the tiles
 * are isometric to the flat sheet (first fundamental forms), Theorem 5.1 holds on the creases'
 * binormals, the creases are space curves, the log-form energies agree with a finite-difference
 * surface integral of the curvature squared built from the creases and normals alone, no bending
 * gives the straight-crease vertex with no energy, and bad vertices are refused with a message. */
#include "check.h"
#include "curvefold.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.141592653589793;
static const char *SPEEDS[6] = {"1", "1 + 0.2*s", "1.3", "1 - 0.1*s", "1.1", "0.9 + 0.1*s"};

static void setup(cf_miura *m, int n, const char *bend, double fold, int branch)
{
  char err[200];
  cf_miura_opts_default(m);
  m->loops = 1;
  m->n = n;
  if (n == 4) m->sector[0] = 1.0, m->sector[1] = 1.7, m->sector[2] = 1.5;
  else
    for (int k = 0; k < n - 1; k++) m->sector[k] = 2 * PI / n + 0.1 * (k % 2 ? -1 : 1);
  for (int k = 1; k <= n - 3; k++) m->lfold[k] = fold * (k % 2 ? 1 : -0.7);
  m->lbranch = branch;
  for (int k = 0; k < n; k++) cf_field_expr(SPEEDS[k], "st", &m->speedf[k], err, sizeof err);
  cf_field_expr(bend, "st", &m->bend, err, sizeof err);
  m->length = 1;
  m->thickness = 0.01;
}

/* a given flat sheet: four circular arcs of curvature K[k] from the vertex */
static const double K[4] = {0.1, 0.6, 0.15, -0.6};
static void setup_sheet(cf_miura *m, double fold)
{
  cf_miura_opts_default(m);
  m->loops = 1, m->lsheet = 1;
  m->n = 4;
  m->sector[0] = 1.0, m->sector[1] = 1.7, m->sector[2] = 1.5;
  m->lfold[1] = fold;
  m->lbranch = 1;
  for (int k = 0; k < 4; k++) m->flatk[k] = cf_field_const(K[k]);
  m->length = 1;
  m->thickness = 0.01;
}

/* the vertex owns its speeds, flat curvatures and bending: cf_miura_destroy frees them (a leak
 * fails under valgrind) */
static void release(cf_miura *m) { cf_miura_destroy(m); }

static const double *Y(const cf_miura *m, size_t i, int k) { return m->ly + (i * (size_t)m->n + (size_t)k) * 3; }
static const double *NN(const cf_miura *m, size_t i, int k) { return m->lN + (i * (size_t)m->n + (size_t)k) * 3; }

/* d/ds of crease k's points (order 1) or second derivative (order 2) at grid point i: central
 * differences, one-sided second-order ones at the ends */
static void dY(const cf_miura *m, size_t i, int k, int order, double o[3])
{
  double h = m->u[1] - m->u[0];
  size_t np = m->np;
  for (int a = 0; a < 3; a++) {
    double f[4];
    if (i == 0) {
      for (int q = 0; q < 4; q++) f[q] = Y(m, q, k)[a];
      o[a] = order == 1 ? (-3 * f[0] + 4 * f[1] - f[2]) / (2 * h) : (2 * f[0] - 5 * f[1] + 4 * f[2] - f[3]) / (h * h);
    } else if (i == np - 1) {
      for (int q = 0; q < 4; q++) f[q] = Y(m, np - 1 - (size_t)q, k)[a];
      o[a] = order == 1 ? (3 * f[0] - 4 * f[1] + f[2]) / (2 * h) : (2 * f[0] - 5 * f[1] + 4 * f[2] - f[3]) / (h * h);
    } else {
      double fm = Y(m, i - 1, k)[a], f0 = Y(m, i, k)[a], fp = Y(m, i + 1, k)[a];
      o[a] = order == 1 ? (fp - fm) / (2 * h) : (fp - 2 * f0 + fm) / (h * h);
    }
  }
}

/* tile j's energy from the creases and normals alone: X = (1 - v) y_j + v y_(j+1), its second
 * fundamental form from finite differences of X along s against the stored normal, the mean
 * curvature 2H = (L G - 2 M F)/(E G - F^2) (X_vv = 0), (Em h^3/24) int (2H)^2 dA: Simpson in s,
 * 8-point Gauss in v.  The differences are O(h^2): about 1e-5 relative on 513 points. */
static double fd_energy(const cf_miura *m, int j)
{
  static const double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                               0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static const double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                               0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  int n = m->n, j1 = (j + 1) % n;
  double h = m->u[1] - m->u[0], E = 0;
  for (size_t i = 1; i < m->np; i++) { /* at the vertex the tile has no width: no area */
    double d0[3], d1[3], dd0[3], dd1[3], Xv[3], acc = 0;
    dY(m, i, j, 1, d0), dY(m, i, j1, 1, d1), dY(m, i, j, 2, dd0), dY(m, i, j1, 2, dd1);
    for (int a = 0; a < 3; a++) Xv[a] = Y(m, i, j1)[a] - Y(m, i, j)[a];
    const double *N = NN(m, i, j);
    for (int q = 0; q < 8; q++) {
      double v = 0.5 * (gx[q] + 1), Xs[3], Xss[3], Xsv[3];
      for (int a = 0; a < 3; a++) {
        Xs[a] = (1 - v) * d0[a] + v * d1[a];
        Xss[a] = (1 - v) * dd0[a] + v * dd1[a];
        Xsv[a] = d1[a] - d0[a];
      }
      double e = Xs[0] * Xs[0] + Xs[1] * Xs[1] + Xs[2] * Xs[2], f = Xs[0] * Xv[0] + Xs[1] * Xv[1] + Xs[2] * Xv[2];
      double g = Xv[0] * Xv[0] + Xv[1] * Xv[1] + Xv[2] * Xv[2];
      double L = Xss[0] * N[0] + Xss[1] * N[1] + Xss[2] * N[2], M = Xsv[0] * N[0] + Xsv[1] * N[1] + Xsv[2] * N[2];
      double det = e * g - f * f, H2 = (L * g - 2 * M * f) / det;
      acc += 0.5 * gw[q] * H2 * H2 * sqrt(det);
    }
    E += acc * (i == 0 || i == m->np - 1 ? 1 : i % 2 ? 4 : 2) * h / 3;
  }
  double th = m->hsec[j] > 0 ? m->hsec[j] : m->thickness;
  return m->modulus * th * th * th / 24 * E;
}

/* the largest distance of crease k's points from the plane through the vertex and two of its
 * points, over its length (0 for a planar crease) */
static double nonplanarity(const cf_miura *m, int k)
{
  const double *a = Y(m, m->np / 3, k), *b = Y(m, m->np - 1, k);
  double nrm[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  double l = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]), worst = 0;
  for (size_t i = 0; i < m->np; i++) {
    const double *y = Y(m, i, k);
    worst = fmax(worst, fabs(y[0] * nrm[0] + y[1] * nrm[1] + y[2] * nrm[2]) / l);
  }
  return worst;
}

static void refused(cf_miura *m, const char *what, const char *expect)
{
  char msg[500];
  cf_status st = cf_miura_build(m, msg, sizeof msg);
  if (st == CF_OK) st = cf_miura_validate(m, NULL, NULL, msg, sizeof msg);
  char label[300];
  snprintf(label, sizeof label, "%s is refused, naming it (\"%s\")", what, expect);
  if (!check_true(st != CF_OK && strstr(msg, expect) != NULL, label)) printf("  status %d: %s\n", st, msg);
  release(m);
}

int main(void)
{
  char msg[500];
  cf_miura m;
  cf_tcheck r;
  double thm = 0;

  /* a general four-crease vertex: unequal sectors, four different speeds, bending growing along s */
  setup(&m, 4, "0.3 + 0.2*s", 0.8, 1);
  cf_status st = cf_miura_build(&m, msg, sizeof msg);
  if (!check_int(st, CF_OK, "a curved Miura vertex with ruling loops and four unequal speeds is built")) printf("  %s\n", msg);
  st = cf_miura_validate(&m, &r, &thm, msg, sizeof msg);
  if (!check_int(st, CF_OK, "it validates (loops close, creases developable, isometric, Theorem 5.1, no crossing)"))
    printf("  %s\n", msg);
  /* tolerances: the integration runs at rtol 1e-11, so the invariants hold to ~1e-10 */
  check_abs(r.closure, 0, 1e-9, "the loop condition G = rho_1 ... rho_4 = 1 holds along the creases (1e-9)");
  check_abs(r.developability, 0, 1e-9, "every crease has the same geodesic curvature seen from both tiles (1e-9 x length)");
  check_abs(r.isometry, 0, 1e-9, "the tiles' first fundamental forms match the flat sheet's, integrated apart (1e-9)");
  check_abs(thm, 0, 1e-9, "Theorem 5.1: P1 P2 P3 P4 = I on the creases' binormals wherever they curve (1e-9)");
  for (int k = 0; k < 4; k++) {
    char label[160];
    snprintf(label, sizeof label, "crease %d is a space curve: it leaves every plane through the vertex by > 1e-4", k + 1);
    check_true(nonplanarity(&m, k) > 1e-4, label);
  }
  int nv = 0;
  for (int k = 0; k < 4; k++) nv += m.valley[k];
  check_true(nv == 1 || nv == 3, "the tangent cone folds 3:1 (mountains against valleys)");
  for (int j = 0; j < 4; j++) {
    char label[200];
    double fd = fd_energy(&m, j);
    snprintf(label, sizeof label, "tile %d: the log-form energy agrees with the finite-difference surface integral of "
             "(2H)^2 from the creases and normals (1e-4; the differences are O(h^2))", j + 1);
    check_rel(m.energy[j], fd, 1e-4, label);
    if (j == 0) printf("  tile 1: exact %.12g, finite differences %.12g\n", m.energy[j], fd);
  }
  check_true(m.energy_err < 1e-8 * cf_miura_energy(&m), "the energy's error estimate (Simpson on the grid against the "
             "integrated quadrature) is below 1e-8 relative");
  cf_mesh me;
  st = cf_miura_mesh(&m, 64, 8, 1, &me);
  check_int(st, CF_OK, "the vertex meshes: one block per tile");
  if (st == CF_OK) {
    check_int((long)me.nblock, 4, "four blocks");
    double Em[4] = {0, 0, 0, 0};
    for (size_t t = 0; t < me.nt; t++) {
      const int *v = &me.tri[3 * t];
      double ax = me.x[2 * v[1]] - me.x[2 * v[0]], ay = me.x[2 * v[1] + 1] - me.x[2 * v[0] + 1];
      double bx = me.x[2 * v[2]] - me.x[2 * v[0]], by = me.x[2 * v[2] + 1] - me.x[2 * v[0] + 1];
      Em[me.tri_tile[t]] += 0.5 * fabs(ax * by - ay * bx) * (me.density[v[0]] + me.density[v[1]] + me.density[v[2]]) / 3;
    }
    check_rel(Em[1], m.energy[1], 2e-2, "the mesh's energy density over its flat triangles gives tile 2's energy (2%, 64 x 8)");
    cf_mesh_clear(&me);
  }
  double E1 = cf_miura_energy(&m);
  /* the sheet this vertex is cut from (its flat creases' curvature against arc length, as splines),
   * folded by the given-sheet construction to the same fold: the same vertex */
  {
    cf_miura q;
    setup_sheet(&q, 0.8);
    for (int k = 0; k < 4; k++) {
      double sg[513], kv[513];
      for (size_t i = 0; i < m.np && i < 513; i++) sg[i] = m.lsig[i * 4 + (size_t)k], kv[i] = m.lkap[i * 4 + (size_t)k];
      cf_field_free(q.flatk[k]);
      q.flatk[k] = NULL;
      cf_field_table(m.np, sg, kv, &q.flatk[k], msg, sizeof msg);
    }
    q.sector[0] = m.sector[0], q.sector[1] = m.sector[1], q.sector[2] = m.sector[2];
    q.length = m.lsig[(m.np - 1) * 4];
    st = cf_miura_build(&q, msg, sizeof msg);
    if (!check_int(st, CF_OK, "the designed vertex's own flat sheet, given as four curvature tables, folds")) printf("  %s\n", msg);
    if (st == CF_OK) {
      printf("  the sheet of the designed vertex folded: E %.15g against %.15g\n", cf_miura_energy(&q), E1);
      check_rel(cf_miura_energy(&q), E1, 1e-7, "folded to the same fold it is the designed vertex: the same energy (1e-7, "
                "the tables' cubic splines)");
      double dc = 0;
      for (int k = 0; k < 4; k++) dc = fmax(dc, fabs(q.lc[(q.np - 1) * 4 + (size_t)k] - m.lc[(m.np - 1) * 4 + (size_t)k]));
      check_abs(dc, 0, 1e-6, "and the same speeds, which the given-sheet construction solves for (1e-6)");
    }
    release(&q);
  }
  release(&m);

  /* the energy is quadratic in a small bending (the shape barely changes) */
  setup(&m, 4, "0.002", 0.8, 1);
  cf_miura_build(&m, msg, sizeof msg);
  double Ea = cf_miura_energy(&m);
  release(&m);
  setup(&m, 4, "0.004", 0.8, 1);
  cf_miura_build(&m, msg, sizeof msg);
  double Eb = cf_miura_energy(&m);
  release(&m);
  check_rel(Eb / Ea, 4, 1e-2, "doubling a small bending quadruples the energy (1%)");
  check_true(E1 > Eb, "the bent vertex stores more than the slightly bent one");

  /* no bending: the straight-crease vertex, planar tiles, no energy */
  setup(&m, 4, "0", 0.8, 1);
  st = cf_miura_build(&m, msg, sizeof msg);
  if (st == CF_OK) st = cf_miura_validate(&m, &r, &thm, msg, sizeof msg);
  if (!check_int(st, CF_OK, "with no bending the vertex builds and validates")) printf("  %s\n", msg);
  if (st == CF_OK) {
    check_abs(cf_miura_energy(&m), 0, 0, "with no bending it stores no energy (exactly)");
    double off = 0;
    for (int k = 0; k < 4; k++) {
      const double *b = Y(&m, m.np - 1, k);
      double lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
      for (size_t i = 1; i < m.np; i++) {
        const double *y = Y(&m, i, k);
        double c[3] = {y[1] * b[2] - y[2] * b[1], y[2] * b[0] - y[0] * b[2], y[0] * b[1] - y[1] * b[0]};
        off = fmax(off, sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / lb);
      }
    }
    check_abs(off, 0, 1e-12, "with no bending every crease is a straight line from the vertex (1e-12)");
  }
  release(&m);

  /* a given flat sheet folding: its creases stay the given arcs whatever the fold */
  double Es[3], folds[3] = {0.3, 0.5, 0.6};
  for (int q = 0; q < 3; q++) {
    setup_sheet(&m, folds[q]);
    st = cf_miura_build(&m, msg, sizeof msg);
    if (st == CF_OK) st = cf_miura_validate(&m, &r, &thm, msg, sizeof msg);
    char label[200];
    snprintf(label, sizeof label, "a given flat sheet of four circular arcs folds to fold angle %.1f and validates", folds[q]);
    if (!check_int(st, CF_OK, label)) printf("  %s\n", msg);
    Es[q] = st == CF_OK ? cf_miura_energy(&m) : -1;
    if (st != CF_OK) {
      release(&m);
      continue;
    }
    /* the flat creases against the arcs in closed form: x(sigma) = R(th0) (sin(K sigma)/K, (1 - cos(K sigma))/K) */
    double worst = 0, th0 = 0, cworst = 0;
    for (int k = 0; k < 4; k++) {
      for (size_t i = 0; i < m.np; i++) {
        double sg = m.lsig[i * 4 + (size_t)k], a = sin(K[k] * sg) / K[k], b = (1 - cos(K[k] * sg)) / K[k];
        double x = cos(th0) * a - sin(th0) * b, y = sin(th0) * a + cos(th0) * b;
        const double *xf = m.lx + (i * 4 + (size_t)k) * 2;
        worst = fmax(worst, hypot(xf[0] - x, xf[1] - y));
        if (k == 0) cworst = fmax(cworst, fabs(m.lc[i * 4] - 1) + fabs(sg - m.u[i]));
      }
      th0 += m.sector[k];
    }
    snprintf(label, sizeof label, "fold %.1f: the flat creases are the given circular arcs at their arc lengths (1e-9)", folds[q]);
    check_abs(worst, 0, 1e-9, label);
    if (q == 1) {
      check_abs(cworst, 0, 1e-12, "crease 1 runs at speed 1: s is its arc length");
      check_abs(r.closure, 0, 1e-9, "the folded sheet: the loop condition (1e-9)");
      check_abs(r.isometry, 0, 1e-9, "the folded sheet: isometric to the flat one (1e-9)");
      check_abs(thm, 0, 1e-9, "the folded sheet: Theorem 5.1 (1e-9)");
      check_rel(m.energy[3], fd_energy(&m, 3), 1e-4, "the folded sheet: tile 4's energy against the finite differences (1e-4)");
    }
    release(&m);
  }
  check_true(Es[0] > 0 && Es[0] < Es[1] && Es[1] < Es[2], "the sheet stores more energy the more it is folded");
  /* a flat crease whose curvature varies along it (a clothoid piece: k = 0.6 + 0.3 sigma) */
  setup_sheet(&m, 0.5);
  cf_field_free(m.flatk[1]);
  cf_field_expr("0.6 + 0.3*s", "st", &m.flatk[1], msg, sizeof msg);
  st = cf_miura_build(&m, msg, sizeof msg);
  if (st == CF_OK) st = cf_miura_validate(&m, &r, &thm, msg, sizeof msg);
  if (!check_int(st, CF_OK, "a sheet with a clothoid crease folds and validates")) printf("  %s\n", msg);
  if (st == CF_OK) {
    /* the crease on the sheet against th(sigma) = th0 + 0.6 sigma + 0.15 sigma^2 integrated by Simpson (2000 steps) */
    double worst = 0, th0 = m.sector[0];
    for (size_t i = 0; i < m.np; i += 8) {
      double sg = m.lsig[i * 4 + 1], x = 0, y = 0;
      int N2 = 2000;
      for (int q = 0; q <= N2; q++) {
        double u = sg * q / N2, th = th0 + 0.6 * u + 0.15 * u * u, w = (q == 0 || q == N2 ? 1 : q % 2 ? 4 : 2) * sg / N2 / 3;
        x += w * cos(th), y += w * sin(th);
      }
      const double *xf = m.lx + (i * 4 + 1) * 2;
      worst = fmax(worst, hypot(xf[0] - x, xf[1] - y));
    }
    check_abs(worst, 0, 1e-9, "the clothoid crease on the folded sheet's development is the given one (1e-9)");
  }
  release(&m);
  setup_sheet(&m, 0.02);
  cf_miura_build(&m, msg, sizeof msg);
  double Ef1 = cf_miura_energy(&m);
  release(&m);
  setup_sheet(&m, 0.04);
  cf_miura_build(&m, msg, sizeof msg);
  double Ef2 = cf_miura_energy(&m);
  release(&m);
  check_rel(Ef2 / Ef1, 4, 2e-2, "near flat the sheet's energy grows as the fold squared (2%)");

  /* bad vertices */
  setup(&m, 4, "0.3", 0.8, 1);
  m.n = 5;
  refused(&m, "an odd number of creases", "expected 4");
  setup(&m, 6, "0.3", 1.5, 1);
  refused(&m, "six creases (the loop condition is not kept; one speed would have to be solved)", "expected 4");
  setup(&m, 4, "0.3", 0.8, 1);
  m.sector[1] = 3.5;
  refused(&m, "a sector wider than pi", "vertex.loops.sectors.1");
  setup(&m, 4, "0.3", 0.8, 1);
  m.sector[1] = 2.9, m.sector[2] = 2.9;
  refused(&m, "sectors that leave no room for the last one", "the sectors make 2 pi");
  setup(&m, 4, "0.3", 2.5, 1);
  m.sector[0] = 1.5, m.sector[1] = 1.5, m.sector[2] = 0.4;
  refused(&m, "a fold the tangent cone cannot make", "no tangent cone");
  setup(&m, 4, "0.3", 0, 1);
  refused(&m, "an unfolded tangent cone", "is not folded");
  setup(&m, 4, "0.3", 0.8, 1);
  cf_field_free(m.speedf[2]);
  cf_field_expr("0.5 - s", "st", &m.speedf[2], msg, sizeof msg);
  refused(&m, "a crease whose speed turns negative", "vertex.loops.speeds.2");
  setup(&m, 4, "6", 0.8, 1);
  refused(&m, "bending that folds a tile over itself or the sheet onto itself", "at s=");
  setup_sheet(&m, 0.5);
  cf_field_free(m.flatk[1]);
  m.flatk[1] = cf_field_const(-0.6);
  refused(&m, "a flat crease curving against the fold", "crease 2 would have to run backwards");
  setup_sheet(&m, 0.5);
  cf_field_free(m.flatk[2]);
  m.flatk[2] = cf_field_const(0);
  refused(&m, "a straight flat crease (its speed is not determined)", "vertex.loops.flat.2 = 0");
  setup_sheet(&m, 0.9);
  refused(&m, "a sheet folded until a crease lies flat", "folds flat");
  return check_summary();
}
