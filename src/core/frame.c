/* The folded crease's Frenet frame and position (T§1): the closed-form helix for constant
 * kappa and tau, SUNDIALS CVODES (Adams + fixed-point: the 12-state system is non-stiff), and
 * a fixed-step 4th-order Magnus (Lie-group) stepper that keeps the frame orthonormal to
 * rounding.  The only file that touches SUNDIALS. */
#include "core/core.h"

#include <cvodes/cvodes.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

struct cf_frame {
  const cf_crease *c;
  cf_frame_opts o;
  cf_frame_method method;
  long steps;
  double t;
  SUNContext ctx;
  void *cv;
  N_Vector y;
  SUNNonlinearSolver nls;
};

void cf_frame_opts_default(cf_frame_opts *o)
{
  o->method = CF_FRAME_AUTO;
  o->rtol = 1e-12;
  o->atol = 1e-14;
  o->max_steps = 100000;
  o->magnus_h = 1e-3;
}

const char *cf_frame_method_name(cf_frame_method m)
{
  switch (m) {
  case CF_FRAME_AUTO: return "auto";
  case CF_FRAME_HELIX: return "helix";
  case CF_FRAME_CVODES: return "cvodes";
  case CF_FRAME_MAGNUS: return "magnus";
  }
  return "unknown";
}

/* ---------------------------------------------------------------- rotations */
/* Skew matrix of w (W x = w x x) and exp(W) by Rodrigues, with series for small angles. */
static void rodrigues(const double w[3], double R[3][3])
{
  double th2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2], th = sqrt(th2);
  double A, B;
  if (th < 1e-4) {
    A = 1 - th2 / 6 + th2 * th2 / 120;
    B = 0.5 - th2 / 24 + th2 * th2 / 720;
  } else {
    A = sin(th) / th;
    B = (1 - cos(th)) / th2;
  }
  double W[3][3] = {{0, -w[2], w[1]}, {w[2], 0, -w[0]}, {-w[1], w[0], 0}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double W2 = 0;
      for (int k = 0; k < 3; k++) W2 += W[i][k] * W[k][j];
      R[i][j] = (i == j) + A * W[i][j] + B * W2;
    }
}

/* F' = K F with F = rows (T, p, b), K = [[0,k,0],[-k,0,tau],[0,-tau,0]] = skew(w),
 * w = (-tau, 0, -kappa). */
static void kw(double kappa, double tau, double w[3])
{
  w[0] = -tau;
  w[1] = 0;
  w[2] = -kappa;
}

static void apply(double R[3][3], double F[3][3])
{
  double G[3][3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) G[i][j] = R[i][0] * F[0][j] + R[i][1] * F[1][j] + R[i][2] * F[2][j];
  memcpy(F, G, sizeof G);
}

static void initial(const cf_crease *c, double F[3][3], double y[3])
{
  for (int i = 0; i < 3; i++) {
    F[0][i] = c->frame_T[i];
    F[1][i] = c->frame_p[i];
    y[i] = c->y_start[i];
  }
  F[2][0] = F[0][1] * F[1][2] - F[0][2] * F[1][1];
  F[2][1] = F[0][2] * F[1][0] - F[0][0] * F[1][2];
  F[2][2] = F[0][0] * F[1][1] - F[0][1] * F[1][0];
}

static void put(double F[3][3], const double y[3], cf_frame_point *o)
{
  for (int i = 0; i < 3; i++) {
    o->y[i] = y[i];
    o->T[i] = F[0][i];
    o->p[i] = F[1][i];
    o->b[i] = F[2][i];
  }
}

/* ---------------------------------------------------------------- helix */
static cf_status helix_solve(cf_frame *f, size_t n, const double *s, cf_frame_point *out)
{
  double F0[3][3], y0[3], k[3], tau[3];
  initial(f->c, F0, y0);
  cf_field_eval(f->c->kappa, f->c->s1, f->t, 0, k);
  cf_field_eval(f->c->tau, f->c->s1, f->t, 0, tau);
  if (!isfinite(k[0]) || !isfinite(tau[0])) return CF_ENONFINITE;
  double w[3];
  kw(k[0], tau[0], w);
  double om2 = k[0] * k[0] + tau[0] * tau[0];
  for (size_t i = 0; i < n; i++) {
    double sg = s[i] - f->c->s1, ws[3] = {w[0] * sg, w[1] * sg, w[2] * sg};
    double R[3][3], F[3][3];
    rodrigues(ws, R);
    memcpy(F, F0, sizeof F);
    apply(R, F);
    /* y = y0 + e0^T M F0, M = int_0^sg exp(uK) du = sg I + P W + Q W^2 (closed form) */
    double x2 = om2 * sg * sg, P, Q;
    if (x2 < 1e-6) {
      P = sg * sg * (0.5 - x2 / 24 + x2 * x2 / 720);
      Q = sg * sg * sg * (1.0 / 6 - x2 / 120 + x2 * x2 / 5040);
    } else {
      double om = sqrt(om2), x = om * sg;
      P = (1 - cos(x)) / om2;
      Q = (sg - sin(x) / om) / om2;
    }
    double W[3][3] = {{0, -w[2], w[1]}, {w[2], 0, -w[0]}, {-w[1], w[0], 0}};
    double m[3]; /* row 0 of M */
    for (int j = 0; j < 3; j++) {
      double W2 = 0;
      for (int l = 0; l < 3; l++) W2 += W[0][l] * W[l][j];
      m[j] = sg * (j == 0) + P * W[0][j] + Q * W2;
    }
    double y[3];
    for (int j = 0; j < 3; j++) y[j] = y0[j] + m[0] * F0[0][j] + m[1] * F0[1][j] + m[2] * F0[2][j];
    put(F, y, &out[i]);
  }
  f->steps = 0;
  return CF_OK;
}

/* ---------------------------------------------------------------- Magnus */
static cf_status kt(const cf_frame *f, double s, double w[3])
{
  double k[3], tau[3];
  cf_field_eval(f->c->kappa, s, f->t, 0, k);
  cf_field_eval(f->c->tau, s, f->t, 0, tau);
  if (!isfinite(k[0]) || !isfinite(tau[0])) return CF_ENONFINITE;
  kw(k[0], tau[0], w);
  return CF_OK;
}

/* One 4th-order Magnus step of length h from s: Omega = h/2 (A1 + A2) - sqrt(3)/12 h^2 [A1, A2],
 * the commutator of skew matrices being the cross product of their axes. */
static cf_status magnus_step(const cf_frame *f, double s, double h, double F[3][3])
{
  const double r3 = 1.7320508075688772;
  double a1[3], a2[3];
  cf_status st = kt(f, s + (0.5 - r3 / 6) * h, a1);
  if (st == CF_OK) st = kt(f, s + (0.5 + r3 / 6) * h, a2);
  if (st != CF_OK) return st;
  double cr[3] = {a1[1] * a2[2] - a1[2] * a2[1], a1[2] * a2[0] - a1[0] * a2[2],
                  a1[0] * a2[1] - a1[1] * a2[0]};
  double om[3], R[3][3];
  for (int i = 0; i < 3; i++) om[i] = 0.5 * h * (a1[i] + a2[i]) - r3 / 12 * h * h * cr[i];
  rodrigues(om, R);
  apply(R, F);
  return CF_OK;
}

static cf_status magnus_solve(cf_frame *f, size_t n, const double *s, cf_frame_point *out)
{
  double F[3][3], y[3], cur = f->c->s1;
  initial(f->c, F, y);
  long steps = 0;
  for (size_t i = 0; i < n; i++) {
    /* steps of at most magnus_h that land on every output; the position by Simpson's rule
     * over two Magnus half steps (4th order, like the frame) */
    while (cur < s[i]) {
      double h = fmin(f->o.magnus_h, s[i] - cur);
      if (s[i] - (cur + h) < 1e-3 * h) h = s[i] - cur;
      double T0[3] = {F[0][0], F[0][1], F[0][2]};
      cf_status st = magnus_step(f, cur, 0.5 * h, F);
      if (st != CF_OK) return st;
      double T1[3] = {F[0][0], F[0][1], F[0][2]};
      st = magnus_step(f, cur + 0.5 * h, 0.5 * h, F);
      if (st != CF_OK) return st;
      for (int j = 0; j < 3; j++) y[j] += h / 6 * (T0[j] + 4 * T1[j] + F[0][j]);
      cur += h;
      steps++;
    }
    put(F, y, &out[i]);
  }
  f->steps = steps;
  return CF_OK;
}

/* ---------------------------------------------------------------- CVODES */
static int rhs(sunrealtype s, N_Vector Y, N_Vector dY, void *user)
{
  const cf_frame *f = user;
  const double *u = N_VGetArrayPointer(Y);
  double *du = N_VGetArrayPointer(dY);
  double k[3], tau[3];
  cf_field_eval(f->c->kappa, s, f->t, 0, k);
  cf_field_eval(f->c->tau, s, f->t, 0, tau);
  if (!isfinite(k[0]) || !isfinite(tau[0])) return -1;
  const double *T = u + 3, *p = u + 6, *b = u + 9;
  for (int i = 0; i < 3; i++) {
    du[i] = T[i];
    du[3 + i] = k[0] * p[i];
    du[6 + i] = -k[0] * T[i] + tau[0] * b[i];
    du[9 + i] = -tau[0] * p[i];
  }
  return 0;
}

static void quiet(int code, const char *module, const char *fn, char *msg, void *data)
{
  (void)code, (void)module, (void)fn, (void)msg, (void)data; /* the status says it all */
}

static cf_status cvodes_setup(cf_frame *f)
{
  if (SUNContext_Create(NULL, &f->ctx) != 0) return CF_ENOMEM;
  f->y = N_VNew_Serial(12, f->ctx);
  f->cv = CVodeCreate(CV_ADAMS, f->ctx);
  if (!f->y || !f->cv) return CF_ENOMEM;
  N_VConst(0.0, f->y);
  if (CVodeInit(f->cv, rhs, f->c->s1, f->y) != CV_SUCCESS) return CF_ESOLVER;
  f->nls = SUNNonlinSol_FixedPoint(f->y, 0, f->ctx);
  if (!f->nls) return CF_ENOMEM;
  if (CVodeSetNonlinearSolver(f->cv, f->nls) != CV_SUCCESS) return CF_ESOLVER;
  CVodeSetErrHandlerFn(f->cv, quiet, NULL);
  CVodeSetUserData(f->cv, f);
  if (CVodeSStolerances(f->cv, f->o.rtol, f->o.atol) != CV_SUCCESS) return CF_EINVAL;
  CVodeSetMaxNumSteps(f->cv, f->o.max_steps);
  return CF_OK;
}

static cf_status cvodes_solve(cf_frame *f, size_t n, const double *s, cf_frame_point *out)
{
  double F[3][3], y[3];
  initial(f->c, F, y);
  double *u = N_VGetArrayPointer(f->y);
  for (int i = 0; i < 3; i++) {
    u[i] = y[i];
    u[3 + i] = F[0][i];
    u[6 + i] = F[1][i];
    u[9 + i] = F[2][i];
  }
  if (CVodeReInit(f->cv, f->c->s1, f->y) != CV_SUCCESS) return CF_ESOLVER;
  /* after every ReInit, or CVODE steps past the end of the crease */
  CVodeSetStopTime(f->cv, f->c->s2);
  for (size_t i = 0; i < n; i++) {
    if (s[i] > f->c->s1) {
      sunrealtype tret;
      int flag = CVode(f->cv, s[i], f->y, &tret, CV_NORMAL);
      if (flag < 0) return CF_ESOLVER;
    }
    u = N_VGetArrayPointer(f->y);
    for (int j = 0; j < 3; j++) {
      y[j] = u[j];
      F[0][j] = u[3 + j];
      F[1][j] = u[6 + j];
      F[2][j] = u[9 + j];
    }
    put(F, y, &out[i]);
  }
  long nst = 0;
  CVodeGetNumSteps(f->cv, &nst);
  f->steps = nst;
  return CF_OK;
}

/* ---------------------------------------------------------------- interface */
cf_status cf_frame_alloc(const cf_crease *c, const cf_frame_opts *o, cf_frame **out)
{
  *out = NULL;
  cf_frame_opts d;
  cf_frame_opts_default(&d);
  if (!o) o = &d;
  if (!(o->rtol > 0) || !(o->atol > 0) || o->max_steps < 1 || !(o->magnus_h > 0))
    return CF_EINVAL;
  cf_frame *f = calloc(1, sizeof *f);
  if (!f) return CF_ENOMEM;
  f->c = c;
  f->o = *o;
  f->method = o->method;
  if (f->method == CF_FRAME_AUTO)
    f->method = cf_field_is_const_in_s(c->kappa) && cf_field_is_const_in_s(c->tau)
                    ? CF_FRAME_HELIX
                    : CF_FRAME_CVODES;
  if (f->method == CF_FRAME_HELIX &&
      !(cf_field_is_const_in_s(c->kappa) && cf_field_is_const_in_s(c->tau))) {
    free(f);
    return CF_EINVAL; /* a helix needs constant kappa and tau */
  }
  if (f->method == CF_FRAME_CVODES) {
    cf_status st = cvodes_setup(f);
    if (st != CF_OK) {
      cf_frame_free(f);
      return st;
    }
  }
  *out = f;
  return CF_OK;
}

cf_status cf_frame_solve(cf_frame *f, double t, size_t n, const double *s, cf_frame_point *out)
{
  for (size_t i = 0; i < n; i++)
    if (!(s[i] >= f->c->s1 && s[i] <= f->c->s2) || (i > 0 && s[i] < s[i - 1])) return CF_EINVAL;
  f->t = t;
  switch (f->method) {
  case CF_FRAME_HELIX: return helix_solve(f, n, s, out);
  case CF_FRAME_MAGNUS: return magnus_solve(f, n, s, out);
  case CF_FRAME_CVODES: return cvodes_solve(f, n, s, out);
  case CF_FRAME_AUTO: break;
  }
  return CF_EINVAL;
}

cf_frame_method cf_frame_get_method(const cf_frame *f) { return f->method; }
long cf_frame_get_steps(const cf_frame *f) { return f->steps; }

void cf_frame_free(cf_frame *f)
{
  if (!f) return;
  if (f->cv) CVodeFree(&f->cv);
  if (f->nls) SUNNonlinSolFree(f->nls);
  if (f->y) N_VDestroy(f->y);
  if (f->ctx) SUNContext_Free(&f->ctx);
  free(f);
}

/* An Adams integrator on y from s0 with the fixed-point solver, SUNDIALS' messages silenced (the
 * status says it all): the set-up of the two one-shot integrations below. */
static cf_status adams_open(SUNContext ctx, CVRhsFn f, double s0, N_Vector y, void *user, double rtol, double atol,
                            long max_steps, void **cv, SUNNonlinearSolver *nls)
{
  *cv = CVodeCreate(CV_ADAMS, ctx);
  if (!*cv) return CF_ENOMEM;
  if (CVodeInit(*cv, f, s0, y) != CV_SUCCESS) return CF_ESOLVER;
  *nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
  if (!*nls || CVodeSetNonlinearSolver(*cv, *nls) != CV_SUCCESS) return CF_ESOLVER;
  CVodeSetErrHandlerFn(*cv, quiet, NULL);
  CVodeSetUserData(*cv, user);
  if (CVodeSStolerances(*cv, rtol, atol) != CV_SUCCESS) return CF_ESOLVER;
  CVodeSetMaxNumSteps(*cv, max_steps);
  return CF_OK;
}

/* ---------------------------------------------------------------- CVODES quadrature */
/* int_a^b f(s) ds as a CVODES quadrature (Adams on a dummy state, the integral as a quadrature
 * variable with error control): a method of the accuracy charts, not the default. */
typedef struct {
  double (*f)(double, void *);
  void *data;
} quad_ctx;

static int dummy_rhs(sunrealtype s, N_Vector y, N_Vector dy, void *user)
{
  (void)s, (void)y, (void)user;
  N_VConst(0.0, dy);
  return 0;
}

static int quad_rhs(sunrealtype s, N_Vector y, N_Vector q, void *user)
{
  (void)y;
  quad_ctx *c = user;
  double v = c->f(s, c->data);
  N_VGetArrayPointer(q)[0] = v;
  return isfinite(v) ? 0 : -1;
}

cf_status cf_cvodes_integrate(double (*f)(double, void *), void *data, double a, double b, double rtol, double atol,
                              double *result, long *steps)
{
  SUNContext ctx = NULL;
  void *cv = NULL;
  N_Vector y = NULL, q = NULL;
  SUNNonlinearSolver nls = NULL;
  cf_status st = CF_ENOMEM;
  quad_ctx c = {f, data};
  if (SUNContext_Create(NULL, &ctx) != 0) return CF_ENOMEM;
  y = N_VNew_Serial(1, ctx);
  q = N_VNew_Serial(1, ctx);
  if (!y || !q) goto out;
  N_VConst(0.0, y);
  N_VConst(0.0, q);
  if ((st = adams_open(ctx, dummy_rhs, a, y, &c, rtol, atol, 1000000, &cv, &nls)) != CF_OK) goto out;
  st = CF_ESOLVER;
  if (CVodeQuadInit(cv, quad_rhs, q) != CV_SUCCESS) goto out;
  CVodeQuadSStolerances(cv, rtol, atol);
  CVodeSetQuadErrCon(cv, SUNTRUE);
  CVodeSetStopTime(cv, b);
  sunrealtype tret;
  if (CVode(cv, b, y, &tret, CV_NORMAL) < 0) goto out;
  if (CVodeGetQuad(cv, &tret, q) != CV_SUCCESS) goto out;
  *result = N_VGetArrayPointer(q)[0];
  long nst = 0;
  CVodeGetNumSteps(cv, &nst);
  if (steps) *steps = nst;
  st = CF_OK;
out:
  if (cv) CVodeFree(&cv);
  if (nls) SUNNonlinSolFree(nls);
  if (y) N_VDestroy(y);
  if (q) N_VDestroy(q);
  if (ctx) SUNContext_Free(&ctx);
  return st;
}

/* ---------------------------------------------------------------- CVODES on a system */
/* y' = f(s, y) from s0 through the points s[] (loops.c: a vertex's creases and normals together). */
typedef struct {
  int (*f)(double, const double *, double *, void *);
  void *data;
} sys_ctx;

static int sys_rhs(sunrealtype s, N_Vector y, N_Vector dy, void *user)
{
  sys_ctx *c = user;
  return c->f(s, N_VGetArrayPointer(y), N_VGetArrayPointer(dy), c->data) ? -1 : 0;
}

cf_status cf_cvodes_system(int (*f)(double, const double *, double *, void *), void *data, int dim, double s0,
                           const double *y0, size_t n, const double *s, double rtol, double atol, long max_steps,
                           double *out, double *fail_s)
{
  SUNContext ctx = NULL;
  void *cv = NULL;
  N_Vector y = NULL;
  SUNNonlinearSolver nls = NULL;
  cf_status st = CF_ENOMEM;
  sys_ctx c = {f, data};
  *fail_s = s0;
  if (SUNContext_Create(NULL, &ctx) != 0) return CF_ENOMEM;
  y = N_VNew_Serial(dim, ctx);
  if (!y) goto out;
  memcpy(N_VGetArrayPointer(y), y0, (size_t)dim * sizeof *y0);
  if ((st = adams_open(ctx, sys_rhs, s0, y, &c, rtol, atol, max_steps, &cv, &nls)) != CF_OK) goto out;
  st = CF_ESOLVER;
  CVodeSetStopTime(cv, s[n - 1]);
  for (size_t i = 0; i < n; i++) {
    sunrealtype tret = s0;
    if (CVode(cv, s[i], y, &tret, CV_NORMAL) < 0) {
      /* where it stopped, and the state there (after the last point's slot, for a diagnosis) */
      *fail_s = tret;
      memcpy(out + i * (size_t)dim, N_VGetArrayPointer(y), (size_t)dim * sizeof *out);
      goto out;
    }
    memcpy(out + i * (size_t)dim, N_VGetArrayPointer(y), (size_t)dim * sizeof *out);
    *fail_s = s[i];
  }
  st = CF_OK;
out:
  if (cv) CVodeFree(&cv);
  if (nls) SUNNonlinSolFree(nls);
  if (y) N_VDestroy(y);
  if (ctx) SUNContext_Free(&ctx);
  return st;
}
