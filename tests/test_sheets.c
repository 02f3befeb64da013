/* Two flat sheets joined at one crease (issue #22; paper Sec. 3, Fig. general_case): the right tile
 * cut from its own sheet (tiles.right.reference), both folding onto the one space curve.  Checks:
 * each tile's energy against the closed form of T§4 for its own sheet; each tile against the same
 * tile of a single sheet with that sheet's reference crease, in each of the four branches; the
 * built surface, by finite differences, isometric to each tile's own sheet and meeting the other
 * along the crease; keys of the right sheet set in place (the plan's per-sheet reference crease
 * follows them); design mode on one sheet; and the refusals. */
#include "check.h"
#include "core/core.h" /* cf_mesh_vid: the mesh layout */
#include "curvefold.h"
#include "scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef CF_PROBLEMS_DIR
#define CF_PROBLEMS_DIR "problems"
#endif

/* T§4's closed form for a tile of a circular reference crease (curvature k0 != 0) with a concentric
 * circular boundary at radius rb, constant kappa and tau, Em = h = 1, arc length len.  The energy is
 * invariant under scaling, so the unit-circle formula applies to kappa/|k0|, tau/|k0|, rb |k0|, over
 * the angle len |k0|: inner tile (rb |k0| < 1) or outer */
static double tile_closed(double k0, double kappa, double tau, double rb, double len)
{
  double a = fabs(k0), kh = kappa / a, th = tau / a, K = kh * kh + th * th - 1, r = rb * a;
  double L = r < 1 ? log((kh * kh - 1) / (r * r * K - th * th)) : log((r * r * K - th * th) / (kh * kh - 1));
  return (1.0 / 24.0) * len * a * 0.5 * K * L;
}

static cf_status load(const char *path, const char *const *sets, size_t n, cf_problem *p)
{
  cf_diag d;
  cf_status st = cf_problem_load(path, sets, n, p, &d);
  if (st != CF_OK) printf("load %s: %s:%d:%d %s\n", path, d.file, d.line, d.col, d.msg);
  return st;
}

static cf_status plan_energy(cf_problem *p, double t, cf_energy *e)
{
  cf_plan *pl;
  memset(e, 0, sizeof *e);
  cf_status st = cf_plan_alloc(p, &pl);
  if (st != CF_OK) return st;
  st = cf_plan_energy(pl, t, e);
  cf_plan_free(pl);
  return st;
}

/* the file's closed form at several t and torsions */
static void closed_forms(void)
{
  const double len = 1.5707963267948966;
  const char *taus[3] = {"crease.folded.tau=0.3*t", "crease.folded.tau=0", "crease.folded.tau=-0.7*t"};
  const double tf[3] = {0.3, 0, -0.7};
  for (int k = 0; k < 3; k++)
    for (double t = 0.5; t <= 2.0; t += 0.75) {
      cf_problem p;
      if (load(CF_PROBLEMS_DIR "/two-sheets.yaml", &taus[k], 1, &p) != CF_OK) {
        check_true(0, "two-sheets.yaml loads");
        return;
      }
      cf_energy e;
      cf_status st = plan_energy(&p, t, &e);
      char what[200];
      snprintf(what, sizeof what, "two-sheets.yaml at t=%g, %s: a fold", t, taus[k]);
      check_true(st == CF_OK, what);
      double kappa = 1 + t, tau = tf[k] * t;
      /* exact (one evaluation of a constant integrand): a few roundings, 1e-13 */
      snprintf(what, sizeof what, "t=%g tau=%g: the left tile (unit circle sheet, inner, r=0.5) is T4's closed form to 1e-13", t, tau);
      check_rel(e.tile[0].energy, tile_closed(1, kappa, tau, 0.5, len), 1e-13, what);
      snprintf(what, sizeof what, "t=%g tau=%g: the right tile (its own sheet, radius 2, inner, r=1.5) is T4's closed form to 1e-13", t, tau);
      check_rel(e.tile[1].energy, tile_closed(-0.5, kappa, tau, 1.5, len), 1e-13, what);
      cf_problem_clear(&p);
    }
}

/* a crease whose fields vary (Gauss-Legendre panels, switch points on the polylines), with two
 * sheets; and the same crease on one sheet, each sheet in turn (the other tile anything) */
#define SHEET_L "{kappa0: \"0.5 + 0.3*s\", start: [0, 0], heading_deg: 0}"
#define SHEET_R "{kappa0: \"-0.4 + 0.2*sin(3*s)\", start: [0.2, -0.1], heading_deg: 10}"
#define FOLDED "  folded: {kappa: \"1.5 + 0.4*s^2\", tau: \"0.2 + 0.3*s\"}\n"
#define TILE_L "{boundary: {polyline: {points: [[-1, 0.45], [0.5, 0.62], [1.5, 0.9]]}}}"
#define BOUND_R "{line: {point: [0, -0.6], direction: [1, -0.15]}}"
static const char *two = "crease:\n  s: [0, 1]\n  reference: " SHEET_L "\n" FOLDED "tiles:\n  left: " TILE_L "\n"
                         "  right: {reference: " SHEET_R ", boundary: " BOUND_R "}\n";
static const char *one_left = "crease:\n  s: [0, 1]\n  reference: " SHEET_L "\n" FOLDED "tiles:\n  left: " TILE_L "\n"
                              "  right: {boundary: {constant: {length: 0.2}}}\n";
static const char *one_right = "crease:\n  s: [0, 1]\n  reference: " SHEET_R "\n" FOLDED
                               "tiles:\n  left: {boundary: {constant: {length: 0.2}}}\n  right: {boundary: " BOUND_R "}\n";

static void four_branches(void)
{
  const char *names[4] = {"A", "B", "AB", "BA"};
  const int lletter[4] = {0, 1, 0, 1}, rletter[4] = {0, 1, 1, 0}; /* each tile's letter, 1: B */
  double el[2], er[2];
  for (int b = 0; b < 2; b++) {
    /* the single sheets in A and B */
    const char *set = b ? "branch=B" : "branch=A";
    cf_energy e;
    check_true(scene_energy(one_left, &set, 1, 0, &e) == CF_OK, "the left sheet alone folds");
    el[b] = e.tile[0].energy;
    check_true(scene_energy(one_right, &set, 1, 0, &e) == CF_OK, "the right sheet alone folds");
    er[b] = e.tile[1].energy;
  }
  /* the branches differ here (tau + gamma' against gamma' - tau): a mix-up would show */
  check_true(fabs(el[0] - el[1]) > 1e-3 * el[0] && fabs(er[0] - er[1]) > 1e-3 * er[0],
             "the left and the right tile each store different energies in A and B (> 1e-3 relative)");
  for (int b = 0; b < 4; b++) {
    char set[32], what[200];
    snprintf(set, sizeof set, "branch=%s", names[b]);
    const char *sp = set;
    cf_energy e;
    snprintf(what, sizeof what, "two sheets in branch %s: a fold", names[b]);
    if (!check_true(scene_energy(two, &sp, 1, 0, &e) == CF_OK, what)) continue;
    int lb = lletter[b], rb = rletter[b];
    /* the same quadrature on the same integrand: rounding, but the panels may split differently
     * (the other tile's switch points are breakpoints too): 1e-11, 10x the default rtol of 1e-10 */
    snprintf(what, sizeof what, "branch %s: the left tile is the left sheet's alone in branch %c (1e-11)", names[b], lb ? 'B' : 'A');
    check_rel(e.tile[0].energy, el[lb], 1e-11, what);
    snprintf(what, sizeof what, "branch %s: the right tile is the right sheet's alone in branch %c (1e-11)", names[b], rb ? 'B' : 'A');
    check_rel(e.tile[1].energy, er[rb], 1e-11, what);
    snprintf(what, sizeof what, "branch %s: the left tile is on surface %d, the right on %d", names[b], lb ? 2 : 1, rb ? 1 : 2);
    check_true(e.tile[0].surface == (lb ? 2 : 1) && e.tile[1].surface == (rb ? 1 : 2), what);
  }
}

/* the built surface: tile points at (s, u) with the frame there; the metric of the flat and the
 * folded maps in the coordinates (s, u = v/vt) by central differences */
static const char *helix_two = "crease:\n  s: [0, 1]\n  reference: " SHEET_L "\n  folded: {kappa: 1.6, tau: 0.35}\n"
                               "tiles:\n  left: " TILE_L "\n  right: {reference: " SHEET_R ", boundary: " BOUND_R "}\n";

static cf_status point_at(cf_plan *pl, cf_frame *fr, cf_side side, double s, double u, double x[2], double y[3])
{
  cf_frame_point f;
  cf_status st = cf_frame_solve(fr, 0, 1, &s, &f);
  if (st != CF_OK) return st;
  cf_tile_point tp;
  st = cf_plan_tile_point(pl, side, s, 0, u, &f, &tp);
  if (st != CF_OK) return st;
  memcpy(x, tp.x, sizeof tp.x);
  memcpy(y, tp.y, sizeof tp.y);
  return CF_OK;
}

static void isometry(const char *branch)
{
  cf_problem p;
  cf_diag d;
  const char *set = branch;
  if (cf_problem_parse(helix_two, strlen(helix_two), "helix_two", &set, 1, &p, &d) != CF_OK) {
    printf("parse: %s\n", d.msg);
    check_true(0, "the helix scene parses");
    return;
  }
  cf_plan *pl = NULL;
  cf_frame *fr = NULL;
  cf_energy e;
  if (cf_plan_alloc(&p, &pl) != CF_OK || cf_plan_energy(pl, 0, &e) != CF_OK || cf_frame_alloc(&p.crease, &p.frame, &fr) != CF_OK) {
    check_true(0, "the helix scene folds");
    cf_plan_free(pl);
    cf_problem_clear(&p);
    return;
  }
  /* h = 1e-4: truncation ~h^2 = 1e-8 of the metric, rounding ~1e-16/h; the helix frame is exact */
  const double h = 1e-4, tol = 1e-6;
  double worst[2] = {0, 0}, meet = 0, apart = 0;
  int bad = 0;
  for (int side = 0; side < 2; side++)
    for (double s = 0.1; s < 0.95; s += 0.2)
      for (double u = 0; u <= 1.0; u += 0.5) {
        double xs[2][2], ys[2][3], xu[2][2], yu[2][3];
        for (int sg = 0; sg < 2; sg++) {
          double ds = sg ? -h : h, uu = u == 0 ? (sg ? 0 : 2 * h) : u == 1 ? (sg ? 1 - 2 * h : 1) : u + ds;
          if (point_at(pl, fr, (cf_side)side, s + ds, u, xs[sg], ys[sg]) != CF_OK ||
              point_at(pl, fr, (cf_side)side, s, uu, xu[sg], yu[sg]) != CF_OK)
            bad++;
        }
        const double du = 2 * h; /* the u-step: both sides, or one side of length 2h at u = 0, 1 */
        double Xs[2], Ys[3], Xu[2], Yu[3];
        for (int i = 0; i < 2; i++) Xs[i] = (xs[0][i] - xs[1][i]) / (2 * h), Xu[i] = (xu[0][i] - xu[1][i]) / du;
        for (int i = 0; i < 3; i++) Ys[i] = (ys[0][i] - ys[1][i]) / (2 * h), Yu[i] = (yu[0][i] - yu[1][i]) / du;
        /* at u = 0 and 1 the u-difference is one-sided: first order, but the maps are affine in u
         * (rulings are straight), so still exact to rounding */
        double Ex = Xs[0] * Xs[0] + Xs[1] * Xs[1], Fx = Xs[0] * Xu[0] + Xs[1] * Xu[1], Gx = Xu[0] * Xu[0] + Xu[1] * Xu[1];
        double Ey = Ys[0] * Ys[0] + Ys[1] * Ys[1] + Ys[2] * Ys[2], Fy = Ys[0] * Yu[0] + Ys[1] * Yu[1] + Ys[2] * Yu[2],
               Gy = Yu[0] * Yu[0] + Yu[1] * Yu[1] + Yu[2] * Yu[2];
        double sc = Ex + Gx;
        double err = fmax(fabs(Ex - Ey), fmax(fabs(Fx - Fy), fabs(Gx - Gy))) / sc;
        if (!(err <= worst[side])) worst[side] = isnan(err) ? (double)INFINITY : err;
        if (u == 0) {
          /* both tiles leave the crease at the same folded point; their flat points lie on different sheets */
          double xl[2], yl[3], xr[2], yr[3];
          if (point_at(pl, fr, CF_LEFT, s, 0, xl, yl) != CF_OK || point_at(pl, fr, CF_RIGHT, s, 0, xr, yr) != CF_OK) bad++;
          meet = fmax(meet, sqrt((yl[0] - yr[0]) * (yl[0] - yr[0]) + (yl[1] - yr[1]) * (yl[1] - yr[1]) + (yl[2] - yr[2]) * (yl[2] - yr[2])));
          apart = fmax(apart, hypot(xl[0] - xr[0], xl[1] - xr[1]));
        }
      }
  char what[200];
  snprintf(what, sizeof what, "%s: every tile point of both tiles is computed", branch);
  check_int(bad, 0, what);
  snprintf(what, sizeof what, "%s: the left tile is isometric to its sheet: first fundamental forms agree to 1e-6 (FD, h = 1e-4)", branch);
  check_abs(worst[0], 0, tol, what);
  snprintf(what, sizeof what, "%s: the right tile is isometric to its own sheet: first fundamental forms agree to 1e-6", branch);
  check_abs(worst[1], 0, tol, what);
  snprintf(what, sizeof what, "%s: both tiles meet along the same space curve (1e-12)", branch);
  check_abs(meet, 0, 1e-12, what);
  snprintf(what, sizeof what, "%s: the sheets are different (their flat creases lie apart, > 0.05)", branch);
  check_true(apart > 0.05, what);
  /* the mesh: the right tile's own flat crease points, and one sheet per tile */
  cf_mesh m, sh;
  cf_side fs;
  double fsv;
  if (check_true(cf_mesh_build(pl, &p, 0, 32, 8, &m, &fs, &fsv) == CF_OK && m.twin_x, "the mesh holds the right tile's own flat crease points")) {
    double dev = 0;
    for (size_t i = 0; i <= m.ns; i++) {
      double s = i == m.ns ? 1.0 : (double)i / (double)m.ns, x[2], y[3];
      if (point_at(pl, fr, CF_RIGHT, s, 0, x, y) != CF_OK) dev = (double)INFINITY;
      else dev = fmax(dev, hypot(x[0] - m.twin_x[2 * i], x[1] - m.twin_x[2 * i + 1]));
    }
    snprintf(what, sizeof what, "%s: the mesh's right crease points are the right sheet's (1e-15)", branch);
    check_abs(dev, 0, 1e-15, what);
    /* on the mesh: every ruling edge keeps its flat length on its own sheet (rulings are straight
     * and isometric: rounding, 1e-12 relative); the crease's chords on both sheets and in space span
     * the same arc length h = 1/ns, and differ from it by the chord's O(h^3 kappa^2/24) only */
    double rul = 0, chord = 0, hs = 1.0 / (double)m.ns, bound = hs * hs * hs * 1.6 * 1.6 / 24 * 1.01;
    for (int side = 0; side < 2; side++)
      for (size_t i = 0; i <= m.ns; i++)
        for (size_t j = 0; j < m.nv; j++) {
          size_t a = cf_mesh_vid(m.ns, m.nv, side, i, j), b = cf_mesh_vid(m.ns, m.nv, side, i, j + 1);
          const double *xa = side && j == 0 ? &m.twin_x[2 * i] : &m.x[2 * a], *xb = &m.x[2 * b];
          double lx = hypot(xb[0] - xa[0], xb[1] - xa[1]);
          double ly = sqrt((m.y[3 * b] - m.y[3 * a]) * (m.y[3 * b] - m.y[3 * a]) + (m.y[3 * b + 1] - m.y[3 * a + 1]) * (m.y[3 * b + 1] - m.y[3 * a + 1]) +
                           (m.y[3 * b + 2] - m.y[3 * a + 2]) * (m.y[3 * b + 2] - m.y[3 * a + 2]));
          rul = fmax(rul, fabs(lx - ly) / ly);
        }
    for (size_t i = 0; i < m.ns; i++) {
      const double *yl = &m.y[3 * i], *yr = &m.y[3 * (i + 1)];
      double cy = sqrt((yr[0] - yl[0]) * (yr[0] - yl[0]) + (yr[1] - yl[1]) * (yr[1] - yl[1]) + (yr[2] - yl[2]) * (yr[2] - yl[2]));
      double cl = hypot(m.x[2 * i + 2] - m.x[2 * i], m.x[2 * i + 3] - m.x[2 * i + 1]);
      double cr = hypot(m.twin_x[2 * i + 2] - m.twin_x[2 * i], m.twin_x[2 * i + 3] - m.twin_x[2 * i + 1]);
      chord = fmax(chord, fmax(fabs(hs - cy), fmax(fabs(hs - cl), fabs(hs - cr))));
    }
    snprintf(what, sizeof what, "%s: the mesh's ruling edges keep their lengths on each tile's own sheet (1e-12)", branch);
    check_abs(rul, 0, 1e-12, what);
    snprintf(what, sizeof what, "%s: the crease's chords on both sheets and in space are the arc length to h^3 kappa^2/24", branch);
    check_abs(chord, 0, bound, what);
    for (int k = 0; k < 2; k++) {
      if (!check_true(cf_mesh_tile(&m, k, &sh) == CF_OK, "a sheet's mesh is built")) continue;
      /* (ns + 1)(nv + 1) points, 2 ns nv triangles, all the tile's; its crease row at the sheet's points */
      check_int((long)sh.np, (long)((m.ns + 1) * (m.nv + 1)), "a sheet's mesh has its tile's points only");
      check_int((long)sh.nt, (long)(2 * m.ns * m.nv), "a sheet's mesh has its tile's triangles only");
      size_t on = 0;
      for (size_t i = 0; i < sh.np; i++)
        for (size_t c = 0; c <= m.ns; c++) {
          const double *xc = k ? &m.twin_x[2 * c] : &m.x[2 * c];
          if (sh.x[2 * i] == xc[0] && sh.x[2 * i + 1] == xc[1]) {
            on++;
            break;
          }
        }
      snprintf(what, sizeof what, "%s: sheet %d's mesh has exactly its own crease points (ns + 1 of them, bit for bit)", branch, k);
      check_int((long)on, (long)(m.ns + 1), what);
      cf_mesh_clear(&sh);
    }
    cf_mesh_clear(&m);
  }
  cf_frame_free(fr);
  cf_plan_free(pl);
  cf_problem_clear(&p);
}

/* the right sheet's keys set in place: the plan's reference crease of that sheet follows */
static void keys_in_place(void)
{
  cf_problem p;
  if (load(CF_PROBLEMS_DIR "/two-sheets.yaml", NULL, 0, &p) != CF_OK) return;
  cf_plan *pl;
  if (!check_true(cf_plan_alloc(&p, &pl) == CF_OK, "two-sheets.yaml plans")) {
    cf_problem_clear(&p);
    return;
  }
  cf_param k0, cx, r;
  cf_diag d;
  int ok = cf_param_resolve(&p, "tiles.right.reference.kappa0", &k0, &d) == CF_OK &&
           cf_param_resolve(&p, "tiles.right.boundary.circle.center.0", &cx, &d) == CF_OK &&
           cf_param_resolve(&p, "tiles.right.boundary.circle.radius", &r, &d) == CF_OK;
  if (!check_true(ok, "tiles.right.reference.kappa0 is a key of a two-sheet problem")) printf("  %s\n", d.msg);
  const double k0s[3] = {-0.5, -0.6, -0.8};
  for (int i = 0; ok && i < 3; i++) {
    /* the right sheet's crease from (1, 0) heading +y bending right: centre (1 + 1/|k0|, 0); the
     * boundary concentric 0.5 inside it */
    double R = 1 / fabs(k0s[i]);
    cf_param_set(&p, &k0, k0s[i]);
    cf_param_set(&p, &cx, 1 + R);
    cf_param_set(&p, &r, R - 0.5);
    cf_energy e;
    char what[200];
    snprintf(what, sizeof what, "right sheet kappa0 = %g set in place: the plan updates and folds", k0s[i]);
    check_true(cf_plan_update(pl) == CF_OK && cf_plan_energy(pl, 1, &e) == CF_OK, what);
    snprintf(what, sizeof what, "right sheet kappa0 = %g in place: the right tile is T4's closed form (1e-13)", k0s[i]);
    check_rel(e.tile[1].energy, tile_closed(k0s[i], 2, 0.3, R - 0.5, 1.5707963267948966), 1e-13, what);
    snprintf(what, sizeof what, "right sheet kappa0 = %g in place: the left tile keeps its sheet's closed form (1e-13)", k0s[i]);
    check_rel(e.tile[0].energy, tile_closed(1, 2, 0.3, 0.5, 1.5707963267948966), 1e-13, what);
  }
  cf_plan_free(pl);
  cf_problem_clear(&p);
  /* a key set in place gives what the file with that value gives (scan rows are what energy says):
   * the right sheet, which gives no start or heading of its own, follows crease.reference's */
  static const struct {
    const char *key, *set;
    double v;
  } follow[] = {{"crease.reference.start.0", "crease.reference.start=[0.9, 0]", 0.9},
                {"crease.reference.heading_deg", "crease.reference.heading_deg=95", 95},
                {"tiles.right.reference.heading_deg", "tiles.right.reference.heading_deg=80", 80},
                {"tiles.right.reference.start.1", "tiles.right.reference.start=[1, 0.05]", 0.05}};
  for (size_t i = 0; i < sizeof follow / sizeof follow[0]; i++) {
    cf_problem q, f;
    cf_param prm;
    cf_energy ei, ef;
    char what[200];
    if (load(CF_PROBLEMS_DIR "/two-sheets.yaml", NULL, 0, &q) != CF_OK) continue;
    int good = cf_param_resolve(&q, follow[i].key, &prm, &d) == CF_OK && cf_plan_alloc(&q, &pl) == CF_OK;
    if (good) {
      good = cf_param_set(&q, &prm, follow[i].v) == CF_OK && cf_plan_update(pl) == CF_OK && cf_plan_energy(pl, 1, &ei) == CF_OK;
      cf_plan_free(pl);
    }
    good = good && load(CF_PROBLEMS_DIR "/two-sheets.yaml", &follow[i].set, 1, &f) == CF_OK;
    if (good) {
      good = plan_energy(&f, 1, &ef) == CF_OK;
      cf_problem_clear(&f);
    }
    snprintf(what, sizeof what, "%s = %g set in place folds as the file with %s does, bit for bit", follow[i].key, follow[i].v,
             follow[i].set);
    check_true(good && ei.tile[0].energy == ef.tile[0].energy && ei.tile[1].energy == ef.tile[1].energy, what);
    cf_problem_clear(&q);
  }
  if (load(CF_PROBLEMS_DIR "/two-sheets.yaml", NULL, 0, &p) != CF_OK) return;
  /* a clone owns its own copy of the right sheet's fields (the path and the design work on clones) */
  cf_problem q;
  cf_energy e0, e1;
  if (check_true(cf_problem_clone(&p, &q) == CF_OK, "a two-sheet problem clones")) {
    check_true(q.crease.right.kappa0 && q.crease.right.kappa0 != p.crease.right.kappa0,
               "the clone has its own right-sheet field");
    check_true(plan_energy(&p, 1, &e0) == CF_OK, "the original folds");
    cf_problem_clear(&p);
    check_true(plan_energy(&q, 1, &e1) == CF_OK && e1.total == e0.total,
               "the clone folds to the original's energy, bit for bit, after the original is freed");
    cf_problem_clear(&q);
  } else {
    cf_problem_clear(&p);
  }
  /* on one sheet the key does not exist */
  if (load(CF_PROBLEMS_DIR "/annulus.yaml", NULL, 0, &p) == CF_OK) {
    check_true(cf_param_resolve(&p, "tiles.right.reference.kappa0", &k0, &d) != CF_OK && strstr(d.msg, "own"),
               "on one sheet tiles.right.reference.kappa0 is refused: the right tile has no sheet of its own");
    cf_problem_clear(&p);
  }
}

/* design mode on the right sheet (gamma given): its reference follows t in one plan */
static void design_sheet(void)
{
  static const char *mixed =
      "crease:\n"
      "  s: [0, 1]\n"
      "  reference: {kappa0: \"0.5 + 0.3*s\"}\n"
      "  folded: {kappa: \"1 + t + 0.3*s\", tau: \"0.2*t\"}\n"
      "tiles:\n"
      "  left: {boundary: {constant: {length: 0.3}}}\n"
      "  right: {reference: {gamma: \"-0.4 + 0.2*s\", heading: 0.3}, boundary: {line: {point: [0, -0.5], direction: [1, 0.1]}}}\n";
  static const char *alone =
      "crease:\n"
      "  s: [0, 1]\n"
      "  reference: {gamma: \"-0.4 + 0.2*s\", heading: 0.3}\n"
      "  folded: {kappa: \"1 + t + 0.3*s\", tau: \"0.2*t\"}\n"
      "tiles:\n"
      "  left: {boundary: {constant: {length: 0.3}}}\n"
      "  right: {boundary: {line: {point: [0, -0.5], direction: [1, 0.1]}}}\n";
  cf_problem p;
  cf_diag d;
  if (!check_true(cf_problem_parse(mixed, strlen(mixed), "mixed", NULL, 0, &p, &d) == CF_OK, "a design-mode right sheet parses")) {
    printf("  %s\n", d.msg);
    return;
  }
  cf_plan *pl;
  if (cf_plan_alloc(&p, &pl) == CF_OK) {
    for (double t = 0.5; t <= 1.6; t += 0.5) {
      cf_energy e, ea;
      char what[200];
      cf_status st = cf_plan_energy(pl, t, &e);
      cf_status sa = scene_energy(alone, NULL, 0, t, &ea);
      snprintf(what, sizeof what, "t=%g: the design-mode right sheet folds in one plan across t", t);
      check_true(st == CF_OK && sa == CF_OK, what);
      snprintf(what, sizeof what, "t=%g: its right tile is the design-mode sheet's alone (1e-11; the reference follows t)", t);
      check_rel(e.tile[1].energy, ea.tile[1].energy, 1e-11, what);
    }
    /* the gradient needs both sheets given (kappa0 moves with kappa in design mode) */
    double gk[2], gt[2];
    cf_energy e;
    check_true(cf_plan_energy_gradient(pl, 1, 2, 2, gk, gt, &e) == CF_EINVAL,
               "the gradient is refused with a design-mode sheet (CF_EINVAL)");
    cf_plan_free(pl);
  }
  cf_problem_clear(&p);
}

static void refusals(void)
{
  struct {
    const char *text, *what, *msg;
  } bad[] = {
      {"crease: {s: [0, 1], reference: {kappa0: 0.5}, folded: {kappa: 1, tau: 0}}\n"
       "tiles: {left: {boundary: {constant: {length: 0.3}}}, right: {boundary: {constant: {length: 0.3}}}}\nbranch: AB\n",
       "branch AB on one sheet is refused, naming the second sheet's key", "tiles.right.reference"},
      {"crease: {s: [0, 1], reference: {kappa0: 0.5}, folded: {kappa: 1, tau: 0}}\n"
       "tiles: {left: {reference: {kappa0: 0.2}, boundary: {constant: {length: 0.3}}}, right: {boundary: {constant: {length: 0.3}}}}\n",
       "tiles.left.reference is refused: the left tile's sheet is crease.reference", "crease.reference"},
      {"crease: {s: [0, 1], reference: {kappa0: 0.5}, folded: {kappa: 1, tau: 0}}\n"
       "tiles: {left: {boundary: {constant: {length: 0.3}}}, right: {reference: {kappa0: 0.2, gamma: 0.1}, boundary: {constant: {length: 0.3}}}}\n",
       "a right sheet with both kappa0 and gamma is refused", "exactly one"},
      {"crease: {s: [0, 1], reference: {kappa0: 0.5}, folded: {kappa: 1, tau: 0}}\n"
       "tiles: {left: {boundary: {constant: {length: 0.3}}}, right: {reference: {kappa0: 0.2, size: 1}, boundary: {constant: {length: 0.3}}}}\n",
       "an unknown key of the right sheet is refused, naming it", "size"},
      {"crease: {s: [0, 1], reference: {kappa0: 0.5}, folded: {kappa: 1, tau: 0}}\n"
       "tiles: {left: {boundary: {constant: {length: 0.3}}}, right: {reference: {kappa0: 0.2}, boundary: {constant: {length: 0.3}}}}\nbranch: C\n",
       "branch C is refused, listing the four branches of two sheets", "AB, BA"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    cf_problem p;
    cf_diag d;
    cf_status st = cf_problem_parse(bad[i].text, strlen(bad[i].text), "bad", NULL, 0, &p, &d);
    if (!check_true(st == CF_EINVAL && strstr(d.msg, bad[i].msg) != NULL, bad[i].what)) printf("  got %d: %s\n", st, d.msg);
    if (st == CF_OK) cf_problem_clear(&p);
  }
  /* the library refuses a branch that is not one (outside A, B, AB, BA) or a mixed one on one sheet */
  cf_problem q;
  if (load(CF_PROBLEMS_DIR "/annulus.yaml", NULL, 0, &q) == CF_OK) {
    cf_plan *pl = NULL;
    q.branch = CF_BRANCH_AB;
    check_true(cf_plan_alloc(&q, &pl) == CF_EINVAL && !pl, "cf_plan_alloc refuses branch AB on one sheet (CF_EINVAL)");
    q.branch = (cf_branch)7;
    check_true(cf_plan_alloc(&q, &pl) == CF_EINVAL && !pl, "cf_plan_alloc refuses a branch outside A, B, AB, BA");
    q.branch = CF_BRANCH_B;
    check_true(cf_plan_alloc(&q, &pl) == CF_OK, "cf_plan_alloc takes branch B (the value 1, as before two sheets)");
    check_int(CF_BRANCH_B, 1, "CF_BRANCH_B keeps its value 1");
    cf_plan_free(pl);
    cf_problem_clear(&q);
  }
  /* a fold that fails on the right sheet names the right tile: |kappa0| >= |kappa| there */
  const char *set = "tiles.right.reference.kappa0=-2.5";
  cf_problem p;
  if (load(CF_PROBLEMS_DIR "/two-sheets.yaml", &set, 1, &p) == CF_OK) {
    cf_energy e;
    cf_status st = plan_energy(&p, 1, &e);
    check_true(st == CF_EKAPPA && e.fail_side == CF_RIGHT,
               "a right sheet that bends more than the folded crease fails with kappa, in the right tile");
    cf_problem_clear(&p);
  }
}

/* a straight segment on two sheets: both sheets straight there (kappa0 = 0 on [-1, 0]), each tile's
 * planes fixed by its own sheet's gamma; the curved parts' energies are the single sheets' */
static void straight_two(void)
{
  const char *two_set[1] = {"tiles.right.reference={kappa0: \"0.3*max(s, 0)^3\"}"};
  const char *one_set[1] = {"crease.reference.kappa0=0.3*max(s, 0)^3"};
  cf_problem p;
  cf_energy e2, e1, e0;
  int ok = load(CF_PROBLEMS_DIR "/straight.yaml", two_set, 1, &p) == CF_OK && plan_energy(&p, 1, &e2) == CF_OK;
  if (ok) cf_problem_clear(&p);
  ok = ok && load(CF_PROBLEMS_DIR "/straight.yaml", one_set, 1, &p) == CF_OK && plan_energy(&p, 1, &e1) == CF_OK;
  if (ok) cf_problem_clear(&p);
  ok = ok && load(CF_PROBLEMS_DIR "/straight.yaml", NULL, 0, &p) == CF_OK && plan_energy(&p, 1, &e0) == CF_OK;
  if (ok) cf_problem_clear(&p);
  if (!check_true(ok, "straight.yaml folds on two sheets and on each sheet alone")) return;
  check_true(e2.nstraight == 1 && e2.straight[0][0] == -1 && e2.straight[0][1] == 0,
             "two sheets straight on [-1, 0]: the segment is found, to the bit");
  /* the same integrand and panels on the curved part: 1e-13 */
  check_rel(e2.tile[0].energy, e0.tile[0].energy, 1e-13, "straight on two sheets: the left tile is the left sheet's alone (1e-13)");
  check_rel(e2.tile[1].energy, e1.tile[1].energy, 1e-13, "straight on two sheets: the right tile is the right sheet's alone (1e-13)");
}

int main(void)
{
  closed_forms();
  four_branches();
  isometry("branch=A");
  isometry("branch=AB");
  isometry("branch=BA");
  keys_in_place();
  design_sheet();
  refusals();
  straight_two();
  return check_summary();
}
