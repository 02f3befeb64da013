/* A loops vertex as the unit cell of a doubly periodic sheet (src/lcell.c): the fitted flat outer
 * loop is a parallelogram, the cells fill its translations' lattice exactly (their flat area is the
 * parallelogram's), the screws take every side of the folded cell onto the opposite side (checked
 * on the meshed copies, point by point), all four corners lie at one distance from every axis of
 * the family, the reported folds across the sides agree with the meshed copies' normals, axis:
 * smooth makes both sides smooth, the energy is the cells' sum, and bad cells are refused. */
#include "check.h"
#include "curvefold.h"
#include "app/app.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef PROBLEMS
#define PROBLEMS "problems"
#endif

static double dist3(const double *a, const double *b)
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* the largest gap between row r of block b1 and row r2 of block b2 reversed (folded and flat) */
static void side_gap(const cf_mesh *me, size_t b1, size_t b2, double *gy, double *gx)
{
  size_t rows = me->blk[3 * b1 + 1], cols = me->blk[3 * b1 + 2];
  size_t o1 = me->blk[3 * b1] + (rows - 1) * cols, o2 = me->blk[3 * b2] + (rows - 1) * cols;
  *gy = *gx = 0;
  for (size_t q = 0; q < cols; q++) {
    size_t i = o1 + q, j = o2 + (cols - 1 - q);
    *gy = fmax(*gy, dist3(&me->y[3 * i], &me->y[3 * j]));
    *gx = fmax(*gx, hypot(me->x[2 * i] - me->x[2 * j], me->x[2 * i + 1] - me->x[2 * j + 1]));
  }
}

/* the unit normal of the triangle next to the outer row of block b, at column q */
static void edge_normal(const cf_mesh *me, size_t b, size_t q, double nrm[3])
{
  size_t rows = me->blk[3 * b + 1], cols = me->blk[3 * b + 2], o = me->blk[3 * b];
  const double *p0 = &me->y[3 * (o + (rows - 1) * cols + q)], *p1 = &me->y[3 * (o + (rows - 1) * cols + q + 1)];
  const double *p2 = &me->y[3 * (o + (rows - 2) * cols + q)];
  double a[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, c[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  nrm[0] = a[1] * c[2] - a[2] * c[1], nrm[1] = a[2] * c[0] - a[0] * c[2], nrm[2] = a[0] * c[1] - a[1] * c[0];
  double l = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
  for (int i = 0; i < 3; i++) nrm[i] /= l;
}

static double angle(const double a[3], const double b[3])
{
  double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  return acos(fmax(-1.0, fmin(1.0, c)));
}

/* Theorem 5.1 at a corner, from the cell's outputs: crease 3's end of cell (0, 0), crease 2's of
 * g_A's, crease 4's of g_B's and crease 1's of g_A g_B's meet at y_2; their binormals turned by the
 * cells' rotations, in their order around the corner on the flat sheet */
static double corner_residual(const cf_miura *m)
{
  cf_isometry R[4];
  cf_isometry_identity(&R[0]);
  R[1] = m->lgen[0], R[2] = m->lgen[1];
  cf_isometry_compose(&m->lgen[0], &m->lgen[1], &R[3]);
  const int cr[4] = {2, 1, 3, 0};
  double b[4][3], ang[4], bo[4][3];
  for (int c = 0; c < 4; c++) {
    double th = m->lth[(m->np - 1) * 4 + (size_t)cr[c]];
    ang[c] = atan2(-sin(th), -cos(th));
    for (int i = 0; i < 3; i++) {
      b[c][i] = 0;
      for (int k = 0; k < 3; k++) b[c][i] += R[c].Q[3 * i + k] * m->binormal[cr[c]][k];
    }
  }
  int used[4] = {0, 0, 0, 0};
  for (int c = 0; c < 4; c++) { /* by angle: a selection sort */
    int best = -1;
    for (int k = 0; k < 4; k++)
      if (!used[k] && (best < 0 || ang[k] < ang[best])) best = k;
    used[best] = 1;
    memcpy(bo[c], b[best], sizeof bo[c]);
  }
  double res = INFINITY;
  cf_miura_vertex(4, (const double(*)[3])bo, &res, NULL, 0);
  return res;
}

int main(void)
{
  cf_problem p;
  cf_diag d;
  memset(&d, 0, sizeof d);
  if (cf_problem_load(PROBLEMS "/miura-cell.yaml", NULL, 0, &p, &d) != CF_OK) {
    printf("FAIL: problems/miura-cell.yaml loads: %s\n", d.msg);
    return 1;
  }
  cf_miura *m = p.vertex;
  char msg[500];
  cf_status st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_OK, "the cell of miura-cell.yaml builds");
  if (st != CF_OK) {
    printf("  %s\n", msg);
    return 1;
  }
  cf_tcheck r;
  double thm;
  st = cf_miura_validate(m, &r, &thm, msg, sizeof msg);
  check_true(st == CF_OK, "the 4 x 3 structure is valid (parallelogram, screws, no cell twice, no crossing)");
  if (st != CF_OK) printf("  %s\n", msg);

  /* the flat outer loop, from the mesh's last rows: x_0 + x_2 = x_1 + x_3 (Newton stops at 1e-13
   * relative; 1e-11 leaves the CVODES state's own error room) */
  check_abs(m->lpar, 0, 1e-12, "the fitted flat outer loop is a parallelogram to 1e-12 (relative to its perimeter)");
  check_true(m->lscale[2] != 1 && m->lscale[3] != 1 && m->lscale[0] == 1 && m->lscale[1] == 1,
             "only the speeds named by fit (2 and 3) are scaled");

  /* the cells fill the lattice: the flat tiles' areas (Simpson on 513 points, error ~h^4) sum to
   * |t_A x t_B| */
  double A[CF_MIURA_MAX], area = 0;
  cf_loops_areas(m, A);
  for (int j = 0; j < 4; j++) area += A[j];
  double par = fabs(m->ltrans[0][0] * m->ltrans[1][1] - m->ltrans[0][1] * m->ltrans[1][0]);
  check_rel(area, par, 1e-9, "the cell's flat area equals the parallelogram |t_A x t_B| of its translations to 1e-9");

  /* the copies' sides match point by point (an independent test of the generators on the mesh) */
  int two[2] = {2, 2};
  cf_mesh me;
  st = cf_lcell_mesh(m, 64, 8, two, &me, 1);
  check_true(st == CF_OK && me.nblock == 16, "2 x 2 copies mesh into 16 blocks (4 tiles per cell)");
  double gy, gx;
  /* cell (0, 0) tile 3's outer row against cell (1, 0) = g_A (cell)'s tile 1, reversed */
  side_gap(&me, 2, 4 * 1 + 0, &gy, &gx);
  printf("  g_A side gap: folded %.3g, flat %.3g\n", gy, gx);
  check_abs(gy, 0, 1e-12, "g_A puts tile 1's outer ruling onto tile 3's (folded, to 1e-12)");
  check_abs(gx, 0, 1e-12, "t_A puts them together on the flat sheet (to 1e-12)");
  /* cell (0, 0) tile 2's outer row against cell (0, 1) = g_B (cell)'s tile 4 */
  side_gap(&me, 1, 4 * 2 + 3, &gy, &gx);
  printf("  g_B side gap: folded %.3g, flat %.3g\n", gy, gx);
  check_abs(gy, 0, 1e-12, "g_B puts tile 4's outer ruling onto tile 2's (folded, to 1e-12)");
  check_abs(gx, 0, 1e-12, "t_B puts them together on the flat sheet (to 1e-12)");
  /* the four cells at the corner y_2 of cell (0, 0) meet at one point */
  {
    size_t c00 = me.blk[3 * 1] + 64 * 9 + 8, c10 = me.blk[3 * 4] + 64 * 9 + 8, c01 = me.blk[3 * 11] + 64 * 9 + 0,
           c11 = me.blk[3 * 12] + 64 * 9 + 0;
    double g = fmax(dist3(&me.y[3 * c00], &me.y[3 * c10]), fmax(dist3(&me.y[3 * c00], &me.y[3 * c01]), dist3(&me.y[3 * c00], &me.y[3 * c11])));
    check_abs(g, 0, 1e-12, "the four cells meet at one corner (crease 3's end of cell (0, 0) = crease 1's of cell (1, 1))");
  }
  /* smooth across the sides: the triangles next to the side on both cells have one normal but for
   * the surface's own turn over half a strip on each side (<= max |beta| ds, ds = length/64) */
  double n1[3], n2[3], bmax = 0;
  for (int j = 0; j < 4; j++) bmax = fmax(bmax, fabs(m->lbeta[(m->np - 1) * 4 + (size_t)j]));
  double turn = bmax * m->length / 64;
  printf("  the strips' turn: %.3g rad\n", turn);
  edge_normal(&me, 2, 3, n1);
  edge_normal(&me, 4, 8 - 4, n2);
  check_abs(angle(n1, n2), 0, turn, "axis: smooth: the meshed copies' normals agree across g_A's side to the strip's turn");
  edge_normal(&me, 1, 3, n1);
  edge_normal(&me, 11, 8 - 4, n2);
  check_abs(angle(n1, n2), 0, turn, "axis: smooth: and across g_B's side");
  cf_mesh_clear(&me);
  /* the smooth axis in closed form: the normal of the plane of the four binormals at s = length
   * (Theorem 5.1 on four creases puts them in one plane) */
  {
    double worst = 0;
    for (int k = 0; k < 4; k++) {
      const double *b = m->binormal[k];
      worst = fmax(worst, fabs(b[0] * m->laxe[0] + b[1] * m->laxe[1] + b[2] * m->laxe[2]));
    }
    printf("  smooth axis against the four binormals: %.3g\n", worst);
    check_abs(worst, 0, 1e-9, "the smooth axis is perpendicular to all four binormals at the outer loop (1e-9)");
  }
  /* 1e-9 rad: the smooth angle is bisected to 1e-15; the folds come from normals good to the
   * loop condition's 1e-11 */
  check_abs(m->ledge[0], 0, 1e-9, "axis: smooth: no fold across the side of creases 4 and 3");
  check_abs(m->ledge[1], 0, 1e-9, "axis: smooth: and none across the side of creases 2 and 3 (measured, not imposed)");

  /* the corners: four curved creases close there when the sides are smooth */
  double cres = corner_residual(m);
  printf("  corner: Theorem 5.1 %.3g (reported %.3g)\n", cres, m->lcorner);
  check_abs(cres, 0, 1e-10, "at the cells' corners the four curved creases close: P1 P2 P3 P4 = I (Theorem 5.1, 1e-10)");
  check_abs(m->lcorner, cres, 1e-12, "the library reports the same corner residual");

  /* smooth across g_A's sides makes g_B's smooth too: measured, not imposed, on three more cells
   * (other sectors, folds of both signs, bending varying along s) */
  {
    const struct {
      double sec[3], fold;
      const char *bend, *speed[4];
    } cells[3] = {{{1.2, 1.5, 1.4}, 0.4, "0.15", {"1", "1", "1", "1"}},
                  {{1.3, 1.3, 1.3}, 0.5, "0.1 + 0.1*s", {"1", "1", "1", "1"}},
                  {{1.0, 1.7, 1.5}, 0.3, "-0.1", {"1", "1", "0.815", "0.566"}}};
    cf_miura c2 = *m;
    c2.ly = c2.lN = c2.lx = c2.lth = c2.lc = c2.lbeta = c2.lG = c2.lsig = c2.lkap = NULL;
    c2.u = c2.sig = c2.c = c2.kap = c2.speed = c2.w = NULL;
    c2.np = 0;
    double worst_b = 0;
    int built = 1;
    for (int i = 0; i < 3; i++) {
      cf_field *own[5];
      memcpy(c2.sector, cells[i].sec, sizeof cells[i].sec);
      c2.lfold[1] = cells[i].fold;
      cf_field_expr(cells[i].bend, "st", &own[4], msg, sizeof msg);
      c2.bend = own[4];
      for (int k = 0; k < 4; k++) cf_field_expr(cells[i].speed[k], "st", &own[k], msg, sizeof msg), c2.speedf[k] = own[k];
      if (cf_miura_build(&c2, msg, sizeof msg) != CF_OK || !(fabs(c2.ledge[0]) <= 1e-9)) {
        built = 0;
        printf("  cell %d: %s (fold across g_A %.3g)\n", i, msg, c2.ledge[0]);
      } else
        worst_b = fmax(worst_b, fabs(c2.ledge[1]));
      cf_miura_clear(&c2);
      for (int k = 0; k < 5; k++) cf_field_free(own[k]);
    }
    printf("  smooth on g_B's sides of three more cells: %.3g rad\n", worst_b);
    check_true(built, "three more cells build with axis: smooth, no fold across g_A's sides");
    check_abs(worst_b, 0, 1e-9, "and on each, none across g_B's sides either (1e-9 rad)");
  }

  /* creases straight at their ends (bending 0.1 (1 - s)): no binormals there, the angle is searched */
  {
    cf_miura c3 = *m;
    c3.ly = c3.lN = c3.lx = c3.lth = c3.lc = c3.lbeta = c3.lG = c3.lsig = c3.lkap = NULL;
    c3.u = c3.sig = c3.c = c3.kap = c3.speed = c3.w = NULL;
    c3.np = 0;
    cf_field *bend;
    cf_field_expr("0.1*(1 - s)", "st", &bend, msg, sizeof msg);
    c3.bend = bend;
    st = cf_miura_build(&c3, msg, sizeof msg);
    check_true(st == CF_OK && fabs(c3.ledge[0]) < 1e-9 && fabs(c3.ledge[1]) < 1e-9 && c3.lcorner < 0,
               "with creases straight at their ends the searched smooth axis joins both sides smoothly (no corner check)");
    cf_miura_clear(&c3);
    cf_field_free(bend);
  }

  /* the energy: 12 cells of one cell's, and that cell is the vertex built alone with the speeds fitted */
  double Ecell = 0;
  for (int j = 0; j < 4; j++) Ecell += m->energy[j];
  check_rel(cf_miura_energy(m), 12 * Ecell, 1e-15, "the structure's energy is 4 x 3 cells' energy");
  {
    cf_miura alone = *m;
    alone.lcell = 0;
    alone.ly = alone.lN = alone.lx = alone.lth = alone.lc = alone.lbeta = alone.lG = alone.lsig = alone.lkap = NULL;
    alone.u = alone.sig = alone.c = alone.kap = alone.speed = alone.w = NULL;
    alone.np = 0;
    st = cf_miura_build(&alone, msg, sizeof msg);
    double Ea = 0;
    for (int j = 0; j < 4; j++) Ea += alone.energy[j];
    check_true(st == CF_OK, "the vertex alone with the fitted speeds builds");
    check_rel(Ea, Ecell, 1e-14, "the cell's energy is the lone vertex's with its fitted speeds");
    cf_miura_clear(&alone);
  }

  /* the family of axes: every angle gives screws that place the corners (to 1e-12 relative) and
   * the corners at one distance from the axis (computed here from the axis alone) */
  int fam = 1;
  double worst = 0, wr = 0;
  m->lsmooth = 0;
  for (int i = 0; i < 8; i++) {
    m->laxis = 0.4 * i;
    if (cf_miura_build(m, msg, sizeof msg) != CF_OK) {
      fam = 0;
      printf("  axis %g: %s\n", m->laxis, msg);
      continue;
    }
    worst = fmax(worst, m->lgmap);
    double rr[4];
    for (int k = 0; k < 4; k++) {
      const double *y = m->ly + ((m->np - 1) * 4 + (size_t)k) * 3;
      double v[3] = {y[0] - m->lpoint[0], y[1] - m->lpoint[1], y[2] - m->lpoint[2]};
      double t = v[0] * m->laxe[0] + v[1] * m->laxe[1] + v[2] * m->laxe[2];
      rr[k] = sqrt(fmax(0.0, v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - t * t));
    }
    for (int k = 1; k < 4; k++) wr = fmax(wr, fabs(rr[k] - rr[0]) / rr[0]);
  }
  printf("  axis family: corner maps %.3g, radii %.3g; flat area vs parallelogram %.3g\n", worst, wr, fabs(area - par) / par);
  check_true(fam, "eight axis angles 0..2.8 all build");
  check_abs(worst, 0, 1e-12, "every axis of the family places the four corners and commutes (relative, 1e-12)");
  check_abs(wr, 0, 1e-12, "every axis of the family holds the four corners at one distance (relative, 1e-12)");

  /* a fold across the sides (axis 2.5, not smooth) reported as the meshed copies show it: the
   * angle between the triangles next to the side, to the strip's turn */
  m->laxis = 2.5;
  m->lcopies[0] = m->lcopies[1] = 1;
  st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_OK && fabs(m->ledge[0]) > 0.1, "axis 2.5 folds the cells across their sides (> 0.1 rad)");
  if (st == CF_OK && cf_lcell_mesh(m, 64, 8, two, &me, 1) == CF_OK) {
    edge_normal(&me, 2, 3, n1);
    edge_normal(&me, 4, 8 - 4, n2);
    printf("  side fold g_A %.6g rad, mesh %.6g\n", fabs(m->ledge[0]), angle(n1, n2));
    check_abs(angle(n1, n2), fabs(m->ledge[0]), turn, "the fold across g_A's side is the meshed copies' angle there");
    edge_normal(&me, 1, 3, n1);
    edge_normal(&me, 11, 8 - 4, n2);
    check_abs(angle(n1, n2), fabs(m->ledge[1]), turn, "the fold across g_B's side is the meshed copies' angle there");
    cf_mesh_clear(&me);
  }
  if (st == CF_OK) {
    double c25 = corner_residual(m);
    printf("  corner at axis 2.5: %.3g\n", c25);
    check_true(c25 > 1e-3 && m->lcorner < 0, "with folded sides the four curved creases alone do not close at the corners "
               "(the check has teeth), and the library does not call the corners Miura vertices");
  }

  /* a rectangle: three speeds fitted (the paper's reference cell is a rectangle) */
  m->laxis = 0, m->lsmooth = 1, m->lfit[2] = 1;
  st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_OK, "fit [2, 3, 1] builds a rectangular cell");
  if (st == CF_OK) {
    double ca = (m->ltrans[0][0] * m->ltrans[1][0] + m->ltrans[0][1] * m->ltrans[1][1]) /
                (hypot(m->ltrans[0][0], m->ltrans[0][1]) * hypot(m->ltrans[1][0], m->ltrans[1][1]));
    printf("  rectangle: cos of the corner angle %.3g, parallelogram %.3g, sides %.3g %.3g rad\n", ca, m->lpar, m->ledge[0],
           m->ledge[1]);
    check_abs(ca, 0, 1e-12, "its translations are perpendicular to 1e-12 (cosine)");
    check_abs(m->lpar, 0, 1e-12, "and it is a parallelogram to 1e-12");
    check_abs(fabs(m->ledge[0]) + fabs(m->ledge[1]), 0, 1e-9, "axis: smooth joins the rectangular cells smoothly too");
  }
  m->lfit[2] = -1, m->lsmooth = 0;

  /* bad cells */
  m->lfit[0] = m->lfit[1] = 2;
  st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_EINVAL && strstr(msg, "two different speeds"), "fitting one speed twice is refused");
  m->lfit[0] = m->lfit[1] = -1;
  st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_OK, "without fit the vertex builds as given");
  st = cf_miura_validate(m, &r, &thm, msg, sizeof msg);
  check_true(st != CF_OK && strstr(msg, "from a parallelogram"), "without fit its loop is no parallelogram, and the cell is refused");
  m->lfit[0] = 2, m->lfit[1] = 3;
  m->laxis = 0.0;
  m->lcopies[0] = m->lcopies[1] = 3;
  m->lsmooth = 0;
  m->lfold[1] = 0.6;
  cf_field_free(m->bend);
  cf_field_expr("0.2", "st", &m->bend, msg, sizeof msg);
  st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_OK, "a more folded cell builds at axis 0");
  st = cf_miura_validate(m, &r, &thm, msg, sizeof msg);
  check_true(st == CF_ETILES && strstr(msg, "cross"), "its 3 x 3 copies at axis 0 cross each other and are refused");
  m->lsheet = 1;
  st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_EINVAL && strstr(msg, "designed by its speeds"), "a given flat sheet cannot be a cell");
  m->lsheet = 0;

  cf_problem_clear(&p);

  /* a closing cell (problems/miura-tube.yaml): close varies the fold and the bending's factor until
   * g_A^1 g_B^-2 = I */
  if (cf_problem_load(PROBLEMS "/miura-tube.yaml", NULL, 0, &p, &d) != CF_OK) {
    printf("FAIL: problems/miura-tube.yaml loads: %s\n", d.msg);
    return 1;
  }
  m = p.vertex;
  st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_OK, "the closing cell of miura-tube.yaml builds");
  if (st != CF_OK) {
    printf("  %s\n", msg);
    return 1;
  }
  st = cf_miura_validate(m, &r, &thm, msg, sizeof msg);
  check_true(st == CF_OK, "its strip of 16 cells is valid");
  {
    /* g_A g_B^-2 computed here (Newton stops at 1e-10 on the angles and advances) */
    cf_isometry b2, g;
    cf_isometry_power(&m->lgen[1], -2, &b2);
    cf_isometry_compose(&m->lgen[0], &b2, &g);
    double e = 0;
    for (int i = 0; i < 9; i++) e = fmax(e, fabs(g.Q[i] - (i % 4 == 0)));
    for (int i = 0; i < 3; i++) e = fmax(e, fabs(g.c[i]));
    printf("  closure g_A g_B^-2 - I: %.3g (reported %.3g)\n", e, m->lclosure);
    check_abs(e, 0, 1e-10, "g_A g_B^-2 = I to 1e-10: the group closes");
    check_true(m->lpq[0] * -2 == m->lpq[1] * 1, "the discreteness search finds the same closing pair (a multiple of (1, -2))");
  }
  check_true(m->lvary_from[0] == 0.3 && m->lvary_from[1] == 1 && fabs(m->lfold[1] - 0.3) > 1e-3 && m->lbscale != 1,
             "the varied fold and bending factor are solved; the given ones are kept as the start");
  /* the mesh: cell 2 of a strip (g_B^2) is g_A's cell, so its tile 1 meets cell 0's tile 3 */
  int strip[2] = {1, 3};
  st = cf_lcell_mesh(m, 64, 8, strip, &me, 1);
  if (st == CF_OK) {
    side_gap(&me, 2, 4 * 2 + 0, &gy, &gx);
    printf("  the tube's seam: folded %.3g\n", gy);
    check_abs(gy, 0, 1e-10, "the strip closes on itself: cell g_B^2 puts its tile 1's outer ruling onto cell 0's tile 3's");
    check_true(gx > 0.1, "(on the flat sheet they are a lattice vector apart: the closure is the folding's)");
    cf_mesh_clear(&me);
  }
  double E1 = cf_miura_energy(m);
  st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_OK && cf_miura_energy(m) == E1, "a rebuild starts from the given fold and bending: the same energy bit for bit");
  check_rel(E1, 16 * (m->energy[0] + m->energy[1] + m->energy[2] + m->energy[3]), 1e-15, "the strip's energy is 16 cells'");
  m->lcopies[0] = 2, m->lcopies[1] = 3;
  st = cf_miura_build(m, msg, sizeof msg);
  if (st == CF_OK) st = cf_miura_validate(m, &r, &thm, msg, sizeof msg);
  check_true(st == CF_EINVAL && strstr(msg, "places a cell twice"), "copies [2, 3] of the closed group place a cell twice and are refused");
  m->lcopies[0] = 1, m->lcopies[1] = 16;
  m->lvary[1] = CF_LVARY_AXIS;
  st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_EINVAL && strstr(msg, "not with axis: smooth"), "varying the axis of a smooth cell is refused");
  m->lvary[1] = CF_LVARY_FOLD;
  st = cf_miura_build(m, msg, sizeof msg);
  check_true(st == CF_EINVAL && strstr(msg, "two different"), "varying the fold twice is refused");
  cf_problem_clear(&p);
  printf("%d passed, %d failed\n", check_passed, check_failed);
  return check_failed ? 1 : 0;
}
