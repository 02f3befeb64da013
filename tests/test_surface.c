/* An independent check of the built surface: sample the folded tiles y(s, u) (u = v/vtilde)
 * on a grid, differentiate numerically, and show
 *   (a) isometry: the metric of the folded surface equals that of the flat sheet;
 *   (b) the normals: the normal from the numerical tangents equals n_sigma of docs/THEORY.md;
 *   (c) energy: (Em h^3/24) int Lambda^2 dA, with Lambda^2 from the numerical second
 *       fundamental form, converges at second order to the log-form energy of the library;
 * on creases whose kappa and tau vary with s (gamma' != 0), both branches, and with negative
 * curvature.  Nothing here uses the library's formulas for |n'|^2, alpha or L. */
#include "check.h"
#include "curvefold.h"

#include <stdlib.h>
#include <string.h>

/* Central differences with step DELTA: truncation ~DELTA^2 |y'''| ~ 1e-8, rounding
 * ~eps/DELTA^2 ~ 2e-8 in second derivatives. */
#define DELTA 1e-4
/* (a), (b): the frame comes from CVODES at rtol 1e-12; the finite differences dominate. */
#define TOL_METRIC 1e-6
#define TOL_NORMAL 1e-6
/* (c): the midpoint rule's error is C h^2; the observed order must be 2 within 0.1. */
#define ORDER_TOL 0.1

static const char *base =
    "material: {modulus: 3.0, thickness: 0.7}\n"
    "crease:\n"
    "  s: [0, 1.5]\n"
    "  reference: {kappa0: \"0.6 + 0.2*s\", start: [0.3, -0.2], heading_deg: 20}\n"
    "  folded: {kappa: \"1.5 + 0.3*sin(2*s)\", tau: \"0.4*cos(s)\"}\n"
    "tiles:\n"
    "  left:  {boundary: {constant: {length: 0.3}}}\n"
    "  right: {boundary: {constant: {length: 0.25}}}\n"
    "branch: A\n";

typedef struct {
  cf_problem p;
  cf_plan *plan;
  cf_frame *frame;
} scene;

static int open_scene(scene *sc, const char *const *sets, size_t n)
{
  cf_diag d;
  if (cf_problem_parse(base, strlen(base), "surface", sets, n, &sc->p, &d) != CF_OK) {
    printf("parse failed: %s (%s)\n", d.msg, d.key);
    return -1;
  }
  if (cf_plan_alloc(&sc->p, &sc->plan) != CF_OK) return -1;
  if (cf_frame_alloc(&sc->p.crease, &sc->p.frame, &sc->frame) != CF_OK) return -1;
  return 0;
}

static void close_scene(scene *sc)
{
  cf_frame_free(sc->frame);
  cf_plan_free(sc->plan);
  cf_problem_clear(&sc->p);
}

static void sub3(const double *a, const double *b, double k, double *o)
{
  for (int i = 0; i < 3; i++) o[i] = (a[i] - b[i]) * k;
}
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Finite-difference energy of one tile on N x N cells; the largest metric and normal errors. */
static double fd_energy(scene *sc, cf_side side, int N, double *metric_err, double *normal_err)
{
  const cf_crease *c = &sc->p.crease;
  double ds = (c->s2 - c->s1) / N, du = 1.0 / N;
  size_t ns = 3 * (size_t)N;
  double *s = malloc(ns * sizeof *s);
  cf_frame_point *fr = malloc(ns * sizeof *fr);
  for (int i = 0; i < N; i++) {
    double sc0 = c->s1 + (i + 0.5) * ds;
    s[3 * i] = sc0 - DELTA;
    s[3 * i + 1] = sc0;
    s[3 * i + 2] = sc0 + DELTA;
  }
  cf_frame_solve(sc->frame, 0.0, ns, s, fr);
  double E = 0, h = sc->p.tile[side].thickness;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double uc = (j + 0.5) * du, X[3][3][3], Y[3][3][3], n0[3] = {0};
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
          cf_tile_point tp;
          cf_plan_tile_point(sc->plan, side, s[3 * i + a], 0.0, uc + (b - 1) * DELTA, &fr[3 * i + a], &tp);
          X[a][b][0] = tp.x[0];
          X[a][b][1] = tp.x[1];
          X[a][b][2] = 0;
          memcpy(Y[a][b], tp.y, sizeof tp.y);
          if (a == 1 && b == 1) memcpy(n0, tp.n, sizeof n0);
        }
      double xs[3], xu[3], ys[3], yu[3], yss[3], yuu[3], ysu[3];
      sub3(X[2][1], X[0][1], 0.5 / DELTA, xs);
      sub3(X[1][2], X[1][0], 0.5 / DELTA, xu);
      sub3(Y[2][1], Y[0][1], 0.5 / DELTA, ys);
      sub3(Y[1][2], Y[1][0], 0.5 / DELTA, yu);
      for (int q = 0; q < 3; q++) {
        yss[q] = (Y[2][1][q] - 2 * Y[1][1][q] + Y[0][1][q]) / (DELTA * DELTA);
        yuu[q] = (Y[1][2][q] - 2 * Y[1][1][q] + Y[1][0][q]) / (DELTA * DELTA);
        ysu[q] = (Y[2][2][q] - Y[2][0][q] - Y[0][2][q] + Y[0][0][q]) / (4 * DELTA * DELTA);
      }
      double Gx[2][2] = {{dot3(xs, xs), dot3(xs, xu)}, {dot3(xs, xu), dot3(xu, xu)}};
      double Gy[2][2] = {{dot3(ys, ys), dot3(ys, yu)}, {dot3(ys, yu), dot3(yu, yu)}};
      double gs = sqrt(Gx[0][0] * Gx[1][1]);
      for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
          double e = fabs(Gy[a][b] - Gx[a][b]) / gs;
          if (e > *metric_err) *metric_err = e;
        }
      double n[3] = {ys[1] * yu[2] - ys[2] * yu[1], ys[2] * yu[0] - ys[0] * yu[2], ys[0] * yu[1] - ys[1] * yu[0]};
      double nn = sqrt(dot3(n, n));
      /* orient like the image of +z: det(x_s, x_u) > 0 keeps the sign */
      double detx = xs[0] * xu[1] - xs[1] * xu[0];
      for (int q = 0; q < 3; q++) n[q] /= detx > 0 ? nn : -nn;
      double dn[3];
      sub3(n, n0, 1.0, dn);
      if (sqrt(dot3(dn, dn)) > *normal_err) *normal_err = sqrt(dot3(dn, dn));
      double II[2][2] = {{dot3(n, yss), dot3(n, ysu)}, {dot3(n, ysu), dot3(n, yuu)}};
      double det = Gx[0][0] * Gx[1][1] - Gx[0][1] * Gx[0][1];
      double Gi[2][2] = {{Gx[1][1] / det, -Gx[0][1] / det}, {-Gx[0][1] / det, Gx[0][0] / det}};
      double A[2][2];
      for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) A[a][b] = Gi[a][0] * II[0][b] + Gi[a][1] * II[1][b];
      double lam2 = A[0][0] * A[0][0] + A[0][1] * A[1][0] + A[1][0] * A[0][1] + A[1][1] * A[1][1];
      E += lam2 * fabs(detx) * ds * du;
    }
  free(s);
  free(fr);
  return sc->p.modulus * h * h * h / 24.0 * E;
}

static void check_scene(const char *name, const char *const *sets, size_t n)
{
  scene sc;
  memset(&sc, 0, sizeof sc);
  char what[200];
  if (open_scene(&sc, sets, n) != 0) {
    snprintf(what, sizeof what, "%s: the scene parses and plans", name);
    check_true(0, what);
    close_scene(&sc);
    return;
  }
  cf_energy e;
  cf_plan_energy(sc.plan, 0.0, &e);
  snprintf(what, sizeof what, "%s: the log-form energy is computed", name);
  check_int(e.status, CF_OK, what);
  for (int side = 0; side < 2; side++) {
    double want = e.tile[side].energy, err[3], Efd[3], merr = 0, nerr = 0;
    int Ns[3] = {16, 32, 64};
    for (int k = 0; k < 3; k++) {
      Efd[k] = fd_energy(&sc, (cf_side)side, Ns[k], &merr, &nerr);
      err[k] = fabs(Efd[k] - want) / want;
    }
    /* Richardson: removes the h^2 term, leaving h^3 and the finite-difference error */
    double rich = fabs((4 * Efd[2] - Efd[1]) / 3 - want) / want;
    double o1 = log2(err[0] / err[1]), o2 = log2(err[1] / err[2]);
    printf("%s %s tile: E = %.15g, FD rel err %.3g %.3g %.3g, order %.3f %.3f, richardson %.2g, metric %.2g normal %.2g\n",
           name, cf_side_name((cf_side)side), want, err[0], err[1], err[2], o1, o2, rich, merr, nerr);
    snprintf(what, sizeof what, "%s %s tile: the folded metric equals the flat one (isometry)", name,
             cf_side_name((cf_side)side));
    check_abs(merr, 0, TOL_METRIC, what);
    snprintf(what, sizeof what, "%s %s tile: the numerical normal equals n_sigma", name, cf_side_name((cf_side)side));
    check_abs(nerr, 0, TOL_NORMAL, what);
    snprintf(what, sizeof what, "%s %s tile: the FD energy converges at second order", name,
             cf_side_name((cf_side)side));
    check_abs(o2, 2.0, ORDER_TOL, what);
    snprintf(what, sizeof what, "%s %s tile: the FD energy on 64x64 cells is within 1e-3 relative", name,
             cf_side_name((cf_side)side));
    check_abs(err[2], 0, 1e-3, what);
    snprintf(what, sizeof what, "%s %s tile: the Richardson-extrapolated FD energy is within 5e-5", name,
             cf_side_name((cf_side)side));
    check_abs(rich, 0, 5e-5, what);
  }
  close_scene(&sc);
}

int main(void)
{
  const char *a[] = {"branch=A"};
  check_scene("varying kappa, tau, branch A", a, 1);
  const char *b[] = {"branch=B"};
  check_scene("varying kappa, tau, branch B", b, 1);
  const char *neg[] = {"crease.reference.kappa0=-(0.6 + 0.2*s)", "crease.folded.kappa=-(1.5 + 0.3*sin(2*s))"};
  check_scene("negative curvature, branch A", neg, 2);
  const char *negb[] = {"crease.reference.kappa0=-(0.6 + 0.2*s)", "crease.folded.kappa=-(1.5 + 0.3*sin(2*s))",
                        "branch=B"};
  check_scene("negative curvature, branch B", negb, 3);
  /* circle and line boundaries: vtilde varies with s */
  const char *circ[] = {"tiles.left.boundary={circle: {center: [0.2, 1.6], radius: 1.1}}",
                        "tiles.right.boundary={line: {point: [0, -0.6], direction: [1, 0.3]}}"};
  check_scene("circle and line boundaries", circ, 2);
  return check_summary();
}
