/* Exact gradients of the tile energies with respect to the folded crease's curvature and torsion.
 *
 * At every s the integrand h^3 |n'|^2 L (T§3) depends on the folded crease only through the local
 * jet J = (kappa, kappa', kappa'', tau, tau') at that s (kappa0 and the flat sheet are fixed in
 * folding mode).  So for a perturbation kappa += c P(s) the derivative of the energy is
 *   dE/dc = (Em/24) int h^3 (F_kappa P + F_kappa' P' + F_kappa'' P'') ds,
 * and likewise for tau with (F_tau, F_tau').  The boundary switch points move with the state, but
 * the integrand is continuous there, so no boundary terms arise (Leibniz).  The five partials F_J
 * are computed exactly by forward-mode differentiation (a dual number with five tangents) through
 * the same formulas as crease.c and energy.c; the integral by the nodes of the engine's own
 * adaptive panels (cf_plan_record).  The one derivative that is not a formula: how far a ruling
 * reaches when its direction turns, dv/dphi = -v (n . w')/(n . w) with n the boundary's normal at
 * the hit (circles, lines, segments: exact; constant lengths: 0; parametric curves: a central
 * difference of the hit in the angle, step 1e-7, documented). */
#include "core/core.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NJ 5 /* kappa, kappa', kappa'', tau, tau' */

typedef struct {
  double v, d[NJ];
} dual;

static dual dc(double v)
{
  dual r;
  memset(&r, 0, sizeof r);
  r.v = v;
  return r;
}
static dual dvar(double v, int i)
{
  dual r = dc(v);
  r.d[i] = 1.0;
  return r;
}
static dual dadd(dual a, dual b)
{
  for (int i = 0; i < NJ; i++) a.d[i] += b.d[i];
  a.v += b.v;
  return a;
}
static dual dsub(dual a, dual b)
{
  for (int i = 0; i < NJ; i++) a.d[i] -= b.d[i];
  a.v -= b.v;
  return a;
}
static dual dmul(dual a, dual b)
{
  dual r;
  r.v = a.v * b.v;
  for (int i = 0; i < NJ; i++) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
static dual dscale(dual a, double s)
{
  a.v *= s;
  for (int i = 0; i < NJ; i++) a.d[i] *= s;
  return a;
}
static dual ddiv(dual a, dual b)
{
  dual r;
  r.v = a.v / b.v;
  for (int i = 0; i < NJ; i++) r.d[i] = (a.d[i] - r.v * b.d[i]) / b.v;
  return r;
}
static dual dsqrt(dual a)
{
  dual r;
  r.v = sqrt(a.v);
  for (int i = 0; i < NJ; i++) r.d[i] = a.d[i] / (2 * r.v);
  return r;
}
/* d atan2(y, x) = (x dy - y dx)/(x^2 + y^2) */
static dual datan2(dual y, dual x)
{
  dual r;
  double rr = x.v * x.v + y.v * y.v;
  r.v = atan2(y.v, x.v);
  for (int i = 0; i < NJ; i++) r.d[i] = (x.v * y.d[i] - y.v * x.d[i]) / rr;
  return r;
}
/* log1p(q)/q, with its series near q = 0 (the b -> 0 limit of L) */
static dual dlog1p_over(dual q)
{
  double g, dg, x = q.v;
  if (fabs(x) < 1e-3) {
    g = 1 - x / 2 + x * x / 3 - x * x * x / 4 + x * x * x * x / 5;
    dg = -0.5 + 2 * x / 3 - 0.75 * x * x + 0.8 * x * x * x - 5.0 / 6.0 * x * x * x * x;
  } else {
    g = log1p(x) / x;
    dg = (x / (1 + x) - log1p(x)) / (x * x);
  }
  dual r;
  r.v = g;
  for (int i = 0; i < NJ; i++) r.d[i] = dg * q.d[i];
  return r;
}

/* how the ruling length changes when the ruling direction w turns by dphi (w' = (-w1, w0)) */
static double dv_dphi(const cf_boundary *b, size_t id, const double x[2], const double w[2], double v)
{
  const cf_piece *pc = &b->pieces[id >> 20];
  double wp[2] = {-w[1], w[0]}, n[2];
  switch (pc->kind) {
  case CF_PIECE_CONSTANT: return 0.0;
  case CF_PIECE_CIRCLE:
    n[0] = x[0] + v * w[0] - pc->c[0];
    n[1] = x[1] + v * w[1] - pc->c[1];
    break;
  case CF_PIECE_LINE:
    n[0] = -pc->q[1];
    n[1] = pc->q[0];
    break;
  case CF_PIECE_SEGMENT:
    n[0] = -(pc->q[1] - pc->p[1]);
    n[1] = pc->q[0] - pc->p[0];
    break;
  case CF_PIECE_CURVE:
  default: {
    /* a parametric curve: the hit is a bracketed root; a central difference in the angle */
    const double h = 1e-7;
    double vv[2];
    for (int sgn = 0; sgn < 2; sgn++) {
      double ph = sgn ? -h : h, c = cos(ph), s = sin(ph);
      double ww[2] = {c * w[0] - s * w[1], s * w[0] + c * w[1]};
      size_t id2;
      if (cf_boundary_hit_id(b, x, ww, &vv[sgn], &id2) != CF_OK || id2 != id) return (double)NAN;
    }
    return (vv[0] - vv[1]) / (2 * h);
  }
  }
  double nw = n[0] * w[0] + n[1] * w[1];
  return nw != 0 ? -v * (n[0] * wp[0] + n[1] * wp[1]) / nw : (double)NAN;
}

/* |n'|^2 L and its five partials at one recorded node of one side */
static cf_status node_jet(const cf_problem *p, cf_side side, const cf_qnode *q, double t, double *F, double dF[NJ])
{
  cf_crease view;
  const cf_crease *c = cf_crease_side(&p->crease, side, &view); /* the tile's own sheet */
  double k[3], tu[3], k0[3];
  cf_field_eval(c->kappa, q->s, t, 2, k);
  cf_field_eval(c->tau, q->s, t, 1, tu);
  cf_field_eval(c->kappa0, q->s, t, 2, k0);
  dual K = dvar(k[0], 0), dK = dvar(k[1], 1), ddK = dvar(k[2], 2), T = dvar(tu[0], 3), dT = dvar(tu[1], 4);
  double ak0 = fabs(k0[0]), sig = k[0] > 0 ? 1.0 : -1.0;
  if (!(fabs(k[0]) > ak0)) return CF_EFLAT;
  dual K2 = dmul(K, K);
  dual u = ddiv(dc(k0[0]), K);
  dual du = ddiv(dsub(dscale(K, k0[1]), dscale(dK, k0[0])), K2);
  /* ddu = k0''/k - 2 k0' k'/k^2 - k0 k''/k^2 + 2 k0 k'^2/k^3 */
  dual ddu = dadd(dsub(dsub(ddiv(dc(k0[2]), K), dscale(ddiv(dK, K2), 2 * k0[1])), dscale(ddiv(ddK, K2), k0[0])),
                  dscale(ddiv(dmul(dK, dK), dmul(K2, K)), 2 * k0[0]));
  dual aK = dscale(K, sig);
  dual root = dsqrt(dmul(dsub(aK, dc(ak0)), dadd(aK, dc(ak0))));
  dual cg = ddiv(root, aK);
  dual dg = ddiv(du, cg);
  dual ddg = ddiv(dadd(ddu, dmul(u, dmul(dg, dg))), cg);
  dual dcgk = dsub(dmul(dK, cg), dmul(K, dmul(u, dg)));
  int surface = cf_side_surface(p->branch, side);
  dual X, Y, dX, dY, w;
  if (surface == 1) {
    Y = dscale(dmul(K, cg), -sig);
    X = dscale(dadd(T, dg), -sig);
    dY = dscale(dcgk, -sig);
    dX = dscale(dadd(dT, ddg), -sig);
    w = dadd(T, dg);
  } else {
    Y = dscale(dmul(K, cg), sig);
    X = dscale(dsub(dg, T), sig);
    dY = dscale(dcgk, sig);
    dX = dscale(dsub(ddg, dT), sig);
    w = dsub(dg, T);
  }
  dual rr = dadd(dmul(X, X), dmul(Y, Y));
  dual alpha = datan2(Y, X);
  dual dalpha = ddiv(dsub(dmul(X, dY), dmul(Y, dX)), rr);
  dual a = ddiv(Y, dsqrt(rr));
  dual b = dsub(dc(k0[0]), dalpha);
  dual np2 = dadd(dmul(K2, dmul(cg, cg)), dmul(w, w));
  /* the ruling length: the direction d e turns by -d(alpha) */
  size_t id;
  double vt;
  cf_status st = cf_boundary_hit_id(&p->tile[side].boundary, q->x0, q->dir, &vt, &id);
  if (st != CF_OK) return st;
  double dvp = dv_dphi(&p->tile[side].boundary, id, q->x0, q->dir, vt);
  if (!isfinite(dvp)) return CF_ENONFINITE;
  dual V = dc(vt);
  for (int i = 0; i < NJ; i++) V.d[i] = -dvp * alpha.d[i];
  double d = cf_side_direction(p->branch, side);
  /* L = vt/|a| log1p(q)/q, q = d b vt/a */
  dual qq = ddiv(dscale(dmul(b, V), d), a);
  dual L = dmul(ddiv(V, dscale(a, a.v < 0 ? -1.0 : 1.0)), dlog1p_over(qq));
  if (!(1 + qq.v > 0)) return CF_ECROSS;
  dual f = dmul(np2, L);
  *F = f.v;
  for (int i = 0; i < NJ; i++) dF[i] = f.d[i];
  for (int i = 0; i < NJ; i++)
    if (!isfinite(dF[i])) return CF_ENONFINITE;
  return isfinite(*F) ? CF_OK : CF_ENONFINITE;
}

/* P_k(x), and the s-derivatives P_k'(s), P_k''(s), x = (2s - s1 - s2)/(s2 - s1), k < n */
static void legendre_jets(size_t n, double x, double dxds, double *P, double *dP, double *ddP)
{
  for (size_t k = 0; k < n; k++) {
    if (k == 0) {
      P[0] = 1, dP[0] = 0, ddP[0] = 0;
    } else if (k == 1) {
      P[1] = x, dP[1] = 1, ddP[1] = 0;
    } else {
      double m = (double)(k - 1);
      P[k] = ((2 * m + 1) * x * P[k - 1] - m * P[k - 2]) / (m + 1);
      dP[k] = dP[k - 2] + (2 * m + 1) * P[k - 1];
      ddP[k] = ddP[k - 2] + (2 * m + 1) * dP[k - 1];
    }
  }
  for (size_t k = 0; k < n; k++) {
    dP[k] *= dxds;
    ddP[k] *= dxds * dxds;
  }
}

cf_status cf_plan_energy_gradient(cf_plan *plan, double t, size_t nk, size_t nt, double *gk, double *gt, cf_energy *e)
{
  const cf_problem *p = cf_plan_problem(plan);
  memset(gk, 0, nk * sizeof *gk);
  memset(gt, 0, nt * sizeof *gt);
  /* design mode (either sheet): kappa0 moves with kappa */
  if (p->crease.gamma || p->crease.right.gamma || nk > 64 || nt > 64) return CF_EINVAL;
  for (int k = 0; k < 2; k++)
    if (p->tile[k].hx) return CF_EINVAL;
  cf_status st = cf_plan_energy(plan, t, e);
  if (st != CF_OK) return st;
  /* a straight segment: its ends move with kappa, and the energy is not differentiable there
   * (a perturbation of kappa on the segment is no longer straight: found by review) */
  if (e->nstraight > 0) return CF_EINVAL;
  double len = p->crease.s2 - p->crease.s1, scale = p->modulus / 24.0;
  double P[64], dP[64], ddP[64];
  size_t nmax = nk > nt ? nk : nt;
  int closed[2] = {cf_plan_closed(plan, 0), cf_plan_closed(plan, 1)};
  for (int side = 0; side < 2 && st == CF_OK; side++) {
    if (!closed[side]) continue;
    /* a constant integrand (the annulus): the partials are constant too, and the integrals of
     * P_k, P_k', P_k'' over [s1, s2] are len delta_k0, P_k(1) - P_k(-1) = 1 - (-1)^k and
     * (2/len)(P_k'(1) - P_k'(-1)) = (2/len) k(k+1)/2 (1 - (-1)^(k-1)) */
    double sm = 0.5 * (p->crease.s1 + p->crease.s2);
    cf_tile_point a, b;
    st = cf_plan_tile_point(plan, (cf_side)side, sm, t, 0.0, NULL, &a);
    if (st == CF_OK) st = cf_plan_tile_point(plan, (cf_side)side, sm, t, 1.0, NULL, &b);
    if (st != CF_OK) break;
    cf_qnode q;
    memset(&q, 0, sizeof q);
    q.s = sm;
    q.x0[0] = a.x[0], q.x0[1] = a.x[1];
    q.dir[0] = (b.x[0] - a.x[0]) / b.vt, q.dir[1] = (b.x[1] - a.x[1]) / b.vt;
    double F, dF[NJ];
    if ((st = node_jet(p, (cf_side)side, &q, t, &F, dF)) != CF_OK) break;
    double h = p->tile[side].thickness, w = scale * h * h * h;
    for (size_t k = 0; k < nmax; k++) {
      double odd = (k % 2) ? 2.0 : 0.0, I0 = k == 0 ? len : 0.0, I1 = odd;
      double I2 = k == 0 ? 0.0 : (2 / len) * 0.5 * (double)(k * (k + 1)) * ((k % 2) ? 0.0 : 2.0);
      if (k < nk) gk[k] += w * (dF[0] * I0 + dF[1] * I1 + dF[2] * I2);
      if (k < nt) gt[k] += w * (dF[3] * I0 + dF[4] * I1);
    }
  }
  if (st != CF_OK || (closed[0] && closed[1])) return st;
  cf_qnodes rec[2] = {{0}, {0}};
  cf_energy unit;
  st = cf_plan_record(plan, t, p->quad.nodes, rec, &unit);
  for (int side = 0; side < 2 && st == CF_OK; side++) {
    if (closed[side]) continue;
    for (size_t i = 0; i < rec[side].n && st == CF_OK; i++) {
      const cf_qnode *q = &rec[side].v[i];
      double F, dF[NJ];
      st = node_jet(p, (cf_side)side, q, t, &F, dF);
      if (st != CF_OK) break;
      double h = p->tile[side].thickness;
      if (p->tile[side].h) {
        double hd[3];
        cf_field_eval(p->tile[side].h, q->s, t, 0, hd);
        h = hd[0];
      }
      double w = scale * q->w * h * h * h;
      legendre_jets(nmax, (2 * q->s - p->crease.s1 - p->crease.s2) / len, 2 / len, P, dP, ddP);
      for (size_t k = 0; k < nk; k++) gk[k] += w * (dF[0] * P[k] + dF[1] * dP[k] + dF[2] * ddP[k]);
      for (size_t k = 0; k < nt; k++) gt[k] += w * (dF[3] * P[k] + dF[4] * dP[k]);
    }
  }
  free(rec[0].v);
  free(rec[1].v);
  return st;
}
