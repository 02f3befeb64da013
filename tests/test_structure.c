/* Translation-group structures (Algorithm 3): the developability condition solved for phi2 makes
 * the two flat tiles glue along one curve; every cell is isometric to its flat cell; neighbouring
 * cells share their creases (folded and flat); the cylinder energy formula against an independent
 * surface integral of the curvature squared (second fundamental form by finite differences,
 * Richardson-extrapolated); degenerate cells refused; the assembled mesh's shared creases match. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "curvefold.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* the tile's point at grid index k and ruling fraction u (any parametrisation serves the
 * second fundamental form below) */
static void point(const cf_tcell *c, size_t k, int tile, double u, double y[3])
{
  const double *t = c->tdir ? &c->tdir[6 * k + 3 * tile] : tile ? c->t2n : c->t1n;
  for (int i = 0; i < 3; i++) y[i] = c->y1[3 * k + i] + u * c->vlen[2 * k + tile] * t[i];
}

/* int Lambda^2 dA of one tile: II and g by central differences of positions on the grid (step m
 * grid points in s, the ruling in M intervals), midpoint rule */
static double surface_integral(const cf_tcell *c, int tile, size_t m, int M)
{
  /* cells of m grid steps centred on a grid point, differences over half a cell */
  size_t half = m / 2;
  double hs = c->s[half] - c->s[0], hw = 1.0 / M, sum = 0, cellw = c->s[m] - c->s[0];
  for (size_t k = half; k + half < c->n; k += m) {
    for (int j = 0; j < M; j++) {
      double w = (j + 0.5) * hw, y[3][3][3];
      for (int a = -1; a <= 1; a++)
        for (int b = -1; b <= 1; b++) point(c, k + (size_t)((long)half * a), tile, w + b * 0.5 * hw, y[a + 1][b + 1]);
      double ys[3], yw[3], yss[3], yww[3], ysw[3];
      for (int i = 0; i < 3; i++) {
        ys[i] = (y[2][1][i] - y[0][1][i]) / (2 * hs);
        yw[i] = (y[1][2][i] - y[1][0][i]) / hw;
        yss[i] = (y[2][1][i] - 2 * y[1][1][i] + y[0][1][i]) / (hs * hs);
        yww[i] = (y[1][2][i] - 2 * y[1][1][i] + y[1][0][i]) / (0.25 * hw * hw);
        ysw[i] = (y[2][2][i] - y[2][0][i] - y[0][2][i] + y[0][0][i]) / (2 * hs * hw);
      }
      double n[3] = {ys[1] * yw[2] - ys[2] * yw[1], ys[2] * yw[0] - ys[0] * yw[2], ys[0] * yw[1] - ys[1] * yw[0]};
      double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (int i = 0; i < 3; i++) n[i] /= nn;
      double E = 0, F = 0, G = 0, l = 0, mm = 0, nnn = 0;
      for (int i = 0; i < 3; i++) {
        E += ys[i] * ys[i], F += ys[i] * yw[i], G += yw[i] * yw[i];
        l += yss[i] * n[i], mm += ysw[i] * n[i], nnn += yww[i] * n[i];
      }
      double det = E * G - F * F;
      /* A = g^-1 II, Lambda^2 = tr(A^2) */
      double a11 = (G * l - F * mm) / det, a12 = (G * mm - F * nnn) / det;
      double a21 = (E * mm - F * l) / det, a22 = (E * nnn - F * mm) / det;
      double lam2 = a11 * a11 + 2 * a12 * a21 + a22 * a22;
      sum += lam2 * sqrt(det) * cellw * hw;
    }
  }
  return c->modulus * c->thickness * c->thickness * c->thickness / 24.0 * sum;
}

/* int Lambda^2 dA of a tile by the surface integral on two meshes, Richardson-extrapolated: the
 * independent reference of every cell's energy formula */
static double surface_energy(const cf_tcell *c, int tile)
{
  double a = surface_integral(c, tile, 32, 32), b = surface_integral(c, tile, 16, 64);
  return (4 * b - a) / 3;
}

int main(void)
{
  cf_field *phi;
  char err[200];
  cf_field_expr("0.6*s + 0.2*sin(2*s)", "st", &phi, err, sizeof err);
  cf_tcell c;
  cf_tcell_opts_default(&c);
  c.s1 = 0, c.s2 = 1.5;
  c.t2[0] = 0.5, c.t2[1] = 0, c.t2[2] = 1;
  c.u2[0] = 0, c.u2[1] = 1, c.u2[2] = 0;
  c.phi1 = phi;
  c.phi2_start = 0.3;
  c.v1 = 0.4, c.v2 = 0.3;
  char msg[300];
  cf_status st = cf_tcell_build(&c, msg, sizeof msg);
  if (!check_int(st, CF_OK, "a translation cell is built")) {
    printf("  %s\n", msg);
    return check_summary();
  }
  printf("developability %.3g, min sin %.3g, energies %.12g %.12g\n", c.developability, c.min_sin, c.energy[0], c.energy[1]);
  check_abs(c.developability, 0, 1e-10,
            "phi2 from (n1 x n2).(n1' + n2') = 0 keeps acos(T.t1) + acos(T.t2) constant: the flat tiles glue (1e-10)");
  cf_tcheck r;
  check_int(cf_tstructure_check(&c, 4, &r), CF_OK, "the structure of 4 cells is checked");
  check_abs(r.position, 0, 1e-12, "neighbouring cells share their crease in the folded structure (1e-12)");
  check_abs(r.flat_position, 0, 1e-12, "and on the flat sheet (1e-12)");
  check_abs(r.isometry, 0, 1e-8, "every cell is isometric to its flat cell: grid edges and diagonals (1e-8, the chords' O(h^2))");
  check_rel(r.energy, 4 * (c.energy[0] + c.energy[1]), 1e-15, "the structure's energy is 4 cells'");
  /* the energy's error estimate |S_h - S_2h|/15: a fast-oscillating phi1 makes Simpson on 4096
   * steps inexact; the same crease built as two halves (each on 4096 steps, 16x more accurate)
   * is the reference, and the estimate must be that error within a factor 3 */
  {
    cf_field *fast;
    cf_field_expr("0.6*s + 0.004*sin(900*s)", "st", &fast, err, sizeof err);
    cf_tcell w;
    cf_tcell_opts_default(&w);
    w.s1 = 0, w.s2 = 1.5;
    w.t2[0] = 0.5, w.t2[1] = 0, w.t2[2] = 1;
    w.u2[0] = 0, w.u2[1] = 1, w.u2[2] = 0;
    w.phi1 = fast;
    w.phi2_start = 0.3;
    w.v1 = 0.4, w.v2 = 0.3;
    cf_tcell_build(&w, msg, sizeof msg);
    double whole = w.energy[0], est = w.energy_err[0];
    w.s2 = 0.75;
    cf_tcell_build(&w, msg, sizeof msg);
    double a = w.energy[0], p2 = w.phi2[w.n - 1];
    w.s1 = 0.75, w.s2 = 1.5, w.phi2_start = p2;
    cf_tcell_build(&w, msg, sizeof msg);
    double ref = a + w.energy[0], tru = fabs(whole - ref);
    printf("error estimate %.3g, true error %.3g (energy %.12g)\n", est, tru, whole);
    check_true(tru > 0 && est > tru / 3 && est < 3 * tru, "the energy's error estimate is the true error within a factor 3");
    cf_tcell_clear(&w);
    cf_field_free(fast);
  }
  /* the energy formula against the surface integral: order 2 in the grid, Richardson to 1e-6 */
  for (int tile = 0; tile < 2; tile++) {
    double a = surface_integral(&c, tile, 32, 32), b = surface_integral(&c, tile, 16, 64);
    double ex = (4 * b - a) / 3;
    char what[160];
    snprintf(what, sizeof what, "tile %d: (Em h^3/24) v int phi'^2/sin(beta) ds = int Lambda^2 dA of the surface (Richardson, 1e-6)", tile + 1);
    printf("tile %d: formula %.12g, surface %.12g / %.12g, extrapolated %.12g\n", tile + 1, c.energy[tile], a, b, ex);
    check_rel(ex, c.energy[tile], 1e-6, what);
  }
  /* the assembled mesh: the shared creases coincide vertex for vertex */
  cf_mesh m;
  check_int(cf_tstructure_mesh(&c, (const int[2]){3, 1}, 64, 8, &m), CF_OK, "a mesh of 3 cells is built");
  double worst = 0;
  size_t ns = 64, nv = 8, per = (ns + 1) * (1 + 2 * nv);
  for (size_t i = 0; i <= ns; i++) {
    size_t a = (ns + 1) + 1 * (ns + 1) * nv + i * nv + (nv - 1);       /* copy 0, tile 2, outer row */
    size_t b = per + (ns + 1) + 0 * (ns + 1) * nv + i * nv + (nv - 1); /* copy 1, tile 1, outer row */
    for (int k = 0; k < 3; k++) worst = fmax(worst, fabs(m.y[3 * a + k] - m.y[3 * b + k]));
    for (int k = 0; k < 2; k++) worst = fmax(worst, fabs(m.x[2 * a + k] - m.x[2 * b + k]));
  }
  check_abs(worst, 0, 1e-12, "the mesh's shared crease vertices coincide, folded and flat (1e-12)");
  char tmpl[] = "/tmp/cf-structure-XXXXXX";
  char *dir = mkdtemp(tmpl);
  if (dir) {
    char path[256];
    snprintf(path, sizeof path, "%s/structure.vtp", dir);
    check_int(cf_write_vtp(&m, 1, path), CF_OK, "the folded structure is written as VTK");
    unlink(path);
    snprintf(path, sizeof path, "%s/structure.obj", dir);
    check_int(cf_write_obj(&m, path), CF_OK, "and as OBJ");
    unlink(path);
    rmdir(dir);
  }
  cf_mesh_clear(&m);
  /* the flat cells do not overlap; a flat generator shortened to 0.6 of itself makes neighbours
   * lie on each other, and the overlap test finds it */
  {
    int ov = 1, oc[2];
    double ox[2];
    const int cp3[2] = {3, 1};
    check_int(cf_tstructure_overlap(&c, cp3, &ov, oc, ox), CF_OK, "the overlap test runs");
    check_true(ov == 0, "a translation structure's flat cells do not overlap");
    double keep[2] = {c.gflat[0], c.gflat[1]};
    c.gflat[0] *= 0.6, c.gflat[1] *= 0.6;
    cf_tstructure_overlap(&c, cp3, &ov, oc, ox);
    check_true(ov == 1 && oc[0] != oc[1], "flat cells moved onto each other are found to overlap (two different cells)");
    c.gflat[0] = keep[0], c.gflat[1] = keep[1];
  }
  cf_tcell_clear(&c);
  /* degenerate cells */
  cf_tcell_opts_default(&c);
  c.phi1 = phi;
  c.u2[0] = 0.4, c.u2[1] = 0, c.u2[2] = 1; /* u2 parallel to t2 */
  check_int(cf_tcell_build(&c, msg, sizeof msg), CF_EINVAL, "a reference direction parallel to the ruling is refused");
  cf_tcell_opts_default(&c);
  c.phi1 = phi;
  c.t2[0] = 0, c.t2[1] = 0, c.t2[2] = 1; /* t2 = t1, n1(0) = u1 = x: n1.t2 = 0 */
  check_int(cf_tcell_build(&c, msg, sizeof msg), CF_EINVAL, "n1.t2 = 0 (phi2 undefined) is refused");
  check_true(strstr(msg, "degenerates at s=") != NULL, "with the s where it happens");
  cf_tcell_clear(&c);
  cf_field_free(phi);

  /* a circle group (Algorithm 2): a sinusoidal planar crease (a buckle edge), 8 cells around the
   * axis; stacked along it a period at a time */
  {
    cf_field *X, *Y;
    cf_field_expr("0.1*sin(2*pi*s)", "st", &X, err, sizeof err);
    cf_field_expr("s", "st", &Y, err, sizeof err);
    cf_tcell q;
    cf_tcell_opts_default(&q);
    q.kind = CF_CELL_CIRCLE;
    q.s1 = 0, q.s2 = 1;
    q.p1[0] = 1, q.p1[1] = 0, q.p1[2] = 0;
    q.p2[0] = 0, q.p2[1] = 0, q.p2[2] = 1;
    q.t1[0] = cos(1.2), q.t1[1] = sin(1.2), q.t1[2] = 0;
    q.X = X, q.Y = Y;
    q.order = 8;
    q.a = 0.3, q.b = 0.3;
    st = cf_tcell_build(&q, msg, sizeof msg);
    if (!check_int(st, CF_OK, "a circle-group cell is built")) printf("  %s\n", msg);
    if (st == CF_OK) {
      cf_tcheck rc;
      cf_tstructure_check(&q, 8, &rc);
      printf("circle: position %.3g flat %.3g isometry %.3g developability %.3g closure %.3g stack %.3g energies %.12g %.12g\n",
             rc.position, rc.flat_position, rc.isometry, rc.developability, rc.closure, rc.stack_position, q.energy[0], q.energy[1]);
      check_abs(rc.position, 0, 1e-12, "circle: the generator maps the cell's tile-1 edge onto its tile-2 edge at every s (1e-12)");
      check_abs(rc.flat_position, 0, 1e-12, "circle: the flat cells tile by one translation (v1 + v2 constant, 1e-12)");
      check_abs(rc.developability, 0, 1e-12, "circle: the flat tiles glue (acos(T.t1) + acos(T.t2) = pi, 1e-12)");
      check_abs(rc.closure, 0, 1e-12, "circle: gen^8 = I, the structure closes around its axis (1e-12)");
      check_abs(rc.stack_position, 0, 1e-12, "circle: a full period stacks along the axis (1e-12)");
      /* chords of a grid step h across the curvature Lambda differ by (h Lambda)^2/24 relative: <= 6e-8 here */
      check_abs(rc.isometry, 0, 1e-7, "circle: every cell is isometric to its flat cell (1e-7, the chords)");
      double ax = fabs(q.axis[2]);
      check_rel(ax, 1, 1e-12, "circle: the axis is t1 x t2, here z (1e-12)");
      for (int tile = 0; tile < 2; tile++) {
        double ex = surface_energy(&q, tile);
        char what[160];
        snprintf(what, sizeof what, "circle tile %d: the energy formula = int Lambda^2 dA of the surface (Richardson, 1e-6)", tile + 1);
        printf("circle tile %d: formula %.12g, extrapolated %.12g\n", tile + 1, q.energy[tile], ex);
        check_rel(ex, q.energy[tile], 1e-6, what);
      }
    }
    /* as a buckled cylinder: small buckles store energy and shorten like the amplitude squared */
    cf_buckling bk;
    check_int(cf_tcell_buckling(&q, 3, &bk), CF_OK, "circle: the buckled-cylinder numbers are computed");
    check_abs(bk.off_axis, 0, 1e-12, "circle: the crease's period runs along the axis (1e-12)");
    check_rel(bk.H, 3.0, 1e-12, "circle: 3 stacked periods of height 1 (1e-12)");
    check_rel(bk.energy, 8 * 3 * (q.energy[0] + q.energy[1]), 1e-15, "circle: the cylinder's energy is its 24 cells'");
    double E1 = bk.energy, S1 = bk.shortening;
    cf_tcell_clear(&q);
    cf_field_free(X);
    double ratioE[2], ratioS[2];
    for (int k = 0; k < 2; k++) {
      double A = k ? 0.005 : 0.01;
      char ex[64];
      snprintf(ex, sizeof ex, "%.17g*sin(2*pi*s)", A);
      cf_field_expr(ex, "st", &X, err, sizeof err);
      q.X = X;
      cf_tcell_build(&q, msg, sizeof msg);
      cf_tcell_buckling(&q, 3, &bk);
      ratioE[k] = bk.energy, ratioS[k] = bk.shortening;
      cf_tcell_clear(&q);
      cf_field_free(X);
    }
    check_rel(ratioE[0] / ratioE[1], 4, 5e-3, "circle: halving a small amplitude quarters the energy (5e-3: corrections O((2 pi A)^2) = 4e-3)");
    check_rel(ratioS[0] / ratioS[1], 4, 5e-3, "circle: and quarters the shortening Delta L / L (5e-3)");
    check_true(E1 > ratioE[0] && S1 > ratioS[0], "circle: a larger amplitude stores more energy and shortens more");
    cf_field_expr("0.1*sin(2*pi*s)", "st", &X, err, sizeof err);
    q.X = X;
    q.a = 0.01;
    check_int(cf_tcell_build(&q, msg, sizeof msg), CF_EINVAL, "circle: a cut plane that crosses the crease is refused");
    check_true(strstr(msg, "no width at s=") != NULL, "with the s where the tile vanishes");
    cf_tcell_destroy(&q); /* frees X and Y: a leak here fails under valgrind and ASan */
  }
  /* a helical group (Algorithm 1): triangle-like tiles cut through the crease's ends; two screws
   * about b0 x b1; closing (p*, q*) = (2, 3) by adjusting the cut normal */
  {
    cf_field *X, *Y;
    cf_field_expr("0.15*sin(pi*s)", "st", &X, err, sizeof err);
    cf_field_expr("s", "st", &Y, err, sizeof err);
    cf_tcell q;
    cf_tcell_opts_default(&q);
    q.kind = CF_CELL_HELICAL;
    q.s1 = 0, q.s2 = 1;
    q.p1[0] = 1, q.p1[1] = 0, q.p1[2] = 0;
    q.p2[0] = 0, q.p2[1] = 0, q.p2[2] = 1;
    q.t1[0] = cos(1.2), q.t1[1] = sin(1.2), q.t1[2] = 0;
    q.X = X, q.Y = Y;
    q.b0[0] = 0.2, q.b0[1] = -0.5, q.b0[2] = 0.8;
    st = cf_tcell_build(&q, msg, sizeof msg);
    if (!check_int(st, CF_OK, "a helical cell is built")) printf("  %s\n", msg);
    if (st == CF_OK) {
      cf_tcheck rh;
      cf_tstructure_check(&q, 3, &rh);
      check_abs(rh.position, 0, 1e-12, "helical: the first screw maps the outer crease y0 onto y2 at every s (1e-12)");
      check_abs(rh.stack_position, 0, 1e-12, "helical: the second screw maps the s1 edge onto the s2 edge (1e-12)");
      check_abs(rh.flat_position, 0, 1e-12, "helical: the flat cells tile by translations (1e-12)");
      check_abs(rh.isometry, 0, 1e-7, "helical: every cell is isometric to its flat cell (1e-7, the chords)");
      cf_isometry ab, ba;
      cf_isometry_compose(&q.gen, &q.gen2, &ab);
      cf_isometry_compose(&q.gen2, &q.gen, &ba);
      check_abs(cf_isometry_distance(&ab, &ba), 0, 1e-12, "helical: the two screws commute (one axis, 1e-12)");
      check_true(q.pq[0] == 0 && q.pq[1] == 0, "helical: this cut normal gives an open (non-discrete) patch");
      for (int tile = 0; tile < 2; tile++) {
        double ex = surface_energy(&q, tile);
        check_rel(ex, q.energy[tile], 1e-5, tile ? "helical tile 2: the energy formula = the surface integral (1e-5, a corner)"
                                                 : "helical tile 1: the energy formula = the surface integral (1e-5, a corner)");
      }
    }
    q.close[0] = 2, q.close[1] = 3;
    st = cf_tcell_build(&q, msg, sizeof msg);
    if (!check_int(st, CF_OK, "helical: a cut normal that closes (p*, q*) = (2, 3) is found")) printf("  %s\n", msg);
    if (st == CF_OK) {
      cf_isometry gp, gq, id;
      cf_isometry_power(&q.gen, 2, &gp);
      cf_isometry_power(&q.gen2, 3, &gq);
      cf_isometry_compose(&gp, &gq, &gp);
      cf_isometry_identity(&id);
      check_abs(cf_isometry_distance(&gp, &id), 0, 1e-10, "helical: g1^2 g2^3 = I, the rolled-up sheet closes (1e-10)");
      check_true(q.pq[0] == 2 && q.pq[1] == 3, "helical: and the discreteness search finds (2, 3)");
      cf_tcheck rh;
      cf_tstructure_check(&q, 2, &rh);
      check_abs(rh.position + rh.stack_position, 0, 1e-12, "helical: the closed cell still matches at its creases (1e-12)");
    }
    q.close[0] = 1, q.close[1] = 0; /* one screw alone cannot close with a pitch */
    st = cf_tcell_build(&q, msg, sizeof msg);
    check_int(st, CF_EINVAL, "helical: an unreachable closure is refused");
    check_true(strstr(msg, "no cut normal near") != NULL, "with a message naming (p*, q*)");
    cf_tcell_clear(&q);
    cf_field_free(X);
    cf_field_free(Y);
  }
  /* a conformal group (Algorithm 5): conical tiles, the dilatation eta on the flat and the folded
   * cell; the copies nest around the cut-out accumulation point */
  {
    cf_field *X, *Y;
    cf_field_expr("s - 0.5", "st", &X, err, sizeof err);
    cf_field_expr("0.2*sin(pi*s)", "st", &Y, err, sizeof err);
    cf_tcell q;
    cf_tcell_opts_default(&q);
    q.kind = CF_CELL_CONFORMAL;
    q.s1 = 0, q.s2 = 1;
    q.p1[0] = 1, q.p2[1] = 1;
    q.X = X, q.Y = Y;
    q.apex[1] = -0.5, q.apex[2] = 0.6;
    q.b0[0] = 0.15, q.b0[2] = 1;
    q.a = 0.7;
    q.eta = 1.6;
    q.scaled = 1;
    q.thickness = 0.01;
    st = cf_tcell_build(&q, msg, sizeof msg);
    if (!check_int(st, CF_OK, "a conformal cell is built")) printf("  %s\n", msg);
    if (st == CF_OK) {
      cf_tcheck rc;
      cf_tstructure_check(&q, 4, &rc);
      check_abs(rc.position, 0, 1e-12, "conformal: g maps the outer crease y0 onto y2 at every s (1e-12)");
      check_abs(rc.flat_position, 0, 1e-12, "conformal: the flat homothety by eta maps x0 onto x2 (1e-12)");
      check_abs(rc.isometry, 0, 1e-7, "conformal: each conical tile is isometric to its flat cell (1e-7, the chords)");
      double eta, e[3], th, cfix[3];
      check_int(cf_conformal_params(&q.gen, &eta, e, &th, cfix), CF_OK, "conformal: the generator is a similarity");
      check_rel(eta, 1.6, 1e-13, "conformal: its dilatation is eta (1e-13)");
      check_true(th > 0.1, "conformal: with a rotation (the cut plane is tilted against the crease's)");
      /* the paper's g^p = (eta^p R_{p theta} | (I - eta^p R_{p theta}) c) */
      cf_isometry g3, r3;
      cf_isometry_power(&q.gen, 3, &g3);
      cf_screw(e, 3 * th, 0, cfix, &r3); /* R_{3 theta} about the axis through c */
      double dmax = 0;
      for (int i = 0; i < 9; i++) dmax = fmax(dmax, fabs(g3.Q[i] - pow(eta, 3) * r3.Q[i]));
      double gc[3];
      cf_isometry_apply(&g3, cfix, gc);
      for (int i = 0; i < 3; i++) dmax = fmax(dmax, fabs(gc[i] - cfix[i]));
      check_abs(dmax, 0, 1e-12, "conformal: g^3 = (eta^3 R_{3 theta} | (I - eta^3 R_{3 theta}) c), c fixed (1e-12)");
      /* the exact cell energy is |log eta| (Em h^3/24) int F ds whatever the planes: the two tiles'
       * log factors |log r0| + |log(eta r0)| add to log eta; against the surface integral */
      for (int tile = 0; tile < 2; tile++) {
        double a = surface_integral(&q, tile, 32, 32), b = surface_integral(&q, tile, 16, 64), ex = (4 * b - a) / 3;
        printf("conformal tile %d: formula %.12g, surface %.12g / %.12g, extrapolated %.12g\n", tile + 1, q.energy[tile], a, b, ex);
        check_rel(ex, q.energy[tile], 1e-6, tile ? "conformal tile 2: the log-form energy = int Lambda^2 dA of the cone (Richardson, 1e-6)"
                                                 : "conformal tile 1: the log-form energy = int Lambda^2 dA of the cone (Richardson, 1e-6)");
      }
      /* eta changes only tile 2's outer cut: the cell's energy grows like log eta */
      double E16 = q.energy[0] + q.energy[1], E1t = q.energy[0];
      q.eta = 2.0;
      cf_tcell_build(&q, msg, sizeof msg);
      check_rel(q.energy[0], E1t, 1e-15, "conformal: eta leaves tile 1 alone");
      check_rel((q.energy[0] + q.energy[1]) / E16, log(2.0) / log(1.6), 1e-12,
                "conformal: the cell's energy is proportional to log eta (1e-12)");
      q.eta = 1.6;
      cf_tcell_build(&q, msg, sizeof msg);
      /* copies: scaled thickness eta^p h stores eta^(3p) E, a uniform sheet E each */
      int cps[2] = {4, 1};
      double Es = cf_tstructure_energy(&q, cps, NULL), want = 0;
      for (int p = 0; p < 4; p++) want += pow(1.6, 3 * p) * E16;
      check_rel(Es, want, 1e-14, "conformal: scaled copies store sum eta^(3p) E");
      q.scaled = 0;
      check_rel(cf_tstructure_energy(&q, cps, NULL), 4 * E16, 1e-14, "conformal: a uniform sheet's copies store E each");
      /* the mesh: neighbouring copies share their crease (folded and flat), and its energy density
       * integrated over the flat triangles is each copy's energy (the mesh's curvature and
       * thickness scale with the copy) to the mesh's discretisation error */
      for (int sc = 0; sc < 2; sc++) {
        q.scaled = sc;
        cf_mesh cm;
        check_int(cf_tstructure_mesh(&q, cps, 256, 32, &cm), CF_OK, "conformal: the structure's mesh is built");
        size_t cper = cm.np / 4;
        double dpos = 0, dflat = 0, big = 0;
        for (int p = 0; p + 1 < 4; p++)
          for (size_t i = 0; i <= 256; i++) {
            /* tile 2's outer edge in copy p, tile 1's outer edge in copy p + 1 */
            size_t ka = cper * (size_t)p + 257 + 257 * 32 + i * 32 + 31, kb = cper * (size_t)(p + 1) + 257 + i * 32 + 31;
            for (int a = 0; a < 3; a++) dpos = fmax(dpos, fabs(cm.y[3 * ka + a] - cm.y[3 * kb + a])), big = fmax(big, fabs(cm.y[3 * ka + a]));
            for (int a = 0; a < 2; a++) dflat = fmax(dflat, fabs(cm.x[2 * ka + a] - cm.x[2 * kb + a]));
          }
        check_abs(dpos / big, 0, 1e-13, "conformal: the copies share their creases in the folded mesh (1e-13 relative)");
        check_abs(dflat / big, 0, 1e-13, "conformal: and on the flat sheet");
        double Em[4] = {0, 0, 0, 0};
        for (size_t t = 0; t < cm.nt; t++) {
          const int *v = &cm.tri[3 * t];
          double ax = cm.x[2 * v[1]] - cm.x[2 * v[0]], ay = cm.x[2 * v[1] + 1] - cm.x[2 * v[0] + 1];
          double bx = cm.x[2 * v[2]] - cm.x[2 * v[0]], by = cm.x[2 * v[2] + 1] - cm.x[2 * v[0] + 1];
          double area = 0.5 * fabs(ax * by - ay * bx);
          Em[(size_t)v[0] / cper] += area * (cm.density[v[0]] + cm.density[v[1]] + cm.density[v[2]]) / 3;
        }
        for (int p = 0; p < 4; p++) {
          char what[200];
          double f = sc ? pow(1.6, 3 * p) : 1;
          snprintf(what, sizeof what, "conformal (%s): copy %d's mesh energy density integrates to %s (1e-3, the mesh)",
                   sc ? "scaled" : "uniform", p, sc ? "eta^(3p) E" : "E");
          check_rel(Em[p], f * E16, 1e-3, what);
        }
        cf_mesh_clear(&cm);
      }
      check_true(q.rmin[0] > 0 && q.rmin[1] > 0, "conformal: the accumulation point is cut out (a positive least distance)");
      check_true(fabs(q.sector) > 0.5 && fabs(q.sector) < 2 * 3.141592653589793, "conformal: the flat cone's angle is below a turn");
    }
    q.eta = 1.2; /* below 1/r0: tile 2 would end before the crease */
    check_int(cf_tcell_build(&q, msg, sizeof msg), CF_EINVAL, "conformal: an eta that leaves no room for tile 2 is refused");
    check_true(strstr(msg, "eta = 1.2") != NULL && strstr(msg, "at s=") != NULL, "with eta, the s and the bound");
    q.eta = 1.6;
    q.b0[0] = 0.3;
    check_int(cf_tcell_build(&q, msg, sizeof msg), CF_EINVAL, "conformal: a cut plane that crosses the crease is refused");
    check_true(strstr(msg, "crosses the crease at s=") != NULL, "with the s where it crosses");
    q.b0[0] = 0.15;
    q.apex[2] = 0;
    check_int(cf_tcell_build(&q, msg, sizeof msg), CF_EINVAL, "conformal: an apex in the crease's plane is refused");
    q.apex[2] = 0.6;
    q.eta = 1;
    check_int(cf_tcell_build(&q, msg, sizeof msg), CF_EINVAL, "conformal: eta = 1 (no dilatation) is refused");
    cf_tcell_clear(&q);
    cf_field_free(X);
    cf_field_free(Y);
    /* a crease that winds the flat cone past a full turn overlaps itself */
    cf_field_expr("0.6*cos(8*s)", "st", &X, err, sizeof err);
    cf_field_expr("0.6*sin(8*s)", "st", &Y, err, sizeof err);
    cf_tcell_opts_default(&q);
    q.kind = CF_CELL_CONFORMAL;
    q.s1 = 0, q.s2 = 1;
    q.p1[0] = 1, q.p2[1] = 1;
    q.X = X, q.Y = Y;
    q.apex[2] = 0.3;
    q.b0[2] = 1;
    q.a = 0.5;
    q.eta = 2.5;
    st = cf_tcell_build(&q, msg, sizeof msg);
    check_int(st, CF_EINVAL, "conformal: a flat cell that wraps past a full turn is refused (overlap)");
    check_true(strstr(msg, "overlap") != NULL, "with a message saying it would overlap");
    cf_tcell_clear(&q);
    cf_field_free(X);
    cf_field_free(Y);
  }
  /* cones (Sec. 7): a conformal cell periodic around the axis through the apex along the crease
   * plane's normal, the cut plane parallel to it; 8 cells around make a full cone.  With a circular
   * crease the tiles are frustums of right circular cones: closed forms for everything */
  for (int wavy = 0; wavy < 2; wavy++) {
    cf_field *X, *Y;
    const double R = 1, Hh = 0.6;
    cf_field_expr(wavy ? "(1 + 0.02*sin(8*pi*s))*cos(pi*s/4)" : "cos(pi*s/4)", "st", &X, err, sizeof err);
    cf_field_expr(wavy ? "(1 + 0.02*sin(8*pi*s))*sin(pi*s/4)" : "sin(pi*s/4)", "st", &Y, err, sizeof err);
    cf_tcell q;
    cf_tcell_opts_default(&q);
    q.kind = CF_CELL_CONFORMAL;
    q.s1 = 0, q.s2 = 1;
    q.p1[0] = 1, q.p2[1] = 1;
    q.X = X, q.Y = Y;
    q.apex[2] = Hh;
    q.b0[2] = 1;
    q.a = 0.8;
    q.eta = 1.4;
    q.thickness = 0.01;
    st = cf_tcell_build(&q, msg, sizeof msg);
    if (!check_int(st, CF_OK, "a cone cell (conformal, periodic around the axis) is built")) printf("  %s\n", msg);
    if (st != CF_OK) continue;
    cf_tcheck rc;
    cf_tstructure_check(&q, 4, &rc);
    check_abs(rc.stack_position, 0, 1e-12, wavy ? "wavy cone: the rotation about the axis maps the s1 edge onto the s2 edge (1e-12)"
                                                 : "cone: the rotation about the axis maps the s1 edge onto the s2 edge (1e-12)");
    check_abs(rc.position + rc.flat_position, 0, 1e-12, "cone: the dilatation maps y0 onto y2, flat and folded (1e-12)");
    check_abs(rc.isometry, 0, 1e-9, "cone: every tile is isometric to its flat cell (1e-9, Richardson on the chords)");
    cf_isometry g8, id;
    cf_isometry_power(&q.gen2, 8, &g8);
    cf_isometry_identity(&id);
    check_abs(cf_isometry_distance(&g8, &id), 0, 1e-12, "cone: 8 rotations about the axis close, h^8 = I (1e-12)");
    cf_isometry gh, hg;
    cf_isometry_compose(&q.gen, &q.gen2, &gh);
    cf_isometry_compose(&q.gen2, &q.gen, &hg);
    check_abs(cf_isometry_distance(&gh, &hg), 0, 1e-12, "cone: the dilatation and the rotation commute (1e-12)");
    int cps[2] = {4, 8};
    cf_buckling b;
    check_int(cf_tcell_cone(&q, cps, &b), CF_OK, "cone: the buckled-cone numbers are computed");
    if (!wavy) {
      double al = atan(R / Hh), sa = sin(al), k = (q.modulus * pow(q.thickness, 3) / 24) * (2 * 3.141592653589793 / 8) *
                                                     cos(al) * cos(al) / sa;
      check_rel(q.energy[0], k * fabs(log(0.8)), 1e-12, "cone: tile 1 = (Em h^3/24)(2 pi/8) cos^2(a)/sin(a) |log r0|, a circular frustum (1e-12)");
      check_rel(q.energy[1], k * fabs(log(1.4 * 0.8)), 1e-12, "cone: tile 2 likewise with |log(eta r0)| (1e-12)");
      check_rel(q.sector, 2 * 3.141592653589793 * sa / 8, 1e-12, "cone: the flat cell's angle is 2 pi sin(a)/8 (1e-12)");
      check_rel(b.half_angle, al, 1e-12, "cone: the rolled-up sheet is the cone of half angle atan(R/H) (1e-12)");
      /* the buckled height: g is the homothety about c on the axis, c = (eta (H - 2 z0) - H)/(1 - eta) */
      double z0 = Hh * (1 - 0.8), cz = (1.4 * (Hh - 2 * z0) - Hh) / (1 - 1.4), Hb = (pow(1.4, 4) - 1) * fabs(z0 - cz);
      double Ls = (pow(1.4, 4) - 1) * 0.8 * sqrt(R * R + Hh * Hh);
      check_rel(b.H, Hb, 1e-12, "cone: the buckled height (eta^4 - 1)|z0 - c| (1e-12)");
      check_rel(b.L, Ls * cos(al), 1e-12, "cone: the smooth cone's axial length: slant x cos(a) (1e-12)");
      check_rel(q.fixed[2], cz, 1e-12, "cone: the accumulation point is the homothety's centre on the axis (1e-12)");
    } else {
      for (int tile = 0; tile < 2; tile++) {
        double ex = surface_energy(&q, tile);
        check_rel(ex, q.energy[tile], 1e-6, tile ? "wavy cone tile 2: the log-form energy = the surface integral (1e-6)"
                                                 : "wavy cone tile 1: the log-form energy = the surface integral (1e-6)");
      }
      check_true(b.shortening > 0 && b.shortening < 1, "wavy cone: the buckled cone is shorter than the smooth one");
    }
    int bad[2] = {4, 7};
    check_int(cf_tcell_cone(&q, bad, &b), CF_EINVAL, "cone: 7 cells of 2 pi/8 are no full ring (refused)");
    cf_tcell_clear(&q);
    cf_field_free(X);
    cf_field_free(Y);
  }
  /* circle groups on the sheet and on the folded state (Algorithm 4): six cells of a disc, a wavy
   * flat crease, cylindrical tiles whose rulings meet on the next crease (loops around the centre) */
  {
    cf_field *X, *Y;
    cf_field_expr("s", "st", &X, err, sizeof err);
    cf_field_expr("0.05*sin(4*pi*s)", "st", &Y, err, sizeof err);
    cf_tcell q;
    cf_tcell_opts_default(&q);
    q.kind = CF_CELL_ROTATION;
    q.s1 = 0.2, q.s2 = 1;
    q.X = X, q.Y = Y;
    q.order = 6;
    q.rulings[0] = -1.320796, q.rulings[1] = 1.320796;
    q.thickness = 0.01;
    st = cf_tcell_build(&q, msg, sizeof msg);
    if (!check_int(st, CF_OK, "rotation: a disc's cell is built")) printf("  %s\n", msg);
    if (st == CF_OK) {
      cf_tcheck rc;
      cf_tstructure_check(&q, 6, &rc);
      printf("rotation: position %.3g flat %.3g isometry %.3g developability %.3g closure %.3g alpha %.12g energies %.12g %.12g\n",
             rc.position, rc.flat_position, rc.isometry, rc.developability, rc.closure, q.alpha, q.energy[0], q.energy[1]);
      check_abs(rc.developability, 0, 1e-14, "rotation: the folding root solves L^T a2 = eb and L^T a1 = ea (1e-14)");
      check_rel(q.alpha, 3.141592653589793 - 2 * 3.141592653589793 / 6 - q.beta, 1e-12,
                "rotation: on a full disc the folded root is alpha = pi - 2 pi/n - beta (1e-12)");
      check_abs(rc.position, 0, 1e-12, "rotation: the turn by 2 pi/6 maps tile 1's outer crease onto tile 2's (1e-12)");
      check_abs(rc.flat_position, 0, 1e-12, "rotation: and on the sheet the turn by the cell's angle does (1e-12)");
      check_abs(rc.closure, 0, 1e-12, "rotation: g^6 = I, the ring closes (1e-12)");
      /* the chords of the tiles (along the crease and across the rulings), folded against flat: the
       * Richardson-cancelled difference is O(h^4), ~1e-12 for these curvatures */
      check_abs(rc.isometry, 0, 1e-9, "rotation: every tile is isometric to its piece of the sheet (chords, 1e-9)");
      for (int tile = 0; tile < 2; tile++) {
        double ex = surface_energy(&q, tile);
        char what[160];
        snprintf(what, sizeof what, "rotation tile %d: the energy formula = int Lambda^2 dA of the built surface (finite "
                 "differences, Richardson, 1e-6)", tile + 1);
        printf("rotation tile %d: formula %.12g, extrapolated %.12g\n", tile + 1, q.energy[tile], ex);
        check_rel(ex, q.energy[tile], 1e-6, what);
      }
      int cps[2] = {6, 1};
      check_int(cf_tstructure_validate(&q, cps, NULL, msg, sizeof msg), CF_OK, "rotation: the six cells make a valid disc");
      int cps2[2] = {6, 2};
      check_int(cf_tstructure_validate(&q, cps2, NULL, msg, sizeof msg), CF_EINVAL, "rotation: copies [6, 2] of a crease that does not end in its starting direction are refused");
      check_true(strstr(msg, "x1(s2) = eta x1(s1)") != NULL, "with what rings need");
      cf_buckling b;
      check_int(cf_tcell_cone(&q, cps, &b), CF_EINVAL, "rotation: a full disc is no cone");
    }
    /* the unfolded root of a disc is the flat sheet itself */
    q.branch_unfolded = 1;
    st = cf_tcell_build(&q, msg, sizeof msg);
    if (!check_int(st, CF_OK, "rotation: the unfolded root builds")) printf("  %s\n", msg);
    if (st == CF_OK) {
      double zmax = 0, dr = 0;
      for (size_t k = 0; k < q.n; k++) {
        zmax = fmax(zmax, fabs(q.y1[3 * k + 2]));
        dr = fmax(dr, fabs(hypot(q.y1[3 * k], q.y1[3 * k + 1]) - hypot(q.x1[2 * k], q.x1[2 * k + 1])));
      }
      check_abs(zmax, 0, 1e-15, "rotation: the unfolded root of a disc stays in its plane");
      check_abs(dr, 0, 1e-12, "rotation: and keeps the crease's distances from the centre (a rigid turn, 1e-12)");
      check_abs(q.energy[0] + q.energy[1], 0, 1e-30, "rotation: the flat sheet stores no energy");
    }
    q.branch_unfolded = 0;
    cf_tcell_clear(&q);
    cf_field_free(X);
    cf_field_free(Y);
    /* a straight flat crease: plane tiles (no energy), the folded crease a straight line as long as the flat one */
    cf_field_expr("s", "st", &X, err, sizeof err);
    cf_field_expr("0.1*s", "st", &Y, err, sizeof err);
    q.X = X, q.Y = Y;
    st = cf_tcell_build(&q, msg, sizeof msg);
    if (!check_int(st, CF_OK, "rotation: a straight crease builds")) printf("  %s\n", msg);
    if (st == CF_OK) {
      size_t e = q.n - 1;
      double dy = sqrt(pow(q.y1[3 * e] - q.y1[0], 2) + pow(q.y1[3 * e + 1] - q.y1[1], 2) + pow(q.y1[3 * e + 2] - q.y1[2], 2));
      double dx = hypot(q.x1[2 * e] - q.x1[0], q.x1[2 * e + 1] - q.x1[1]);
      check_rel(dy, dx, 1e-12, "rotation: a straight crease folds into a straight crease of its length (1e-12)");
      check_abs(q.energy[0] + q.energy[1], 0, 1e-25, "rotation: its plane tiles store no energy (a polyhedral fold)");
      check_true(q.y1[3 * e + 2] > 0.1, "rotation: and it rises out of the sheet's plane");
    }
    cf_tcell_clear(&q);
    /* a sector of the sheet closed into a ring: a cone (8 cells of 0.85 x 2 pi/8) */
    cf_field_free(Y);
    cf_field_expr("0.03*sin(4*pi*s)", "st", &Y, err, sizeof err);
    q.Y = Y;
    q.order = 8;
    q.sheet_angle = 0.85 * 2 * 3.141592653589793 / 8;
    q.rulings[0] = -1.3708, q.rulings[1] = 1.3708;
    for (int br = 0; br < 2; br++) {
      q.branch_unfolded = br;
      st = cf_tcell_build(&q, msg, sizeof msg);
      if (!check_int(st, CF_OK, br ? "rotation cone: the unfolded root builds" : "rotation cone: the folded root builds"))
        printf("  %s\n", msg);
      if (st != CF_OK) continue;
      cf_tcheck rc;
      cf_tstructure_check(&q, 8, &rc);
      check_abs(rc.developability, 0, 1e-14, "rotation cone: the root solves the folding condition (1e-14)");
      check_abs(rc.position + rc.flat_position + rc.closure, 0, 1e-12, "rotation cone: the cells share their creases, the ring closes (1e-12)");
      check_abs(rc.isometry, 0, 1e-9, "rotation cone: every tile is isometric to the sheet (1e-9)");
      double k2 = sin(3.141592653589793 / 8) * sin(q.rot[0] / 2 + q.beta) / sin(q.rot[0] / 2);
      check_rel(sin(3.141592653589793 / 8 + q.alpha), k2, 1e-12, "rotation cone: sin(theta2/2 + alpha) = sin(theta2/2) sin(theta1/2 + beta)/sin(theta1/2) (1e-12)");
      for (int tile = 0; tile < 2; tile++) {
        check_rel(surface_energy(&q, tile), q.energy[tile], 1e-6, "rotation cone: the energy formula = the surface integral (1e-6)");
      }
      int cps[2] = {8, 1};
      cf_buckling b;
      check_int(cf_tcell_cone(&q, cps, &b), CF_OK, "rotation cone: the buckled-cone numbers are computed");
      check_rel(b.half_angle, asin(0.85), 1e-12, "rotation cone: the sheet rolls into the cone of half angle asin(0.85) (1e-12)");
      check_rel(b.H, q.y1[3 * (q.n - 1) + 2] - q.y1[2], 1e-15, "rotation cone: its buckled height is the crease's rise");
      int c9[2] = {9, 1};
      check_int(cf_tstructure_validate(&q, c9, NULL, msg, sizeof msg), CF_EINVAL, "rotation cone: 9 copies of an order-8 ring are refused");
    }
    q.branch_unfolded = 0;
    cf_tcell_clear(&q);
    /* rings: a crease that ends in the direction it starts (x1(1) = 1.25 x1(0.8)) stacks rings of
     * cells by the homothety 1.25 about the centre (folded: about a point of the axis); the rings
     * meet along loops of straight rulings */
    cf_field_free(Y);
    cf_field_expr("0.02*sin(5*pi*(s - 0.8))", "st", &Y, err, sizeof err);
    q.Y = Y;
    q.s1 = 0.8, q.s2 = 1;
    q.rulings[0] = -1.420796, q.rulings[1] = 1.420796;
    q.branch_unfolded = 0;
    st = cf_tcell_build(&q, msg, sizeof msg);
    if (!check_int(st, CF_OK, "rings: the cell builds")) printf("  %s\n", msg);
    if (st == CF_OK) {
      check_true(q.rings == 1, "rings: the crease ending in its starting direction makes the cell stackable");
      check_rel(q.eta, 1.25, 1e-14, "rings: eta = |x1(s2)|/|x1(s1)| = 1.25");
      cf_tcheck rc;
      cf_tstructure_check(&q, 8, &rc);
      check_abs(rc.stack_position, 0, 1e-12, "rings: the homothety maps each ring's inner loop onto the last's outer loop, folded and flat (1e-12)");
      int cps[2] = {8, 4};
      check_int(cf_tstructure_validate(&q, cps, NULL, msg, sizeof msg), CF_OK, "rings: 8 x 4 cells make a valid cone");
      double E1 = q.energy[0] + q.energy[1];
      check_rel(cf_tstructure_energy(&q, cps, NULL), 32 * E1, 1e-15, "rings: one sheet, every ring stores the cell's energy x 8 (the bending energy is scale-invariant)");
      q.scaled = 1;
      check_rel(cf_tstructure_energy(&q, cps, NULL), 8 * E1 * (1 + pow(1.25, 3) + pow(1.25, 6) + pow(1.25, 9)), 1e-14,
                "rings: scaled copies (ring q eta^q thick) store eta^(3q) times");
      q.scaled = 0;
      /* the mesh: the rings' energy density integrates to the structure's energy (the mesh's
       * midpoint rule on 64 x 8 per tile: O(h^2), 1e-3) */
      cf_mesh rm;
      if (check_int(cf_tstructure_mesh(&q, cps, 64, 8, &rm), CF_OK, "rings: the mesh of 32 cells is built")) {
        double sum = 0;
        for (size_t t = 0; t < rm.nt; t++) {
          const int *v = &rm.tri[3 * t];
          double ax = rm.x[2 * v[1]] - rm.x[2 * v[0]], ay = rm.x[2 * v[1] + 1] - rm.x[2 * v[0] + 1];
          double bx = rm.x[2 * v[2]] - rm.x[2 * v[0]], by = rm.x[2 * v[2] + 1] - rm.x[2 * v[0] + 1];
          sum += 0.5 * fabs(ax * by - ay * bx) * (rm.density[v[0]] + rm.density[v[1]] + rm.density[v[2]]) / 3;
        }
        check_rel(sum, 32 * E1, 1e-3, "rings: the mesh's energy density integrates to the energy (1e-3, the mesh)");
        cf_mesh_clear(&rm);
      }
      cf_buckling b;
      check_int(cf_tcell_cone(&q, cps, &b), CF_OK, "rings: the buckled-cone numbers are computed");
      double zc = q.fixed[2], z2 = q.y1[3 * (q.n - 1) + 2];
      check_rel(b.H, zc + pow(1.25, 3) * (z2 - zc), 1e-12, "rings: the height is the last ring's outer loop, zc + eta^3 (z(s2) - zc)");
      int c5[2] = {9, 2};
      check_int(cf_tstructure_validate(&q, c5, NULL, msg, sizeof msg), CF_EINVAL, "rings: 9 cells around an order-8 ring are refused");
    }
    /* a crease that turns (y(s2) != 0) does not stack */
    cf_field_free(Y);
    cf_field_expr("0.02*sin(2.5*pi*(s - 0.8))", "st", &Y, err, sizeof err);
    q.Y = Y;
    st = cf_tcell_build(&q, msg, sizeof msg);
    if (st == CF_OK) {
      int cps[2] = {8, 2};
      check_true(q.rings == 0, "rings: a crease ending off its starting direction is not stackable");
      check_int(cf_tstructure_validate(&q, cps, NULL, msg, sizeof msg), CF_EINVAL, "rings: its rings are refused");
      check_true(strstr(msg, "x1(s2) = eta x1(s1)") != NULL, "with the condition and the crease's ends");
    }
    cf_tcell_clear(&q);
    q.s1 = 0.2, q.s2 = 1;
    /* an open fan (5 cells of 0.7 rad on the sheet): a given turn has two roots alpha; given alpha,
     * the turn follows from tan(theta2/2) = sin(alpha)/(K - cos(alpha)) and the same state is built */
    cf_field_free(Y);
    cf_field_expr("0.05*sin(4*pi*s)", "st", &Y, err, sizeof err);
    q.Y = Y;
    q.order = 0, q.turn = 0.85, q.sheet_angle = 0.7;
    q.rulings[0] = -1.320796, q.rulings[1] = 1.320796;
    for (int br = 0; br < 2; br++) {
      q.branch_unfolded = br, q.use_alpha = 0;
      st = cf_tcell_build(&q, msg, sizeof msg);
      if (!check_int(st, CF_OK, "fan: a turn of 0.85 rad builds on both roots")) printf("  %s\n", msg);
      if (st != CF_OK) continue;
      double al = q.alpha, e0 = q.energy[0], e1 = q.energy[1];
      cf_tcheck rc;
      cf_tstructure_check(&q, 5, &rc);
      check_abs(rc.position + rc.flat_position, 0, 1e-12, "fan: the cells share their creases (1e-12)");
      check_abs(rc.closure, 0, 0, "fan: an open fan has no closure to check");
      q.use_alpha = 1, q.alpha_in = al;
      st = cf_tcell_build(&q, msg, sizeof msg);
      if (!check_int(st, CF_OK, "fan: the root's alpha builds")) printf("  %s\n", msg);
      check_rel(q.rot[1], 0.85, 1e-12, "fan: alpha gives back the turn 0.85 (1e-12)");
      check_rel(q.energy[0] + q.energy[1], e0 + e1, 1e-9, "fan: and the same energy (1e-9)");
      int cps[2] = {5, 1};
      check_int(cf_tstructure_validate(&q, cps, NULL, msg, sizeof msg), CF_OK, "fan: five cells make a valid fan");
      int c9[2] = {9, 1};
      check_int(cf_tstructure_validate(&q, c9, NULL, msg, sizeof msg), CF_EINVAL, "fan: nine cells of 0.85 rad (beyond a turn) are refused");
    }
    /* alpha = beta is the flat fan; alpha a little larger folds it: |L x'|^2 = |x'|^2 (1 - O(d)),
     * d = alpha - beta, so the rise z' ~ sqrt(d), the tiles' curvature Lambda ~ z'' ~ sqrt(d) and the
     * energy ~ d (not d^2: an inextensible fold lifts the sheet by sqrt(d)) */
    q.use_alpha = 1, q.branch_unfolded = 0;
    double bet = -1;
    cf_tcell_build(&q, msg, sizeof msg);
    bet = q.beta;
    q.alpha_in = bet;
    st = cf_tcell_build(&q, msg, sizeof msg);
    check_int(st, CF_OK, "fan: alpha = beta builds");
    check_rel(q.rot[1], 0.7, 1e-12, "fan: alpha = beta turns the cells as on the sheet (1e-12)");
    check_abs(q.energy[0] + q.energy[1], 0, 1e-25, "fan: and stores no energy (the flat fan)");
    double ef[2];
    for (int k = 0; k < 2; k++) {
      q.alpha_in = bet + (k ? 0.005 : 0.01);
      cf_tcell_build(&q, msg, sizeof msg);
      ef[k] = q.energy[0] + q.energy[1];
    }
    check_rel(ef[0] / ef[1], 2, 0.02, "fan: halving a small fold halves the energy (2%: the next order, measured 0.6%)");
    /* the largest turn, where the two roots of a turn meet: cos(alpha) = 1/K, sin(theta2/2) =
     * sin(theta1/2)/sin(theta1/2 + beta) */
    {
      double K = sin(0.35 + bet) / sin(0.35);
      q.alpha_in = acos(1 / K);
      st = cf_tcell_build(&q, msg, sizeof msg);
      if (!check_int(st, CF_OK, "fan: the fold at its largest turn builds (the roots meet)")) printf("  %s\n", msg);
      check_rel(q.rot[1], 2 * asin(sin(0.35) / sin(0.35 + bet)), 1e-12, "fan: its turn is 2 asin(sin(theta1/2)/sin(theta1/2 + beta)) (1e-12)");
    }
    cf_tcell_clear(&q);
    q.use_alpha = 0, q.turn = 0;
    /* bad cells: each refused with what is wrong and where */
    q.sheet_angle = 0;
    q.order = 6;
    q.rulings[0] = -1.320796, q.rulings[1] = 1.320796;
    cf_field_free(Y);
    cf_field_expr("s - 0.5", "st", &Y, err, sizeof err); /* leaves the wedge: y = x - 0.5 crosses the lower edge */
    q.Y = Y;
    check_int(cf_tcell_build(&q, msg, sizeof msg), CF_EINVAL, "rotation: a crease leaving the rulings' wedge is refused");
    check_true(strstr(msg, "at s=") != NULL && strstr(msg, "ruling has length") != NULL, "with the s and the tile whose ruling vanishes");
    cf_field_free(Y);
    /* rulings 1.2 rad apart (beta): the folded root's L lengthens directions inside the wedge (by up
     * to 1.31 along its middle), so a crease along the middle has no folded state */
    cf_field_expr("0", "st", &Y, err, sizeof err);
    q.Y = Y;
    q.rulings[0] = -0.970796, q.rulings[1] = 0.970796;
    check_int(cf_tcell_build(&q, msg, sizeof msg), CF_EINVAL, "rotation: a crease the fold would lengthen is refused");
    check_true(strstr(msg, "no folded state at s=") != NULL && strstr(msg, "> 1") != NULL, "with the s and the stretch |L x'|/|x'|");
    printf("  (%s)\n", msg);
    /* a narrow sheet cell cannot turn by as much as 2 pi/6 */
    q.sheet_angle = 0.2;
    check_int(cf_tcell_build(&q, msg, sizeof msg), CF_EINVAL, "rotation: a cell whose loops cannot turn by 2 pi/6 is refused");
    check_true(strstr(msg, "beyond [-1, 1]") != NULL, "with the folding condition's value");
    printf("  (%s)\n", msg);
    q.sheet_angle = 0;
    cf_tcell_clear(&q);
    cf_field_free(X);
    cf_field_free(Y);
  }
  return check_summary();
}
