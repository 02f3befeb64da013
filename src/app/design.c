/* Thickness design (`curvefold design`): choose the tiles' thickness so that the sheet prefers the
 * folding the designer wants.
 *
 * Plan, then execute.  The energy of a tile is (Em/24) int h^3 |n'|^2 L ds (T§3), linear in h^3
 * at every quadrature node.  So every state the goal needs (the path's samples in each branch,
 * the targets' times) is integrated once, with unit thickness, by the engine's own adaptive
 * panels (cf_plan_record), and its nodes are kept: E = sum_p W_p (phi_p . c)^3 with phi_p the
 * thickness basis at the node (1; the Bernstein basis at s; monomials at the node's point on the
 * flat sheet, with the ruling integral on 16 Gauss points in the log-uniform variable u).  A
 * design evaluation is then a sum over nodes, and its gradient 3 W_p (phi_p . c)^2 phi_p is exact.
 * The result is re-checked by the engine itself on the designed problem (its adaptive quadrature,
 * not the recorded nodes), the budget by a second recording with a different rule.
 *
 * This is the one optimiser of every thickness design: a structure's or vertex's tiles
 * (tdesign.c) are a model of it (cf_design_pieces, at the end), recorded by their own engine. */
#define _POSIX_C_SOURCE 200809L
#include "app/app.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define NU 16 /* Gauss points along a ruling (sheet model) */
#define NCHECK_U 3

static const double gu_x[NU] = {0.0052995325041750, 0.0277124884633837, 0.0671843988060841, 0.1222977958224985,
                                0.1910618777986781, 0.2709916111713863, 0.3591982246103705, 0.4524937450811813,
                                0.5475062549188188, 0.6408017753896295, 0.7290083888286137, 0.8089381222013219,
                                0.8777022041775016, 0.9328156011939159, 0.9722875115366163, 0.9947004674958250};
static const double gu_w[NU] = {0.0135762297058770, 0.0311267619693240, 0.0475792558412464, 0.0623144856277669,
                                0.0747979944082884, 0.0845782596975013, 0.0913017075224618, 0.0947253052275342,
                                0.0947253052275342, 0.0913017075224618, 0.0845782596975013, 0.0747979944082884,
                                0.0623144856277669, 0.0475792558412464, 0.0311267619693240, 0.0135762297058770};

void cf_design_opts_default(cf_design_opts *o)
{
  memset(o, 0, sizeof *o);
  o->model = CF_HMODEL_TILE;
  o->coefs = -1;
  o->tiles = 3;
  o->h_min = o->h_max = NAN;
  o->budget = CF_BUDGET_DEFAULT;
  o->volume = NAN;
  o->goal = CF_GOAL_BRANCH;
  o->target = -1;
  o->t0 = 0;
  o->t1 = NAN;
  o->path_n = 16;
  o->algorithm = "LD_SLSQP";
  o->xtol_rel = 1e-12;
  o->ftol_rel = 1e-14;
  o->goal_tol = 1e-6;
  o->maxeval = 2000;
  o->tol = 1e-9;
}

/* points of one (state, tile): energy weights W (with Em/24) or volume weights, basis rows phi */
typedef struct {
  size_t np;
  double *W, *phi;
} pts;

/* The design model: K designed pieces (a crease's two tiles, a structure's two cell tiles, a
 * vertex's n sectors), each with nb coefficients, and per (state, piece) its recorded points.  A
 * selection sums the pieces' energies: 0 / 1 / 2 = left / right / total.  A crease's tile k counts
 * whole in selection k and 2 (sel NULL); a vertex's sector k counts in left and right by its parts
 * there, which vary with the state, so those weights are per (state, piece, selection).  The
 * callbacks below see only this, so one optimiser serves every kind of scene. */
#define KMAX CF_MIURA_MAX
typedef struct {
  const cf_problem *p;             /* the crease's problem (NULL for pieces of a structure/vertex) */
  const cf_design_opts *o;
  cf_hmodel model;
  int K;                           /* pieces (<= KMAX) */
  int nb, designed[KMAX], off[KMAX], nc; /* nc: design coefficients (without z) */
  double box[2][4];
  int ns;                          /* states */
  pts (*E)[KMAX];                  /* per state and piece */
  double (*sel)[KMAX][3];          /* per state, piece and selection: its weight (NULL: a crease's tiles) */
  double (*fixed)[KMAX];           /* engine energies of the undesigned pieces */
  pts V[KMAX], C[2];               /* volume weights and bound check points (sheet), state at t1 */
  pts (*B)[2];                     /* sheet model, a sheet that moves with t: each state's dense bound points */
  /* goal data */
  int npath, *jt, *jo;             /* branch: the target state of each path sample, and its competitors' */
  int nob, npair;                  /* branch: competitors per sample (1 on one sheet, 3 on two), pairs */
  double *scale;                   /* per constraint normalisation */
  int *jtarget;                    /* stiffness: first state of target i (4 for slopes) */
  double delta[CF_DESIGN_MAX_TARGETS];
  double *estar;                   /* profile: E*(t_k) */
  double estar2;
  double V0;
  int budget, eq_budget;
  /* a fixed budget for MMA and CCSAQ (no equality constraints; a pair of opposite inequalities
   * leaves them no interior, and they stop off the budget): the volume is linear, so one
   * coefficient is eliminated, x_e = (V0 - sum_{b != e} g_b x_b)/g_e, and its bounds become two
   * inequalities.  elim < 0: not used. */
  int elim, nfull;
  double gvol[257], lbe, ube;
  double xfull[257], gfull[257];
  double *gbuf;
  long evals;
  double h_min, h_max;
  double xtol_rel, ftol_rel;       /* NLopt's stops (the options'; the pieces' tighter, see pieces_request) */
} design;

static void pts_free(pts *q)
{
  free(q->W);
  free(q->phi);
  q->W = q->phi = NULL;
  q->np = 0;
}

static void basis(const design *D, int k, double s, const double x[2], double *phi)
{
  const cf_crease *c = &D->p->crease;
  if (D->model == CF_HMODEL_TILE) {
    phi[0] = 1;
  } else if (D->model == CF_HMODEL_PROFILE) {
    double u = (s - c->s1) / (c->s2 - c->s1);
    cf_bernstein_basis((size_t)D->nb, u < 0 ? 0 : u > 1 ? 1 : u, phi);
  } else {
    double X = (x[0] - D->box[k][0]) / D->box[k][1], Y = (x[1] - D->box[k][2]) / D->box[k][3];
    int P = D->o->coefs, b = 0;
    for (int deg = 0; deg <= P; deg++)
      for (int j = 0; j <= deg; j++) phi[b++] = pow(X, deg - j) * pow(Y, j);
  }
}

/* the points of recorded nodes: energy (vol = 0) or volume (vol = 1) weights; the sheet model
 * spreads each node over NU points along its ruling */
static cf_status make_pts(const design *D, int k, const cf_qnodes *q, int vol, pts *out)
{
  int per = D->model == CF_HMODEL_SHEET ? NU : 1;
  size_t np = q->n * (size_t)per;
  out->np = np;
  out->W = malloc((np ? np : 1) * sizeof *out->W);
  out->phi = malloc((np ? np : 1) * (size_t)D->nb * sizeof *out->phi);
  if (!out->W || !out->phi) return CF_ENOMEM;
  double scale = vol ? 1.0 : D->p->modulus / 24.0;
  size_t m = 0;
  for (size_t i = 0; i < q->n; i++) {
    const cf_qnode *n = &q->v[i];
    for (int j = 0; j < per; j++, m++) {
      double x[2] = {n->x0[0], n->x0[1]}, w;
      if (per == 1) {
        /* h constant along the ruling: int_0^vt h^3 dv/(A + Bv) = h^3 L; area int (A + Bv) dv */
        w = vol ? n->w * (n->A * n->vt + 0.5 * n->B * n->vt * n->vt) : n->w * n->nprime2 * n->L;
      } else {
        double v = cf_ruling_v(n->A, n->B, n->L, gu_x[j]);
        x[0] += v * n->dir[0];
        x[1] += v * n->dir[1];
        /* dv = L (A + B v) du: energy L du per unit h^3, area L (A + B v)^2 du */
        double J = n->A + n->B * v;
        w = vol ? n->w * n->L * gu_w[j] * J * J : n->w * n->nprime2 * n->L * gu_w[j];
      }
      out->W[m] = scale * w;
      basis(D, k, n->s, x, out->phi + m * (size_t)D->nb);
    }
  }
  return CF_OK;
}

static double hval(const double *phi, const double *c, int nb)
{
  double h = 0;
  for (int b = 0; b < nb; b++) h += phi[b] * c[b];
  return h;
}

/* sum_p W_p h_p^3 and (added to g) its gradient */
static double pts_energy(const pts *q, const double *c, int nb, double *g)
{
  double E = 0;
  for (size_t p = 0; p < q->np; p++) {
    const double *phi = q->phi + p * (size_t)nb;
    double h = hval(phi, c, nb), w = q->W[p];
    E += w * h * h * h;
    if (g) {
      double f = 3 * w * h * h;
      for (int b = 0; b < nb; b++) g[b] += f * phi[b];
    }
  }
  return E;
}

static double pts_linear(const pts *q, const double *c, int nb, double *g)
{
  double V = 0;
  for (size_t p = 0; p < q->np; p++) {
    const double *phi = q->phi + p * (size_t)nb;
    V += q->W[p] * hval(phi, c, nb);
    if (g)
      for (int b = 0; b < nb; b++) g[b] += q->W[p] * phi[b];
  }
  return V;
}

/* the weight of piece k in selection sel (0 left, 1 right, 2 total) in state j */
static double sel_weight(const design *D, int j, int k, int sel)
{
  if (D->sel) return D->sel[j][k][sel];
  return sel == 2 || sel == k ? 1.0 : 0.0;
}

/* energy of selection tile (0 left, 1 right, 2 total) in state j; g (length nvar) gets the
 * gradient.  A crease's weights are 1, so its sums are those of the two tiles, bit for bit. */
static double state_energy(const design *D, int j, int tile, const double *x, double *g, double gs)
{
  double E = 0;
  for (int k = 0; k < D->K; k++) {
    double w = sel_weight(D, j, k, tile);
    if (w == 0) continue;
    if (!D->designed[k]) {
      E += w * D->fixed[j][k];
      continue;
    }
    double tmp[128];
    double *gg = g ? tmp : NULL;
    if (gg) memset(tmp, 0, sizeof(double) * (size_t)D->nb);
    E += w * pts_energy(&D->E[j][k], x + D->off[k], D->nb, gg);
    if (g)
      for (int b = 0; b < D->nb; b++) g[D->off[k] + b] += gs * w * tmp[b];
  }
  return E;
}

static double volume(const design *D, const double *x, double *g)
{
  double V = 0;
  for (int k = 0; k < D->K; k++) {
    if (!D->designed[k]) continue;
    double tmp[128];
    memset(tmp, 0, sizeof tmp);
    V += pts_linear(&D->V[k], x + D->off[k], D->nb, g ? tmp : NULL);
    if (g)
      for (int b = 0; b < D->nb; b++) g[D->off[k] + b] = tmp[b];
  }
  return V;
}

/* stiffness: the measured quantity of target i and its gradient */
static double target_value(const design *D, int i, const double *x, double *g)
{
  const cf_design_target *T = &D->o->targets[i];
  int j = D->jtarget[i];
  if (!T->slope) return state_energy(D, j, T->tile, x, g, 1.0);
  /* states j..j+3: t - 2d, t - d, t + d, t + 2d; (8 (E+ - E-) - (E2+ - E2-)) / (12 d) */
  double d = D->delta[i], c1 = 8.0 / (12 * d), c2 = 1.0 / (12 * d);
  return c1 * (state_energy(D, j + 2, T->tile, x, g, c1) - state_energy(D, j + 1, T->tile, x, g, -c1)) -
         c2 * (state_energy(D, j + 3, T->tile, x, g, c2) - state_energy(D, j, T->tile, x, g, -c2));
}

static double objective(unsigned n, const double *x, double *grad, void *data)
{
  design *D = data;
  D->evals++;
  if (grad) memset(grad, 0, n * sizeof *grad);
  switch (D->o->goal) {
  case CF_GOAL_BRANCH:
    if (grad) grad[D->nc] = -1.0;
    return -x[D->nc];
  case CF_GOAL_STIFFNESS: {
    double f = 0, g[256];
    for (int i = 0; i < D->o->ntargets; i++) {
      const cf_design_target *T = &D->o->targets[i];
      memset(g, 0, sizeof(double) * n);
      double r = (target_value(D, i, x, grad ? g : NULL) - T->value) / fabs(T->value);
      f += r * r;
      if (grad)
        for (unsigned b = 0; b < n; b++) grad[b] += 2 * r * g[b] / fabs(T->value);
    }
    return f;
  }
  case CF_GOAL_PROFILE: {
    double f = 0, g[256];
    for (int k = 0; k < D->npath; k++) {
      memset(g, 0, sizeof(double) * n);
      double r = state_energy(D, D->jt[k], 2, x, grad ? g : NULL, 1.0) - D->estar[k];
      f += r * r / D->estar2;
      if (grad)
        for (unsigned b = 0; b < n; b++) grad[b] += 2 * r * g[b] / D->estar2;
    }
    return f;
  }
  }
  return 0;
}

static unsigned n_goal_constraints(const design *D) { return D->o->goal == CF_GOAL_BRANCH ? (unsigned)D->npair : 0; }
static unsigned n_budget_ineq(const design *D)
{
  return D->budget == CF_BUDGET_MAX ? 1u : 0u;
}
static unsigned n_bound_constraints(const design *D)
{
  if (D->model != CF_HMODEL_SHEET) return 0;
  unsigned m = 0;
  for (int k = 0; k < 2; k++)
    if (D->designed[k]) m += 2 * (unsigned)D->C[k].np;
  return m;
}

/* the fixed budget as two inequalities for the methods without equality constraints (MMA,
 * CCSAQ): |V - V0| <= 1e-10 V0, well inside the re-check's 1e-8 */
#define BUDGET_SLACK 1e-10

static void ineq(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data)
{
  design *D = data;
  if (grad) memset(grad, 0, (size_t)m * n * sizeof *grad);
  unsigned r = 0;
  if (D->o->goal == CF_GOAL_BRANCH) {
    double z = x[D->nc];
    for (int i = 0; i < D->npair; i++, r++) { /* (pair i: sample i / nob against its competitor i % nob) */
      double *g = grad ? grad + (size_t)r * n : NULL;
      double S = D->scale[i];
      int jt = D->jt[i / D->nob];
      if (!D->o->difference) {
        /* (z E_T - E_O) / E_T(c0) <= 0 */
        double ET = state_energy(D, jt, 2, x, g, z / S);
        double EO = state_energy(D, D->jo[i], 2, x, g, -1.0 / S);
        res[r] = (z * ET - EO) / S;
        if (g) g[D->nc] = ET / S;
      } else {
        double ET = state_energy(D, jt, 2, x, g, 1.0 / S);
        double EO = state_energy(D, D->jo[i], 2, x, g, -1.0 / S);
        res[r] = (z - (EO - ET)) / S;
        if (g) g[D->nc] = 1.0 / S;
      }
    }
  }
  unsigned nbud = n_budget_ineq(D);
  if (nbud) {
    double gv[256];
    double V = volume(D, x, grad ? gv : NULL);
    if (D->budget == CF_BUDGET_MAX) {
      res[r] = (V - D->V0) / D->V0;
      if (grad)
        for (int b = 0; b < D->nc; b++) grad[(size_t)r * n + (size_t)b] = gv[b] / D->V0;
      r++;
    } else {
      res[r] = (V - D->V0) / D->V0 - BUDGET_SLACK;
      res[r + 1] = (D->V0 - V) / D->V0 - BUDGET_SLACK;
      if (grad)
        for (int b = 0; b < D->nc; b++) {
          grad[(size_t)r * n + (size_t)b] = gv[b] / D->V0;
          grad[(size_t)(r + 1) * n + (size_t)b] = -gv[b] / D->V0;
        }
      r += 2;
    }
  }
  if (D->model == CF_HMODEL_SHEET) {
    for (int k = 0; k < 2; k++) {
      if (!D->designed[k]) continue;
      const double *c = x + D->off[k];
      for (size_t p = 0; p < D->C[k].np; p++) {
        const double *phi = D->C[k].phi + p * (size_t)D->nb;
        double h = hval(phi, c, D->nb);
        res[r] = (D->h_min - h) / D->h_max;
        res[r + 1] = (h - D->h_max) / D->h_max;
        if (grad)
          for (int b = 0; b < D->nb; b++) {
            grad[(size_t)r * n + (size_t)(D->off[k] + b)] = -phi[b] / D->h_max;
            grad[(size_t)(r + 1) * n + (size_t)(D->off[k] + b)] = phi[b] / D->h_max;
          }
        r += 2;
      }
    }
  }
  (void)m;
}

static void eqc(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data)
{
  design *D = data;
  double gv[256];
  double V = volume(D, x, grad ? gv : NULL);
  res[0] = (V - D->V0) / D->V0;
  if (grad) {
    memset(grad, 0, (size_t)m * n * sizeof *grad);
    for (int b = 0; b < D->nc; b++) grad[b] = gv[b] / D->V0;
  }
}

/* the full variables from the reduced ones (fixed budget, coefficient elim eliminated) */
static void expand(design *D, const double *y)
{
  int e = D->elim;
  double v = D->V0;
  for (int i = 0, j = 0; i < D->nfull; i++) {
    if (i == e) continue;
    D->xfull[i] = y[j++];
    if (i < D->nc) v -= D->gvol[i] * D->xfull[i];
  }
  D->xfull[e] = v / D->gvol[e];
}

/* d/dy_j of a function with full gradient gx */
static void reduce_grad(const design *D, const double *gx, double *gy)
{
  int e = D->elim;
  for (int i = 0, j = 0; i < D->nfull; i++) {
    if (i == e) continue;
    gy[j++] = gx[i] - (i < D->nc ? gx[e] * D->gvol[i] / D->gvol[e] : 0.0);
  }
}

static double objective_r(unsigned n, const double *y, double *grad, void *data)
{
  design *D = data;
  expand(D, y);
  double f = objective((unsigned)D->nfull, D->xfull, grad ? D->gfull : NULL, D);
  if (grad) reduce_grad(D, D->gfull, grad);
  (void)n;
  return f;
}

static void ineq_r(unsigned m, double *res, unsigned n, const double *y, double *grad, void *data)
{
  design *D = data;
  expand(D, y);
  unsigned m0 = m - 2, nf = (unsigned)D->nfull;
  if (m0) ineq(m0, res, nf, D->xfull, grad ? D->gbuf : NULL, D);
  if (grad)
    for (unsigned r = 0; r < m0; r++) reduce_grad(D, D->gbuf + (size_t)r * nf, grad + (size_t)r * n);
  /* the bounds of the eliminated coefficient */
  int e = D->elim;
  double s = D->h_max;
  res[m0] = (D->lbe - D->xfull[e]) / s;
  res[m0 + 1] = (D->xfull[e] - D->ube) / s;
  if (grad) {
    double ge[257], gy[257];
    memset(ge, 0, sizeof(double) * nf);
    ge[e] = 1.0;
    reduce_grad(D, ge, gy);
    for (unsigned j = 0; j < n; j++) {
      grad[(size_t)m0 * n + j] = -gy[j] / s;
      grad[(size_t)(m0 + 1) * n + j] = gy[j] / s;
    }
  }
}

/* ---------------------------------------------------------------- states */
typedef struct {
  double t;
  cf_branch branch;
  int role;
} state_spec;

static cf_status add_state(state_spec **v, int *n, int *cap, double t, cf_branch b, int role)
{
  if (*n == *cap) {
    int nc = *cap ? 2 * *cap : 32;
    state_spec *w = realloc(*v, (size_t)nc * sizeof *w);
    if (!w) return CF_ENOMEM;
    *v = w;
    *cap = nc;
  }
  (*v)[*n] = (state_spec){t, b, role};
  (*n)++;
  return CF_OK;
}

static const char *branch_name(cf_branch b) { return cf_branch_name(b); }

static cf_status fold_error(cf_diag *d, const char *what, double t, cf_branch b, const cf_energy *e, cf_status st)
{
  if (d)
    snprintf(d->msg, sizeof d->msg, "%s at t=%.17g (branch %s) is not a fold: %s, in the %s tile at s=%.17g", what, t,
             branch_name(b), cf_strerror(st), cf_side_name(e->fail_side), e->fail_s);
  return st;
}

/* the design model's name and the sizes of the bases */
static int model_coefs(const cf_design_opts *o)
{
  if (o->model == CF_HMODEL_TILE) return 1;
  if (o->model == CF_HMODEL_PROFILE) return o->coefs < 0 ? 4 : o->coefs;
  int P = o->coefs < 0 ? 2 : o->coefs;
  return (P + 1) * (P + 2) / 2;
}

void cf_design_clear(cf_design *r)
{
  for (int k = 0; k < 2; k++) {
    free(r->coef[k]);
    free(r->set[k]);
  }
  free(r->states);
  memset(r, 0, sizeof *r);
}

/* the --set value of the designed thickness of tile k */
static char *set_value(const design *D, const double *c, int k)
{
  size_t cap = 64 + 40 * (size_t)D->nb * (D->model == CF_HMODEL_SHEET ? 4 : 1);
  char *s = malloc(cap), num[32];
  if (!s) return NULL;
  size_t n = 0;
  if (D->model == CF_HMODEL_TILE) {
    cf_fmt17(c[0], num);
    n += (size_t)snprintf(s + n, cap - n, "%s", num);
  } else if (D->model == CF_HMODEL_PROFILE) {
    n += (size_t)snprintf(s + n, cap - n, "{bernstein: [");
    for (int b = 0; b < D->nb; b++) {
      cf_fmt17(c[b], num);
      n += (size_t)snprintf(s + n, cap - n, "%s%s", b ? ", " : "", num);
    }
    n += (size_t)snprintf(s + n, cap - n, "]}");
  } else {
    char X[96], Y[96], a[32], b2[32];
    cf_fmt17(D->box[k][0], a);
    cf_fmt17(D->box[k][1], b2);
    snprintf(X, sizeof X, "((x-(%s))/%s)", a, b2);
    cf_fmt17(D->box[k][2], a);
    cf_fmt17(D->box[k][3], b2);
    snprintf(Y, sizeof Y, "((y-(%s))/%s)", a, b2);
    n += (size_t)snprintf(s + n, cap - n, "{sheet: \"");
    int P = D->o->coefs < 0 ? 2 : D->o->coefs, b = 0;
    for (int deg = 0; deg <= P; deg++)
      for (int j = 0; j <= deg; j++, b++) {
        cf_fmt17(c[b], num);
        n += (size_t)snprintf(s + n, cap - n, "%s(%s)", b ? " + " : "", num);
        if (deg - j > 0) n += (size_t)snprintf(s + n, cap - n, "*%s^%d", X, deg - j);
        if (j > 0) n += (size_t)snprintf(s + n, cap - n, "*%s^%d", Y, j);
      }
    n += (size_t)snprintf(s + n, cap - n, "\"}");
  }
  if (n >= cap) {
    free(s);
    return NULL;
  }
  return s;
}

static cf_status apply_tile(const cf_design *r, int k, cf_tile *t, const cf_problem *p)
{
  cf_field_free(t->h);
  cf_field_free(t->hx);
  t->h = t->hx = NULL;
  t->h_given = 1;
  const double *c = r->coef[k];
  if (strcmp(r->model_name, "tile") == 0) {
    t->thickness = c[0];
    return CF_OK;
  }
  if (strncmp(r->model_name, "profile", 7) == 0)
    return cf_field_bernstein((size_t)r->nb, c, p->crease.s1, p->crease.s2, &t->h);
  /* sheet: the expression of set[k] without its {sheet: "..."} wrapper */
  const char *q = strchr(r->set[k], '"');
  if (!q) return CF_EINVAL;
  size_t len = strlen(q + 1);
  char *e = malloc(len);
  if (!e) return CF_ENOMEM;
  memcpy(e, q + 1, len - 2); /* drop the closing "} */
  e[len - 2] = 0;
  cf_status st = cf_field_expr(e, "xy", &t->hx, NULL, 0);
  free(e);
  return st;
}

cf_status cf_design_apply(const cf_problem *p, const cf_design *r, cf_problem *out)
{
  cf_status st = cf_problem_clone(p, out);
  if (st != CF_OK) return st;
  for (int k = 0; k < 2 && st == CF_OK; k++)
    if (r->designed[k]) st = apply_tile(r, k, &out->tile[k], p);
  if (st != CF_OK) cf_problem_clear(out);
  return st;
}

/* one state: the engine on a copy of p in that branch, and its recorded nodes */
static cf_status record_state(const cf_problem *p, double t, cf_branch b, int nodes, cf_qnodes rec[2],
                              cf_energy *before, cf_energy *unit)
{
  cf_problem q;
  cf_status st = cf_problem_clone(p, &q);
  if (st != CF_OK) return st;
  q.branch = b;
  q.t = t;
  cf_plan *pl = NULL;
  st = cf_plan_alloc(&q, &pl);
  if (st == CF_OK) st = cf_plan_energy(pl, t, before);
  if (st == CF_OK) st = cf_plan_record(pl, t, nodes, rec, unit);
  if (st != CF_OK && st != before->status) *before = *unit;
  cf_plan_free(pl);
  cf_problem_clear(&q);
  return st;
}

static cf_status engine_energy(const cf_problem *p, double t, cf_branch b, cf_energy *e)
{
  cf_problem q;
  cf_status st = cf_problem_clone(p, &q);
  if (st != CF_OK) return st;
  q.branch = b;
  q.t = t;
  cf_plan *pl = NULL;
  st = cf_plan_alloc(&q, &pl);
  if (st == CF_OK) st = cf_plan_energy(pl, t, e);
  cf_plan_free(pl);
  cf_problem_clear(&q);
  return st;
}

/* the thickness of the file's tile k at a recorded node point (for its volume) */
static double file_h(const cf_problem *p, int k, double s, const double x[2])
{
  const cf_tile *t = &p->tile[k];
  double d[3];
  if (t->h) {
    cf_field_eval(t->h, s, p->t, 0, d);
    return d[0];
  }
  if (t->hx) {
    cf_field_eval(t->hx, x[0], x[1], 0, d);
    return d[0];
  }
  return t->thickness;
}

/* volume of the file's thickness and area of tile k from recorded nodes (NU points per ruling) */
static void file_volume(const cf_problem *p, int k, const cf_qnodes *q, double *V, double *A)
{
  *V = *A = 0;
  for (size_t i = 0; i < q->n; i++) {
    const cf_qnode *n = &q->v[i];
    for (int j = 0; j < NU; j++) {
      double v = cf_ruling_v(n->A, n->B, n->L, gu_x[j]), J = n->A + n->B * v;
      double x[2] = {n->x0[0] + v * n->dir[0], n->x0[1] + v * n->dir[1]};
      double w = n->w * n->L * gu_w[j] * J * J;
      *A += w;
      *V += w * file_h(p, k, n->s, x);
    }
  }
}

static void design_free(design *D)
{
  if (D->E)
    for (int j = 0; j < D->ns; j++)
      for (int k = 0; k < KMAX; k++) pts_free(&D->E[j][k]);
  for (int k = 0; k < KMAX; k++) pts_free(&D->V[k]);
  for (int k = 0; k < 2; k++) pts_free(&D->C[k]);
  if (D->B)
    for (int j = 0; j < D->ns; j++)
      for (int k = 0; k < 2; k++) pts_free(&D->B[j][k]);
  free(D->B);
  free(D->E);
  free(D->sel);
  free(D->fixed);
  free(D->jt);
  free(D->jo);
  free(D->scale);
  free(D->jtarget);
  free(D->estar);
  free(D->gbuf);
}

/* the branch goal's margin, the least over the path's samples and their competitors; into *least
 * (unless NULL) the competitor (its index in ob[]) of the first least */
static double branch_margin(const cf_design_opts *o, const design *D, const double (*E)[3], int *least)
{
  double m = INFINITY;
  for (int i = 0; i < D->npair; i++) {
    double ET = E[D->jt[i / D->nob]][2], EO = E[D->jo[i]][2];
    double v = o->difference ? EO - ET : EO / ET;
    if (v < m) {
      m = v;
      if (least) *least = i % D->nob;
    }
  }
  return m;
}

static double goal_from(const cf_design_opts *o, const design *D, const double (*E)[3], const double *tv, double *worst)
{
  /* branch: min ratio (or difference) over the path; stiffness: rms relative residual (worst in
   * *worst); profile: rms of (E - E*) relative to the rms of E* */
  *worst = 0;
  if (o->goal == CF_GOAL_BRANCH) {
    return branch_margin(o, D, E, NULL);
  }
  if (o->goal == CF_GOAL_STIFFNESS) {
    double f = 0;
    for (int i = 0; i < o->ntargets; i++) {
      double r = fabs(tv[i] - o->targets[i].value) / fabs(o->targets[i].value);
      f += r * r;
      if (r > *worst) *worst = r;
    }
    return sqrt(f / o->ntargets);
  }
  double f = 0;
  for (int k = 0; k < D->npath; k++) f += cf_sq(E[D->jt[k]][2] - D->estar[k]);
  return sqrt(f / D->estar2);
}

/* the targets' values from the energies of every state (engine or model) */
static void targets_from(const cf_design_opts *o, const design *D, const double (*E)[3], double *tv)
{
  for (int i = 0; i < o->ntargets; i++) {
    const cf_design_target *T = &o->targets[i];
    int j = D->jtarget[i];
    if (!T->slope) {
      tv[i] = E[j][T->tile];
    } else {
      double d = D->delta[i];
      tv[i] = (8 * (E[j + 2][T->tile] - E[j + 1][T->tile]) - (E[j + 3][T->tile] - E[j][T->tile])) / (12 * d);
    }
  }
}

/* ---------------------------------------------------------------- the run */
/* What the phases of cf_design_run hand on to each other: the model D (what the optimiser's
 * callbacks see) and the driver's plan, start and report. */
typedef struct {
  design D;
  cf_design *r;
  cf_diag *d;
  double T0;                       /* the run's start (its timings) */
  int P;                           /* sheet: the polynomial degree */
  double t1;                       /* the path's end, the volume state's time */
  cf_branch tb, ob[3];             /* the target branch and the others (D.nob of them) */
  int ob_least;                    /* the competitor of the least margin after the design (ob[]) */
  cf_field *estar;                 /* profile goal: E*(t) */
  state_spec *ss;                  /* the states; ss[0] is the volume state */
  int nss, nodes, nvar;            /* nodes: per panel of the recording; nvar: nc and z */
  double Vfile, Afile, hmean;      /* the file's volume and area of the designed tiles; the start's h */
  double hstart[KMAX];             /* the start's thickness per piece (hmean unless a model says) */
  double Atile[2];                 /* the designed tiles' areas (the volume state's nodes) */
  double x[257], lb[257], ub[257]; /* the variables (the start, then the optimum) and their bounds */
} run;

static void run_free(run *R)
{
  cf_field_free(R->estar);
  free(R->ss);
  design_free(&R->D);
}

/* the request's fault into d, and CF_EINVAL out of the phase that found it */
#define BAD(d, ...)                                          \
  do {                                                       \
    if (d) snprintf((d)->msg, sizeof (d)->msg, __VA_ARGS__); \
    return CF_EINVAL;                                        \
  } while (0)

/* the thickness bounds (default 0.2 and 5 times h0), the path (its end t unless given) and the
 * target branch (b unless given), for every kind of model */
static cf_status check_span(run *R, double h0, double t, cf_branch b)
{
  design *D = &R->D;
  const cf_design_opts *o = D->o;
  cf_diag *d = R->d;
  D->h_min = isnan(o->h_min) ? 0.2 * h0 : o->h_min;
  D->h_max = isnan(o->h_max) ? 5 * h0 : o->h_max;
  if (!(D->h_min > 0) || !(D->h_max >= D->h_min) || !isfinite(D->h_max))
    BAD(d, "thickness bounds [%g, %g]; expected 0 < h_min <= h_max", D->h_min, D->h_max);
  R->t1 = isnan(o->t1) ? t : o->t1;
  if (!isfinite(o->t0) || !isfinite(R->t1) || o->path_n < 1 || o->path_n > 4096)
    BAD(d, "path t0=%g t1=%g with %d samples; expected finite times and 1 to 4096 samples", o->t0, R->t1, o->path_n);
  int target = o->target < 0 ? (int)b : o->target;
  if ((target == CF_BRANCH_AB || target == CF_BRANCH_BA) && !(R->D.p && cf_crease_two_sheets(&R->D.p->crease)))
    BAD(d, "target branch %s needs two sheets (tiles.right.reference); expected A or B", cf_branch_name((cf_branch)target));
  /* the competitors: on one sheet the other branch; on two every other (each tile's letter is
   * its own: for AB the branches A and B change one tile, BA both, and any of them can be the
   * cheaper; in the order of their values) */
  R->tb = (cf_branch)target;
  R->D.nob = 0;
  if (R->D.p && cf_crease_two_sheets(&R->D.p->crease)) { /* (p: a crease's; NULL for a structure's pieces) */
    for (int b2 = CF_BRANCH_A; b2 <= CF_BRANCH_BA; b2++)
      if (b2 != target) R->ob[R->D.nob++] = (cf_branch)b2;
  } else
    R->ob[R->D.nob++] = cf_branch_other((cf_branch)target);
  return CF_OK;
}

/* the request on its face (the basis, the tiles, the thickness bounds, the path) and the model's
 * settings that follow from it into D */
static cf_status check_request(run *R, const cf_problem *p, const cf_design_opts *o)
{
  design *D = &R->D;
  cf_diag *d = R->d;
  D->p = p;
  D->o = o;
  D->model = o->model;
  D->K = 2;
  D->xtol_rel = o->xtol_rel, D->ftol_rel = o->ftol_rel;
  D->nb = model_coefs(o);
  R->P = o->coefs < 0 ? 2 : o->coefs;
  if (o->model == CF_HMODEL_PROFILE && (D->nb < 1 || D->nb > 64)) BAD(d, "%d profile coefficients; expected 1 to 64", D->nb);
  if (o->model == CF_HMODEL_SHEET && (R->P < 0 || R->P > 6)) BAD(d, "sheet polynomial degree %d; expected 0 to 6", R->P);
  if (!(o->tiles & 3)) BAD(d, "no tile to design; expected left, right or both");
  for (int k = 0; k < 2; k++) D->designed[k] = (o->tiles >> k) & 1;
  return check_span(R, p->thickness, p->t, p->branch);
}

/* the goal on its face (the stiffness targets, the profile's expression into R->estar) and the
 * budget it implies: fixed for the branch goal, none for the others, unless asked; an equality
 * only for the algorithms that take one */
static cf_status check_goal(run *R)
{
  design *D = &R->D;
  const cf_design_opts *o = D->o;
  cf_diag *d = R->d;
  /* what another goal reads is refused, never ignored (the run was the same as without it: the
   * --goal was likely forgotten) */
  if (o->goal != CF_GOAL_STIFFNESS && o->ntargets > 0)
    BAD(d, "--target is read by --goal stiffness, and this design's goal is %s; expected --goal stiffness with it",
        o->goal == CF_GOAL_BRANCH ? "branch" : "profile");
  if (o->goal != CF_GOAL_PROFILE && o->profile)
    BAD(d, "--profile is read by --goal profile, and this design's goal is %s; expected --goal profile with it",
        o->goal == CF_GOAL_BRANCH ? "branch" : "stiffness");
  if (o->goal != CF_GOAL_STIFFNESS && o->goal_tol != 1e-6) /* (1e-6: the default, cf_design_opts_default) */
    BAD(d, "--goal-tol is the stiffness goal's tolerance, and this design's goal is %s; expected --goal stiffness with it",
        o->goal == CF_GOAL_BRANCH ? "branch" : "profile");
  if (o->goal != CF_GOAL_BRANCH && o->difference)
    BAD(d, "--margin difference is the branch goal's margin, and this design's goal is %s; expected --goal branch with it",
        o->goal == CF_GOAL_STIFFNESS ? "stiffness" : "profile");
  if (o->goal == CF_GOAL_STIFFNESS) {
    if (o->ntargets < 1) BAD(d, "the stiffness goal has no targets; expected at least one --target");
    for (int i = 0; i < o->ntargets; i++)
      if (!isfinite(o->targets[i].value) || !isfinite(o->targets[i].t) ||
          (!o->targets[i].slope && !(o->targets[i].value > 0)) || o->targets[i].value == 0)
        BAD(d, "target %d: %s = %g at t=%g; expected a finite %s", i + 1, o->targets[i].slope ? "slope" : "energy",
            o->targets[i].value, o->targets[i].t, o->targets[i].slope ? "nonzero slope" : "energy > 0 (energies are never negative)");
  }
  if (o->goal == CF_GOAL_PROFILE) {
    if (!o->profile) BAD(d, "the profile goal has no target profile; expected --profile EXPR (an expression in t)");
    char err[256];
    if (cf_field_expr(o->profile, "t", &R->estar, err, sizeof err) != CF_OK)
      BAD(d, "bad target profile \"%s\": %s; expected an expression in t", o->profile, err);
  }
  D->budget = o->budget == CF_BUDGET_DEFAULT ? (o->goal == CF_GOAL_BRANCH ? CF_BUDGET_FIXED : CF_BUDGET_NONE) : (int)o->budget;
  int alg_eq = strcmp(o->algorithm, "LD_SLSQP") == 0 || strcmp(o->algorithm, "LN_COBYLA") == 0 ||
               strncmp(o->algorithm, "AUGLAG", 6) == 0;
  D->eq_budget = D->budget == CF_BUDGET_FIXED && alg_eq;
  return CF_OK;
}

/* the states the goal needs, in order: the volume state (t1, target branch), each path sample in
 * the target branch (and, for the branch goal, the competing one) with E* there for the profile
 * goal, then each stiffness target's time (four around it for a slope) */
static cf_status plan_states(run *R)
{
  design *D = &R->D;
  const cf_design_opts *o = D->o;
  int cap = 0;
  cf_status st = CF_OK;
  int npath = o->goal == CF_GOAL_STIFFNESS ? 0 : o->path_n;
  D->npath = npath;
  D->jt = calloc((size_t)npath + 1, sizeof *D->jt);
  D->npair = o->goal == CF_GOAL_BRANCH ? npath * D->nob : 0;
  D->jo = calloc((size_t)D->npair + 1, sizeof *D->jo);
  D->scale = calloc((size_t)D->npair + 1, sizeof *D->scale);
  D->jtarget = calloc((size_t)o->ntargets + 1, sizeof *D->jtarget);
  D->estar = calloc((size_t)npath + 1, sizeof *D->estar);
  if (!D->jt || !D->jo || !D->scale || !D->jtarget || !D->estar) st = CF_ENOMEM;
  if (st == CF_OK) st = add_state(&R->ss, &R->nss, &cap, R->t1, R->tb, 0);
  for (int k = 0; k < npath && st == CF_OK; k++) {
    double t = o->t0 + (R->t1 - o->t0) * (k + 1) / npath;
    D->jt[k] = R->nss;
    st = add_state(&R->ss, &R->nss, &cap, t, R->tb, 0);
    for (int c = 0; st == CF_OK && o->goal == CF_GOAL_BRANCH && c < D->nob; c++) {
      D->jo[k * D->nob + c] = R->nss;
      st = add_state(&R->ss, &R->nss, &cap, t, R->ob[c], 1);
    }
    if (R->estar) {
      double v[3];
      cf_field_eval(R->estar, t, t, 0, v);
      D->estar[k] = v[0];
      D->estar2 += v[0] * v[0];
      if (!isfinite(v[0]) || v[0] < 0) BAD(R->d, "target profile E*(t=%g) = %g; expected a finite energy >= 0", t, v[0]);
    }
  }
  if (o->goal == CF_GOAL_PROFILE && !(D->estar2 > 0)) BAD(R->d, "the target profile is 0 along the whole path; expected some energy");
  for (int i = 0; i < o->ntargets && st == CF_OK && o->goal == CF_GOAL_STIFFNESS; i++) {
    const cf_design_target *T = &o->targets[i];
    D->jtarget[i] = R->nss;
    if (!T->slope) {
      st = add_state(&R->ss, &R->nss, &cap, T->t, R->tb, 3);
    } else {
      double dl = 1e-3 * fmax(1.0, fabs(T->t));
      D->delta[i] = dl;
      for (int q = 0; q < 4 && st == CF_OK; q++)
        st = add_state(&R->ss, &R->nss, &cap, T->t + (q == 0 ? -2 : q == 1 ? -1 : q == 2 ? 1 : 2) * dl, R->tb, 2);
    }
  }
  return st;
}

/* room for each state: its recorded weights and fixed energies in D, its report in r */
static cf_status alloc_states(run *R)
{
  design *D = &R->D;
  D->ns = R->nss;
  D->E = calloc((size_t)R->nss, sizeof *D->E);
  D->fixed = calloc((size_t)R->nss, sizeof *D->fixed);
  R->r->states = calloc((size_t)R->nss, sizeof *R->r->states);
  return !D->E || !D->fixed || !R->r->states ? CF_ENOMEM : CF_OK;
}

/* tile k's box on the flat sheet (its crease points and ruling ends), the sheet basis's centre
 * and half-widths */
static void tile_box(design *D, int k, const cf_qnodes *q)
{
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (size_t i = 0; i < q->n; i++) {
    const cf_qnode *n = &q->v[i];
    for (int e = 0; e < 2; e++) {
      double x = n->x0[0] + e * n->vt * n->dir[0], y = n->x0[1] + e * n->vt * n->dir[1];
      lo[0] = fmin(lo[0], x), hi[0] = fmax(hi[0], x);
      lo[1] = fmin(lo[1], y), hi[1] = fmax(hi[1], y);
    }
  }
  for (int a = 0; a < 2; a++) {
    D->box[k][2 * a] = 0.5 * (lo[a] + hi[a]);
    D->box[k][2 * a + 1] = fmax(0.5 * (hi[a] - lo[a]), 1e-12);
  }
}

/* bound test points of tile k: nu evenly spaced u from 0 to 1 on every ruling of the nodes q (the
 * sheet model's check points: NCHECK_U; a dense test's: 17); only their basis rows (phi) */
static cf_status ruling_points(const design *D, int k, const cf_qnodes *q, int nu, pts *C)
{
  C->np = q->n * (size_t)nu;
  C->phi = malloc((C->np + 1) * (size_t)D->nb * sizeof *C->phi);
  if (!C->phi) return CF_ENOMEM;
  for (size_t i = 0; i < q->n; i++)
    for (int u = 0; u < nu; u++) {
      const cf_qnode *n = &q->v[i];
      double v = cf_ruling_v(n->A, n->B, n->L, (double)u / (nu - 1));
      double x[2] = {n->x0[0] + v * n->dir[0], n->x0[1] + v * n->dir[1]};
      basis(D, k, n->s, x, C->phi + (i * (size_t)nu + (size_t)u) * (size_t)D->nb);
    }
  return CF_OK;
}

/* what the volume state's nodes give each designed tile: the file's volume and area, the tile's
 * box (before any basis row: the sheet basis needs it), the volume weights and the sheet model's
 * bound check points */
static cf_status volume_state(run *R, const cf_qnodes rec[2])
{
  design *D = &R->D;
  for (int k = 0; k < 2; k++) {
    if (!D->designed[k]) continue;
    double V, A;
    file_volume(D->p, k, &rec[k], &V, &A);
    R->Vfile += V;
    R->Afile += A;
    R->Atile[k] = A;
    tile_box(D, k, &rec[k]);
    cf_status st = make_pts(D, k, &rec[k], 1, &D->V[k]);
    if (st == CF_OK && D->model == CF_HMODEL_SHEET) st = ruling_points(D, k, &rec[k], NCHECK_U, &D->C[k]);
    if (st != CF_OK) return st;
  }
  return CF_OK;
}

/* every state recorded once with unit thickness: its engine energies (the file's, "before"; the
 * undesigned tiles' fixed ones) and its nodes' energy weights */
static int sheet_moves(const design *D, int k);

static cf_status record_states(run *R)
{
  design *D = &R->D;
  const cf_design_opts *o = D->o;
  cf_design *r = R->r;
  R->nodes = o->nodes > 0 ? o->nodes : D->p->quad.nodes;
  if (o->nodes <= 0 && o->model == CF_HMODEL_PROFILE) R->nodes = (int)fmin(64, fmax(R->nodes, (3 * (D->nb - 1) + 2) / 2 + 8));
  if (o->nodes <= 0 && o->model == CF_HMODEL_SHEET) R->nodes = (int)fmin(64, R->nodes + 3 * R->P);
  cf_qnodes rec[2] = {{0}, {0}};
  cf_status st = CF_OK;
  for (int j = 0; j < R->nss && st == CF_OK; j++) {
    const state_spec *s = &R->ss[j];
    cf_energy before, unit;
    st = record_state(D->p, s->t, s->branch, R->nodes, rec, &before, &unit);
    if (st != CF_OK) {
      fold_error(R->d, j == 0 ? "the design state" : s->role == 1 ? "the competing branch" : "a state of the path", s->t,
                 s->branch, &before, st);
      break;
    }
    if (o->model == CF_HMODEL_SHEET && before.nstraight > 0) {
      /* the sheet model's bounds are checked on the rulings of the curved parts, and a planar
       * tile has none: its h(x, y) would go unchecked (found by review) */
      if (R->d)
        snprintf(R->d->msg, sizeof R->d->msg, "the crease has a straight segment at t=%g (s in [%.9g, %.9g], planar tiles), "
                 "where the sheet model's thickness would not be checked; expected --model tile or profile", s->t,
                 before.straight[0][0], before.straight[0][1]);
      st = CF_EINVAL;
      break;
    }
    cf_design_state *rs = &r->states[j];
    rs->t = s->t;
    rs->branch = s->branch;
    rs->role = s->role;
    for (int k = 0; k < 2; k++) rs->before[k] = before.tile[k].energy;
    rs->before[2] = before.total;
    for (int k = 0; k < 2; k++) D->fixed[j][k] = before.tile[k].energy;
    if (j == 0) st = volume_state(R, rec);
    for (int k = 0; k < 2 && st == CF_OK; k++)
      if (D->designed[k]) st = make_pts(D, k, &rec[k], 0, &D->E[j][k]);
    /* a sheet that moves with t: this state's own tile holds h(x, y) too, its bounds tested at 17
     * points on each of its rulings (as the volume state's) */
    for (int k = 0; k < 2 && st == CF_OK && o->model == CF_HMODEL_SHEET; k++)
      if (D->designed[k] && sheet_moves(D, k)) {
        if (!D->B && !(D->B = calloc((size_t)R->nss, sizeof *D->B))) st = CF_ENOMEM;
        if (st == CF_OK) st = ruling_points(D, k, &rec[k], 17, &D->B[j][k]);
      }
    r->nodes += (long)(rec[0].n + rec[1].n);
  }
  free(rec[0].v);
  free(rec[1].v);
  return st;
}

/* the design variables: each designed tile's coefficients, then (branch goal) the margin z */
static cf_status count_variables(run *R)
{
  design *D = &R->D;
  D->nc = 0;
  for (int k = 0; k < D->K; k++) {
    D->off[k] = D->nc;
    D->nc += D->designed[k] * D->nb;
  }
  R->nvar = D->nc + (D->o->goal == CF_GOAL_BRANCH);
  if (R->nvar > 256) BAD(R->d, "%d design variables; expected at most 256", R->nvar);
  return CF_OK;
}

/* the budget V0 (the file's volume unless given) against what the bounds can hold, and the
 * start's thickness: the file's mean, or the budget's when it is fixed or below the file's */
static cf_status set_budget(run *R)
{
  design *D = &R->D;
  const cf_design_opts *o = D->o;
  cf_design *r = R->r;
  double Vfile = R->Vfile, Afile = R->Afile;
  D->V0 = isnan(o->volume) ? Vfile : o->volume;
  r->volume_before = Vfile;
  r->volume_target = D->budget == CF_BUDGET_NONE ? (double)NAN : D->V0;
  R->hmean = Vfile / Afile;
  if (D->budget != CF_BUDGET_NONE) {
    if (!(D->V0 > 0) || !isfinite(D->V0)) BAD(R->d, "volume budget %g; expected > 0", D->V0);
    if (D->V0 < D->h_min * Afile * (1 - 1e-12))
      BAD(R->d, "the volume budget %.6g is below h_min x area = %.6g x %.6g = %.6g: no thickness >= h_min fits; expected a larger "
          "budget or a smaller h_min",
          D->V0, D->h_min, Afile, D->h_min * Afile);
    if (D->budget == CF_BUDGET_FIXED && D->V0 > D->h_max * Afile * (1 + 1e-12))
      BAD(R->d, "the volume budget %.6g is above h_max x area = %.6g x %.6g = %.6g: it cannot be used up; expected a smaller "
          "budget or a larger h_max",
          D->V0, D->h_max, Afile, D->h_max * Afile);
    if (D->budget == CF_BUDGET_FIXED || D->V0 < Vfile) R->hmean = D->V0 / Afile;
  }
  R->hmean = fmin(fmax(R->hmean, D->h_min), D->h_max);
  for (int k = 0; k < KMAX; k++) R->hstart[k] = R->hmean;
  return CF_OK;
}

/* branch goal: z starts at the margin of the uniform start, a feasible point; each constraint is
 * scaled by the target branch's energy there (the difference: by the largest of them) */
static cf_status branch_start(run *R)
{
  design *D = &R->D;
  const cf_design_opts *o = D->o;
  double m = INFINITY;
  for (int i = 0; i < D->npair; i++) {
    int jt = D->jt[i / D->nob];
    double ET = state_energy(D, jt, 2, R->x, NULL, 0), EO = state_energy(D, D->jo[i], 2, R->x, NULL, 0);
    if (!(ET > 0)) BAD(R->d, "the target branch has no energy at t=%g; expected a folded state", R->r->states[jt].t);
    D->scale[i] = ET;
    double v = o->difference ? EO - ET : EO / ET;
    if (v < m) m = v;
  }
  if (o->difference) {
    double S = 0;
    for (int i = 0; i < D->npair; i++) S = fmax(S, D->scale[i]);
    for (int i = 0; i < D->npair; i++) D->scale[i] = S;
  }
  R->x[D->nc] = m;
  R->lb[D->nc] = o->difference ? -HUGE_VAL : 0;
  R->ub[D->nc] = HUGE_VAL;
  return CF_OK;
}

/* the start: a uniform thickness hmean (a sheet: its constant term, the others 0) and the bounds
 * (a sheet's higher terms within the bounds' span) */
static cf_status set_start(run *R)
{
  design *D = &R->D;
  for (int k = 0; k < D->K; k++) {
    if (!D->designed[k]) continue;
    for (int b = 0; b < D->nb; b++) {
      int i = D->off[k] + b;
      if (D->model == CF_HMODEL_SHEET) {
        R->x[i] = b == 0 ? R->hmean : 0;
        R->lb[i] = b == 0 ? D->h_min : -(D->h_max - D->h_min);
        R->ub[i] = b == 0 ? D->h_max : D->h_max - D->h_min;
      } else {
        R->x[i] = R->hstart[k];
        R->lb[i] = D->h_min;
        R->ub[i] = D->h_max;
      }
    }
  }
  return D->o->goal == CF_GOAL_BRANCH ? branch_start(R) : CF_OK;
}

/* The stiffness and profile goals without a budget: the start scaled first along the line of the
 * file's thickness.  Every designed h times lambda multiplies the designed tiles' energies by mu =
 * lambda^3 (E is linear in h^3), so the misfit is exactly a quadratic in mu, fitted from mu = 0, 1
 * and 8, and its least mu within the bounds is the start.  (From the file's thickness a target 1e4
 * times below reach left SLSQP at its start after one evaluation, "failure", and the report named
 * the start as the best.)  The tile and profile models: their coefficients are h's bounds. */
static void scale_start(run *R)
{
  design *D = &R->D;
  const cf_design_opts *o = D->o;
  if (o->goal == CF_GOAL_BRANCH || D->budget != CF_BUDGET_NONE || D->model == CF_HMODEL_SHEET) return;
  double lo = 0, hi = INFINITY, y[257];
  for (int i = 0; i < D->nc; i++) {
    if (!(R->x[i] > 0)) return;
    lo = fmax(lo, R->lb[i] / R->x[i]), hi = fmin(hi, R->ub[i] / R->x[i]);
  }
  if (!(lo <= hi) || !(hi > 0)) return;
  long evals = D->evals;
  double f[3], mus[3] = {0, 1, 8};
  for (int k = 0; k < 3; k++) {
    for (int i = 0; i < D->nc; i++) y[i] = cbrt(mus[k]) * R->x[i];
    f[k] = objective((unsigned)D->nc, y, NULL, D);
  }
  D->evals = evals; /* (the line's evaluations are not the optimiser's) */
  /* f(mu) = c + b mu + a mu^2 through (0, f0), (1, f1), (8, f8) */
  double c = f[0], a = (f[2] - c - 8 * (f[1] - c)) / 56, b = f[1] - c - a;
  if (!(a > 0) || !isfinite(b)) return;
  double mu = fmin(fmax(-b / (2 * a), lo * lo * lo), hi * hi * hi), lam = cbrt(mu);
  for (int i = 0; i < D->nc; i++) y[i] = lam * R->x[i];
  double fy = objective((unsigned)D->nc, y, NULL, D);
  D->evals = evals;
  if (!(fy < f[1])) return;
  for (int i = 0; i < D->nc; i++) R->x[i] = fmin(fmax(y[i], R->lb[i]), R->ub[i]);
}

/* the volume state recorded again with another rule (8 nodes more, or fewer near the cap of 64):
 * the dense checks do not reuse the model's own nodes */
static cf_status second_rule(const cf_problem *p, const run *R, cf_qnodes rc[2])
{
  cf_energy b2, u2;
  int n2 = R->nodes + 8 <= 64 ? R->nodes + 8 : R->nodes - 8;
  return record_state(p, R->ss[0].t, R->ss[0].branch, n2, rc, &b2, &u2);
}

/* the sheet model's bounds hold at check points; after each solve a denser set (17 points on
 * every ruling of a second rule) is tested and its violators join the check points */
static cf_status dense_points(run *R, pts dense[2])
{
  design *D = &R->D;
  if (D->model != CF_HMODEL_SHEET) return CF_OK;
  cf_qnodes rc[2] = {{0}, {0}};
  cf_status st = second_rule(D->p, R, rc);
  for (int k = 0; k < 2 && st == CF_OK; k++)
    if (D->designed[k]) st = ruling_points(D, k, &rc[k], 17, &dense[k]);
  free(rc[0].v);
  free(rc[1].v);
  return st;
}

/* the gradients (objective and constraints) against central differences at the start, the worst
 * relative to the largest of its row into r->gradient_error */
static cf_status check_gradients(run *R)
{
  design *D = &R->D;
  int nvar = R->nvar;
  const double *x = R->x;
  unsigned mi = n_goal_constraints(D) + n_budget_ineq(D) + n_bound_constraints(D);
  double *J = malloc(sizeof(double) * (size_t)(mi + 1) * (size_t)nvar), *cp = malloc(sizeof(double) * (mi + 1)),
         *cm = malloc(sizeof(double) * (mi + 1)), *c0 = malloc(sizeof(double) * (mi + 1));
  double g[257], xp[257], worst = 0;
  cf_status st = CF_OK;
  if (!J || !cp || !cm || !c0) st = CF_ENOMEM;
  if (st == CF_OK) {
    objective((unsigned)nvar, x, g, D);
    if (mi) ineq(mi, c0, (unsigned)nvar, x, J, D);
    for (int i = 0; i < nvar; i++) {
      memcpy(xp, x, sizeof(double) * (size_t)nvar);
      double hh = 1e-6 * fmax(fabs(x[i]), R->hmean);
      xp[i] = x[i] + hh;
      double fp = objective((unsigned)nvar, xp, NULL, D);
      if (mi) ineq(mi, cp, (unsigned)nvar, xp, NULL, D);
      xp[i] = x[i] - hh;
      double fm = objective((unsigned)nvar, xp, NULL, D);
      if (mi) ineq(mi, cm, (unsigned)nvar, xp, NULL, D);
      double gm = 0;
      for (int b = 0; b < nvar; b++) gm = fmax(gm, fabs(g[b]));
      worst = fmax(worst, fabs((fp - fm) / (2 * hh) - g[i]) / fmax(gm, 1e-300));
      for (unsigned r2 = 0; r2 < mi; r2++) {
        double rm = 0;
        for (int b = 0; b < nvar; b++) rm = fmax(rm, fabs(J[(size_t)r2 * (size_t)nvar + (size_t)b]));
        if (rm > 0) worst = fmax(worst, fabs((cp[r2] - cm[r2]) / (2 * hh) - J[(size_t)r2 * (size_t)nvar + (size_t)i]) / rm);
      }
    }
    R->r->gradient_error = worst;
  }
  free(J);
  free(cp);
  free(cm);
  free(c0);
  return st;
}

/* a fixed budget for MMA and CCSAQ: the coefficient of the largest volume weight is eliminated
 * (see design.elim); q becomes the reduced problem, y, ly, uy its start and bounds */
static cf_status eliminate(run *R, cf_nlopt_problem *q, double *y, double *ly, double *uy)
{
  design *D = &R->D;
  double gv[257];
  memset(gv, 0, sizeof gv);
  (void)volume(D, R->x, gv);
  int e = 0;
  for (int i = 1; i < D->nc; i++)
    if (fabs(gv[i]) > fabs(gv[e])) e = i;
  D->elim = e;
  memcpy(D->gvol, gv, sizeof gv);
  D->lbe = R->lb[e];
  D->ube = R->ub[e];
  free(D->gbuf);
  D->gbuf = malloc(sizeof(double) * (size_t)R->nvar * (q->m_ineq + 1));
  if (!D->gbuf) return CF_ENOMEM;
  for (int i = 0, j = 0; i < R->nvar; i++) {
    if (i == e) continue;
    y[j] = R->x[i], ly[j] = R->lb[i], uy[j] = R->ub[i];
    j++;
  }
  q->n = (unsigned)(R->nvar - 1);
  q->m_ineq += 2;
  q->lb = ly;
  q->ub = uy;
  q->objective = objective_r;
  q->ineq = ineq_r;
  return CF_OK;
}

/* the full variables after a reduced solve.  MMA and CCSAQ stop at ftol with the eliminated
 * coefficient's bounds (inequalities to them) possibly missed by ~1e-5: clamp it and move the
 * volume it leaves to the others, within their bounds (the budget is linear, so this is exact) */
static void restore_eliminated(run *R, const double *y)
{
  design *D = &R->D;
  double *x = R->x;
  expand(D, y);
  memcpy(x, D->xfull, sizeof(double) * (size_t)R->nvar);
  int e = D->elim;
  double xe = fmin(fmax(x[e], D->lbe), D->ube), need = D->gvol[e] * (x[e] - xe);
  x[e] = xe;
  for (int i = 0; i < D->nc && need != 0; i++) {
    if (i == e || D->gvol[i] <= 0) continue;
    double dx = need / D->gvol[i], xi = fmin(fmax(x[i] + dx, R->lb[i]), R->ub[i]);
    need -= D->gvol[i] * (xi - x[i]);
    x[i] = xi;
  }
}

/* tile k's flat sheet moves with t (design mode: its reference crease follows from gamma and the
 * folded kappa at each state), so the volume state's tile does not cover the others' */
static int sheet_moves(const design *D, int k)
{
  cf_crease view;
  return D->p && cf_crease_side(&D->p->crease, k, &view)->gamma != NULL;
}

/* the dense test: the points that violate the bounds (beyond 1e-12 h_max) become check points;
 * their number into *added.  The points: the dense set on the volume state's tile, and where the
 * sheet moves with t every state's own energy points (h(x, y) is read there too: a polynomial
 * bounded on one state's tile went below 0 on another's, which the engine refused) */
static cf_status add_violators_of(run *R, int k, const pts *T, size_t *added)
{
  design *D = &R->D;
  pts *C = &D->C[k];
  for (size_t pnt = 0; pnt < T->np; pnt++) {
    const double *phi = T->phi + pnt * (size_t)D->nb;
    double h = hval(phi, R->x + D->off[k], D->nb);
    if (h >= D->h_min - 1e-12 * D->h_max && h <= D->h_max * (1 + 1e-12)) continue;
    double *np2 = realloc(C->phi, (C->np + 1) * (size_t)D->nb * sizeof *np2);
    if (!np2) return CF_ENOMEM;
    C->phi = np2;
    memcpy(C->phi + C->np * (size_t)D->nb, phi, sizeof(double) * (size_t)D->nb);
    C->np++;
    (*added)++;
  }
  return CF_OK;
}

static cf_status add_violators(run *R, const pts dense[2], size_t *added)
{
  design *D = &R->D;
  cf_status st = CF_OK;
  for (int k = 0; k < 2 && st == CF_OK; k++) {
    if (!D->designed[k]) continue;
    st = add_violators_of(R, k, &dense[k], added);
    for (int j = 0; D->B && j < D->ns && st == CF_OK; j++) st = add_violators_of(R, k, &D->B[j][k], added);
  }
  return st;
}

/* NLopt from the start in R->x, the optimum back into it: in rounds for the sheet model (at most
 * 6), each solving again with the dense test's violators as check points, until none is left */
static cf_status optimise(run *R, const pts dense[2], cf_nlopt_report *rep)
{
  design *D = &R->D;
  const cf_design_opts *o = D->o;
  cf_nlopt_problem q = {.algorithm = o->algorithm, .m_eq = D->eq_budget ? 1 : 0, .eq = eqc, .data = D, .ctol = 1e-12,
                        .xtol_rel = D->xtol_rel, .ftol_rel = D->ftol_rel, .maxeval = o->maxeval};
  double fbest = 0, y[257], ly[257], uy[257];
  cf_status st = CF_OK;
  D->elim = -1;
  D->nfull = R->nvar;
  for (int round = 0; round < 6 && st == CF_OK; round++) {
    q.n = (unsigned)R->nvar;
    q.m_ineq = n_goal_constraints(D) + n_budget_ineq(D) + n_bound_constraints(D);
    q.lb = R->lb;
    q.ub = R->ub;
    q.objective = objective;
    q.ineq = ineq;
    if (D->budget == CF_BUDGET_FIXED && !D->eq_budget && (st = eliminate(R, &q, y, ly, uy)) != CF_OK) break;
    st = cf_nlopt_minimize(&q, D->elim >= 0 ? y : R->x, &fbest, rep);
    if (D->elim >= 0) restore_eliminated(R, y);
    if (st != CF_OK || D->model != CF_HMODEL_SHEET) break;
    size_t added = 0;
    st = add_violators(R, dense, &added);
    if (!added) break;
    D->elim = -1;
  }
  return st;
}

/* the optimisation phase: the dense points, the gradient check, the solve; NLopt's report into r.
 * CF_EINVAL (with d) for an algorithm that is unknown or cannot take the budget */
static cf_status solve(run *R)
{
  cf_design *r = R->r;
  double T1 = cf_now_s();
  pts dense[2] = {{0}, {0}};
  cf_nlopt_report rep = {0};
  cf_status st = dense_points(R, dense);
  if (st == CF_OK) st = check_gradients(R); /* (at the file's thickness: at the scaled start the gradient may vanish) */
  if (st == CF_OK) scale_start(R);
  if (st == CF_OK) st = optimise(R, dense, &rep);
  for (int k = 0; k < 2; k++) pts_free(&dense[k]);
  r->seconds_optimize = cf_now_s() - T1;
  r->nlopt_result = rep.result;
  r->nlopt_message = rep.message;
  r->nlopt_evals = rep.evals;
  r->algorithm = R->D.o->algorithm;
  if (st == CF_EINVAL)
    BAD(R->d, "algorithm \"%s\" is unknown or cannot take the fixed budget (an equality); expected LD_MMA, LD_CCSAQ or LD_SLSQP",
        R->D.o->algorithm);
  return st;
}

/* the design into r: the names, the coefficients and their --set values (the names even when the
 * solve failed) */
static cf_status fill_result(run *R, cf_status st)
{
  const design *D = &R->D;
  const cf_design_opts *o = D->o;
  cf_design *r = R->r;
  r->nb = D->nb;
  r->model_name = o->model == CF_HMODEL_TILE ? "tile" : o->model == CF_HMODEL_PROFILE ? "profile" : "sheet";
  r->goal_name = o->goal == CF_GOAL_BRANCH ? "branch" : o->goal == CF_GOAL_STIFFNESS ? "stiffness" : "profile";
  for (int k = 0; k < 2 && st == CF_OK; k++) {
    r->designed[k] = D->designed[k];
    memcpy(r->box[k], D->box[k], sizeof D->box[k]);
    if (!D->designed[k]) continue;
    r->coef[k] = malloc(sizeof(double) * (size_t)D->nb);
    if (!r->coef[k]) st = CF_ENOMEM;
    else memcpy(r->coef[k], R->x + D->off[k], sizeof(double) * (size_t)D->nb);
    if (st == CF_OK && !(r->set[k] = set_value(D, r->coef[k], k))) st = CF_ENOMEM;
  }
  return st;
}

/* a state's engine energies against the model's: the worst relative difference into r->model_error */
static void compare_state(cf_design *r, const cf_design_state *rs)
{
  for (int k = 0; k < 3; k++) {
    double rel = fabs(rs->after[k] - rs->model[k]) / fmax(fabs(rs->after[k]), 1e-300);
    if (rs->after[k] == 0 && rs->model[k] == 0) rel = 0;
    r->model_error = fmax(r->model_error, rel);
  }
}

/* not verified when the model and the engine differ by more than tol; the remedy in the message */
static void judge_model(const design *D, cf_design *r, const char *remedy)
{
  if (r->verified && r->model_error > D->o->tol) {
    r->verified = 0;
    snprintf(r->why, sizeof r->why, "the design model and the engine differ by %.3g (relative) > %.3g; expected %s",
             r->model_error, D->o->tol, remedy);
  }
}

/* the re-check of every state: the engine on the designed problem des against the model, their
 * energies (and the file's) into Ea, Em, Eb; not verified if the engine fails or they differ by
 * more than tol */
static void recheck_states(run *R, const cf_problem *des, double (*Ea)[3], double (*Em)[3], double (*Eb)[3])
{
  const design *D = &R->D;
  cf_design *r = R->r;
  /* the file's energies of every state (known from the recording): the goal before stands even
   * when a state fails below; the engine's after, NaN until computed */
  for (int j = 0; j < R->nss; j++)
    for (int k = 0; k < 3; k++) Eb[j][k] = r->states[j].before[k], Ea[j][k] = (double)NAN;
  for (int j = 0; j < R->nss; j++) {
    const state_spec *s = &R->ss[j];
    cf_energy e;
    memset(&e, 0, sizeof e); /* (a clone or plan that fails leaves it unwritten) */
    cf_status es = engine_energy(des, s->t, s->branch, &e);
    cf_design_state *rs = &r->states[j];
    for (int k = 0; k < 2; k++) {
      rs->model[k] = state_energy(D, j, k, R->x, NULL, 0);
      rs->after[k] = e.tile[k].energy;
      Ea[j][k] = rs->after[k];
      Em[j][k] = rs->model[k];
      Eb[j][k] = rs->before[k];
    }
    rs->model[2] = rs->model[0] + rs->model[1];
    rs->after[2] = e.total;
    Ea[j][2] = rs->after[2];
    Em[j][2] = rs->model[2];
    Eb[j][2] = rs->before[2];
    if (es != CF_OK) {
      r->verified = 0;
      snprintf(r->why, sizeof r->why, "the designed sheet at t=%.17g (branch %s) fails in the engine: %s at s=%.17g",
               s->t, branch_name(s->branch), cf_strerror(es), e.fail_s);
      for (int k = 0; k < 3; k++) Ea[j][k] = (double)NAN; /* no energy after: not the engine's zeros */
      break;
    }
    compare_state(r, rs);
  }
  judge_model(D, r, "more recording nodes (--nodes)");
}

/* the designed thickness, as the engine's problem des has it, at a second rule's nodes: the
 * volume into *Va (NU points per ruling), the range into r->h_lo, h_hi (17 points per ruling; a
 * profile's Bernstein coefficients bound it everywhere, the convex hull property) */
static cf_status measure_design(run *R, const cf_problem *des, double *Va, double A2[2])
{
  const design *D = &R->D;
  cf_design *r = R->r;
  cf_qnodes rc[2] = {{0}, {0}};
  cf_status st = second_rule(des, R, rc);
  *Va = 0;
  for (int k = 0; k < 2 && st == CF_OK; k++) {
    if (!D->designed[k]) continue;
    r->h_lo[k] = INFINITY;
    r->h_hi[k] = -INFINITY;
    for (size_t i = 0; i < rc[k].n; i++) {
      const cf_qnode *n = &rc[k].v[i];
      for (int j = 0; j < NU; j++) {
        double v = cf_ruling_v(n->A, n->B, n->L, gu_x[j]), J = n->A + n->B * v;
        double xx[2] = {n->x0[0] + v * n->dir[0], n->x0[1] + v * n->dir[1]};
        double h = file_h(des, k, n->s, xx), w = n->w * n->L * gu_w[j] * J * J;
        *Va += w * h;
        if (A2) A2[k] += w;
      }
      for (int j = 0; j <= 16; j++) {
        double v = cf_ruling_v(n->A, n->B, n->L, j / 16.0);
        double xx[2] = {n->x0[0] + v * n->dir[0], n->x0[1] + v * n->dir[1]};
        double h = file_h(des, k, n->s, xx);
        r->h_lo[k] = fmin(r->h_lo[k], h);
        r->h_hi[k] = fmax(r->h_hi[k], h);
      }
    }
    if (D->model != CF_HMODEL_SHEET)
      for (int b = 0; b < D->nb; b++) {
        r->h_lo[k] = fmin(r->h_lo[k], r->coef[k][b]);
        r->h_hi[k] = fmax(r->h_hi[k], r->coef[k][b]);
      }
    /* a sheet that moves with t: every state's dense points too (the model's h there) */
    for (int j = 0; D->B && j < D->ns; j++)
      for (size_t q = 0; q < D->B[j][k].np; q++) {
        double h = hval(D->B[j][k].phi + q * (size_t)D->nb, R->x + D->off[k], D->nb);
        r->h_lo[k] = fmin(r->h_lo[k], h);
        r->h_hi[k] = fmax(r->h_hi[k], h);
      }
  }
  free(rc[0].v);
  free(rc[1].v);
  return st;
}

static void judge_budget(const design *D, cf_design *r, double Va, double eq);

/* the re-check of the bounds, densely, and of the budget by an independent rule */
static void recheck_volume(run *R, const cf_problem *des)
{
  const design *D = &R->D;
  cf_design *r = R->r;
  double Va, A2[2] = {0, 0};
  cf_status rs2 = measure_design(R, des, &Va, A2);
  /* what the independent rule can tell: each designed tile's area by the two rules, their
   * difference times its largest thickness.  (On problems/straight.yaml, whose crease is straight
   * on [-1, 0], each tile's area differs between the rules by 7e-7 of 0.5, the two tiles' in
   * opposite senses; a design that thickens one tile then missed the 1e-8 budget in every
   * re-check, the model's own volume exact.) */
  double eq = 0;
  for (int k = 0; k < 2; k++)
    if (D->designed[k] && isfinite(r->h_hi[k])) eq += fabs(r->h_hi[k]) * fabs(A2[k] - R->Atile[k]);
  r->volume_after = Va;
  if (rs2 != CF_OK && r->verified) {
    r->verified = 0;
    snprintf(r->why, sizeof r->why, "the designed sheet's volume could not be measured: %s", cf_strerror(rs2));
  }
  double slack = 1e-9 * D->h_max;
  for (int k = 0; k < 2 && r->verified; k++)
    if (D->designed[k] && (r->h_lo[k] < D->h_min - slack || r->h_hi[k] > D->h_max + slack)) {
      r->verified = 0;
      snprintf(r->why, sizeof r->why, "the %s tile's thickness spans [%.9g, %.9g], outside the bounds [%g, %g]",
               cf_side_name((cf_side)k), r->h_lo[k], r->h_hi[k], D->h_min, D->h_max);
    }
  judge_budget(D, r, Va, eq);
}

/* not verified when the volume Va misses a fixed budget or exceeds a bound one by more than 1e-8
 * and twice eq, the rules' disagreement on the designed tiles' areas weighted by their thickness */
static void judge_budget(const design *D, cf_design *r, double Va, double eq)
{
  double tol = 1e-8 * D->V0 + 2 * eq;
  if (r->verified && D->budget == CF_BUDGET_FIXED && fabs(Va - D->V0) > tol) {
    r->verified = 0;
    snprintf(r->why, sizeof r->why, "the volume %.12g misses the fixed budget %.12g (by more than %.3g: 1e-8 of it and twice "
             "the quadrature rules' disagreement %.3g)", Va, D->V0, tol, eq);
  }
  if (r->verified && D->budget == CF_BUDGET_MAX && Va > D->V0 + tol) {
    r->verified = 0;
    snprintf(r->why, sizeof r->why, "the volume %.12g exceeds the budget %.12g (by more than %.3g)", Va, D->V0, tol);
  }
}

/* the targets and the goal before (the file), after (the engine) and in the model */
static void goal_values(run *R, const double (*Ea)[3], const double (*Em)[3], const double (*Eb)[3])
{
  const design *D = &R->D;
  const cf_design_opts *o = D->o;
  cf_design *r = R->r;
  double w0, w1, wm;
  targets_from(o, D, Eb, r->target_before);
  targets_from(o, D, Ea, r->target_after);
  targets_from(o, D, Em, r->target_model);
  r->goal_before = goal_from(o, D, Eb, r->target_before, &w0);
  w1 = 0; /* (the branch goal's margin: its competitor of the least too, which judge_goal names) */
  r->goal_after = o->goal == CF_GOAL_BRANCH ? branch_margin(o, D, Ea, &R->ob_least) : goal_from(o, D, Ea, r->target_after, &w1);
  (void)goal_from(o, D, Em, r->target_model, &wm);
  r->worst_residual = w1;
  /* a state the engine could not fold: no goal after (null in design.json), never one of the
   * states before it only (a failed re-check printed "0 -> inf") */
  for (int j = 0; j < R->nss; j++)
    if (isnan(Ea[j][2])) r->goal_after = r->worst_residual = (double)NAN;
}

/* the goal itself, of a verified design: CF_EDESIGN with r->why when the target branch is not
 * the cheaper along the path, or a stiffness target is missed */
static cf_status judge_goal(const run *R)
{
  const design *D = &R->D;
  const cf_design_opts *o = D->o;
  cf_design *r = R->r;
  if (o->goal == CF_GOAL_BRANCH && !(o->difference ? r->goal_after > 0 : r->goal_after > 1)) {
    snprintf(r->why, sizeof r->why, "the target branch %s is not cheaper than branch %s along the path: the best margin is %.9g (%s), "
             "expected %s", branch_name(R->tb), branch_name(R->ob[R->ob_least]), r->goal_after, o->difference ? "E_other - E_target" : "E_other/E_target",
             o->difference ? "> 0" : "> 1");
    return CF_EDESIGN;
  }
  if (o->goal == CF_GOAL_STIFFNESS && r->worst_residual > o->goal_tol) {
    int iw = 0;
    double w = 0;
    for (int i = 0; i < o->ntargets; i++) {
      double rr = fabs(r->target_after[i] - o->targets[i].value) / fabs(o->targets[i].value);
      if (rr > w) w = rr, iw = i;
    }
    const cf_design_target *T = &o->targets[iw];
    snprintf(r->why, sizeof r->why, "target %d (%s of the %s at t=%g = %.9g) is not reached within %g: the best is %.9g "
             "(thickness in [%g, %g]%s)", iw + 1, T->slope ? "slope" : "energy", T->tile == 2 ? "sheet" : T->tile ? "right tile" : "left tile",
             T->t, T->value, o->goal_tol, r->target_after[iw], D->h_min, D->h_max,
             D->budget == CF_BUDGET_NONE ? "" : D->budget == CF_BUDGET_FIXED ? ", volume fixed" : ", volume bounded");
    return CF_EDESIGN;
  }
  return CF_OK;
}

/* after the solve (st its status): the result, re-checked by the engine on the designed problem,
 * its goal judged.  Not verified: CF_OK with r->verified = 0 and r->why */
static cf_status report(run *R, cf_status st)
{
  cf_design *r = R->r;
  st = fill_result(R, st);
  cf_problem des;
  int have_des = 0;
  if (st == CF_OK && (st = cf_design_apply(R->D.p, r, &des)) == CF_OK) have_des = 1;
  double (*Ea)[3] = calloc((size_t)R->nss + 1, sizeof *Ea), (*Em)[3] = calloc((size_t)R->nss + 1, sizeof *Em);
  double (*Eb)[3] = calloc((size_t)R->nss + 1, sizeof *Eb);
  if (!Ea || !Em || !Eb) st = CF_ENOMEM;
  r->verified = st == CF_OK;
  r->model_error = 0;
  if (st == CF_OK) recheck_states(R, &des, Ea, Em, Eb);
  if (st == CF_OK) recheck_volume(R, &des);
  if (st == CF_OK) goal_values(R, (const double(*)[3])Ea, (const double(*)[3])Em, (const double(*)[3])Eb);
  r->nstates = R->nss;
  r->seconds = cf_now_s() - R->T0;
  cf_status result = st;
  if (st == CF_OK && r->verified) result = judge_goal(R);
  if (have_des) cf_problem_clear(&des);
  free(Ea);
  free(Em);
  free(Eb);
  return result;
}

/* ---------------------------------------------------------------- pieces: structures, vertices */
/* A structure's or a vertex's thickness design is a model of this module, not a second optimiser:
 * its energy sum_k h_k^3 U_k(t) is the tile model with one recorded point per (state, piece),
 * W = U_k(t) (the engine at unit thickness, m->engine) and phi = 1, and its volume sum_k h_k A_k
 * one point W = A_k per piece.  The goal's states (slopes by the same 4 states around t), the
 * variables, the budget, the start (the uniform mean thickness), the gradient check and NLopt with
 * its elimination are the crease's own phases above; only the recording and the re-check (the
 * engine rebuilt with the designed thickness at every state, against the model to o->tol) are
 * the pieces'. */

/* one point of weight W and basis phi = 1 */
static cf_status pts_one(pts *q, double W)
{
  q->np = 1;
  q->W = malloc(sizeof *q->W);
  q->phi = malloc(sizeof *q->phi);
  if (!q->W || !q->phi) return CF_ENOMEM;
  q->W[0] = W, q->phi[0] = 1;
  return CF_OK;
}

static cf_status pieces_request(run *R, const cf_pieces *m, const cf_design_opts *o)
{
  design *D = &R->D;
  D->o = o;
  D->model = CF_HMODEL_TILE;
  R->r->model_name = "tile";
  R->r->goal_name = o->goal == CF_GOAL_BRANCH ? "branch" : o->goal == CF_GOAL_STIFFNESS ? "stiffness" : "profile";
  D->nb = 1;
  D->K = m->K;
  /* a piece's thickness is small (a structure's ~1e-2) and a far target's relative misfit is
   * flat in it (df/dh ~ E/T / h): SLSQP's first quasi-Newton steps then change f by less than
   * 1e-14 relative and it stops at the start.  K <= 16 variables of one point each are cheap, so
   * the stops are tighter (at least 1e-14 and 1e-16, what the structures' design always took). */
  D->xtol_rel = fmin(o->xtol_rel, 1e-14), D->ftol_rel = fmin(o->ftol_rel, 1e-16);
  if (m->K < 1 || m->K > KMAX) BAD(R->d, "%d pieces to design; expected 1 to %d", m->K, KMAX);
  int any = 0;
  for (int k = 0; k < m->K; k++) any |= D->designed[k] = m->designed[k] != 0;
  if (!any) BAD(R->d, "no tile to design; expected left, right or both");
  return check_span(R, m->thickness, m->t, CF_BRANCH_A);
}

/* every state built once by the engine with unit thickness: one point per designed piece, its
 * selection weights, the undesigned pieces' energies at the file's thickness, the file's energies
 * (exactly the model's at h0: E is linear in h^3); the volume weights from the pieces' areas */
static cf_status pieces_record(run *R, const cf_pieces *m)
{
  design *D = &R->D;
  cf_design *r = R->r;
  D->sel = calloc((size_t)R->nss, sizeof *D->sel);
  if (!D->sel) return CF_ENOMEM;
  double one[KMAX];
  for (int k = 0; k < KMAX; k++) one[k] = 1;
  cf_status st = CF_OK;
  for (int j = 0; j < R->nss && st == CF_OK; j++) {
    const state_spec *s = &R->ss[j];
    double E[3][KMAX];
    st = m->engine(m->ctx, s->t, one, E);
    if (st != CF_OK) {
      if (R->d) snprintf(R->d->msg, sizeof R->d->msg, "%s does not build at t=%.17g: %s", m->what, s->t, cf_strerror(st));
      return CF_EDESIGN;
    }
    cf_design_state *rs = &r->states[j];
    rs->t = s->t, rs->branch = s->branch, rs->role = s->role;
    for (int k = 0; k < D->K && st == CF_OK; k++) {
      double U = E[2][k], h3 = m->h0[k] * m->h0[k] * m->h0[k];
      for (int a = 0; a < 3; a++) {
        D->sel[j][k][a] = U == 0 ? 0 : a == 2 ? 1 : E[a][k] / U;
        rs->before[a] += h3 * E[a][k];
      }
      D->fixed[j][k] = h3 * U;
      if (D->designed[k]) st = pts_one(&D->E[j][k], U);
    }
    r->nodes += D->K;
  }
  for (int k = 0; k < D->K && st == CF_OK; k++) {
    if (!D->designed[k]) continue;
    R->Vfile += m->h0[k] * m->area[k];
    R->Afile += m->area[k];
    st = pts_one(&D->V[k], m->area[k]);
  }
  return st;
}

/* the start: the file's thickness of each piece, scaled to the budget when set_budget scaled the
 * uniform start (fixed, or bounded below the file's volume), within the bounds.  Not the crease's
 * uniform mean: on a fixed volume the uniform thickness is where E is stationary when the pieces'
 * energies per area agree (a symmetric cell), so a gradient method started there never leaves it */
static void pieces_start(run *R, const cf_pieces *m)
{
  const design *D = &R->D;
  double f = D->budget == CF_BUDGET_FIXED || (D->budget == CF_BUDGET_MAX && D->V0 < R->Vfile) ? D->V0 / R->Vfile : 1;
  for (int k = 0; k < D->K; k++) R->hstart[k] = fmin(fmax(f * m->h0[k], D->h_min), D->h_max);
}

/* the re-check: the engine with the designed thickness h at every state against the model (to
 * o->tol), the volume (exact in the model) against the budget, the goal before/after */
static cf_status pieces_report(run *R, const cf_pieces *m, double *h, cf_status st)
{
  const design *D = &R->D;
  cf_design *r = R->r;
  r->nb = 1;
  r->nstates = R->nss;
  if (st != CF_OK) return st; /* not verified */
  for (int k = 0; k < D->K; k++) h[k] = D->designed[k] ? R->x[D->off[k]] : m->h0[k];
  double (*Ea)[3] = calloc((size_t)R->nss + 1, sizeof *Ea), (*Em)[3] = calloc((size_t)R->nss + 1, sizeof *Em);
  double (*Eb)[3] = calloc((size_t)R->nss + 1, sizeof *Eb);
  r->verified = Ea && Em && Eb;
  if (!r->verified) snprintf(r->why, sizeof r->why, "%s", cf_strerror(CF_ENOMEM));
  r->model_error = 0;
  /* the file's energies of every state; the engine's after NaN until computed (a state that does
   * not build has none: no goal after, null in design.json) */
  for (int j = 0; j < R->nss && r->verified; j++)
    for (int a = 0; a < 3; a++) {
      Eb[j][a] = r->states[j].before[a], Ea[j][a] = (double)NAN;
      Em[j][a] = r->states[j].model[a] = state_energy(D, j, a, R->x, NULL, 0); /* (once: the loop below reads it) */
      r->states[j].after[a] = (double)NAN;
    }
  for (int j = 0; j < R->nss && r->verified; j++) {
    const state_spec *s = &R->ss[j];
    cf_design_state *rs = &r->states[j];
    double E[3][KMAX];
    cf_status es = m->engine(m->ctx, s->t, h, E);
    if (es != CF_OK) {
      r->verified = 0;
      snprintf(r->why, sizeof r->why, "the design does not build at t=%.17g: %s", s->t, cf_strerror(es));
      break;
    }
    for (int a = 0; a < 3; a++) {
      rs->after[a] = 0;
      for (int k = 0; k < D->K; k++) rs->after[a] += E[a][k];
      Ea[j][a] = rs->after[a];
    }
    compare_state(r, rs);
  }
  judge_model(D, r, "a model that is not linear in h^3 (a bug)");
  r->volume_after = volume(D, R->x, NULL);
  judge_budget(D, r, r->volume_after, 0); /* (a structure's volume is exact: sum h_k A_k) */
  if (Ea && Em && Eb) goal_values(R, (const double(*)[3])Ea, (const double(*)[3])Em, (const double(*)[3])Eb);
  r->seconds = cf_now_s() - R->T0;
  free(Ea);
  free(Em);
  free(Eb);
  return CF_OK;
}

/* the phases, for a crease (p) or for pieces (m: then their thickness into h): the request, the
 * goal, the states, their recording, the variables, the budget, the start, the solve, the report */
static cf_status run_phases(const cf_problem *p, const cf_pieces *m, const cf_design_opts *o, cf_design *r, double *h,
                            cf_diag *d)
{
  memset(r, 0, sizeof *r);
  if (d) d->msg[0] = 0;
  run R;
  memset(&R, 0, sizeof R);
  R.r = r;
  R.d = d;
  R.T0 = cf_now_s();
  cf_status st = m ? pieces_request(&R, m, o) : check_request(&R, p, o);
  if (st == CF_OK) st = check_goal(&R);
  if (st == CF_OK) st = plan_states(&R);
  if (st == CF_OK) st = alloc_states(&R);
  if (st == CF_OK) st = m ? pieces_record(&R, m) : record_states(&R);
  if (st == CF_OK) st = count_variables(&R);
  if (st == CF_OK) st = set_budget(&R);
  if (st == CF_OK && m) pieces_start(&R, m);
  if (st == CF_OK) st = set_start(&R);
  if (st == CF_OK) {
    r->seconds_record = cf_now_s() - R.T0;
    st = solve(&R);
    /* a failed solve is still reported (not verified); only a refused algorithm stops here */
    if (st != CF_EINVAL) st = m ? pieces_report(&R, m, h, st) : report(&R, st);
  }
  run_free(&R);
  return st;
}

cf_status cf_design_run(const cf_problem *p, const cf_design_opts *o, cf_design *r, cf_diag *d)
{
  return run_phases(p, NULL, o, r, NULL, d);
}

cf_status cf_design_pieces(const cf_pieces *m, const cf_design_opts *o, cf_design *r, double *h, cf_diag *d)
{
  return run_phases(NULL, m, o, r, h, d);
}

#undef BAD
