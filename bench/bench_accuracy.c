/* Accuracy against speed for every method, on three scenes, and the folded frame: writes
 * DIR/energy-<scene>.csv and DIR/frames.csv (method, parameter, seconds per evaluation,
 * relative error) and the charts DIR/energy-<scene>.png, DIR/frames.png through gnuplot.
 * Scenes: the annulus (closed form, docs/THEORY.md 4), a smooth crease given by expressions in s
 * (reference: Gauss-Legendre n = 32 at rtol 1e-15, converged to rounding), and a boundary with
 * two switch points (reference: Simpson's rule with 2 x 10^4 intervals per piece, split at the
 * analytic switch points).  The mesh baseline computes the energy the way a mesh user would:
 * the folded surface sampled on an N x N structured mesh, its second fundamental form by
 * finite differences of the vertex positions.  Run: make accuracy (never a timed test). */
#define _POSIX_C_SOURCE 200809L
#include "curvefold.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *annulus =
    "crease: {s: [0, 1.5707963267948966], reference: {kappa0: 1, start: [1, 0], heading_deg: 90},\n"
    "         folded: {kappa: 2, tau: 0.3}}\n"
    "tiles: {left: {boundary: {circle: {center: [0, 0], radius: 0.5}}},\n"
    "        right: {boundary: {circle: {center: [0, 0], radius: 1.5}}}}\n";
static const char *wavy =
    "crease: {s: [0, 1.5], reference: {kappa0: \"0.6 + 0.2*s\", start: [0, 0], heading_deg: 0},\n"
    "         folded: {kappa: \"1.5 + 0.3*sin(2*s)\", tau: \"0.4*cos(s)\"}}\n"
    "tiles: {left: {boundary: {constant: {length: 0.3}}}, right: {boundary: {constant: {length: 0.25}}}}\n";
static const char *kink =
    "crease: {s: [0, 1.5707963267948966], reference: {kappa0: 1, start: [1, 0], heading_deg: 90},\n"
    "         folded: {kappa: 2, tau: 0}}\n"
    "tiles: {left: {boundary: {circle: {center: [0, 0], radius: 0.5}}},\n"
    "        right: {boundary: [{circle: {center: [0, 0], radius: 1.5}}, {line: {point: [0.8, 0.8], direction: [1, -1]}}]}}\n";

static double kink_f(double s) { return log(fmin(1.5, 1.6 / (cos(s) + sin(s)))); }
static double simpson(double a, double b, int n)
{
  double h = (b - a) / n, sum = kink_f(a) + kink_f(b);
  for (int i = 1; i < n; i++) sum += (i % 2 ? 4 : 2) * kink_f(a + i * h);
  return sum * h / 3;
}

/* time per energy evaluation and its value, repeating for at least `secs` */
static double timed(cf_problem *p, double secs, double *value)
{
  cf_plan *plan;
  if (cf_plan_alloc(p, &plan) != CF_OK) return NAN;
  cf_energy e;
  long n = 0;
  double t0 = now(), el;
  do {
    for (int i = 0; i < 10; i++) cf_plan_energy(plan, 0, &e);
    n += 10;
    el = now() - t0;
  } while (el < secs);
  *value = e.status == CF_OK ? e.total : (double)NAN;
  cf_plan_free(plan);
  return el / (double)n;
}

static int load(const char *text, const char *const *sets, size_t n, cf_problem *p)
{
  cf_diag d;
  if (cf_problem_parse(text, strlen(text), "accuracy", sets, n, p, &d) != CF_OK) {
    fprintf(stderr, "%s\n", d.msg);
    return -1;
  }
  return 0;
}

/* the mesh baseline: E = (Em h^3/24) sum Lambda^2 dA on an N x N mesh of each tile */
static double mesh_energy(const cf_problem *pp, int N, double *seconds)
{
  cf_problem p;
  cf_problem_clone(pp, &p);
  double t0 = now(), E = 0;
  cf_plan *plan;
  cf_plan_alloc(&p, &plan);
  cf_frame *fr;
  cf_frame_alloc(&p.crease, &p.frame, &fr);
  const cf_crease *c = &p.crease;
  int n1 = N + 1;
  double *s = malloc((size_t)n1 * sizeof *s), *X = malloc((size_t)n1 * n1 * 2 * sizeof *X),
         *Y = malloc((size_t)n1 * n1 * 3 * sizeof *Y);
  cf_frame_point *fp = malloc((size_t)n1 * sizeof *fp);
  for (int i = 0; i <= N; i++) s[i] = c->s1 + (c->s2 - c->s1) * i / N;
  cf_frame_solve(fr, 0, (size_t)n1, s, fp);
  for (int side = 0; side < 2; side++) {
    for (int i = 0; i <= N; i++)
      for (int j = 0; j <= N; j++) {
        cf_tile_point tp;
        cf_plan_tile_point(plan, (cf_side)side, s[i], 0, (double)j / N, &fp[i], &tp);
        memcpy(&X[2 * (i * n1 + j)], tp.x, 2 * sizeof(double));
        memcpy(&Y[3 * (i * n1 + j)], tp.y, 3 * sizeof(double));
      }
    double sum = 0, ds = (c->s2 - c->s1) / N, du = 1.0 / N;
    for (int i = 0; i <= N; i++)
      for (int j = 0; j <= N; j++) {
        /* one-sided at the mesh boundary, central inside: second order everywhere */
        int i0 = i == 0 ? 0 : (i == N ? N - 2 : i - 1), j0 = j == 0 ? 0 : (j == N ? N - 2 : j - 1);
        double ys[3], yu[3], yss[3], yuu[3], ysu[3], xs[2], xu[2];
#define Yv(a, b, k) Y[3 * ((a) * n1 + (b)) + (k)]
#define Xv(a, b, k) X[2 * ((a) * n1 + (b)) + (k)]
        double wi = (double)(i - i0) - 1, wj = (double)(j - j0) - 1; /* -1, 0, 1: where in the stencil */
        for (int k = 0; k < 3; k++) {
          double a0 = Yv(i0, j, k), a1 = Yv(i0 + 1, j, k), a2 = Yv(i0 + 2, j, k);
          ys[k] = ((a2 - a0) / 2 + wi * (a2 - 2 * a1 + a0)) / ds;
          yss[k] = (a2 - 2 * a1 + a0) / (ds * ds);
          double b0 = Yv(i, j0, k), b1 = Yv(i, j0 + 1, k), b2 = Yv(i, j0 + 2, k);
          yu[k] = ((b2 - b0) / 2 + wj * (b2 - 2 * b1 + b0)) / du;
          yuu[k] = (b2 - 2 * b1 + b0) / (du * du);
          ysu[k] = (Yv(i0 + 2, j0 + 2, k) - Yv(i0 + 2, j0, k) - Yv(i0, j0 + 2, k) + Yv(i0, j0, k)) / (4 * ds * du);
        }
        for (int k = 0; k < 2; k++) {
          double a0 = Xv(i0, j, k), a1 = Xv(i0 + 1, j, k), a2 = Xv(i0 + 2, j, k);
          xs[k] = ((a2 - a0) / 2 + wi * (a2 - 2 * a1 + a0)) / ds;
          double b0 = Xv(i, j0, k), b1 = Xv(i, j0 + 1, k), b2 = Xv(i, j0 + 2, k);
          xu[k] = ((b2 - b0) / 2 + wj * (b2 - 2 * b1 + b0)) / du;
        }
        double nn[3] = {ys[1] * yu[2] - ys[2] * yu[1], ys[2] * yu[0] - ys[0] * yu[2], ys[0] * yu[1] - ys[1] * yu[0]};
        double L = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
        for (int k = 0; k < 3; k++) nn[k] /= L;
        double G[2][2] = {{xs[0] * xs[0] + xs[1] * xs[1], xs[0] * xu[0] + xs[1] * xu[1]}, {0, xu[0] * xu[0] + xu[1] * xu[1]}};
        G[1][0] = G[0][1];
        double II[2][2] = {{nn[0] * yss[0] + nn[1] * yss[1] + nn[2] * yss[2], nn[0] * ysu[0] + nn[1] * ysu[1] + nn[2] * ysu[2]},
                           {0, nn[0] * yuu[0] + nn[1] * yuu[1] + nn[2] * yuu[2]}};
        II[1][0] = II[0][1];
        double det = G[0][0] * G[1][1] - G[0][1] * G[1][0];
        double Gi[2][2] = {{G[1][1] / det, -G[0][1] / det}, {-G[1][0] / det, G[0][0] / det}}, A[2][2];
        for (int a = 0; a < 2; a++)
          for (int b = 0; b < 2; b++) A[a][b] = Gi[a][0] * II[0][b] + Gi[a][1] * II[1][b];
        double lam2 = A[0][0] * A[0][0] + 2 * A[0][1] * A[1][0] + A[1][1] * A[1][1];
        double w = (i == 0 || i == N ? 0.5 : 1) * (j == 0 || j == N ? 0.5 : 1); /* trapezoid */
        sum += w * lam2 * fabs(xs[0] * xu[1] - xs[1] * xu[0]) * ds * du;
#undef Yv
#undef Xv
      }
    double h = p.tile[side].thickness;
    E += p.modulus * h * h * h / 24 * sum;
  }
  *seconds = now() - t0;
  free(s);
  free(X);
  free(Y);
  free(fp);
  cf_frame_free(fr);
  cf_plan_free(plan);
  cf_problem_clear(&p);
  return E;
}

static void scene(FILE *f, const char *name, const char *text, double ref, int force_panels, double secs)
{
  cf_problem p;
  double v, t;
  /* the default: what the tool chooses */
  load(text, NULL, 0, &p);
  t = timed(&p, secs, &v);
  fprintf(f, "%s,auto,0,%.6g,%.6g\n", name, t, fabs(v - ref) / ref);
  cf_problem_clear(&p);
  /* Gauss-Legendre, one panel per piece, n nodes (no adaptivity) */
  const char *fp[2] = {"crease.folded.kappa=2 + 0*s", "crease.folded.tau=0.3 + 0*s"};
  for (int n = 2; n <= 24; n += 2) {
    char nodes[64];
    snprintf(nodes, sizeof nodes, "quadrature={nodes: %d, rtol: 1}", n);
    const char *sets[3] = {nodes, fp[0], fp[1]};
    load(text, force_panels ? sets : sets, force_panels ? 3 : 1, &p);
    t = timed(&p, secs / 4, &v);
    fprintf(f, "%s,gauss-fixed,%d,%.6g,%.6g\n", name, n, t, fabs(v - ref) / ref);
    cf_problem_clear(&p);
  }
  /* adaptive Gauss-Legendre panels at several tolerances */
  for (int e = 4; e <= 14; e += 2) {
    char tol[64];
    snprintf(tol, sizeof tol, "quadrature.rtol=1e-%d", e);
    const char *sets[3] = {tol, fp[0], fp[1]};
    load(text, sets, force_panels ? 3 : 1, &p);
    t = timed(&p, secs / 4, &v);
    fprintf(f, "%s,gauss-adaptive,1e-%d,%.6g,%.6g\n", name, e, t, fabs(v - ref) / ref);
    cf_problem_clear(&p);
    snprintf(tol, sizeof tol, "quadrature={method: adaptive, rtol: 1e-%d}", e);
    load(text, sets, force_panels ? 3 : 1, &p);
    t = timed(&p, secs / 4, &v);
    fprintf(f, "%s,gsl-qag,1e-%d,%.6g,%.6g\n", name, e, t, fabs(v - ref) / ref);
    cf_problem_clear(&p);
    snprintf(tol, sizeof tol, "quadrature={method: cvodes, rtol: 1e-%d}", e);
    load(text, sets, force_panels ? 3 : 1, &p);
    t = timed(&p, secs / 8, &v);
    fprintf(f, "%s,cvodes-quad,1e-%d,%.6g,%.6g\n", name, e, t, fabs(v - ref) / ref);
    cf_problem_clear(&p);
  }
  /* the mesh baseline, refined until its error is below 1e-6, then the headline: the time the
   * mesh needs for 1e-6 (log-log interpolation between the bracketing meshes) over the default */
  load(text, NULL, 0, &p);
  double pt = 0, pe = 0, tm = NAN;
  for (int N = 8; N <= 2048; N *= 2) {
    double sec, E = mesh_energy(&p, N, &sec), er = fabs(E - ref) / ref;
    fprintf(f, "%s,mesh,%d,%.6g,%.6g\n", name, N, sec, er);
    if (er <= 1e-6 && pe > 1e-6) {
      double w = (log(1e-6) - log(pe)) / (log(er) - log(pe));
      tm = exp(log(pt) + w * (log(sec) - log(pt)));
      break;
    }
    pt = sec, pe = er;
    if (sec > 20) break;
  }
  cf_problem_clear(&p);
  load(text, NULL, 0, &p);
  double va, ta = timed(&p, secs, &va);
  cf_problem_clear(&p);
  printf("%-8s default %.3g s at %.2g; mesh baseline at 1e-6: %.3g s; ratio %.3g\n", name, ta, fabs(va - ref) / ref,
         tm, tm / ta);
  fflush(f);
}

static void frames(FILE *f, const char *name, const char *kappa, const char *tau, double secs)
{
  cf_crease c;
  memset(&c, 0, sizeof c);
  c.s1 = 0, c.s2 = 10;
  cf_field_expr(kappa, "st", &c.kappa, NULL, 0);
  cf_field_expr(tau, "st", &c.tau, NULL, 0);
  c.kappa0 = cf_field_const(0.5);
  c.frame_T[0] = 1, c.frame_p[1] = 1;
  double s[2] = {0, 10};
  cf_frame_point ref[2], got[2];
  cf_frame_opts o;
  cf_frame_opts_default(&o);
  int helix = strchr(kappa, 's') == NULL && strchr(tau, 's') == NULL;
  cf_frame *fr;
  if (helix) {
    cf_field_free(c.kappa), cf_field_free(c.tau);
    c.kappa = cf_field_const(atof(kappa)), c.tau = cf_field_const(atof(tau));
    o.method = CF_FRAME_HELIX;
  } else {
    o.method = CF_FRAME_MAGNUS;
    o.magnus_h = 1e-4; /* 4th order: error ~1e-15 at this step */
  }
  cf_frame_alloc(&c, &o, &fr);
  double t0 = now();
  long n = 0;
  do {
    cf_frame_solve(fr, 0, 2, s, ref);
    n++;
  } while (now() - t0 < (helix ? secs / 4 : 0));
  if (helix) fprintf(f, "%s,helix,0,%.6g,%.6g\n", name, (now() - t0) / n, 0.0);
  cf_frame_free(fr);
  for (int m = 0; m < 2; m++)
    for (int k = 0; k < 9; k++) {
      o.method = m ? CF_FRAME_MAGNUS : CF_FRAME_CVODES;
      o.rtol = pow(10.0, -4 - k);
      o.atol = o.rtol * 1e-2;
      o.magnus_h = 10.0 / (8 << k);
      cf_frame_alloc(&c, &o, &fr);
      n = 0;
      t0 = now();
      do {
        cf_frame_solve(fr, 0, 2, s, got);
        n++;
      } while (now() - t0 < secs / 8);
      double e = 0;
      for (int q = 0; q < 3; q++) {
        e = fmax(e, fabs(got[1].y[q] - ref[1].y[q]));
        e = fmax(e, fabs(got[1].T[q] - ref[1].T[q]));
      }
      if (m) fprintf(f, "%s,magnus,%d,%.6g,%.6g\n", name, 8 << k, (now() - t0) / n, e);
      else fprintf(f, "%s,cvodes,1e-%d,%.6g,%.6g\n", name, 4 + k, (now() - t0) / n, e);
      cf_frame_free(fr);
    }
  cf_crease_clear(&c);
}

static void chart(const char *dir, const char *csv, const char *png, const char *title, const char *methods)
{
  char cmd[4096];
  int n = snprintf(cmd, sizeof cmd,
                   "set terminal pngcairo size 1000,700 font ',11'\nset output '%s/%s'\nset datafile separator ','\n"
                   "set logscale xy\nset format y '1e%%T'\nset format x '1e%%T'\nset grid\nset key outside right\n"
                   "set title \"%s\" noenhanced\nset xlabel 'seconds per evaluation'\nset ylabel 'relative error'\n"
                   "set yrange [1e-17:1]\nplot ",
                   dir, png, title);
  char m[512];
  snprintf(m, sizeof m, "%s", methods);
  int first = 1;
  for (char *tok = strtok(m, " "); tok; tok = strtok(NULL, " ")) {
    n += snprintf(cmd + n, sizeof cmd - (size_t)n,
                  "%s'%s/%s' using ($4):(strcol(2) eq '%s' ? ($5 > 1e-17 ? $5 : 1e-17) : NaN) with linespoints lw 2 pt 7 title '%s'",
                  first ? "" : ", ", dir, csv, tok, tok);
    first = 0;
  }
  snprintf(cmd + n, sizeof cmd - (size_t)n, "\nset output\n");
  FILE *g = popen("gnuplot", "w");
  if (!g) return;
  fputs(cmd, g);
  pclose(g);
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const char *dir = argc > 1 ? argv[1] : "out/accuracy";
  double secs = argc > 2 ? atof(argv[2]) : 0.2;
  char path[512];
  snprintf(path, sizeof path, "mkdir -p '%s'", dir);
  if (system(path) != 0) return 1;
  double k = 2, tau = 0.3, K = k * k + tau * tau - 1;
  double ref_annulus = 3.14159265358979323846 / 48 * K / 2 * log((2.25 * K - tau * tau) / (0.25 * K - tau * tau));
  cf_problem p;
  const char *tight[] = {"quadrature={nodes: 32, rtol: 1e-15}"};
  load(wavy, tight, 1, &p);
  double ref_wavy;
  timed(&p, 0, &ref_wavy);
  cf_problem_clear(&p);
  double s1 = asin(1.6 / (1.5 * sqrt(2.0))) - 0.78539816339744831, s2 = 1.5707963267948966 - s1;
  double I = simpson(0, s1, 20000) + simpson(s1, s2, 20000) + simpson(s2, 1.5707963267948966, 20000);
  double ref_kink = 3.0 / 24 * I + 1.5707963267948966 / 24 * 3 / 2 * log(3 / 0.75);
  const char *names[3] = {"annulus", "smooth", "kink"}, *texts[3] = {annulus, wavy, kink};
  double refs[3] = {ref_annulus, ref_wavy, ref_kink};
  for (int i = 0; i < 3; i++) {
    snprintf(path, sizeof path, "%s/energy-%s.csv", dir, names[i]);
    FILE *f = fopen(path, "w");
    if (!f) return 1;
    fprintf(f, "scene,method,parameter,seconds,rel_error\n");
    scene(f, names[i], texts[i], refs[i], i == 0, secs);
    fclose(f);
    char csv[64], png[64], title[160];
    snprintf(csv, sizeof csv, "energy-%s.csv", names[i]);
    snprintf(png, sizeof png, "energy-%s.png", names[i]);
    snprintf(title, sizeof title, "energy of the %s scene: error against time per evaluation", names[i]);
    chart(dir, csv, png, title, "auto gauss-fixed gauss-adaptive gsl-qag cvodes-quad mesh");
  }
  snprintf(path, sizeof path, "%s/frames.csv", dir);
  FILE *f = fopen(path, "w");
  if (!f) return 1;
  fprintf(f, "scene,method,parameter,seconds,rel_error\n");
  frames(f, "helix", "1.7", "-0.6", secs);
  frames(f, "varying", "1.2 + 0.5*sin(3*s)", "0.4*cos(2*s) - 0.1", secs);
  fclose(f);
  chart(dir, "frames.csv", "frames.png", "frame at s = 10: error (position, tangent) against time per solve",
        "cvodes magnus helix");
  printf("wrote %s/energy-{annulus,smooth,kink}.{csv,png} and %s/frames.{csv,png}\n", dir, dir);
  return 0;
}
