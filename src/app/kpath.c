/* Folding paths of group-orbit structures and Miura vertices over their numeric keys.
 *
 * A structure's cell is fixed by numbers (ruling lengths, offsets, the cut, eta, t in its
 * expressions; a vertex's crease directions, axis, width): its folding motions are curves in the
 * space of one or two of them.  The energy of a state costs a cell build and its checks (1-10 ms),
 * and the feasible set (cells that build and glue, copies that do not overlap) has no margins to
 * differentiate, so the search is on a grid of exact states rather than by a gradient optimiser
 * (path.c, where the engine's gradients exist): every node is a full engine state, the searches
 * are grid.c's, and the path found is re-checked by the engine between the nodes.
 *
 * Plan, then execute: the keys are resolved and the grid laid once; the states are computed in
 * parallel (one problem copy per thread, every state from the same inputs, so the result does not
 * depend on the threads); the search and the descent are serial and cheap. */
#define _POSIX_C_SOURCE 200809L
#include "app/app.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

void cf_kpath_opts_default(cf_kpath_opts *o)
{
  memset(o, 0, sizeof *o);
  o->objective = CF_PATH_BARRIER;
  o->grid = 0; /* 41 nodes per axis, 201 states on a segment */
  o->recheck = 4;
  for (int k = 0; k < CF_KPATH_MAX; k++) o->scale[k] = 1;
  o->iterations = 400;
}

static void dmsg(cf_diag *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void dmsg(cf_diag *d, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(d->msg, sizeof d->msg, fmt, ap); /* long key paths and reasons are cut at the message's end */
  va_end(ap);
}

/* the state x (D values) of q: its energies into e, the failure's reason into why */
static cf_status state(cf_problem *q, const cf_path *r, const double *x, cf_energy *e, char *why, size_t len)
{
  memset(e, 0, sizeof *e);
  cf_status st = CF_OK;
  /* twice: a pair such as s.0, s.1 may pass through s1 >= s2 while the first is set */
  for (int k = 0; k < r->D; k++)
    if (cf_param_check(&r->prm[k], x[k], NULL, 0) == CF_OK) cf_param_set(q, &r->prm[k], x[k]);
  for (int k = 0; k < r->D; k++) {
    char m[200];
    if (cf_param_check(&r->prm[k], x[k], m, sizeof m) != CF_OK) {
      if (why) snprintf(why, len, "%s", m);
      st = CF_EINVAL;
    } else if (cf_param_set(q, &r->prm[k], x[k]) != CF_OK && st == CF_OK) {
      if (why) snprintf(why, len, "%s = %.17g is not allowed with the other values (an interval s1 < s2, a vertex "
                        "inside the sheet, an axis not zero)", r->prm[k].path, x[k]);
      st = CF_EINVAL;
    }
  }
  if (st != CF_OK) {
    e->status = st;
    return st;
  }
  return cf_scene_energy(q, e, why, len);
}

/* n states X (n x D) into E3 (n x 3) and status, in parallel */
static cf_status states(const cf_problem *p, const cf_path *r, long n, const double *X, double *E3, int *status,
                        int threads)
{
  cf_status result = CF_OK;
#ifdef _OPENMP
  int nth = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel num_threads(nth)
#else
  (void)threads;
#endif
  {
    cf_problem q;
    cf_status st = cf_problem_clone(p, &q);
    if (st != CF_OK) {
#ifdef _OPENMP
#pragma omp critical
#endif
      result = st;
    }
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 4)
#endif
    for (long i = 0; i < n; i++) {
      if (st != CF_OK) continue;
      cf_energy e;
      status[i] = state(&q, r, X + (size_t)i * (size_t)r->D, &e, NULL, 0);
      E3[3 * i] = status[i] == CF_OK ? e.tile[0].energy : 0;
      E3[3 * i + 1] = status[i] == CF_OK ? e.tile[1].energy : 0;
      E3[3 * i + 2] = status[i] == CF_OK ? e.total : 0;
    }
    if (st == CF_OK) cf_problem_clear(&q);
  }
  return result;
}

/* why the state x fails (one serial evaluation for the message) */
static void why_not(const cf_problem *p, const cf_path *r, const double *x, char *why, size_t len)
{
  cf_problem q;
  why[0] = 0;
  if (cf_problem_clone(p, &q) != CF_OK) return;
  cf_energy e;
  cf_status st = state(&q, r, x, &e, why, len);
  if (st != CF_OK && !why[0]) snprintf(why, len, "%s", cf_strerror(st));
  cf_problem_clear(&q);
}

static void name_state(const cf_path *r, const double *x, char *out, size_t len)
{
  out[0] = 0;
  for (int k = 0; k < r->D; k++)
    snprintf(out + strlen(out), len - strlen(out), "%s%s = %.17g", k ? ", " : "", r->prm[k].path, x[k]);
}

static double metric(const cf_kpath_opts *o, const double *dq, int D)
{
  double s = 0;
  for (int k = 0; k < D; k++) s += (dq[k] / o->scale[k]) * (dq[k] / o->scale[k]);
  return sqrt(s);
}

/* the re-check: n states evenly spaced in metric length along the polyline r->pts into
 * r->samples; the path's value (trapezoid of E over the length, or the max), peak, verified */
static cf_status recheck(const cf_problem *p, const cf_kpath_opts *o, cf_path *r, long n)
{
  int D = r->D;
  double *cum = malloc((size_t)r->npts * sizeof *cum);
  double *X = malloc((size_t)n * (size_t)D * sizeof *X), *E3 = malloc((size_t)n * 3 * sizeof *E3);
  int *status = malloc((size_t)n * sizeof *status);
  free(r->samples);
  r->samples = calloc((size_t)n, sizeof *r->samples);
  cf_status st = CF_ENOMEM;
  if (!cum || !X || !E3 || !status || !r->samples) goto out;
  cum[0] = 0;
  for (int i = 1; i < r->npts; i++) {
    double dq[CF_KPATH_MAX] = {0};
    for (int k = 0; k < D; k++) dq[k] = r->pts[i * D + k] - r->pts[(i - 1) * D + k];
    cum[i] = cum[i - 1] + metric(o, dq, D);
  }
  double L = cum[r->npts - 1];
  r->length = L;
  int seg = 0;
  for (long j = 0; j < n; j++) {
    double s = L * (double)j / (double)(n - 1);
    while (seg < r->npts - 2 && cum[seg + 1] < s) seg++;
    double w = cum[seg + 1] > cum[seg] ? (s - cum[seg]) / (cum[seg + 1] - cum[seg]) : 0;
    w = fmin(fmax(w, 0), 1);
    for (int k = 0; k < D; k++) {
      double x = (1 - w) * r->pts[seg * D + k] + w * r->pts[(seg + 1) * D + k];
      if (j == 0) x = r->from[k];
      if (j == n - 1) x = r->to[k];
      X[j * D + k] = x;
      r->samples[j].q[k] = x;
    }
    r->samples[j].u = L > 0 ? s / L : (double)j / (double)(n - 1);
  }
  st = states(p, r, n, X, E3, status, o->threads);
  if (st != CF_OK) goto out;
  r->nsamples = n;
  r->energy_evals += n;
  r->verified = 1;
  r->fail_u = NAN;
  r->peak = 0;
  double integral = 0;
  for (long j = 0; j < n; j++) {
    cf_path_sample *sm = &r->samples[j];
    sm->status = status[j];
    for (int k = 0; k < 3; k++) sm->E[k] = E3[3 * j + k];
    if (status[j] != CF_OK && r->verified) {
      r->verified = 0;
      r->fail_u = sm->u;
      r->fail_status = status[j];
      why_not(p, r, sm->q, r->fail_why, sizeof r->fail_why);
    }
    r->peak = fmax(r->peak, sm->E[2]);
    if (j > 0) integral += 0.5 * (sm->E[2] + r->samples[j - 1].E[2]) * L * (sm->u - r->samples[j - 1].u);
  }
  r->value = o->objective == CF_PATH_BARRIER ? r->peak : integral;
out:
  free(cum);
  free(X);
  free(E3);
  free(status);
  return st;
}

/* the path from the end down the fast-marching arrival times T to the start, in grid index
 * coordinates (returned start first): bilinear gradient steps of a quarter cell (in the metric) where the cell's four
 * corners are reached, otherwise a move to the lowest neighbouring node; 0 when it stalls */
static int descend(const double *T, int nx, int ny, const double H[2], int s0, int s1, double **out, int *nout)
{
  int cap = 64 * (nx + ny), n = 0, maxit = 16 * nx * ny + 64;
  double *pts = malloc((size_t)cap * 2 * sizeof *pts);
  if (!pts) return 0;
  double p[2] = {s1 % nx, s1 / nx}, p0[2] = {s0 % nx, s0 / nx}, hmin = fmin(H[0], H[1]);
  pts[n * 2] = p[0], pts[n * 2 + 1] = p[1], n++;
  for (int it = 0; it < maxit; it++) {
    if (n + 2 >= cap) {
      cap *= 2;
      double *np = realloc(pts, (size_t)cap * 2 * sizeof *np);
      if (!np) break;
      pts = np;
    }
    if (hypot((p[0] - p0[0]) * H[0], (p[1] - p0[1]) * H[1]) <= hmin) {
      pts[n * 2] = p0[0], pts[n * 2 + 1] = p0[1], n++;
      for (int i = 0; i < n / 2; i++) /* start first */
        for (int k = 0; k < 2; k++) {
          double t = pts[2 * i + k];
          pts[2 * i + k] = pts[2 * (n - 1 - i) + k];
          pts[2 * (n - 1 - i) + k] = t;
        }
      *out = pts;
      *nout = n;
      return 1;
    }
    int ci = (int)floor(p[0]), cj = (int)floor(p[1]);
    ci = ci < 0 ? 0 : ci > nx - 2 ? nx - 2 : ci;
    cj = cj < 0 ? 0 : cj > ny - 2 ? ny - 2 : cj;
    double fx = p[0] - ci, fy = p[1] - cj;
    double t00 = T[ci + nx * cj], t10 = T[ci + 1 + nx * cj], t01 = T[ci + nx * (cj + 1)], t11 = T[ci + 1 + nx * (cj + 1)];
    int moved = 0;
    if (t00 < HUGE_VAL && t10 < HUGE_VAL && t01 < HUGE_VAL && t11 < HUGE_VAL) {
      double gx = (1 - fy) * (t10 - t00) + fy * (t11 - t01), gy = (1 - fx) * (t01 - t00) + fx * (t11 - t10);
      /* steepest descent in the metric z = H idx: dT/dz_k = g_k / H_k */
      double dz0 = -gx / H[0], dz1 = -gy / H[1], nr = hypot(dz0, dz1);
      if (nr > 0) {
        double q0 = p[0] + 0.25 * hmin * dz0 / nr / H[0], q1 = p[1] + 0.25 * hmin * dz1 / nr / H[1];
        if (q0 >= 0 && q0 <= nx - 1 && q1 >= 0 && q1 <= ny - 1) p[0] = q0, p[1] = q1, moved = 1;
      }
    }
    if (!moved) {
      int ni = (int)lround(p[0]), nj = (int)lround(p[1]), bi = -1, bj = -1;
      double best = T[ni + nx * nj];
      for (int dj = -1; dj <= 1; dj++)
        for (int di = -1; di <= 1; di++) {
          int vi = ni + di, vj = nj + dj;
          if ((di || dj) && vi >= 0 && vj >= 0 && vi < nx && vj < ny && T[vi + nx * vj] < best)
            best = T[vi + nx * vj], bi = vi, bj = vj;
        }
      if (bi < 0) break;
      p[0] = bi, p[1] = bj;
    }
    pts[n * 2] = p[0], pts[n * 2 + 1] = p[1], n++;
  }
  free(pts);
  return 0;
}

/* ---------------------------------------------------------------- polishing the integral's path */
/* The grid path (fast marching's descent) carries the march's first-order error: near the start
 * its characteristics bend towards the grid's axes.  It is polished by NLopt on a smooth
 * interpolant of the grid's exact energies (Catmull-Rom bicubic: C1, exact for quadratics, error
 * O(h^3)), a polyline of images in the metric's coordinates z = H idx whose integral of E |dz| is
 * summed by 3-point Gauss-Legendre on each segment, with exact gradients; every sample stays in
 * cells whose four corners are valid states (1 - bilinear(valid) <= 0).  The polished path is
 * then re-checked by the engine like any other and kept only if it is valid and lower. */
typedef struct {
  int nx, ny, K;
  double H[2], z0[2], z1[2];
  const double *F;   /* energies, the invalid nodes filled from their valid neighbours */
  const int *ok;
  double scale;      /* the objective's scale (1 / a typical energy x length) */
} polish_ctx;

static void cr_weights(double t, double w[4], double dw[4])
{
  double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2 * t2 - t), w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
  w[2] = 0.5 * (-3 * t3 + 4 * t2 + t), w[3] = 0.5 * (t3 - t2);
  dw[0] = 0.5 * (-3 * t2 + 4 * t - 1), dw[1] = 0.5 * (9 * t2 - 10 * t);
  dw[2] = 0.5 * (-9 * t2 + 8 * t + 1), dw[3] = 0.5 * (3 * t2 - 2 * t);
}

static int clampi(int i, int lo, int hi) { return i < lo ? lo : i > hi ? hi : i; }

/* E at metric point z, its gradient in z, and the cell's validity deficit 1 - bilinear(ok) and
 * its gradient */
static double surf(const polish_ctx *c, const double z[2], double g[2], double *def, double dg[2])
{
  double x = z[0] / c->H[0], y = z[1] / c->H[1];
  x = fmin(fmax(x, 0), c->nx - 1), y = fmin(fmax(y, 0), c->ny - 1);
  int i = clampi((int)floor(x), 0, c->nx - 2), j = clampi((int)floor(y), 0, c->ny - 2);
  double fx = x - i, fy = y - j, wx[4], dwx[4], wy[4], dwy[4];
  cr_weights(fx, wx, dwx);
  cr_weights(fy, wy, dwy);
  double v = 0, gx = 0, gy = 0;
  for (int b = 0; b < 4; b++) {
    int jj = clampi(j - 1 + b, 0, c->ny - 1);
    for (int a = 0; a < 4; a++) {
      int ii = clampi(i - 1 + a, 0, c->nx - 1);
      double F = c->F[ii + (long)c->nx * jj];
      v += wx[a] * wy[b] * F;
      gx += dwx[a] * wy[b] * F;
      gy += wx[a] * dwy[b] * F;
    }
  }
  g[0] = gx / c->H[0], g[1] = gy / c->H[1];
  const int *o = c->ok + i + (long)c->nx * j;
  double o00 = o[0], o10 = o[1], o01 = o[c->nx], o11 = o[c->nx + 1];
  *def = 1 - ((1 - fx) * (1 - fy) * o00 + fx * (1 - fy) * o10 + (1 - fx) * fy * o01 + fx * fy * o11);
  dg[0] = -((1 - fy) * (o10 - o00) + fy * (o11 - o01)) / c->H[0];
  dg[1] = -((1 - fx) * (o01 - o00) + fx * (o11 - o10)) / c->H[1];
  return v;
}

static const double GX[3] = {0.11270166537925831, 0.5, 0.88729833462074169};
static const double GW[3] = {0.27777777777777778, 0.44444444444444444, 0.27777777777777778};

static void polish_point(const polish_ctx *c, const double *x, int i, double p[2])
{
  if (i == 0) p[0] = c->z0[0], p[1] = c->z0[1];
  else if (i == c->K + 1) p[0] = c->z1[0], p[1] = c->z1[1];
  else p[0] = x[2 * (i - 1)], p[1] = x[2 * (i - 1) + 1];
}

static double polish_obj(unsigned n, const double *x, double *grad, void *data)
{
  const polish_ctx *c = data;
  if (grad) memset(grad, 0, n * sizeof *grad);
  double sum = 0;
  for (int i = 0; i <= c->K; i++) {
    double a[2], b[2];
    polish_point(c, x, i, a);
    polish_point(c, x, i + 1, b);
    double d[2] = {b[0] - a[0], b[1] - a[1]}, L = hypot(d[0], d[1]);
    for (int q = 0; q < 3; q++) {
      double z[2] = {a[0] + GX[q] * d[0], a[1] + GX[q] * d[1]}, g[2], def, dg[2];
      double E = surf(c, z, g, &def, dg);
      sum += GW[q] * E * L;
      if (!grad) continue;
      for (int k = 0; k < 2; k++) {
        double t = L > 0 ? d[k] / L : 0;
        if (i > 0) grad[2 * (i - 1) + k] += c->scale * GW[q] * (g[k] * (1 - GX[q]) * L - E * t);
        if (i < c->K) grad[2 * i + k] += c->scale * GW[q] * (g[k] * GX[q] * L + E * t);
      }
    }
  }
  return c->scale * sum;
}

static void polish_cons(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data)
{
  const polish_ctx *c = data;
  if (grad) memset(grad, 0, (size_t)m * n * sizeof *grad);
  unsigned r = 0;
  for (int i = 0; i <= c->K; i++) {
    double a[2], b[2];
    polish_point(c, x, i, a);
    polish_point(c, x, i + 1, b);
    for (int q = 0; q < 3; q++, r++) {
      double z[2] = {a[0] + GX[q] * (b[0] - a[0]), a[1] + GX[q] * (b[1] - a[1])}, g[2], def, dg[2];
      surf(c, z, g, &def, dg);
      res[r] = def;
      if (!grad) continue;
      for (int k = 0; k < 2; k++) {
        if (i > 0) grad[(size_t)r * n + 2 * (i - 1) + k] = dg[k] * (1 - GX[q]);
        if (i < c->K) grad[(size_t)r * n + 2 * i + k] = dg[k] * GX[q];
      }
    }
  }
}

/* polish r->pts (grid index coordinates: the descent) into *out (npts x 2 key values) */
static int polish(const cf_path *r, const int *ok, const double H[2], const double *ip, int nip, double **out, int *nout)
{
  int nx = r->nx, ny = r->ny, K = 24, n = 2 * K, st = 0;
  long nn = (long)nx * ny;
  double *F = malloc((size_t)nn * sizeof *F), *x = malloc((size_t)n * sizeof *x), *lb = malloc((size_t)n * sizeof *lb),
         *ub = malloc((size_t)n * sizeof *ub), *cum = malloc((size_t)nip * sizeof *cum);
  char *have = malloc((size_t)nn);
  if (!F || !x || !lb || !ub || !cum || !have) goto out;
  /* the invalid nodes take the mean of their valid (or filled) neighbours, layer by layer */
  double emax = 0;
  for (long k = 0; k < nn; k++) {
    have[k] = (char)ok[k];
    F[k] = ok[k] ? r->E[k] : 0;
    if (ok[k]) emax = fmax(emax, F[k]);
  }
  for (int pass = 0; pass < nx + ny; pass++) {
    int changed = 0;
    for (long k = 0; k < nn; k++) {
      if (have[k]) continue;
      int i = (int)(k % nx), j = (int)(k / nx), cnt = 0;
      double s = 0;
      for (int dj = -1; dj <= 1; dj++)
        for (int di = -1; di <= 1; di++) {
          int a = i + di, b = j + dj;
          if (a >= 0 && b >= 0 && a < nx && b < ny && have[a + (long)nx * b] == 1) s += F[a + (long)nx * b], cnt++;
        }
      if (cnt) F[k] = s / cnt, have[k] = 2, changed = 1;
    }
    for (long k = 0; k < nn; k++)
      if (have[k] == 2) have[k] = 1;
    if (!changed) break;
  }
  for (long k = 0; k < nn; k++)
    if (!have[k]) F[k] = emax;
  /* the start: the descent resampled at K + 2 points evenly in the metric */
  polish_ctx c = {nx, ny, K, {H[0], H[1]}, {0, 0}, {0, 0}, F, ok, 1};
  cum[0] = 0;
  for (int i = 1; i < nip; i++)
    cum[i] = cum[i - 1] + hypot((ip[2 * i] - ip[2 * i - 2]) * H[0], (ip[2 * i + 1] - ip[2 * i - 1]) * H[1]);
  double L = cum[nip - 1];
  if (!(L > 0)) goto out;
  c.z0[0] = ip[0] * H[0], c.z0[1] = ip[1] * H[1];
  c.z1[0] = ip[2 * (nip - 1)] * H[0], c.z1[1] = ip[2 * (nip - 1) + 1] * H[1];
  int seg = 0;
  for (int k = 1; k <= K; k++) {
    double sv = L * k / (K + 1.0);
    while (seg < nip - 2 && cum[seg + 1] < sv) seg++;
    double w = cum[seg + 1] > cum[seg] ? (sv - cum[seg]) / (cum[seg + 1] - cum[seg]) : 0;
    for (int d = 0; d < 2; d++) {
      x[2 * (k - 1) + d] = ((1 - w) * ip[2 * seg + d] + w * ip[2 * (seg + 1) + d]) * H[d];
      lb[2 * (k - 1) + d] = 0;
      ub[2 * (k - 1) + d] = ((d ? ny : nx) - 1) * H[d];
    }
  }
  c.scale = 1;
  double f0 = polish_obj((unsigned)n, x, NULL, &c);
  if (!(f0 > 0)) goto out;
  c.scale = 1 / f0;
  cf_nlopt_problem q = {.algorithm = "LD_SLSQP", .n = (unsigned)n, .m_ineq = (unsigned)(3 * (K + 1)), .lb = lb,
                        .ub = ub, .objective = polish_obj, .ineq = polish_cons, .data = &c, .ctol = 1e-9,
                        .xtol_rel = 1e-10, .ftol_rel = 1e-12, .maxeval = 3000};
  double fmin;
  cf_nlopt_report rep = {0};
  /* NLopt's codes are not trusted: the engine's re-check decides (maxeval and roundoff stops
   * keep the iterate, which is still a valid start-to-end polyline) */
  if (cf_nlopt_minimize(&q, x, &fmin, &rep) != CF_OK || !(rep.result > 0 || rep.result == -4)) goto out;
  double *pts = malloc((size_t)(K + 2) * 2 * sizeof *pts);
  if (!pts) goto out;
  for (int i = 0; i < K + 2; i++) {
    double p[2];
    polish_point(&c, x, i, p);
    pts[2 * i] = r->a[0] + r->h[0] * p[0] / H[0];
    pts[2 * i + 1] = r->a[1] + r->h[1] * p[1] / H[1];
  }
  *out = pts;
  *nout = K + 2;
  st = 1;
out:
  free(F);
  free(x);
  free(lb);
  free(ub);
  free(cum);
  free(have);
  return st;
}

/* lay the grid of one axis: the start and end nodes an even number of steps apart */
static cf_status lay_axis(cf_path *r, int k, double lo, double hi, int n, cf_diag *d)
{
  double h = (hi - lo) / (n - 1), span = r->to[k] - r->from[k];
  if (fabs(span) > 0) {
    double m = 2 * fmax(1.0, round(fabs(span) / (2 * h)));
    h = fabs(span) / m;
  }
  double a = r->from[k] - h * floor((r->from[k] - lo) / h + 1e-9);
  long count = (long)floor((hi - a) / h + 1e-9) + 1;
  if (count > 2L * n + 1) {
    dmsg(d, "%s: the start and the end are %.3g apart, %ld grid steps of the box [%.17g, %.17g]; "
             "expected them further apart, a smaller box or fewer nodes (--grid)", r->prm[k].path, fabs(span),
             count, lo, hi);
    return CF_EINVAL;
  }
  r->a[k] = a;
  r->h[k] = h;
  if (k == 0) r->nx = (int)count;
  else r->ny = (int)count;
  return CF_OK;
}

static cf_status fail_end(const cf_problem *p, cf_path *r, const double *x, const char *which, cf_diag *d)
{
  char nm[400], why[300];
  name_state(r, x, nm, sizeof nm);
  why_not(p, r, x, why, sizeof why);
  dmsg(d, "the %s state (%s) is not valid: %s", which, nm, why);
  return CF_ENOPATH;
}

/* one key: the segment's states, the value by the trapezoid rule with its Richardson estimate */
static cf_status run_segment(const cf_problem *p, const cf_kpath_opts *o, cf_path *r, cf_diag *d)
{
  long n = o->grid > 2 ? o->grid : 201;
  if (n % 2 == 0) n++;
  r->npts = 2;
  r->pts = malloc(2 * sizeof *r->pts);
  if (!r->pts) return CF_ENOMEM;
  r->pts[0] = r->from[0], r->pts[1] = r->to[0];
  cf_status st = recheck(p, o, r, n);
  if (st != CF_OK) return st;
  r->method = "the segment (one key: the only path)";
  if (!r->verified) {
    char nm[400] = "";
    for (long j = 0; j < n; j++)
      if (r->samples[j].status != CF_OK) {
        name_state(r, r->samples[j].q, nm, sizeof nm);
        break;
      }
    dmsg(d, "no feasible path: the state %s on the segment is not valid: %s", nm,
             r->fail_why);
    return CF_ENOPATH;
  }
  /* the trapezoid on every other state: T_n - T_{n/2} = 3 x the error of T_n (second order) */
  double coarse = 0, cmax = 0;
  for (long j = 2; j < n; j += 2) {
    const cf_path_sample *a = &r->samples[j - 2], *b = &r->samples[j];
    coarse += 0.5 * (a->E[2] + b->E[2]) * r->length * (b->u - a->u);
  }
  for (long j = 0; j < n; j += 2) cmax = fmax(cmax, r->samples[j].E[2]);
  if (o->objective == CF_PATH_BARRIER) {
    r->reference = r->value;
    r->reference_err = fabs(r->value - cmax);
  } else {
    r->reference = (4 * r->value - coarse) / 3;
    r->reference_err = fabs(r->value - coarse) / 3;
  }
  return CF_OK;
}

static cf_status run_grid(const cf_problem *p, const double lo[], const double hi[], const cf_kpath_opts *o, cf_path *r,
                          cf_diag *d)
{
  int n = o->grid > 2 ? o->grid : 41;
  cf_status st;
  for (int k = 0; k < 2; k++)
    if ((st = lay_axis(r, k, lo[k], hi[k], n, d)) != CF_OK) return st;
  int nx = r->nx, ny = r->ny;
  long nn = (long)nx * ny;
  int i0 = (int)lround((r->from[0] - r->a[0]) / r->h[0]), j0 = (int)lround((r->from[1] - r->a[1]) / r->h[1]);
  int i1 = (int)lround((r->to[0] - r->a[0]) / r->h[0]), j1 = (int)lround((r->to[1] - r->a[1]) / r->h[1]);
  int s0 = i0 + nx * j0, s1 = i1 + nx * j1;
  double *X = malloc((size_t)nn * 2 * sizeof *X), *E3 = malloc((size_t)nn * 3 * sizeof *E3), *T = NULL, *Ec = NULL;
  int *ok = NULL, *okc = NULL, *nodes = NULL, nnodes = 0;
  r->E = malloc((size_t)nn * sizeof *r->E);
  r->status = malloc((size_t)nn * sizeof *r->status);
  st = CF_ENOMEM;
  if (!X || !E3 || !r->E || !r->status) goto out;
  for (long k = 0; k < nn; k++) {
    X[2 * k] = r->a[0] + r->h[0] * (double)(k % nx);
    X[2 * k + 1] = r->a[1] + r->h[1] * (double)(k / nx);
  }
  /* the start and the end exactly (not a + h i, which may differ in the last bits) */
  X[2 * s0] = r->from[0], X[2 * s0 + 1] = r->from[1];
  X[2 * s1] = r->to[0], X[2 * s1 + 1] = r->to[1];
  if ((st = states(p, r, nn, X, E3, r->status, o->threads)) != CF_OK) goto out;
  r->energy_evals += nn;
  ok = malloc((size_t)nn * sizeof *ok);
  T = malloc((size_t)nn * sizeof *T);
  if (!ok || !T) {
    st = CF_ENOMEM;
    goto out;
  }
  for (long k = 0; k < nn; k++) {
    ok[k] = r->status[k] == CF_OK;
    r->E[k] = E3[3 * k + 2];
    r->feasible += ok[k];
  }
  if (!ok[s0]) {
    st = fail_end(p, r, r->from, "start", d);
    goto out;
  }
  if (!ok[s1]) {
    st = fail_end(p, r, r->to, "end", d);
    goto out;
  }
  double H[2] = {r->h[0] / o->scale[0], r->h[1] / o->scale[1]}, value;
  int barrier = o->objective == CF_PATH_BARRIER;
  cf_grid g = {nx, ny, {H[0], H[1]}, r->E, ok, barrier, NULL, NULL};
  st = cf_grid_search(&g, s0, s1, &value, &nodes, &nnodes, barrier ? NULL : T);
  if (st == CF_ENOPATH) {
    char a[400], b[400];
    name_state(r, r->from, a, sizeof a);
    name_state(r, r->to, b, sizeof b);
    dmsg(d, "no feasible path from (%s) to (%s) on the %d x %d grid: the %d valid states do not "
             "connect them; expected a larger box or another end", a, b, nx, ny, r->feasible);
    goto out;
  }
  if (st != CF_OK) goto out;
  r->graph = nodes;
  r->ngraph = nnodes;
  nodes = NULL;
  /* the grid of every other node, through the start and the end */
  int ox = i0 % 2, oy = j0 % 2, cx = (nx - ox + 1) / 2, cy = (ny - oy + 1) / 2;
  Ec = malloc((size_t)cx * cy * sizeof *Ec);
  okc = malloc((size_t)cx * cy * sizeof *okc);
  if (!Ec || !okc) {
    st = CF_ENOMEM;
    goto out;
  }
  for (int J = 0; J < cy; J++)
    for (int I = 0; I < cx; I++) {
      long f = (ox + 2 * I) + (long)nx * (oy + 2 * J);
      Ec[I + cx * J] = r->E[f];
      okc[I + cx * J] = ok[f];
    }
  double vc;
  cf_grid gc = {cx, cy, {2 * H[0], 2 * H[1]}, Ec, okc, barrier, NULL, NULL};
  int cs0 = (i0 - ox) / 2 + cx * ((j0 - oy) / 2), cs1 = (i1 - ox) / 2 + cx * ((j1 - oy) / 2);
  if (cf_grid_search(&gc, cs0, cs1, &vc, NULL, NULL, NULL) == CF_OK) {
    r->reference = barrier ? value : 2 * value - vc;
    r->reference_err = fabs(value - vc);
  } else {
    r->reference = value;
    r->reference_err = HUGE_VAL; /* the coarse grid does not connect them */
  }
  /* the path: the descent of the arrival times polished on the interpolant, the descent itself,
   * or the graph path (barrier; or when the others fail their re-check); each re-checked */
  double *ip = NULL, *pp = NULL;
  int nip = 0, npp = 0, descended = !barrier && descend(T, nx, ny, H, s0, s1, &ip, &nip);
  int polished = descended && polish(r, ok, H, ip, nip, &pp, &npp);
  cf_path best; /* the lowest verified path so far: its arrays moved out of r (best.pts != NULL) */
  memset(&best, 0, sizeof best);
  for (int attempt = 0; attempt < 3; attempt++) {
    if ((attempt == 0 && !polished) || (attempt == 1 && !descended)) continue;
    if (attempt == 2 && best.pts) break; /* the graph path only when nothing better passed */
    int np = attempt == 0 ? npp : attempt == 1 ? nip : r->ngraph;
    free(r->pts);
    r->pts = malloc((size_t)np * 2 * sizeof *r->pts);
    if (!r->pts) {
      st = CF_ENOMEM;
      break;
    }
    r->npts = np;
    for (int i = 0; i < np; i++) {
      if (attempt == 0) {
        r->pts[2 * i] = pp[2 * i], r->pts[2 * i + 1] = pp[2 * i + 1];
        continue;
      }
      double gi = attempt == 1 ? ip[2 * i] : (double)(r->graph[i] % nx);
      double gj = attempt == 1 ? ip[2 * i + 1] : (double)(r->graph[i] / nx);
      r->pts[2 * i] = r->a[0] + r->h[0] * gi;
      r->pts[2 * i + 1] = r->a[1] + r->h[1] * gj;
    }
    memcpy(r->pts, r->from, 2 * sizeof *r->pts);
    memcpy(r->pts + 2 * (np - 1), r->to, 2 * sizeof *r->pts);
    /* re-check: o->recheck states per grid step of the metric length */
    double L = 0, hmin = fmin(H[0], H[1]);
    for (int i = 1; i < np; i++) {
      double dq[2] = {r->pts[2 * i] - r->pts[2 * i - 2], r->pts[2 * i + 1] - r->pts[2 * i - 1]};
      L += metric(o, dq, 2);
    }
    long ns = (long)ceil(L / hmin * (o->recheck > 0 ? o->recheck : 4)) + 1;
    if (ns < 3) ns = 3;
    st = recheck(p, o, r, ns);
    if (st != CF_OK) break;
    r->method = attempt == 0   ? "fast marching, descent of the arrival times, polished on the interpolant of the grid (NLopt LD_SLSQP)"
                : attempt == 1 ? "fast marching, descent of the arrival times"
                : barrier      ? "minimax Dijkstra (16 neighbours)"
                               : "Dijkstra on 16 neighbours (the descent failed its re-check)";
    if (!r->verified) continue;
    if (!best.pts || r->value < best.value) {
      /* keep this path: move its arrays into best */
      free(best.pts);
      free(best.samples);
      best.pts = r->pts, best.npts = r->npts, best.samples = r->samples, best.nsamples = r->nsamples;
      best.value = r->value, best.peak = r->peak, best.length = r->length, best.method = r->method;
      r->pts = NULL, r->samples = NULL;
    }
  }
  if (best.pts) {
    free(r->pts);
    free(r->samples);
    r->pts = best.pts, r->npts = best.npts, r->samples = best.samples, r->nsamples = best.nsamples;
    r->value = best.value, r->peak = best.peak, r->length = best.length, r->method = best.method;
    r->verified = 1;
    r->fail_why[0] = 0;
  }
  free(pp);
  free(ip);
out:
  free(X);
  free(E3);
  free(T);
  free(ok);
  free(Ec);
  free(okc);
  free(nodes);
  return st;
}

/* ---------------------------------------------------------------- three keys or more: the string method */
/* M nodes q_0 .. q_(M-1) (the ends fixed) in the metric's coordinates u_k = q_k/scale_k.  The
 * integral J = sum_i (E_i + E_(i+1))/2 |u_(i+1) - u_i| (the trapezoid over the nodes) is minimised
 * by L-BFGS over the interior nodes: dJ/du_i = grad E_i (l_(i-1) + l_i)/2 + (E_(i-1) + E_i)/2 t_(i-1)
 * - (E_i + E_(i+1))/2 t_i (t the unit chords), grad E by central differences of the exact energies
 * (step 1e-5 of the metric's unit: truncation ~1e-10, rounding ~1e-11 of E); an invalid state makes
 * J infinite, so the line search backs off it.  Between rounds the nodes are re-spaced at equal
 * length (J is nearly invariant under sliding them along the path, a flat direction).  The barrier
 * (least peak) is the minimum-energy path: the nodes move against the part of grad E across the
 * path by at most a tenth of a segment, re-spaced every step, the step halved when a node would be
 * invalid.  The best valid nodes are kept and re-checked by the engine like every path. */
typedef struct {
  const cf_problem *p;
  const cf_kpath_opts *o;
  cf_path *r;
  int M, D;
  double *Q, *E3, *X;     /* nodes (M x D, key units), their energies (M x 3), scratch states */
  double *Eb, *Gb;        /* the objective's scratch: the nodes' energies (M) and gradients (M x D) */
  int *status;
  double best, *bestx;    /* the lowest J of valid nodes and its interior nodes (u) */
  double fs;              /* the optimiser sees J fs (fs = 1/J of the straight line: values and gradients of
                           * order 1, which L-BFGS's first step and tolerances assume) */
  int calls;
  cf_status err;
} string_ctx;

static double sc_of(const string_ctx *c, int k) { return c->o->scale[k]; }

/* the nodes' states and, with G, the energies' central differences: E (M), G (M x D, metric units) */
static cf_status string_eval(string_ctx *c, const double *Q, double *E, double *G, int *allok)
{
  int M = c->M, D = c->D;
  long n = M + (G ? 2L * D * (M - 2) : 0);
  const double h = 1e-5;
  for (int i = 0; i < M; i++) memcpy(&c->X[(size_t)i * D], &Q[(size_t)i * D], (size_t)D * sizeof *Q);
  long at = M;
  if (G)
    for (int i = 1; i < M - 1; i++)
      for (int k = 0; k < D; k++)
        for (int sg = -1; sg <= 1; sg += 2, at++) {
          memcpy(&c->X[(size_t)at * D], &Q[(size_t)i * D], (size_t)D * sizeof *Q);
          c->X[(size_t)at * D + k] += sg * h * sc_of(c, k);
        }
  cf_status st = states(c->p, c->r, n, c->X, c->E3, c->status, c->o->threads);
  c->r->energy_evals += n;
  if (st != CF_OK) return st;
  *allok = 1;
  for (int i = 0; i < M; i++) {
    E[i] = c->E3[3 * i + 2];
    if (c->status[i] != CF_OK) *allok = 0;
  }
  if (G) {
    at = M;
    for (int k = 0; k < D; k++) G[k] = G[(size_t)(M - 1) * D + k] = 0;
    for (int i = 1; i < M - 1; i++)
      for (int k = 0; k < D; k++, at += 2) {
        int okm = c->status[at] == CF_OK, okp = c->status[at + 1] == CF_OK;
        double em = c->E3[3 * at + 2], ep = c->E3[3 * (at + 1) + 2], g = 0;
        if (okm && okp) g = (ep - em) / (2 * h);
        else if (okp && c->status[i] == CF_OK) g = (ep - E[i]) / h;
        else if (okm && c->status[i] == CF_OK) g = (E[i] - em) / h;
        G[(size_t)i * D + k] = g;
      }
  }
  return CF_OK;
}

/* the interior nodes x (metric units) into Q (key units), the ends from r */
static void string_nodes(const string_ctx *c, const double *x, double *Q)
{
  int M = c->M, D = c->D;
  for (int k = 0; k < D; k++) Q[k] = c->r->from[k], Q[(size_t)(M - 1) * D + k] = c->r->to[k];
  for (int i = 1; i < M - 1; i++)
    for (int k = 0; k < D; k++) Q[(size_t)i * D + k] = x[(size_t)(i - 1) * D + k] * sc_of(c, k);
}

static double seglen(const string_ctx *c, const double *Q, int i, double t[])
{
  double l = 0;
  for (int k = 0; k < c->D; k++) {
    t[k] = (Q[(size_t)(i + 1) * c->D + k] - Q[(size_t)i * c->D + k]) / sc_of(c, k);
    l += t[k] * t[k];
  }
  l = sqrt(l);
  for (int k = 0; k < c->D; k++) t[k] = l > 0 ? t[k] / l : 0;
  return l;
}

static double string_J(unsigned n, const double *x, double *grad, void *data)
{
  string_ctx *c = data;
  int M = c->M, D = c->D, ok = 0;
  (void)n;
  double *E = c->Eb, *G = grad ? c->Gb : NULL;
  string_nodes(c, x, c->Q);
  cf_status st = string_eval(c, c->Q, E, G, &ok);
  c->calls++;
  double J = 0;
  if (st != CF_OK) c->err = st;
  if (st != CF_OK || !ok) J = HUGE_VAL;
  else {
    double tprev[CF_KPATH_MAX], t[CF_KPATH_MAX], lprev = 0;
    for (int i = 0; i < M - 1; i++) J += 0.5 * (E[i] + E[i + 1]) * seglen(c, c->Q, i, t);
    if (grad) {
      lprev = seglen(c, c->Q, 0, tprev);
      for (int i = 1; i < M - 1; i++) {
        double l = seglen(c, c->Q, i, t);
        for (int k = 0; k < D; k++)
          grad[(size_t)(i - 1) * D + k] = G[(size_t)i * D + k] * 0.5 * (lprev + l) + 0.5 * (E[i - 1] + E[i]) * tprev[k] -
                                          0.5 * (E[i] + E[i + 1]) * t[k];
        memcpy(tprev, t, sizeof t);
        lprev = l;
      }
    }
    if (J < c->best) {
      c->best = J;
      memcpy(c->bestx, x, (size_t)(M - 2) * D * sizeof *x);
    }
  }
  if (grad && !(J < HUGE_VAL))
    for (unsigned i = 0; i < n; i++) grad[i] = 0;
  else if (grad)
    for (unsigned i = 0; i < n; i++) grad[i] *= c->fs;
  return J < HUGE_VAL ? J * c->fs : J;
}

/* re-space the nodes Q (M x D) at equal metric length along their polyline */
static void respace(const string_ctx *c, double *Q)
{
  int M = c->M, D = c->D;
  double *cum = malloc((size_t)M * sizeof *cum), *R = malloc((size_t)M * D * sizeof *R), t[CF_KPATH_MAX];
  if (!cum || !R) {
    free(cum), free(R);
    return;
  }
  cum[0] = 0;
  for (int i = 0; i + 1 < M; i++) cum[i + 1] = cum[i] + seglen(c, Q, i, t);
  memcpy(R, Q, (size_t)M * D * sizeof *R);
  int seg = 0;
  for (int i = 1; i < M - 1; i++) {
    double s = cum[M - 1] * i / (M - 1);
    while (seg < M - 2 && cum[seg + 1] < s) seg++;
    double w = cum[seg + 1] > cum[seg] ? (s - cum[seg]) / (cum[seg + 1] - cum[seg]) : 0;
    for (int k = 0; k < D; k++) R[(size_t)i * D + k] = (1 - w) * Q[(size_t)seg * D + k] + w * Q[(size_t)(seg + 1) * D + k];
  }
  memcpy(Q, R, (size_t)M * D * sizeof *R);
  free(cum), free(R);
}

static cf_status run_string(const cf_problem *p, const double lo[], const double hi[], const cf_kpath_opts *o, cf_path *r,
                            cf_diag *d)
{
  int D = r->D, M = o->grid > 2 ? o->grid : 17, nx;
  if (M < 5) M = 5;
  nx = (M - 2) * D;
  string_ctx c = {p, o, r, M, D, NULL, NULL, NULL, NULL, NULL, NULL, HUGE_VAL, NULL, 1, 0, CF_OK};
  long nmax = M + 2L * D * (M - 2);
  c.Q = malloc((size_t)M * D * sizeof *c.Q);
  c.E3 = malloc((size_t)nmax * 3 * sizeof *c.E3);
  c.X = malloc((size_t)nmax * D * sizeof *c.X);
  c.status = malloc((size_t)nmax * sizeof *c.status);
  c.bestx = malloc((size_t)nx * sizeof *c.bestx);
  c.Eb = malloc((size_t)M * sizeof *c.Eb);
  c.Gb = malloc((size_t)M * D * sizeof *c.Gb);
  double *x = malloc((size_t)nx * sizeof *x), *lb = malloc((size_t)nx * sizeof *lb), *ub = malloc((size_t)nx * sizeof *ub);
  double *E = malloc((size_t)M * sizeof *E), *G = malloc((size_t)M * D * sizeof *G), *Qn = malloc((size_t)M * D * sizeof *Qn);
  cf_status st = CF_ENOMEM;
  if (!c.Q || !c.E3 || !c.X || !c.status || !c.bestx || !c.Eb || !c.Gb || !x || !lb || !ub || !E || !G || !Qn) goto out;
  /* the straight line, which must be valid */
  for (int i = 0; i < M; i++)
    for (int k = 0; k < D; k++) c.Q[(size_t)i * D + k] = r->from[k] + (r->to[k] - r->from[k]) * i / (M - 1);
  int ok = 0;
  if ((st = string_eval(&c, c.Q, E, NULL, &ok)) != CF_OK) goto out;
  if (!ok) {
    for (int i = 0; i < M; i++)
      if (c.status[i] != CF_OK) {
        char nm[600] = "", why[300];
        for (int k = 0; k < D; k++)
          snprintf(nm + strlen(nm), sizeof nm - strlen(nm), "%s%s = %.17g", k ? ", " : "", r->prm[k].path, c.Q[(size_t)i * D + k]);
        why_not(p, r, &c.Q[(size_t)i * D], why, sizeof why);
        dmsg(d, "the string method starts from the straight line between the ends, and its state %s is not valid: %s; "
                "expected ends joined by valid states", nm, why);
        st = CF_ENOPATH;
        goto out;
      }
  }
  for (int i = 1; i < M - 1; i++)
    for (int k = 0; k < D; k++) {
      x[(size_t)(i - 1) * D + k] = c.Q[(size_t)i * D + k] / o->scale[k];
      lb[(size_t)(i - 1) * D + k] = lo && isfinite(lo[k]) ? lo[k] / o->scale[k] : -HUGE_VAL;
      ub[(size_t)(i - 1) * D + k] = hi && isfinite(hi[k]) ? hi[k] / o->scale[k] : HUGE_VAL;
    }
  int budget = o->iterations > 0 ? o->iterations : 400;
  {
    double J0 = 0, t0[CF_KPATH_MAX];
    for (int i = 0; i < M - 1; i++) J0 += 0.5 * (E[i] + E[i + 1]) * seglen(&c, c.Q, i, t0);
    c.fs = J0 > 0 ? 1 / J0 : 1;
  }
  if (o->objective == CF_PATH_INTEGRAL) {
    memcpy(c.bestx, x, (size_t)nx * sizeof *x);
    for (int round = 0; round < 4 && c.calls < budget; round++) {
      double before = c.best, fmin = 0;
      cf_nlopt_problem q = {.algorithm = "LD_LBFGS", .n = (unsigned)nx, .lb = lb, .ub = ub, .objective = string_J,
                            .data = &c, .xtol_rel = 1e-9, .ftol_rel = 1e-10, .maxeval = budget - c.calls};
      cf_nlopt_report rep = {0};
      memcpy(x, c.bestx, (size_t)nx * sizeof *x);
      if (cf_nlopt_minimize(&q, x, &fmin, &rep) != CF_OK && c.err == CF_OK) break;
      if (c.err != CF_OK) {
        st = c.err;
        goto out;
      }
      /* re-space the best nodes; keep them if they stay valid and no dearer than 1e-9 */
      string_nodes(&c, c.bestx, Qn);
      respace(&c, Qn);
      if (string_eval(&c, Qn, E, NULL, &ok) == CF_OK && ok) {
        double J = 0, t[CF_KPATH_MAX];
        for (int i = 0; i < M - 1; i++) J += 0.5 * (E[i] + E[i + 1]) * seglen(&c, Qn, i, t);
        if (J <= c.best * (1 + 1e-9)) {
          c.best = J;
          for (int i = 1; i < M - 1; i++)
            for (int k = 0; k < D; k++) c.bestx[(size_t)(i - 1) * D + k] = Qn[(size_t)i * D + k] / o->scale[k];
        }
      }
      if (round > 0 && !(c.best < before * (1 - 1e-9))) break;
    }
    string_nodes(&c, c.bestx, c.Q);
    r->method = "string method: L-BFGS on the nodes, gradients by central differences of exact energies";
  } else {
    /* the minimum-energy path */
    double rho = 0.1, t[CF_KPATH_MAX];
    for (int it = 0; it < budget / 4 && rho > 1e-3; it++) {
      if ((st = string_eval(&c, c.Q, E, G, &ok)) != CF_OK) goto out;
      double L = 0, gmax = 0, emax = 0;
      for (int i = 0; i < M - 1; i++) L += seglen(&c, c.Q, i, t);
      for (int i = 0; i < M; i++) emax = fmax(emax, E[i]);
      for (int i = 1; i < M - 1; i++) {
        double tau[CF_KPATH_MAX], nt = 0, gt = 0;
        for (int k = 0; k < D; k++) {
          tau[k] = (c.Q[(size_t)(i + 1) * D + k] - c.Q[(size_t)(i - 1) * D + k]) / o->scale[k];
          nt += tau[k] * tau[k];
        }
        nt = sqrt(nt);
        for (int k = 0; k < D; k++) tau[k] /= nt, gt += G[(size_t)i * D + k] * tau[k];
        double g2 = 0;
        for (int k = 0; k < D; k++) {
          G[(size_t)i * D + k] -= gt * tau[k];
          g2 += G[(size_t)i * D + k] * G[(size_t)i * D + k];
        }
        gmax = fmax(gmax, sqrt(g2));
      }
      if (!(gmax * L / (M - 1) > 1e-9 * fmax(emax, 1e-300))) break;
      int moved = 0;
      while (rho > 1e-3 && !moved) {
        double a = rho * (L / (M - 1)) / gmax;
        memcpy(Qn, c.Q, (size_t)M * D * sizeof *Qn);
        for (int i = 1; i < M - 1; i++)
          for (int k = 0; k < D; k++) {
            double v = Qn[(size_t)i * D + k] / o->scale[k] - a * G[(size_t)i * D + k];
            v = fmin(fmax(v, lb[(size_t)(i - 1) * D + k]), ub[(size_t)(i - 1) * D + k]);
            Qn[(size_t)i * D + k] = v * o->scale[k];
          }
        respace(&c, Qn);
        /* (E is recomputed with the gradients at the top of the next step) */
        if ((st = string_eval(&c, Qn, E, NULL, &ok)) != CF_OK) goto out;
        if (ok) memcpy(c.Q, Qn, (size_t)M * D * sizeof *Qn), moved = 1;
        else rho *= 0.5;
      }
    }
    r->method = "string method: the minimum-energy path, gradients by central differences of exact energies";
  }
  r->npts = M;
  free(r->pts);
  r->pts = malloc((size_t)M * D * sizeof *r->pts);
  if (!r->pts) {
    st = CF_ENOMEM;
    goto out;
  }
  memcpy(r->pts, c.Q, (size_t)M * D * sizeof *c.Q);
  /* the nodes' own value (trapezoid, or their peak) as the reference */
  if ((st = string_eval(&c, c.Q, E, NULL, &ok)) != CF_OK) goto out;
  double J = 0, pk = 0, t[CF_KPATH_MAX];
  for (int i = 0; i < M - 1; i++) J += 0.5 * (E[i] + E[i + 1]) * seglen(&c, c.Q, i, t);
  for (int i = 0; i < M; i++) pk = fmax(pk, E[i]);
  st = recheck(p, o, r, (long)(M - 1) * (o->recheck > 0 ? o->recheck : 4) + 1);
  if (st != CF_OK) goto out;
  r->reference = o->objective == CF_PATH_BARRIER ? pk : J;
  r->reference_err = fabs(r->value - r->reference);
out:
  free(c.Q), free(c.E3), free(c.X), free(c.status), free(c.bestx), free(c.Eb), free(c.Gb);
  free(x), free(lb), free(ub), free(E), free(G), free(Qn);
  return st;
}

cf_status cf_kpath_run(const cf_problem *p, int D, const char *const keys[], const double lo[], const double hi[],
                       const double from[], const double to[], const cf_kpath_opts *o_in, cf_path *r, cf_diag *d)
{
  cf_kpath_opts od;
  cf_kpath_opts_default(&od);
  const cf_kpath_opts *o = o_in ? o_in : &od;
  cf_diag dd;
  if (!d) d = &dd;
  memset(d, 0, sizeof *d);
  memset(r, 0, sizeof *r);
  r->kind = CF_PATH_KEYS;
  r->kopts = *o;
  double t0 = cf_now_s();
  if (!p->structure && !p->vertex) {
    dmsg(d, "a path over keys is for structures and vertices (a single crease's path optimises "
             "its kappa and tau: path without --key)");
    return CF_EINVAL;
  }
  if (D < 1 || D > CF_KPATH_MAX) {
    dmsg(d, "%d keys; expected 1 to %d", D, CF_KPATH_MAX);
    return CF_EINVAL;
  }
  r->D = D;
  for (int k = 0; k < D; k++) {
    cf_status st = cf_param_resolve(p, keys[k], &r->prm[k], d);
    if (st != CF_OK) return st;
    if (!(o->scale[k] > 0) || !isfinite(o->scale[k])) {
      dmsg(d, "the metric's scale of %s is %g; expected a number > 0", keys[k], o->scale[k]);
      return CF_EINVAL;
    }
    r->from[k] = from[k];
    r->to[k] = to[k];
    if (!isfinite(from[k]) || !isfinite(to[k])) {
      dmsg(d, "%s: the start or the end is not a number", keys[k]);
      return CF_EINVAL;
    }
    if (D >= 3 && lo && hi && !(lo[k] <= fmin(from[k], to[k]) && fmax(from[k], to[k]) <= hi[k])) {
      dmsg(d, "%s: the start %.17g and the end %.17g must lie in the box [%.17g, %.17g]", keys[k], from[k], to[k], lo[k],
           hi[k]);
      return CF_EINVAL;
    }
    if (D == 2 && !(lo[k] < hi[k] && lo[k] <= fmin(from[k], to[k]) && fmax(from[k], to[k]) <= hi[k])) {
      dmsg(d, "%s: the start %.17g and the end %.17g must lie in the box [%.17g, %.17g] (lo < hi)",
               keys[k], from[k], to[k], lo[k], hi[k]);
      return CF_EINVAL;
    }
  }
  for (int a = 0; a < D; a++)
    for (int b = a + 1; b < D; b++)
      if (strcmp(r->prm[a].path, r->prm[b].path) == 0) {
        dmsg(d, "the key %s is given twice; expected different keys", keys[a]);
        return CF_EINVAL;
      }
  if (D == 1 && from[0] == to[0]) {
    dmsg(d, "%s: the start and the end are the same state", keys[0]);
    return CF_EINVAL;
  }
  int same = D >= 2;
  for (int k = 0; k < D; k++) same &= from[k] == to[k];
  if (same) {
    dmsg(d, "the start and the end are the same state");
    return CF_EINVAL;
  }
  cf_status st = D == 1 ? run_segment(p, o, r, d) : D == 2 ? run_grid(p, lo, hi, o, r, d) : run_string(p, lo, hi, o, r, d);
  r->seconds = cf_now_s() - t0;
  return st;
}
