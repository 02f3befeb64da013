/* Straight crease segments (issue #22; paper Sec. 3, Fig. continuous_normal): where kappa =
 * kappa0 = 0 on an interval both tiles are planar, store no energy, and meet along the segment
 * at the fold angle that the curved parts' normals give; a segment whose planes from its two
 * sides differ is refused (CF_ESTRAIGHT, naming s).  Energies against the same crease cut to
 * its curved parts, the segment's ends against where the fields stop vanishing, and the mesh:
 * planar tiles, isometric to the sheet, one fold angle along the segment. */
#include "check.h"
#include "curvefold.h"
#include "scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef CF_PROBLEMS_DIR
#define CF_PROBLEMS_DIR "problems"
#endif

/* the curved, straight, curved crease: q = 0 on [-1/4, 1/4]; constant ruling lengths, so a piece's
 * energy does not depend on where its reference crease lies and the pieces can be cut out */
static const char *middle =
    "crease:\n"
    "  s: [-1, 1]\n"
    "  reference: {kappa0: \"0.6*max(abs(s) - 0.25, 0)^3\", start: [0, 0], heading_deg: 0}\n"
    "  folded: {kappa: \"1.2*max(abs(s) - 0.25, 0)^3\", tau: \"0.3*max(abs(s) - 0.25, 0)^3\"}\n"
    "tiles:\n"
    "  left:  {boundary: {constant: {length: 0.4}}}\n"
    "  right: {boundary: {constant: {length: 0.3}}}\n";

/* tau on the segment: a bump whose integral is c 2 pi (the Frenet frame turns by it about T) */
#define BUMP(c) "crease.folded.tau=0.3*max(abs(s) - 0.25, 0)^3 + if(abs(s) <= 0.25, " c "*2*pi^2*sin(2*pi*(s + 0.25)), 0)"

static cf_status file_energy(const char *const *sets, size_t n, cf_energy *e)
{
  cf_problem p;
  cf_diag d;
  memset(e, 0, sizeof *e);
  cf_status st = cf_problem_load(CF_PROBLEMS_DIR "/straight.yaml", sets, n, &p, &d);
  if (st != CF_OK) {
    printf("load: %s:%d:%d %s\n", d.file, d.line, d.col, d.msg);
    return st;
  }
  cf_plan *plan;
  st = cf_plan_alloc(&p, &plan);
  if (st == CF_OK) {
    st = cf_plan_energy(plan, p.t, e);
    cf_plan_free(plan);
  }
  cf_problem_clear(&p);
  return st;
}

static void sub3(const double *a, const double *b, double *r)
{
  for (int i = 0; i < 3; i++) r[i] = a[i] - b[i];
}
static void tri_normal(const cf_mesh *m, size_t t, double n[3])
{
  const int *v = &m->tri[3 * t];
  double a[3], b[3];
  sub3(&m->y[3 * v[1]], &m->y[3 * v[0]], a);
  sub3(&m->y[3 * v[2]], &m->y[3 * v[0]], b);
  n[0] = a[1] * b[2] - a[2] * b[1], n[1] = a[2] * b[0] - a[0] * b[2], n[2] = a[0] * b[1] - a[1] * b[0];
  double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int i = 0; i < 3; i++) n[i] /= nn;
}
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* The mesh of a problem with one straight segment [sa, sb]: its planar triangles (every vertex at
 * s in [sa, sb]) coplanar per tile, the fold angle there constant (cos of the normals' angle
 * n1.n2 = 2 sin^2 gamma - 1 = want_cos), and every edge as long as on the sheet: to rounding
 * on the planar tiles, elsewhere within the chord error of the curved tiles. */
static void check_mesh(const char *text, const char *const *sets, size_t nsets, double sa, double sb, double want_cos,
                       size_t ns, const char *what)
{
  cf_problem p;
  cf_diag d;
  char msg[256];
  if (cf_problem_parse(text, strlen(text), "mesh", sets, nsets, &p, &d) != CF_OK) {
    check_true(0, "the mesh's problem parses");
    return;
  }
  cf_plan *plan = NULL;
  cf_mesh m;
  memset(&m, 0, sizeof m);
  size_t nv = 8;
  cf_status st = cf_plan_alloc(&p, &plan);
  if (st == CF_OK) st = cf_mesh_build(plan, &p, p.t, ns, nv, &m, NULL, NULL);
  snprintf(msg, sizeof msg, "%s: the mesh is built", what);
  if (check_int(st, CF_OK, msg)) {
    double len = p.crease.s2 - p.crease.s1;
    double nref[2][3] = {{0}}, coplanar = 0, fold_lo = 2, fold_hi = -2, planar_len = 0, curved_len = 0;
    int have[2] = {0, 0};
    size_t nplanar = 0;
    /* the planar triangles: per tile, each triangle's normal against the first one's, and every
     * vertex's distance from that tile's plane through the crease point at sa */
    for (size_t t = 0; t < m.nt; t++) {
      /* triangles 2 (side ns nv + i nv + j) and the next: cell (i, j), s from s_i to s_i+1 */
      int side = m.tri_tile[t];
      size_t i = (t / 2) % (ns * nv) / nv;
      double s0 = p.crease.s1 + len * (double)i / (double)ns, s1 = p.crease.s1 + len * (double)(i + 1) / (double)ns;
      if (s0 < sa || s1 > sb) continue;
      nplanar++;
      double n[3];
      tri_normal(&m, t, n);
      if (!have[side]) memcpy(nref[side], n, sizeof n), have[side] = 1;
      double dn[3];
      sub3(n, nref[side], dn);
      coplanar = fmax(coplanar, sqrt(dot3(dn, dn)));
      for (int k = 0; k < 3; k++) {
        double r[3];
        sub3(&m.y[3 * m.tri[3 * t + k]], &m.y[3 * m.tri[3 * t]], r);
        coplanar = fmax(coplanar, fabs(dot3(r, nref[side])));
      }
    }
    snprintf(msg, sizeof msg, "%s: both tiles have planar triangles on the segment", what);
    check_true(have[0] && have[1] && nplanar > 0, msg);
    snprintf(msg, sizeof msg, "%s: the planar triangles of each tile are coplanar (normals and offsets to 1e-12)", what);
    check_abs(coplanar, 0, 1e-12, msg);
    /* the fold angle along the segment: the two triangles at each crease edge of the segment */
    for (size_t i = 0; i < ns; i++) {
      double s0 = p.crease.s1 + len * (double)i / (double)ns, s1 = p.crease.s1 + len * (double)(i + 1) / (double)ns;
      if (s0 < sa || s1 > sb) continue;
      /* triangle order: side, i, j: two per cell; the cell at j = 0 holds the crease edge */
      double nl[3], nr[3];
      tri_normal(&m, (0 * ns * nv + i * nv) * 2, nl);
      tri_normal(&m, (1 * ns * nv + i * nv) * 2, nr);
      double c = dot3(nl, nr);
      fold_lo = fmin(fold_lo, c), fold_hi = fmax(fold_hi, c);
    }
    snprintf(msg, sizeof msg, "%s: the fold angle is constant along the segment (cos to 1e-12)", what);
    check_abs(fold_hi - fold_lo, 0, 1e-12, msg);
    /* gamma is the curved part's limit, extrapolated to ~1e-12 (energy.c), the frame orthonormal
     * to ~1e-13: 1e-10 on the cosine */
    snprintf(msg, sizeof msg, "%s: the fold angle is the curved part's, n1.n2 = 2 sin^2(gamma) - 1 (to 1e-10)", what);
    check_abs(fold_lo, want_cos, 1e-10, msg);
    /* isometry, edge by edge.  On the planar tiles the map is a rigid motion: rounding only
     * (relative 1e-12).  Elsewhere an edge of flat length l is the chord of a geodesic of
     * curvature at most Lambda (the largest at its ends, doubled for its interior), shorter by at
     * most (Lambda l)^2/24 of its length, and its ends carry the frame solver's error in position
     * (CVODES at rtol 1e-12 on a crease of length 2: a few 1e-12 where a planar tile, placed from
     * one end of its segment, meets the curved part at the other) and that of the bounding
     * ruling's limits (~1e-12, energy.c): 1e-11 absolute added. */
    int iso_ok = 1;
    for (size_t t = 0; t < m.nt; t++)
      for (int k = 0; k < 3; k++) {
        int a = m.tri[3 * t + k], b = m.tri[3 * t + (k + 1) % 3];
        double dx = hypot(m.x[2 * a] - m.x[2 * b], m.x[2 * a + 1] - m.x[2 * b + 1]), dy[3];
        sub3(&m.y[3 * a], &m.y[3 * b], dy);
        double dev = fabs(sqrt(dot3(dy, dy)) - dx), rel = dev / dx;
        double lam = 2 * fmax(m.lambda[a], m.lambda[b]);
        int on_plane = m.lambda[a] == 0 && m.lambda[b] == 0;
        if (on_plane) planar_len = fmax(planar_len, rel);
        else curved_len = fmax(curved_len, dev);
        if (!(on_plane ? rel <= 1e-12 : dev <= lam * lam * dx * dx * dx / 24 + 1e-11)) {
          if (iso_ok && getenv("CF_DIAG"))
            printf("edge %d-%d x (%g %g)-(%g %g) lam %g %g dev %g dx %g\n", a, b, m.x[2 * a], m.x[2 * a + 1], m.x[2 * b],
                   m.x[2 * b + 1], m.lambda[a], m.lambda[b], dev, dx);
          iso_ok = 0;
        }
      }
    /* no triangle folds over on the sheet: every one counterclockwise (the planar tiles' lines,
     * turning between two bounding rulings, do not cross) */
    size_t flipped = 0;
    for (size_t t = 0; t < m.nt; t++) {
      const int *v = &m.tri[3 * t];
      double ax = m.x[2 * v[1]] - m.x[2 * v[0]], ay = m.x[2 * v[1] + 1] - m.x[2 * v[0] + 1];
      double bx = m.x[2 * v[2]] - m.x[2 * v[0]], by = m.x[2 * v[2] + 1] - m.x[2 * v[0] + 1];
      if (!(ax * by - ay * bx > 0)) flipped++;
    }
    snprintf(msg, sizeof msg, "%s: every triangle is counterclockwise on the sheet (none folds over)", what);
    check_int((long)flipped, 0, msg);
    snprintf(msg, sizeof msg, "%s: the planar tiles' edges keep their flat lengths (relative 1e-12; largest %.2g)",
             what, planar_len);
    check_abs(planar_len, 0, 1e-12, msg);
    snprintf(msg, sizeof msg, "%s: every edge keeps its flat length within the chord error (largest %.2g)",
             what, curved_len);
    check_true(iso_ok, msg);
    printf("%s: measured: coplanarity %.2g, fold cos spread %.2g, fold cos - want %.2g, planar edges %.2g "
           "(relative), curved edges %.2g (absolute, within their bound)\n",
           what, coplanar, fold_hi - fold_lo, fold_lo - want_cos, planar_len, curved_len);
  }
  cf_mesh_clear(&m);
  cf_plan_free(plan);
  cf_problem_clear(&p);
}

int main(void)
{
  cf_energy whole, cut, e;
  /* (1) problems/straight.yaml: straight on [-1, 0], curved on (0, 1] */
  check_int(file_energy(NULL, 0, &whole), CF_OK, "the crease with a straight segment at its start folds");
  check_int((long)whole.nstraight, 1, "one straight segment is reported");
  /* the sample grid s = -1 + 2i/64 holds 0, where max(s, 0)^3 stops vanishing: both ends exact */
  check_true(whole.straight[0][0] == -1 && whole.straight[0][1] == 0, "the segment is s in [-1, 0], exactly");
  const char *c01[] = {"crease.s=[0, 1]"};
  check_int(file_energy(c01, 1, &cut), CF_OK, "the crease cut to its curved part s in [0, 1] folds");
  /* the same integrand on the same breakpoints {0, 1} (line boundaries: no kinks) gives the same
   * panels: agreement to rounding; 1e-12 leaves room for a different panel split */
  check_rel(whole.total, cut.total, 1e-12, "the energy is the curved part's alone");
  check_rel(whole.tile[0].energy, cut.tile[0].energy, 1e-12, "the left tile's energy is its curved part's");
  check_rel(whole.tile[1].energy, cut.tile[1].energy, 1e-12, "the right tile's energy is its curved part's");
  check_true(whole.total > 0, "the curved part stores energy");
  printf("straight.yaml: measured relative difference to the cut crease %.2g\n", fabs(whole.total - cut.total) / cut.total);
  /* the planar part contributes exactly 0: its integrand is 0, and a longer planar part adds
   * nothing (bit for bit: the curved part is integrated on the same panels) */
  {
    cf_problem p;
    cf_diag d;
    cf_plan *plan;
    if (cf_problem_load(CF_PROBLEMS_DIR "/straight.yaml", NULL, 0, &p, &d) == CF_OK && cf_plan_alloc(&p, &plan) == CF_OK) {
      int zero = 1;
      for (int i = 0; i <= 20; i++) {
        double f = -1, vt = 0;
        cf_status st = cf_plan_integrand(plan, i % 2 ? CF_LEFT : CF_RIGHT, -1 + i / 20.0, 1, &f, &vt);
        if (st != CF_OK || f != 0.0 || !(vt > 0)) zero = 0;
      }
      check_true(zero, "the integrand is exactly 0 on the planar part, whose lines reach the boundary");
      cf_plan_free(plan);
      cf_problem_clear(&p);
    }
    const char *longer[] = {"crease.s=[-3, 1]"};
    check_int(file_energy(longer, 1, &e), CF_OK, "a longer straight segment folds");
    check_true(e.total == whole.total, "a longer planar part adds exactly nothing");
  }
  /* the mirror: curved on [-1, 0), straight on [0, 1] (the segment at the crease's end) */
  {
    const char *sets[] = {"crease.reference.kappa0=0.6*max(-s, 0)^3", "crease.folded.kappa=1.2*max(-s, 0)^3",
                          "crease.folded.tau=0.3*max(-s, 0)^3"};
    const char *cutm[] = {sets[0], sets[1], sets[2], "crease.s=[-1, 0]"};
    cf_energy m1, m2;
    check_int(file_energy(sets, 3, &m1), CF_OK, "a straight segment at the crease's end folds");
    check_true(m1.nstraight == 1 && m1.straight[0][0] == 0 && m1.straight[0][1] == 1, "the segment is s in [0, 1], exactly");
    check_int(file_energy(cutm, 4, &m2), CF_OK, "the crease cut to its curved part s in [-1, 0] folds");
    check_rel(m1.total, m2.total, 1e-12, "the energy is the curved part's alone (the segment at the end)");
  }
  /* an end that is no sample: max(s - 0.3, 0) vanishes up to the double nearest 0.3, found by
   * bisection to its stopping width 4e-16 (|s1| + |s2|) = 8e-16 */
  {
    const char *sets[] = {"crease.reference.kappa0=0.6*max(s - 0.3, 0)^3", "crease.folded.kappa=1.2*max(s - 0.3, 0)^3",
                          "crease.folded.tau=0.3*max(s - 0.3, 0)^3"};
    check_int(file_energy(sets, 3, &e), CF_OK, "a segment ending between samples folds");
    check_true(e.nstraight == 1 && e.straight[0][0] == -1, "it starts at the crease's start");
    check_abs(e.straight[0][1], 0.3, 8e-16, "its end is found to rounding");
  }
  /* design mode: gamma = pi/6 given, kappa0 = kappa sin(gamma) = 0.6 max(s, 0)^3 derived (and 0
   * where kappa is): the same crease, the same segment; the reference crease is tabulated
   * instead of evaluated, so 1e-12 */
  {
    const char *sets[] = {"crease.reference={gamma: 0.52359877559829887, start: [0, 0], heading_deg: 0}"};
    check_int(file_energy(sets, 1, &e), CF_OK, "design mode: a straight segment folds");
    check_true(e.nstraight == 1 && e.straight[0][0] == -1 && e.straight[0][1] == 0, "design mode finds the same segment");
    check_rel(e.total, whole.total, 1e-12, "design mode stores the same energy as the sheet it designs");
  }
  /* a crease that is straight throughout: nothing fixes the angle of its planes */
  {
    const char *sets[] = {"crease.reference.kappa0=0", "crease.folded.kappa=0"};
    check_int(file_energy(sets, 2, &e), CF_ESTRAIGHT, "a crease straight throughout is refused as a straight segment");
    check_true(e.fail_s == -1 && e.total == 0, "at its start, with no energy");
  }

  /* (2) curved, straight, curved: both sides give gamma = pi/6 and tau = 0 on the segment */
  cf_energy lo, hi;
  check_int(scene_energy(middle, NULL, 0, 0, &whole), CF_OK, "a straight segment between two curved parts closes");
  check_true(whole.nstraight == 1 && whole.straight[0][0] == -0.25 && whole.straight[0][1] == 0.25,
             "the middle segment is s in [-1/4, 1/4], exactly (both ends are samples)");
  const char *left_part[] = {"crease.s=[-1, -0.25]"}, *right_part[] = {"crease.s=[0.25, 1]"};
  check_int(scene_energy(middle, left_part, 1, 0, &lo), CF_OK, "the left curved part alone folds");
  check_int(scene_energy(middle, right_part, 1, 0, &hi), CF_OK, "the right curved part alone folds");
  /* each part is integrated on the same breakpoints as in the whole crease: rounding, 1e-12 */
  check_rel(whole.total, lo.total + hi.total, 1e-12, "the energy is the sum of the curved parts'");
  printf("middle: measured relative difference to the sum of the parts %.2g\n",
         fabs(whole.total - lo.total - hi.total) / whole.total);
  /* tau on the segment turns the Frenet frame by 2 pi: the planes close all the same */
  const char *turn2pi[] = {BUMP("1")};
  check_int(scene_energy(middle, turn2pi, 1, 0, &e), CF_OK, "a segment whose frame turns by 2 pi closes");
  check_rel(e.total, whole.total, 1e-12, "and stores the same energy (tau on the segment is no curvature)");

  /* quadrature.method=cvodes: the curved part next to the segment takes the Gauss panels (CVODES
   * steps to its interval's ends, where kappa = 0; it failed there as an inflection: found by
   * review), so the energy is the default's */
  {
    cf_energy eg, ec;
    const char *cv[1] = {"quadrature.method=cvodes"};
    check_int(file_energy(NULL, 0, &eg), CF_OK, "straight.yaml folds (default quadrature)");
    check_int(file_energy(cv, 1, &ec), CF_OK, "straight.yaml folds with quadrature.method=cvodes");
    check_rel(ec.total, eg.total, 1e-12, "and its energy is the default's (1e-12)");
  }

  /* the energy's gradient in the folded crease is refused at a state with a segment: the segment's
   * ends move with kappa (path refuses such creases too) */
  {
    cf_problem p;
    cf_diag d;
    cf_plan *plan = NULL;
    double gk[2], gt[2];
    if (check_int(cf_problem_load(CF_PROBLEMS_DIR "/straight.yaml", NULL, 0, &p, &d), CF_OK, "straight.yaml loads") &&
        check_int(cf_plan_alloc(&p, &plan), CF_OK, "its plan is made")) {
      check_int(cf_plan_energy_gradient(plan, p.t, 2, 2, gk, gt, &e), CF_EINVAL,
                "the energy gradient at a state with a straight segment is refused (CF_EINVAL)");
      check_true(e.status == CF_OK && e.nstraight == 1, "with the state's energy and its segment in e");
      cf_plan_free(plan);
      cf_problem_clear(&p);
    }
  }

  /* (3) segments that cannot close: exit status CF_ESTRAIGHT at the segment's first s */
  const char *turnpi[] = {BUMP("0.5")};
  check_int(scene_energy(middle, turnpi, 1, 0, &e), CF_ESTRAIGHT, "a frame turned by pi cannot close the planes");
  check_true(e.fail_s == -0.25 && e.total == 0, "the failure names s = -1/4, with no energy");
  const char *small[] = {BUMP("1e-6")};
  check_int(scene_energy(middle, small, 1, 0, &e), CF_ESTRAIGHT,
            "a turn of 2 pi 1e-6 (above the 1e-9 closing tolerance) does not close");
  const char *mismatch[] = {"crease.reference.kappa0=if(s < 0, 0.6, 0.4)*max(abs(s) - 0.25, 0)^3"};
  check_int(scene_energy(middle, mismatch, 1, 0, &e), CF_ESTRAIGHT,
            "different kappa0/kappa on the two sides (gamma pi/6 and asin(1/3)) cannot close");
  check_true(e.fail_s == -0.25, "the failure names the segment's s");
  /* a segment of 2e-5 around s = 0: it holds the sample s = 0 but no quadrature node, and cannot
   * close; it is found and refused all the same (a search only after a node met kappa = 0 missed
   * it: found by review) */
  const char *narrow[] = {"crease.reference.kappa0=if(s < 0, 0.6, 0.3)*max(abs(s) - 1e-5, 0)^3",
                          "crease.folded.kappa=1.2*max(abs(s) - 1e-5, 0)^3", "crease.folded.tau=0.3*max(abs(s) - 1e-5, 0)^3"};
  check_int(scene_energy(middle, narrow, 3, 0, &e), CF_ESTRAIGHT,
            "a segment of 2e-5 holding a sample but no quadrature node that cannot close is refused");
  check_abs(e.fail_s, -1e-5, 1e-15, "the failure names its first s, -1e-5");
  const char *design_mismatch[] = {"crease.reference={gamma: \"if(s < 0, 0.5, 0.3)\", start: [0, 0], heading_deg: 0}"};
  check_int(scene_energy(middle, design_mismatch, 1, 0, &e), CF_ESTRAIGHT,
            "design mode: gamma 0.5 before the segment and 0.3 after it cannot close");
  const char *design_match[] = {"crease.reference={gamma: \"if(s < 0, 0.5, 0.5)\", start: [0, 0], heading_deg: 0}"};
  check_int(scene_energy(middle, design_match, 1, 0, &e), CF_OK, "design mode: the same gamma on both sides closes");
  check_true(cf_status_is_domain(CF_ESTRAIGHT) && strstr(cf_strerror(CF_ESTRAIGHT), "straight") != NULL &&
                 strcmp(cf_status_name(CF_ESTRAIGHT), "straight") == 0,
             "CF_ESTRAIGHT is a domain status (exit 3) named straight");

  /* (4) the mesh: gamma = pi/6, n1.n2 = 2 (1/4) - 1 = -1/2 */
  {
    char *text = NULL;
    FILE *f = fopen(CF_PROBLEMS_DIR "/straight.yaml", "rb");
    if (f) {
      text = calloc(1, 1 << 16);
      if (text) fread(text, 1, (1 << 16) - 1, f);
      fclose(f);
    }
    check_true(text != NULL, "problems/straight.yaml is read");
    if (text) check_mesh(text, NULL, 0, -1, 0, -0.5, 64, "straight.yaml");
    const char *sets[] = {"crease.reference.kappa0=0.6*max(-s, 0)^3", "crease.folded.kappa=1.2*max(-s, 0)^3",
                          "crease.folded.tau=0.3*max(-s, 0)^3"};
    if (text) check_mesh(text, sets, 3, 0, 1, -0.5, 64, "the segment at the crease's end");
    free(text);
  }
  {
    /* line boundaries (not constant lengths) in the middle case, tau = 0 on the segment */
    const char *sets[] = {"tiles.left.boundary={line: {point: [0, 0.5], direction: [1, 0]}}",
                          "tiles.right.boundary={line: {point: [0, -0.5], direction: [1, 0]}}", BUMP("1")};
    check_mesh(middle, sets, 2, -0.25, 0.25, -0.5, 64, "curved, straight, curved");
    /* the frame turning by 2 pi on the segment (tau up to 2 pi^2) while the planes stay */
    check_mesh(middle, sets, 3, -0.25, 0.25, -0.5, 64, "curved, straight (frame turning 2 pi), curved");
  }
  {
    /* ends that are no samples (s = -1.5 + 3i/64), found to within the bisection's width, while
     * the mesh's grid (s = -1.5 + 3i/48) has points on the true ends -1/2 and 1/2: they belong
     * to the segment, not to a curved part (where kappa = 0 would be an inflection) */
    const char *sets[] = {"crease.s=[-1.5, 1.5]", "crease.reference.kappa0=0.8*max(abs(s) - 0.5, 0)^2",
                          "crease.folded.kappa=1.6*max(abs(s) - 0.5, 0)^2", "crease.folded.tau=0.4*max(abs(s) - 0.5, 0)^2"};
    check_int(scene_energy(middle, sets, 4, 0, &e), CF_OK, "a middle segment whose ends are no samples closes");
    check_true(e.nstraight == 1 && fabs(e.straight[0][0] + 0.5) <= 1.2e-15 && fabs(e.straight[0][1] - 0.5) <= 1.2e-15,
               "its ends are found within the bisection's width 4e-16 (|s1| + |s2|)");
    check_mesh(middle, sets, 4, -0.5, 0.5, 2 * 0.25 - 1, 48, "ends between samples, grid points on them");
  }
  return check_summary();
}
