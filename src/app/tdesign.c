/* Thickness design of group-orbit structures: one thickness per tile of the unit cell (the same in
 * every copy; a scaled conformal copy p is eta^p thicker), chosen so that the structure's energy
 * meets stiffness targets (energies or slopes dE/dt at given t, of a tile or the total) or follows
 * a target profile E*(t).
 *
 * Plan, then execute: the structure's energy is exactly linear in h_k^3 per tile k, E(t) =
 * sum_k h_k^3 U_k(t), so every state the goal needs is built once with unit thickness by the
 * engine (cf_tcell_build; U_k summed over the copies with their scaling), slopes from a 4-point
 * central difference of U_k (step 1e-3, error O(1e-12) relative), and the optimiser (NLopt via
 * cf_nlopt_minimize: SLSQP by default) minimises the relative least squares
 * sum_i ((M_i(h) - T_i)/T_i)^2 with the exact gradient dM_i/dh_k = 3 h_k^2 A_ik, under bounds on h
 * and an optional volume budget sum_k h_k V_k (V_k the tile's flat area over the structure, scaled
 * copies included).  Then the re-check: the designed structure rebuilt by the engine at every
 * state must agree with the model to 1e-9 relative, the gradient with central differences. */
#define _POSIX_C_SOURCE 200809L
#include "app/app.h"

#include <math.h>
#include <stdio.h>
#include <unistd.h>
#include <stdlib.h>
#include <string.h>

/* K tiles: a structure's two cell tiles, or a vertex's n sectors */
#define KMAX CF_MIURA_MAX
typedef struct {
  int n;                /* rows: targets or profile points */
  int K;
  double *A;            /* n x K: the row's unit energies (or slopes) per tile */
  double *T;            /* n: the target values */
  double V[KMAX];       /* the tiles' areas over the structure */
  int designed[KMAX];
  double fixed[KMAX];   /* the thickness of tiles not designed */
  cf_budget budget;
  double volume;
} tplan;

static double model_row(const tplan *P, int i, const double *h)
{
  double m = 0;
  for (int k = 0; k < P->K; k++) m += h[k] * h[k] * h[k] * P->A[P->K * i + k];
  return m;
}

/* the variables x are the designed tiles' thicknesses in order */
static void unpack(const tplan *P, const double *x, double *h)
{
  int q = 0;
  for (int k = 0; k < P->K; k++) h[k] = P->designed[k] ? x[q++] : P->fixed[k];
}

static double t_objective(unsigned n, const double *x, double *grad, void *data)
{
  const tplan *P = data;
  double h[KMAX], f = 0, g[KMAX] = {0};
  unpack(P, x, h);
  for (int i = 0; i < P->n; i++) {
    double r = (model_row(P, i, h) - P->T[i]) / P->T[i];
    f += r * r;
    for (int k = 0; k < P->K; k++) g[k] += 2 * r * 3 * h[k] * h[k] * P->A[P->K * i + k] / P->T[i];
  }
  if (grad) {
    int q = 0;
    for (int k = 0; k < P->K; k++)
      if (P->designed[k]) grad[q++] = g[k];
  }
  (void)n;
  return f;
}

/* central differences of a cubic-in-h objective with step 1e-6 h agree to ~1e-9 relative */
static int gmax_ok(double gerr) { return gerr <= 1e-6; }

static double t_volume(const tplan *P, const double *x, double *grad)
{
  double h[KMAX], v = 0;
  unpack(P, x, h);
  int q = 0;
  for (int k = 0; k < P->K; k++) {
    v += h[k] * P->V[k];
    if (grad && P->designed[k]) grad[q++] = P->V[k];
  }
  return v;
}

static void t_ineq(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data)
{
  const tplan *P = data;
  res[0] = (t_volume(P, x, grad) - P->volume) / P->volume;
  if (grad)
    for (unsigned j = 0; j < n; j++) grad[j] /= P->volume;
  (void)m;
}

/* the tiles' flat areas of the cell: int |x1' x e| L + (e' x e) L^2/2 ds over the ruling
 * segments x1(s) + w e(s), w in [0, L(s)] (e' by central differences of the grid's flat rulings,
 * zero for cylinders), composite Simpson */
static void cell_areas(const cf_tcell *c, double A[2])
{
  size_t N = c->n - 1;
  double h = (c->s2 - c->s1) / (double)N;
  for (int tile = 0; tile < 2; tile++) {
    double sum = 0;
    for (size_t k = 0; k <= N; k++) {
      size_t a = k == 0 ? 0 : k - 1, b = k == N ? N : k + 1;
      double dx[2], e[2], de[2] = {0, 0};
      for (int i = 0; i < 2; i++) {
        dx[i] = (c->x1[2 * b + i] - c->x1[2 * a + i]) / (c->s[b] - c->s[a]);
        e[i] = c->edir ? c->edir[4 * k + 2 * tile + i] : (tile ? c->e2[i] : c->e1[i]);
        if (c->edir) de[i] = (c->edir[4 * b + 2 * tile + i] - c->edir[4 * a + 2 * tile + i]) / (c->s[b] - c->s[a]);
      }
      double L = c->vlen[2 * k + tile];
      double f = fabs((dx[0] * e[1] - dx[1] * e[0]) * L + (de[0] * e[1] - de[1] * e[0]) * L * L / 2);
      sum += ((k == 0 || k == N) ? 1 : (k % 2 ? 4 : 2)) * f;
    }
    A[tile] = sum * h / 3;
  }
}

/* the tiles' energies at t with the given thickness (the engine), copies summed: E[sel][k] is
 * tile k's part of the selection sel (0: a structure's tile 1 / the sheet left of a vertex; 1: tile
 * 2 / right of it; 2: the total) */
static cf_status engine(cf_problem *p, double t, const double *h, double E[3][KMAX])
{
  memset(E, 0, 3 * sizeof *E);
  if (p->vertex) {
    cf_miura *m = p->vertex;
    m->t = t;
    for (int k = 0; k < m->n; k++) m->hsec[k] = h[k];
    cf_status st = cf_miura_build(m, NULL, 0);
    if (st != CF_OK) return st;
    for (int k = 0; k < m->n; k++) {
      E[0][k] = cf_miura_cells(m) * m->sector_side[k][0];
      E[1][k] = cf_miura_cells(m) * m->sector_side[k][1];
      E[2][k] = cf_miura_cells(m) * m->energy[k];
    }
    return CF_OK;
  }
  cf_tcell *c = p->structure;
  c->t = t;
  c->htile[0] = h[0], c->htile[1] = h[1];
  cf_status st = cf_tcell_build(c, NULL, 0);
  if (st != CF_OK) return st;
  double Et[2];
  cf_tstructure_energy(c, p->copies, Et);
  E[0][0] = Et[0], E[1][1] = Et[1], E[2][0] = Et[0], E[2][1] = Et[1];
  return CF_OK;
}

/* the tiles' energies at t with thickness h, or their slope in t there (4-point central
 * difference, step 1e-3) */
static cf_status engine_row(cf_problem *p, int K, double t, int slope, const double *h, double U[3][KMAX])
{
  if (!slope) return engine(p, t, h, U);
  const double d = 1e-3, w[4] = {1, -8, 8, -1}, off[4] = {-2, -1, 1, 2};
  memset(U, 0, 3 * sizeof *U);
  for (int j = 0; j < 4; j++) {
    double E[3][KMAX];
    cf_status st = engine(p, t + off[j] * d, h, E);
    if (st != CF_OK) return st;
    for (int a = 0; a < 3; a++)
      for (int k = 0; k < K; k++) U[a][k] += w[j] * E[a][k] / (12 * d);
  }
  return CF_OK;
}

/* unit energies, or their slope in t at t */
static cf_status unit_row(cf_problem *p, int K, double t, int slope, double U[3][KMAX])
{
  double one[KMAX];
  for (int k = 0; k < KMAX; k++) one[k] = 1;
  return engine_row(p, K, t, slope, one, U);
}

/* a vertex's sectors' flat areas: int speed x width du on each side, Simpson */
static void sector_areas(const cf_miura *m, double *A)
{
  if (m->loops) {
    cf_loops_areas(m, A);
    return;
  }
  for (int j = 0; j < m->n; j++) A[j] = 0;
  for (int sd = 0; sd < 2; sd++) {
    size_t k0 = sd ? m->kv : 0, k1 = sd ? m->np - 1 : m->kv;
    double h = (m->u[k1] - m->u[k0]) / (double)(k1 - k0);
    for (size_t k = k0; k <= k1; k++) {
      double lo[KMAX], hi[KMAX], wk = (k == k0 || k == k1) ? 1 : ((k - k0) % 2 ? 4 : 2);
      cf_miura_intervals(m, k, lo, hi);
      for (int j = 0; j < m->n; j++) A[j] += wk * h / 3 * m->speed[k] * (hi[j] - lo[j]);
    }
  }
}

void cf_tdesign_clear(cf_tdesign *r)
{
  free(r->rows);
  memset(r, 0, sizeof *r);
}

/* What the phases of cf_tdesign_run hand on to each other: the plan P (what the optimiser's
 * callbacks see), the working copy of the problem the engine builds into, the start and the bounds */
typedef struct {
  tplan P;
  cf_problem pp;
  const cf_design_opts *o;
  cf_tdesign *r;
  cf_diag *d;
  double h0[KMAX];                    /* the file's thickness per tile */
  double hmin, hmax;
  int nx;                             /* the variables: the designed tiles' thickness */
  double x[KMAX], lb[KMAX], ub[KMAX];
  double xstart_h[KMAX];              /* every tile's thickness at the start */
} trun;

/* the request on its face: a structure or a vertex, with a goal and a model it can take */
static cf_status t_check_request(const cf_problem *p0, const cf_design_opts *o, cf_diag *d)
{
  if (!p0->structure && !p0->vertex) return CF_EINVAL;
  const char *what = p0->vertex ? "a vertex" : "a structure";
  if (o->goal == CF_GOAL_BRANCH) {
    snprintf(d->msg, sizeof d->msg, "%s has no branches to choose between; expected --goal stiffness (with --target) or "
             "--goal profile (with --profile)", what);
    return CF_EINVAL;
  }
  if (o->model != CF_HMODEL_TILE) {
    snprintf(d->msg, sizeof d->msg, "%s's thickness is designed per %s; expected --model tile", what,
             p0->vertex ? "sector" : "tile of its cell");
    return CF_EINVAL;
  }
  if (o->goal == CF_GOAL_STIFFNESS && o->ntargets == 0) {
    snprintf(d->msg, sizeof d->msg, "--goal stiffness needs at least one --target KIND[:TILE]@T=VALUE");
    return CF_EINVAL;
  }
  if (o->goal == CF_GOAL_PROFILE && !o->profile) {
    snprintf(d->msg, sizeof d->msg, "--goal profile needs --profile EXPR (E*(t))");
    return CF_EINVAL;
  }
  return CF_OK;
}

/* the tiles (a structure's two, a vertex's sectors), which are designed, the file's thickness
 * (which the others keep) and the bounds */
static cf_status t_tiles(trun *R)
{
  const cf_design_opts *o = R->o;
  cf_problem *p = &R->pp;
  tplan *P = &R->P;
  if (p->vertex) {
    P->K = p->vertex->n;
    for (int k = 0; k < P->K; k++) R->h0[k] = p->vertex->hsec[k] > 0 ? p->vertex->hsec[k] : p->vertex->thickness, P->designed[k] = 1;
  } else {
    cf_tcell *c = p->structure;
    P->K = 2;
    for (int k = 0; k < 2; k++) R->h0[k] = c->htile[k] > 0 ? c->htile[k] : c->thickness;
    P->designed[0] = (o->tiles & 1) != 0, P->designed[1] = (o->tiles & 2) != 0;
  }
  R->r->K = P->K;
  for (int k = 0; k < P->K; k++) P->fixed[k] = R->h0[k];
  R->hmin = isnan(o->h_min) ? 0.2 * p->thickness : o->h_min, R->hmax = isnan(o->h_max) ? 5 * p->thickness : o->h_max;
  if (!(R->hmin > 0) || !(R->hmin < R->hmax)) {
    snprintf(R->d->msg, sizeof R->d->msg, "--h-range %g:%g; expected 0 < h_min < h_max", R->hmin, R->hmax);
    return CF_EINVAL;
  }
  return CF_OK;
}

/* row i (a target, or the profile at the path's point i + 1 of n from t0 to t1): its time, kind,
 * tile and target value, the tiles' unit energies (or slopes) there from the engine, and the
 * model's value at the file's thickness */
static cf_status t_row(trun *R, int i, const cf_field *prof, double t0, double t1)
{
  const cf_design_opts *o = R->o;
  tplan *P = &R->P;
  cf_diag *d = R->d;
  int n = P->n;
  cf_tdesign_row *row = &R->r->rows[i];
  if (o->goal == CF_GOAL_STIFFNESS) {
    row->t = o->targets[i].t, row->slope = o->targets[i].slope, row->tile = o->targets[i].tile, row->target = o->targets[i].value;
  } else {
    row->t = t0 + (t1 - t0) * (i + 1) / n, row->slope = 0, row->tile = 2;
    double v[3];
    cf_field_eval(prof, row->t, 0, 0, v);
    row->target = v[0];
  }
  if (!row->slope && !(row->target > 0 && isfinite(row->target))) { /* as the crease's design refuses it */
    snprintf(d->msg, sizeof d->msg, "target %d: energy = %g at t=%g; expected a finite energy > 0 (energies are never "
             "negative)", i + 1, row->target, row->t);
    return CF_EINVAL;
  }
  if (!(row->target != 0) || !isfinite(row->target)) {
    snprintf(d->msg, sizeof d->msg, "target %d at t=%.17g is %g; expected a finite nonzero value (the misfit is relative)",
             i + 1, row->t, row->target);
    return CF_EINVAL;
  }
  double U[3][KMAX];
  cf_status st = unit_row(&R->pp, P->K, row->t, row->slope, U);
  if (st != CF_OK) {
    snprintf(d->msg, sizeof d->msg, "%s does not build at t=%.17g (target %d): %s", R->pp.vertex ? "the vertex" : "the structure's cell",
             row->t, i + 1, cf_strerror(st));
    return CF_EDESIGN;
  }
  for (int k = 0; k < P->K; k++) P->A[P->K * i + k] = U[row->tile][k];
  P->T[i] = row->target;
  row->before = model_row(P, i, R->h0);
  return CF_OK;
}

/* the rows: the stiffness targets, or the target profile E*(t) at the path's points */
static cf_status t_rows(trun *R)
{
  const cf_design_opts *o = R->o;
  tplan *P = &R->P;
  cf_tdesign *r = R->r;
  cf_diag *d = R->d;
  int n = o->goal == CF_GOAL_STIFFNESS ? o->ntargets : o->path_n;
  double t0 = o->t0, t1 = isnan(o->t1) ? R->pp.t : o->t1;
  if (o->goal == CF_GOAL_PROFILE && !(t1 != t0)) {
    snprintf(d->msg, sizeof d->msg, "--goal profile needs a path T0:T1:N with T0 != T1 (--path)");
    return CF_EINVAL;
  }
  cf_field *prof = NULL;
  if (o->goal == CF_GOAL_PROFILE) {
    char err[256];
    if (cf_field_expr(o->profile, "t", &prof, err, sizeof err) != CF_OK) {
      snprintf(d->msg, sizeof d->msg, "--profile: %s", err);
      return CF_EINVAL;
    }
  }
  P->n = n;
  P->A = calloc((size_t)P->K * (size_t)n, sizeof *P->A);
  P->T = calloc((size_t)n, sizeof *P->T);
  r->rows = calloc((size_t)n, sizeof *r->rows);
  cf_status st = CF_OK;
  if (!P->A || !P->T || !r->rows) st = CF_ENOMEM;
  else r->nrows = n;
  for (int i = 0; i < n && st == CF_OK; i++) st = t_row(R, i, prof, t0, t1);
  cf_field_free(prof);
  return st;
}

/* the tiles' areas (at the design state p->t): a structure's over its copies, scaled conformal
 * copies eta^(2p) larger; a vertex's sectors times its cells */
static cf_status t_areas(trun *R)
{
  cf_problem *p = &R->pp;
  tplan *P = &R->P;
  double one[KMAX], E[3][KMAX];
  for (int k = 0; k < KMAX; k++) one[k] = 1;
  cf_status st = engine(p, p->t, one, E);
  if (st != CF_OK) {
    snprintf(R->d->msg, sizeof R->d->msg, "%s does not build at the design state t=%.17g",
             p->vertex ? "the vertex" : "the structure's cell", p->t);
    return CF_EDESIGN;
  }
  if (p->vertex) {
    sector_areas(p->vertex, P->V);
    for (int k = 0; k < P->K; k++) P->V[k] *= cf_miura_cells(p->vertex);
    return CF_OK;
  }
  cf_tcell *c = p->structure;
  double A[2], f = 0;
  cell_areas(c, A);
  /* the dilatation runs along copies[0] (conformal) or copies[1] (the rings of a rotation cell) */
  int rot = c->kind == CF_CELL_ROTATION && c->rings, nq = rot ? p->copies[1] : p->copies[0];
  for (int q = 0; q < nq; q++) {
    int dil = c->kind == CF_CELL_CONFORMAL || rot;
    double lf = dil ? pow(c->eta, q) : 1, hf = dil && c->scaled ? lf : 1;
    f += lf * lf * hf;
  }
  f *= rot ? p->copies[0] : p->copies[1];
  P->V[0] = f * A[0], P->V[1] = f * A[1];
  return CF_OK;
}

/* the budget (the file's volume unless given) and the start: the file's thickness within the
 * bounds; CF_EINVAL for a budget the bounds cannot meet */
static cf_status t_start(trun *R)
{
  const cf_design_opts *o = R->o;
  tplan *P = &R->P;
  cf_tdesign *r = R->r;
  r->volume_before = 0;
  for (int k = 0; k < P->K; k++) r->volume_before += R->h0[k] * P->V[k];
  P->budget = o->budget == CF_BUDGET_DEFAULT ? CF_BUDGET_NONE : o->budget;
  P->volume = isnan(o->volume) ? r->volume_before : o->volume;
  for (int k = 0; k < P->K; k++)
    if (P->designed[k]) {
      R->x[R->nx] = fmin(R->hmax, fmax(R->hmin, R->h0[k]));
      R->lb[R->nx] = R->hmin, R->ub[R->nx] = R->hmax;
      R->nx++;
    }
  if (P->budget != CF_BUDGET_NONE) {
    double vlo = 0, vhi = 0;
    for (int k = 0; k < P->K; k++)
      vlo += (P->designed[k] ? R->hmin : P->fixed[k]) * P->V[k], vhi += (P->designed[k] ? R->hmax : P->fixed[k]) * P->V[k];
    if (P->volume < vlo * (1 - 1e-12) || (P->budget == CF_BUDGET_FIXED && P->volume > vhi * (1 + 1e-12))) {
      snprintf(R->d->msg, sizeof R->d->msg, "the volume %.9g is %s (%.9g); expected a budget the bounds can meet", P->volume,
               P->volume < vlo ? "below h_min x area" : "above h_max x area", P->volume < vlo ? vlo : vhi);
      return CF_EINVAL;
    }
  }
  return CF_OK;
}

/* NLopt (SLSQP unless asked) on the relative least squares from the start, within the bounds and
 * the budget (fixed: an equality; at most: an inequality); the thickness it finds into r */
static cf_status t_optimise(trun *R)
{
  const cf_design_opts *o = R->o;
  tplan *P = &R->P;
  cf_tdesign *r = R->r;
  cf_nlopt_problem np = {.algorithm = o->algorithm ? o->algorithm : "LD_SLSQP", .n = (unsigned)R->nx, .lb = R->lb,
                         .ub = R->ub, .objective = t_objective, .data = P, .ctol = 1e-12, .xtol_rel = 1e-14,
                         .ftol_rel = 1e-16, .maxeval = o->maxeval > 0 ? o->maxeval : 2000};
  if (P->budget == CF_BUDGET_FIXED) {
    np.m_eq = 1;
    np.eq = t_ineq;
  } else if (P->budget == CF_BUDGET_MAX) {
    np.m_ineq = 1;
    np.ineq = t_ineq;
  }
  double fbest = 0;
  unpack(P, R->x, R->xstart_h);
  cf_nlopt_report rep = {0};
  if (cf_nlopt_minimize(&np, R->x, &fbest, &rep) != CF_OK) {
    snprintf(R->d->msg, sizeof R->d->msg, "the algorithm %s is unknown or cannot take this problem's constraints", np.algorithm);
    return CF_EINVAL;
  }
  r->algorithm = np.algorithm;
  r->nlopt_message = rep.message;
  r->evals = rep.evals;
  unpack(P, R->x, r->h);
  r->volume_after = t_volume(P, R->x, NULL);
  r->volume_target = P->budget == CF_BUDGET_NONE ? (double)NAN : P->volume;
  return CF_OK;
}

/* the model's derivatives dM_i/dh_k = 3 h_k^2 A_ik against central differences of M_i at the
 * start (step 1e-6 h: the rows are cubics, so the differences are exact to rounding, ~1e-10);
 * the objective's gradient is assembled from these (a difference of the objective itself is lost
 * in rounding when the misfit is large) */
static double t_gradient_error(const trun *R)
{
  const tplan *P = &R->P;
  const double *h = R->xstart_h;
  double gerr = 0;
  for (int i = 0; i < P->n; i++) {
    double sc = 0;
    for (int k = 0; k < P->K; k++) sc = fmax(sc, fabs(3 * h[k] * h[k] * P->A[P->K * i + k]));
    for (int k = 0; k < P->K; k++) {
      if (!P->designed[k] || !(sc > 0)) continue;
      double hp[KMAX], hm[KMAX], hh = 1e-6 * h[k];
      memcpy(hp, h, sizeof hp);
      memcpy(hm, h, sizeof hm);
      hp[k] += hh, hm[k] -= hh;
      double fd = (model_row(P, i, hp) - model_row(P, i, hm)) / (2 * hh);
      double an = 3 * h[k] * h[k] * P->A[P->K * i + k];
      gerr = fmax(gerr, fabs(fd - an) / sc);
    }
  }
  return gerr;
}

/* the re-check: the engine at every row with the designed thickness against the model (to tol,
 * 1e-9 unless asked) and the gradient against central differences; the goal before and after.
 * Not verified: r->verified = 0 and r->why */
static void t_recheck(trun *R)
{
  const cf_design_opts *o = R->o;
  const tplan *P = &R->P;
  cf_tdesign *r = R->r;
  int n = P->n;
  double err = 0, gerr = 0, rms0 = 0, rms1 = 0;
  cf_status st = CF_OK;
  r->worst = 0;
  for (int i = 0; i < n; i++) {
    cf_tdesign_row *row = &r->rows[i];
    row->model = model_row(P, i, r->h);
    double E[3][KMAX];
    st = engine_row(&R->pp, P->K, row->t, row->slope, r->h, E);
    if (st != CF_OK) break;
    row->after = 0;
    for (int k = 0; k < P->K; k++) row->after += E[row->tile][k];
    err = fmax(err, fabs(row->after - row->model) / fmax(fabs(row->model), 1e-300));
    double r0 = (row->before - row->target) / row->target, r1 = (row->after - row->target) / row->target;
    rms0 += r0 * r0, rms1 += r1 * r1;
    r->worst = fmax(r->worst, fabs(r1));
  }
  r->goal_before = sqrt(rms0 / n), r->goal_after = sqrt(rms1 / n);
  if (R->nx > 0) gerr = t_gradient_error(R);
  r->model_error = err, r->gradient_error = gerr;
  r->verified = st == CF_OK && err <= (o->tol > 0 ? o->tol : 1e-9) && (R->nx == 0 || gmax_ok(gerr));
  if (st != CF_OK) snprintf(r->why, sizeof r->why, "the design does not build: %s", cf_strerror(st));
  else if (!r->verified)
    snprintf(r->why, sizeof r->why, "model vs engine %.3g (tolerance 1e-9), gradient vs central differences %.3g", err, gerr);
}

/* the goal itself, of a verified design: CF_EDESIGN when a stiffness target is missed by more
 * than goal_tol (1e-6 unless asked) */
static cf_status t_goal(const trun *R)
{
  const cf_design_opts *o = R->o;
  cf_tdesign *r = R->r;
  double gt = o->goal_tol > 0 ? o->goal_tol : 1e-6;
  if (r->verified && o->goal == CF_GOAL_STIFFNESS && r->worst > gt) {
    snprintf(r->why, sizeof r->why, "the targets are not reached: the worst misses by %.3g (relative; --goal-tol %.3g); the "
             "thickness bounds or the budget stop it (thickness in [%.9g, %.9g])", r->worst, gt, R->hmin, R->hmax);
    return CF_EDESIGN;
  }
  return CF_OK;
}

cf_status cf_tdesign_run(const cf_problem *p0, const cf_design_opts *o, cf_tdesign *r, cf_diag *d)
{
  memset(r, 0, sizeof *r);
  memset(d, 0, sizeof *d);
  cf_status st = t_check_request(p0, o, d);
  if (st != CF_OK) return st;
  trun R;
  memset(&R, 0, sizeof R);
  R.o = o, R.r = r, R.d = d;
  if ((st = cf_problem_clone(p0, &R.pp)) != CF_OK) return st;
  st = t_tiles(&R);
  if (st == CF_OK) st = t_rows(&R);
  if (st == CF_OK) st = t_areas(&R);
  if (st == CF_OK) st = t_start(&R);
  if (st == CF_OK) st = t_optimise(&R);
  /* from here a design is reported: not verified is CF_OK with r->why */
  if (st == CF_OK) t_recheck(&R);
  free(R.P.A), free(R.P.T);
  cf_problem_clear(&R.pp);
  return st == CF_OK ? t_goal(&R) : st;
}

/* design.json, design.csv, overrides.txt (the designed thickness as a --set line) and, for the
 * profile goal, energy.png (E(t) before and after against E*), all written atomically */
void cf_tdesign_list(const cf_tdesign *r, char *out, size_t len)
{
  size_t L = 0;
  out[0] = 0;
  for (int k = 0; k < r->K && L + 30 < len; k++) L += (size_t)snprintf(out + L, len - L, "%s%.17g", k ? ", " : "", r->h[k]);
}
