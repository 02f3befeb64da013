/* Paths of structures and vertices over their numeric keys (src/kpath.c, src/grid.c), against
 * closed forms.  The curved Miura vertex (problems/miura-vertex.yaml) stores E = C b: its sectors'
 * energies add to the whole cylinder's, 2 b (Em h^3/24) int kappa^2 ds over the directrix (computed
 * here by Simpson, independently of the engine), whatever the creases' directions.  So:
 *   - over the half-width b alone the path integral is C (b1^2 - b0^2)/2;
 *   - over (a crease's direction d, b) the least integral of C b |dq| joins two states of equal b
 *     by a catenary b = c cosh((d - x0)/c) (the metric b |dq| is the hanging chain's);
 *   - where the catenary would dip below the least valid b* (a crease reaches the sheet's edge),
 *     the least valid path is catenary arcs tangent to b = b*, joined along it.
 * The grid searches alone: fast marching around a disc against the tangent-arc length, the
 * minimax barrier at a saddle (to the stencil's O(h^2)). */
#include "check.h"
#include "curvefold.h"
#include "app/app.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.141592653589793;

static int load(const char *name, cf_problem *p)
{
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", CF_PROBLEMS_DIR, name);
  cf_diag d;
  cf_status st = cf_problem_load(path, NULL, 0, p, &d);
  if (st != CF_OK) printf("cannot load %s: %s\n", path, d.msg);
  return st == CF_OK;
}

/* C = 2 (Em h^3 / 24) int kappa^2 ds for the directrix (s, 0.3 (1 - cos s)), s in [-1, 1]:
 * Simpson on 2e5 steps (error ~1e-20 relative: the integrand is smooth) */
static double cylinder_C(double Em, double h)
{
  int n = 200000;
  double sum = 0;
  for (int i = 0; i <= n; i++) {
    double u = -1 + 2.0 * i / n, yp = 0.3 * sin(u), ypp = 0.3 * cos(u);
    double f = ypp * ypp / pow(1 + yp * yp, 3) * sqrt(1 + yp * yp);
    sum += (i == 0 || i == n ? 1 : i % 2 ? 4 : 2) * f;
  }
  return 2 * Em * h * h * h / 24 * sum * (2.0 / n) / 3;
}

/* the least b at which the vertex is valid (bisection on the engine's validity, to 1e-12) */
static double least_width(const cf_problem *p)
{
  cf_problem q;
  cf_problem_clone(p, &q);
  cf_param prm;
  cf_param_resolve(&q, "vertex.sheet.width", &prm, NULL);
  double lo = 1.0, hi = 1.2;
  for (int it = 0; it < 45; it++) {
    double mid = 0.5 * (lo + hi);
    cf_energy e;
    cf_param_set(&q, &prm, mid);
    if (cf_scene_energy(&q, &e, NULL, 0) == CF_OK) hi = mid;
    else lo = mid;
  }
  cf_problem_clear(&q);
  return hi;
}

/* the catenary through (+-D/2, b0) with its vertex between: c cosh(D/(2c)) = b0 (the shallow root) */
static double catenary_c(double b0, double D)
{
  double c = b0;
  for (int i = 0; i < 200; i++) c = b0 / cosh(D / (2 * c));
  return c;
}

/* int b ds along the catenary b = c cosh(x/c) from its vertex over a distance X in d */
static double catenary_int(double c, double X)
{
  double T = X / c;
  return c * c / 2 * (T + sinh(2 * T) / 2);
}

static void grid_searches(void)
{
  /* fast marching on E = 1 around a disc of radius R: the shortest way from (-a, 0) to (a, 0) is
   * two tangents and an arc, 2 sqrt(a^2 - R^2) + R (pi - 2 acos(R/a)) */
  enum { N = 401 };
  double *E = malloc(N * N * sizeof *E), R = 0.3, A = 0.8, h = 2.0 / (N - 1);
  int *ok = malloc(N * N * sizeof *ok);
  for (int j = 0; j < N; j++)
    for (int i = 0; i < N; i++) {
      double x = -1 + h * i, y = -1 + h * j;
      E[i + N * j] = 1;
      ok[i + N * j] = hypot(x, y) > R;
    }
  int s0 = (int)lround((1 - A) / h) + N * (N / 2), s1 = (int)lround((1 + A) / h) + N * (N / 2), *nodes = NULL, nn = 0;
  double v, want = 2 * sqrt(A * A - R * R) + R * (PI - 2 * acos(R / A));
  cf_grid g = {N, N, {h, h}, E, ok, 0, NULL, NULL};
  check_int(cf_grid_search(&g, s0, s1, &v, &nodes, &nn, NULL), CF_OK, "fast marching finds a way around a disc");
  /* first-order upwind: error O(h) with a constant of order 1 near the disc (measured 0.8%) */
  check_rel(v, want, 0.015, "fast marching around a disc: the tangent-and-arc length to 1.5% on 401 x 401");
  int through = 0;
  for (int k = 0; k < nn; k++) through |= !ok[nodes[k]];
  check_true(nn > 2 && nodes[0] == s0 && nodes[nn - 1] == s1 && !through, "the graph path runs from the start to the end through valid nodes");
  free(nodes);
  /* the barrier: E = (x^2 - 1)^2 + y^2 + 0.5 x^2 y^2 between the wells (-1, 0), (1, 0): the least
   * peak is the saddle's E(0, 0) = 1 (a node), exactly */
  for (int j = 0; j < N; j++)
    for (int i = 0; i < N; i++) {
      double x = -1.5 + 3.0 * i / (N - 1), y = -1.5 + 3.0 * j / (N - 1);
      E[i + N * j] = (x * x - 1) * (x * x - 1) + y * y + 0.5 * x * x * y * y;
      ok[i + N * j] = 1;
    }
  cf_grid gb = {N, N, {3.0 / (N - 1), 3.0 / (N - 1)}, E, ok, 1, NULL, NULL};
  s0 = (N - 1) / 6 + N * (N / 2), s1 = 5 * (N - 1) / 6 + N * (N / 2);
  check_int(cf_grid_search(&gb, s0, s1, &v, NULL, NULL, NULL), CF_OK, "the minimax search joins two wells");
  /* the 16-neighbour stencil's knight moves step over the node at x = 0 from x = -h, where E = 1 -
   * 2 h^2 + O(h^4): the barrier's grid error is O(h^2), h = 0.0075 (measured 5.6e-5) */
  check_rel(v, 1.0, 3 * (3.0 / (N - 1)) * (3.0 / (N - 1)), "the least barrier between two wells is the saddle's energy to 3 h^2");
  check_true(v <= 1.0, "the grid's barrier does not exceed the saddle's (it passes the saddle's row of nodes)");
  /* a wall across the grid: no path */
  for (int j = 0; j < N; j++) ok[N / 2 + N * j] = 0;
  check_int(cf_grid_search(&gb, s0, s1, &v, NULL, NULL, NULL), CF_ENOPATH, "a wall of invalid states leaves no path");
  free(E);
  free(ok);
}

/* every numeric key of a structure or vertex file: get returns what the file says, setting it moves
 * the energy (or makes the state invalid), and setting it back restores the energy bit for bit */
static void keys_of(const char *file, const char *const *keys, const double *want)
{
  cf_problem p;
  if (!load(file, &p)) return;
  cf_problem q;
  cf_problem_clone(&p, &q);
  cf_energy e0, e1, e2;
  cf_scene_energy(&q, &e0, NULL, 0);
  for (int k = 0; keys[k]; k++) {
    char what[300];
    cf_param prm;
    cf_diag d;
    cf_status st = cf_param_resolve(&q, keys[k], &prm, &d);
    snprintf(what, sizeof what, "%s: the key %s resolves", file, keys[k]);
    if (!check_int(st, CF_OK, what)) {
      printf("  %s\n", d.msg);
      continue;
    }
    double v;
    cf_param_get(&q, &prm, &v);
    snprintf(what, sizeof what, "%s: %s reads the file's value %g", file, keys[k], want[k]);
    check_true(v == want[k], what);
    cf_param_set(&q, &prm, v + 0.01 * (fabs(v) > 0 ? fabs(v) : 1));
    cf_status s1 = cf_scene_energy(&q, &e1, NULL, 0);
    cf_param_set(&q, &prm, v);
    cf_scene_energy(&q, &e2, NULL, 0);
    snprintf(what, sizeof what, "%s: moving %s moves the energy (or leaves no valid state), and moving it back restores it bit for bit",
             file, keys[k]);
    check_true((s1 != CF_OK || e1.total != e0.total) && e2.status == CF_OK && e2.total == e0.total, what);
  }
  cf_problem_clear(&q);
  cf_problem_clear(&p);
}

int main(void)
{
  grid_searches();
  {
    const char *tk[] = {"structure.cell.s.1", "structure.cell.tile1.length", "structure.cell.tile2.length",
                        "structure.cell.tile2.angle_start", "structure.cell.tile1.ruling.0", "structure.cell.tile2.reference.2",
                        "structure.cell.thickness.0", NULL};
    const double tv[] = {1.5, 0.5, 0.4, 0.8, 0, 0, 0.02};
    keys_of("translation.yaml", tk, tv);
    const char *ck[] = {"structure.cell.offsets.0", "structure.cell.offsets.1", "structure.cell.ruling.0", NULL};
    const double cv[] = {0.3, 0.3, 0.36235775447667357};
    keys_of("buckled-cylinder.yaml", ck, cv);
    const char *hk[] = {"parameters.amp", "structure.cell.cut.0", "structure.cell.s.1", NULL};
    const double hv[] = {0.15, 0.2, 1};
    keys_of("helical.yaml", hk, hv);
    const char *ok[] = {"structure.eta", "structure.cell.apex.1", "structure.cell.s.1", NULL};
    const double ov[] = {1.6, -0.5, 1};
    keys_of("conformal.yaml", ok, ov);
    /* a conformal cell spans one dilatation eta from its cut y0 to g(y0) along every ruling, so its
     * energy |log eta| int F ds does not depend on where the cut is: moving cut.at leaves it to
     * rounding (the log-form integrand is the same; the grid's rho_out/rho_in = eta exactly) */
    cf_problem cp;
    if (load("conformal.yaml", &cp)) {
      cf_param at;
      cf_param_resolve(&cp, "structure.cell.cut.at", &at, NULL);
      cf_energy a0, a1;
      cf_scene_energy(&cp, &a0, NULL, 0);
      cf_param_set(&cp, &at, 0.75);
      cf_scene_energy(&cp, &a1, NULL, 0);
      check_rel(a1.total, a0.total, 1e-12, "a conformal cell's energy does not depend on where its cut is (cut.at 0.7 -> 0.75)");
      cf_problem_clear(&cp);
    }
    const char *vk[] = {"vertex.sheet.width", "vertex.axis.1", "vertex.creases.0.direction", "vertex.sheet.at", NULL};
    const double vv[] = {1.2, -0.3, -0.6, 0};
    keys_of("miura-vertex.yaml", vk, vv);
  }
  cf_problem p;
  if (!load("miura-vertex.yaml", &p)) return 1;
  double C = cylinder_C(1.0, 0.01);
  cf_kpath_opts o;
  cf_kpath_opts_default(&o);
  o.objective = CF_PATH_INTEGRAL;
  cf_path r;
  cf_diag d;

  /* one key: b from 1.2 to 1.6, E = C b linear, so the trapezoid is exact: rounding only */
  {
    const char *keys[1] = {"vertex.sheet.width"};
    double from[1] = {1.2}, to[1] = {1.6};
    cf_status st = cf_kpath_run(&p, 1, keys, NULL, NULL, from, to, &o, &r, &d);
    if (!check_int(st, CF_OK, "a vertex's path over its half-width runs")) printf("  %s\n", d.msg);
    check_rel(r.value, C * (1.6 * 1.6 - 1.2 * 1.2) / 2, 1e-10, "the segment's integral is C (b1^2 - b0^2)/2 (E = C b: the cylinder's closed form)");
    check_rel(r.peak, C * 1.6, 1e-10, "its peak energy is the end's, C b1");
    check_true(r.verified && r.nsamples == 201 && r.reference_err < 1e-12 * r.value, "all 201 states valid; the Richardson estimate of a linear integrand vanishes");
    /* the one path type: a key path says its kind and keeps its options, and the state at u is
     * the problem with the key set (the ends exactly, u = 0.5 the mid value to rounding) */
    check_true(r.kind == CF_PATH_KEYS && r.kopts.objective == CF_PATH_INTEGRAL && r.kopts.recheck == o.recheck,
               "a key path is of kind CF_PATH_KEYS and keeps the options it was found with");
    double us[3] = {0, 0.5, 1}, want[3] = {1.2, 1.4, 1.6};
    for (int k = 0; k < 3; k++) {
      cf_problem q;
      double tq = -1, v = NAN;
      char what[160];
      snprintf(what, sizeof what, "cf_path_state_problem of a key path at u = %g sets the half-width to %g (1e-15)", us[k], want[k]);
      if (check_int(cf_path_state_problem(&p, &r, us[k], &q, &tq), CF_OK, "cf_path_state_problem takes a key path")) {
        cf_param_get(&q, &r.prm[0], &v);
        check_rel(v, want[k], 1e-15, what);
        check_true(tq == q.t, "the state's t is the copy's");
        cf_problem_clear(&q);
      }
    }
    cf_path_clear(&r);
    check_true(r.kind == CF_PATH_CREASE && r.pts == NULL && r.E == NULL && r.samples == NULL, "cf_path_clear frees a key path and leaves it empty");
    o.objective = CF_PATH_BARRIER;
    st = cf_kpath_run(&p, 1, keys, NULL, NULL, to, from, &o, &r, &d);
    check_rel(r.value, C * 1.6, 1e-10, "the barrier of the segment run backwards is the start's energy");
    cf_path_clear(&r);
    o.objective = CF_PATH_INTEGRAL;
    double low[1] = {1.0};
    st = cf_kpath_run(&p, 1, keys, NULL, NULL, from, low, &o, &r, &d);
    check_int(st, CF_ENOPATH, "a segment through invalid states (a crease leaving the sheet) has no path");
    check_true(strstr(d.msg, "vertex.sheet.width = ") && strstr(d.msg, "leaves the sheet"), "the message names the state and why it fails");
    cf_path_clear(&r);
  }

  /* two keys: (crease 2's direction, b) from (-0.45, 1.5) to (0.45, 1.5): the catenary */
  const char *keys[2] = {"vertex.creases.1.direction", "vertex.sheet.width"};
  {
    double from[2] = {-0.45, 1.5}, to[2] = {0.45, 1.5}, lo[2] = {-0.5, 1.2}, hi[2] = {0.5, 1.6};
    o.grid = 21;
    cf_status st = cf_kpath_run(&p, 2, keys, lo, hi, from, to, &o, &r, &d);
    if (!check_int(st, CF_OK, "a vertex's path over a crease direction and the half-width runs")) printf("  %s\n", d.msg);
    double c = catenary_c(1.5, 0.9), want = C * 2 * catenary_int(c, 0.45), straight = C * 1.5 * 0.9;
    /* the polished polyline of 24 images on an exact (linear) interpolant: its chord error is
     * O((L/25)^2 kappa) ~ 1e-4 of the length; measured 3e-5 */
    check_rel(r.value, want, 2e-4, "the least integral path is the catenary c cosh(d/c): its integral to 2e-4");
    check_true(r.value >= want * (1 - 1e-9), "no path beats the catenary (the engine's value is an upper bound)");
    check_true(r.value < straight * 0.99, "the path sags below the straight line, 1.6% lower");
    check_true(r.verified && strstr(r.method, "polished") != NULL, "the polished path passes the engine's re-check");
    /* fast marching's first-order error: the estimate from the grid of every other node bounds it */
    check_true(fabs(r.reference - want) <= 3 * r.reference_err, "the grid reference is within 3x its error estimate of the catenary");
    double bmin = 10;
    for (long k = 0; k < r.nsamples; k++) bmin = fmin(bmin, r.samples[k].q[1]);
    check_rel(bmin, c, 2e-3, "the path's lowest half-width is the catenary's vertex c");
    cf_path_clear(&r);
    /* the barrier between the same ends: no path stays below the ends' energy C b0, and the
     * minimax path never rises above it (the graph path, re-checked between the nodes) */
    o.objective = CF_PATH_BARRIER;
    st = cf_kpath_run(&p, 2, keys, lo, hi, from, to, &o, &r, &d);
    check_int(st, CF_OK, "the least-barrier path over two keys runs");
    check_rel(r.value, C * 1.5, 1e-10, "its barrier is the ends' energy C b0 (the re-checked peak)");
    check_rel(r.reference, C * 1.5, 1e-10, "and so is the grid's minimax");
    check_true(r.verified && strstr(r.method, "minimax") != NULL, "the minimax node path passes the re-check");
    cf_path_clear(&r);
    o.objective = CF_PATH_INTEGRAL;
  }

  /* the same ends at b = 1.2: the catenary would dip below b* (crease 1 reaches the edge), so the
   * path follows b* between two tangent arcs; the grid keeps it in cells with valid corners, so
   * its floor lies within two steps above b* */
  {
    double bs = least_width(&p);
    double from[2] = {-0.45, 1.2}, to[2] = {0.45, 1.2}, lo[2] = {-0.5, 1.0}, hi[2] = {0.5, 1.3};
    o.grid = 41;
    cf_status st = cf_kpath_run(&p, 2, keys, lo, hi, from, to, &o, &r, &d);
    if (!check_int(st, CF_OK, "a path along the edge of the valid states runs")) printf("  %s\n", d.msg);
    check_true(catenary_c(1.2, 0.9) < bs, "the free catenary would leave the valid states (the test's premise)");
    double step = r.h[1], best[2];
    for (int k = 0; k < 2; k++) {
      double f = bs + 2 * step * k, X = f * acosh(1.2 / f);
      best[k] = C * (2 * catenary_int(f, X) + f * (0.9 - 2 * X));
    }
    check_true(r.verified, "every re-checked state of the path is a valid vertex");
    check_true(r.value >= best[0] * (1 - 1e-9) && r.value <= best[1] * (1 + 1e-4),
               "its integral lies between the constrained optima with the floor at b* and at b* + 2 steps");
    double bmin = 10;
    for (long k = 0; k < r.nsamples; k++) bmin = fmin(bmin, r.samples[k].q[1]);
    check_true(bmin >= bs && bmin <= bs + 2 * step, "the path runs along the edge b* of the valid states, within two grid steps");
    check_true(r.value < C * 1.2 * 0.9, "and below the straight line");
    cf_path_clear(&r);
  }

  /* three keys (two crease directions and b; E = C b whatever the directions): the least integral
   * is the catenary in the vertical plane through the ends, over the directions' distance D */
  {
    const char *k3[3] = {"vertex.creases.0.direction", "vertex.creases.1.direction", "vertex.sheet.width"};
    double from[3] = {-0.6, -0.45, 1.5}, to[3] = {-0.7, 0.45, 1.5};
    double Dd = hypot(0.1, 0.9), c = catenary_c(1.5, Dd), want = C * 2 * catenary_int(c, Dd / 2);
    o.grid = 9;
    o.objective = CF_PATH_INTEGRAL;
    cf_status st = cf_kpath_run(&p, 3, k3, NULL, NULL, from, to, &o, &r, &d);
    if (!check_int(st, CF_OK, "a vertex's path over three keys runs (the string method)")) printf("  %s\n", d.msg);
    printf("three keys: integral %.12g, catenary %.12g (%.2g), %ld states, %.3g s\n", r.value, want, r.value / want - 1,
           r.energy_evals, r.seconds);
    /* a polyline of 8 segments along a curve of relative sag ~5%: its integral exceeds the curve's
     * by O((L/8)^2 kappa^2) ~ 3e-4 (measured 2.6e-4; 7e-5 with 16 segments) */
    check_rel(r.value, want, 5e-4, "the string's integral over three keys is the catenary's over their distance (5e-4, 8 segments)");
    check_true(r.value >= want * (1 - 1e-9), "and no lower: the engine's value of a polyline bounds the catenary from above");
    check_true(r.value < C * 1.5 * Dd * 0.99, "1.6% below the straight line");
    check_true(r.verified && strstr(r.method, "string") != NULL, "the string passes the engine's re-check");
    /* the catenary hangs in the vertical plane: the directions move along the straight line between the ends */
    double off = 0, bmin = 10;
    for (long k = 0; k < r.nsamples; k++) {
      double a = r.samples[k].q[0] + 0.6, b = r.samples[k].q[1] + 0.45;
      off = fmax(off, fabs(a * 0.9 - b * (-0.1)) / Dd);
      bmin = fmin(bmin, r.samples[k].q[2]);
    }
    check_abs(off, 0, 1e-3 * Dd, "the path's directions stay on the line between the ends (1e-3 of D)");
    check_rel(bmin, c, 5e-3, "its lowest half-width is the catenary's vertex c (5e-3)");
    cf_path_clear(&r);
    /* the barrier: the minimum-energy string only descends, so its peak is the ends' energy */
    o.objective = CF_PATH_BARRIER;
    st = cf_kpath_run(&p, 3, k3, NULL, NULL, from, to, &o, &r, &d);
    check_int(st, CF_OK, "the least-barrier path over three keys runs");
    check_rel(r.value, C * 1.5, 1e-10, "its barrier is the ends' energy C b0");
    check_true(r.verified && strstr(r.method, "minimum-energy") != NULL, "the minimum-energy string passes the re-check");
    cf_path_clear(&r);
    /* a bound keeps the string inside it: the catenary cut off at b >= 1.45 */
    double lo3[3] = {-1, -1, 1.45}, hi3[3] = {1, 1, 2};
    o.objective = CF_PATH_INTEGRAL;
    st = cf_kpath_run(&p, 3, k3, lo3, hi3, from, to, &o, &r, &d);
    check_int(st, CF_OK, "a bounded string runs");
    bmin = 10;
    for (long k = 0; k < r.nsamples; k++) bmin = fmin(bmin, r.samples[k].q[2]);
    check_true(bmin >= 1.45 - 1e-12 && r.value > want, "it keeps b >= 1.45 and costs more than the free catenary");
    cf_path_clear(&r);
    /* the straight line through invalid states (b = 1.0: a crease leaves the sheet) */
    double low3[3] = {-0.6, -0.45, 1.0}, hi4[3] = {-0.7, 0.45, 1.0};
    st = cf_kpath_run(&p, 3, k3, NULL, NULL, low3, hi4, &o, &r, &d);
    check_int(st, CF_ENOPATH, "a string whose straight start is invalid has no path");
    check_true(strstr(d.msg, "straight line") != NULL && strstr(d.msg, "leaves the sheet") != NULL, "the message names the state and why");
    cf_path_clear(&r);
    /* one thread and two give the same string, bit for bit (every state is computed alone from the
     * same inputs; the optimiser is serial) */
    {
      double v[2] = {0, 0}, p0[2][5 * 3];
      for (int th = 1; th <= 2; th++) {
        cf_kpath_opts ot = o;
        ot.grid = 5, ot.threads = th, ot.objective = CF_PATH_INTEGRAL;
        st = cf_kpath_run(&p, 3, k3, NULL, NULL, from, to, &ot, &r, &d);
        v[th - 1] = st == CF_OK ? r.value : -1;
        for (int i = 0; i < 15; i++) p0[th - 1][i] = st == CF_OK && r.npts == 5 ? r.pts[i] : -1;
        cf_path_clear(&r);
      }
      check_true(v[0] == v[1] && v[0] > 0 && memcmp(p0[0], p0[1], sizeof p0[0]) == 0,
                 "the string over three keys is the same for one and two threads, bit for bit");
    }
    const char *dup[3] = {"vertex.sheet.width", "vertex.creases.0.direction", "vertex.sheet.width"};
    check_int(cf_kpath_run(&p, 3, dup, NULL, NULL, from, to, &o, &r, &d), CF_EINVAL, "a key twice among three is refused");
    cf_path_clear(&r);
    const char *seven[7] = {"t", "t", "t", "t", "t", "t", "t"};
    double f7[7] = {0}, t7[7] = {1, 1, 1, 1, 1, 1, 1};
    check_int(cf_kpath_run(&p, 7, seven, NULL, NULL, f7, t7, &o, &r, &d), CF_EINVAL, "seven keys are refused");
    check_true(strstr(d.msg, "expected 1 to 6") != NULL, "with how many are allowed");
    cf_path_clear(&r);
    o.grid = 0;
  }

  /* bad requests */
  {
    double from[2] = {-0.45, 1.5}, to[2] = {0.45, 1.5}, lo[2] = {-0.5, 1.2}, hi[2] = {0.5, 1.6};
    const char *bad[2] = {"vertex.creases.1.direction", "vertex.order"};
    check_int(cf_kpath_run(&p, 2, bad, lo, hi, from, to, &o, &r, &d), CF_EINVAL, "a key that is not a number of the vertex is refused");
    check_true(strstr(d.msg, "vertex.order") != NULL, "the message names the key");
    cf_path_clear(&r);
    double out_of_box[2] = {-0.7, 1.5};
    check_int(cf_kpath_run(&p, 2, keys, lo, hi, out_of_box, to, &o, &r, &d), CF_EINVAL, "a start outside the box is refused");
    cf_path_clear(&r);
    double low[2] = {-0.45, 1.0}, lo2[2] = {-0.5, 0.9};
    check_int(cf_kpath_run(&p, 2, keys, lo2, hi, low, to, &o, &r, &d), CF_ENOPATH, "an invalid start state leaves no path");
    check_true(strstr(d.msg, "start state") != NULL && strstr(d.msg, "leaves the sheet") != NULL, "the message says the start is invalid and why");
    cf_path_clear(&r);
    const char *same[2] = {"vertex.sheet.width", "vertex.sheet.width"};
    check_int(cf_kpath_run(&p, 2, same, lo, hi, from, to, &o, &r, &d), CF_EINVAL, "the same key twice is refused");
    cf_path_clear(&r);
  }
  cf_problem_clear(&p);

  /* the same state gives the same bits whatever was built before: a helical cell's closing solve
   * starts from the file's cut normal, not from the last solution; a path's value does not depend
   * on the threads */
  cf_problem hp;
  if (load("helical.yaml", &hp)) {
    cf_param amp;
    cf_param_resolve(&hp, "parameters.amp", &amp, NULL);
    cf_problem q1, q2;
    cf_problem_clone(&hp, &q1);
    cf_problem_clone(&hp, &q2);
    cf_energy e1, e2;
    cf_param_set(&q1, &amp, 0.18);
    cf_scene_energy(&q1, &e1, NULL, 0);
    cf_param_set(&q2, &amp, 0.1);
    cf_scene_energy(&q2, &e2, NULL, 0);
    cf_param_set(&q2, &amp, 0.18);
    cf_scene_energy(&q2, &e2, NULL, 0);
    check_true(e1.status == CF_OK && e1.total == e2.total, "a helical state rebuilt after another gives a fresh build's bits");
    const char *k1[1] = {"parameters.amp"};
    double f1[1] = {0.15}, t1[1] = {0.18};
    cf_path r1, r2;
    o.grid = 21;
    o.threads = 1;
    cf_status s1 = cf_kpath_run(&hp, 1, k1, NULL, NULL, f1, t1, &o, &r1, &d);
    o.threads = 2;
    cf_status s2 = cf_kpath_run(&hp, 1, k1, NULL, NULL, f1, t1, &o, &r2, &d);
    check_true(s1 == CF_OK && s2 == CF_OK && r1.value == r2.value && r1.peak == r2.peak,
               "a path over a named parameter has the same bits on one and two threads");
    cf_path_clear(&r1);
    cf_path_clear(&r2);
    o.threads = 0;
    /* beyond amp ~ 0.19 tile 2 of a cell passes through its neighbour's (a crossing curve whose
     * triangle pairs double with the mesh: 19, 48, 102, 202 from 32 to 256 steps): no path */
    double t2[1] = {0.25};
    check_int(cf_kpath_run(&hp, 1, k1, NULL, NULL, f1, t2, &o, &r1, &d), CF_ENOPATH, "a path into states whose cells cross in space has none");
    check_true(strstr(d.msg, "cross each other") != NULL, "the message says the cells cross");
    cf_path_clear(&r1);
    cf_problem_clear(&q1);
    cf_problem_clear(&q2);
    cf_problem_clear(&hp);
  }

  cf_problem a;
  if (load("annulus.yaml", &a)) {
    const char *k1[1] = {"t"};
    double f1[1] = {0}, t1[1] = {1};
    check_int(cf_kpath_run(&a, 1, k1, NULL, NULL, f1, t1, &o, &r, &d), CF_EINVAL, "a single crease is refused (its path is path.c's)");
    cf_path_clear(&r);
    cf_problem_clear(&a);
  }
  return check_summary();
}
