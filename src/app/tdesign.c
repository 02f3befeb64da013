/* Thickness design of group-orbit structures and Miura vertices: one thickness per tile of the
 * unit cell (the same in every copy; a scaled conformal copy p is eta^p thicker) or per sector of
 * the vertex, chosen so that the energy meets stiffness targets (energies or slopes dE/dt at given
 * t, of a tile or the total) or follows a target profile E*(t).
 *
 * This file is a model of the design module, not an optimiser: the energy is exactly linear in
 * h_k^3 per piece k, E(t) = sum_k h_k^3 U_k(t), which is design.c's tile model with one point per
 * (state, piece).  So what stays here is what is particular to structures and vertices: the
 * request's checks, the engine (cf_tcell_build, the copies summed with their scaling; cf_miura_build
 * and its sectors' parts left and right of the vertex), the pieces' areas (the volume), and the
 * result as a cf_tdesign; cf_design_pieces records every state with unit thickness by this
 * engine, optimises with the crease's own phases and callbacks, and re-checks by rebuilding. */
#define _POSIX_C_SOURCE 200809L
#include "app/app.h"

#include <math.h>
#include <stdio.h>
#include <unistd.h>
#include <stdlib.h>
#include <string.h>

/* K tiles: a structure's two cell tiles, or a vertex's n sectors */
#define KMAX CF_MIURA_MAX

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
static cf_status engine(void *ctx, double t, const double *h, double E[3][KMAX])
{
  cf_problem *p = ctx;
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

/* the request on its face: a structure or a vertex, with a goal and a model it can take (the
 * goal's own checks are the design module's) */
static cf_status t_check_request(const cf_problem *p0, const cf_design_opts *o, cf_diag *d)
{
  if (!p0->structure && !p0->vertex) return CF_EINVAL;
  const char *what = p0->vertex ? "a vertex" : "a structure";
  if (o->goal == CF_GOAL_BRANCH) {
    snprintf(d->msg, sizeof d->msg, "%s has no branches to choose between; expected --goal stiffness (with --target) or "
             "--goal profile (with --profile)", what);
    return CF_EINVAL;
  }
  /* a crease design's options: refused, never ignored */
  if (o->target >= 0 || o->difference || o->nodes > 0) {
    snprintf(d->msg, sizeof d->msg, "%s is a crease design's option; %s has no branches and no quadrature nodes to "
             "record (its energy is linear in each tile's h^3); expected --goal, --target, --profile, --path, --h-range, "
             "--volume, %s--algorithm", o->target >= 0 ? "--target-branch" : o->difference ? "--margin difference" : "--nodes", what,
             p0->vertex ? "" : "--tiles, ");
    return CF_EINVAL;
  }
  if (o->model != CF_HMODEL_TILE) {
    snprintf(d->msg, sizeof d->msg, "%s's thickness is designed per %s; expected --model tile", what,
             p0->vertex ? "sector" : "tile of its cell");
    return CF_EINVAL;
  }
  if (p0->vertex && (o->tiles & 3) != 3) {
    /* every sector of a vertex is designed; --tiles left or right was taken and ignored (found by
     * review) */
    snprintf(d->msg, sizeof d->msg, "a vertex's thickness is designed in every sector; --tiles (left, right) is for a "
             "structure's cell tiles");
    return CF_EINVAL;
  }
  double t1 = isnan(o->t1) ? p0->t : o->t1;
  if (o->goal == CF_GOAL_PROFILE && !(t1 != o->t0)) {
    snprintf(d->msg, sizeof d->msg, "--goal profile needs a path T0:T1:N with T0 != T1 (--path)");
    return CF_EINVAL;
  }
  return CF_OK;
}

/* the pieces (a structure's two tiles, a vertex's sectors), which are designed (a vertex: all),
 * the file's thickness (which the others keep), and their areas at the design state p->t: a
 * structure's over its copies, scaled conformal copies eta^(2p) larger (and eta^p thicker); a
 * vertex's sectors times its cells */
static cf_status t_pieces(cf_problem *p, const cf_design_opts *o, cf_pieces *m, cf_diag *d)
{
  m->what = p->vertex ? "the vertex" : "the structure's cell";
  m->thickness = p->thickness;
  m->t = p->t;
  m->engine = engine;
  m->ctx = p;
  if (p->vertex) {
    m->K = p->vertex->n;
    for (int k = 0; k < m->K; k++) m->h0[k] = p->vertex->hsec[k] > 0 ? p->vertex->hsec[k] : p->vertex->thickness, m->designed[k] = 1;
  } else {
    cf_tcell *c = p->structure;
    m->K = 2;
    for (int k = 0; k < 2; k++) m->h0[k] = c->htile[k] > 0 ? c->htile[k] : c->thickness;
    m->designed[0] = (o->tiles & 1) != 0, m->designed[1] = (o->tiles & 2) != 0;
  }
  double one[KMAX], E[3][KMAX];
  for (int k = 0; k < KMAX; k++) one[k] = 1;
  if (engine(p, p->t, one, E) != CF_OK) {
    snprintf(d->msg, sizeof d->msg, "%s does not build at the design state t=%.17g", m->what, p->t);
    return CF_EDESIGN;
  }
  if (p->vertex) {
    sector_areas(p->vertex, m->area);
    for (int k = 0; k < m->K; k++) m->area[k] *= cf_miura_cells(p->vertex);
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
  m->area[0] = f * A[0], m->area[1] = f * A[1];
  return CF_OK;
}

/* the design module's result as rows: the stiffness targets, or the profile E*(t) at the path's
 * samples (the states after the volume state, in order); the worst relative misfit after */
static cf_status t_rows(const cf_design *dr, const cf_design_opts *o, cf_tdesign *r)
{
  int n = o->goal == CF_GOAL_STIFFNESS ? o->ntargets : o->path_n;
  cf_field *prof = NULL;
  if (o->goal == CF_GOAL_PROFILE && cf_field_expr(o->profile, "t", &prof, NULL, 0) != CF_OK) return CF_EINVAL;
  r->rows = calloc((size_t)n + 1, sizeof *r->rows);
  if (!r->rows) {
    cf_field_free(prof);
    return CF_ENOMEM;
  }
  r->nrows = n;
  r->worst = 0;
  for (int i = 0; i < n; i++) {
    cf_tdesign_row *w = &r->rows[i];
    if (o->goal == CF_GOAL_STIFFNESS) {
      const cf_design_target *T = &o->targets[i];
      *w = (cf_tdesign_row){T->t, T->slope, T->tile, T->value, dr->target_before[i], dr->target_model[i], dr->target_after[i]};
    } else {
      const cf_design_state *s = &dr->states[1 + i];
      double v[3];
      cf_field_eval(prof, s->t, s->t, 0, v);
      *w = (cf_tdesign_row){s->t, 0, 2, v[0], s->before[2], s->model[2], s->after[2]};
    }
    if (w->target != 0) r->worst = fmax(r->worst, fabs(w->after - w->target) / fabs(w->target));
  }
  cf_field_free(prof);
  return CF_OK;
}

/* the goal itself, of a verified design: CF_EDESIGN when a stiffness target is missed by more
 * than goal_tol */
static cf_status t_goal(const cf_design_opts *o, double h0, cf_tdesign *r)
{
  if (r->verified && o->goal == CF_GOAL_STIFFNESS && r->worst > o->goal_tol) {
    double lo = isnan(o->h_min) ? 0.2 * h0 : o->h_min, hi = isnan(o->h_max) ? 5 * h0 : o->h_max;
    snprintf(r->why, sizeof r->why, "the targets are not reached: the worst misses by %.3g (relative; --goal-tol %.3g); the "
             "thickness bounds or the budget stop it (thickness in [%.9g, %.9g])", r->worst, o->goal_tol, lo, hi);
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
  cf_problem pp;
  if ((st = cf_problem_clone(p0, &pp)) != CF_OK) return st;
  cf_pieces m;
  memset(&m, 0, sizeof m);
  cf_design dr;
  memset(&dr, 0, sizeof dr);
  st = t_pieces(&pp, o, &m, d);
  r->K = m.K;
  if (st == CF_OK) st = cf_design_pieces(&m, o, &dr, r->h, d);
  /* from here a design is reported: not verified is CF_OK with r->why */
  if (st == CF_OK) st = t_rows(&dr, o, r);
  if (st == CF_OK) {
    r->goal_before = dr.goal_before, r->goal_after = dr.goal_after;
    r->volume_before = dr.volume_before, r->volume_after = dr.volume_after, r->volume_target = dr.volume_target;
    r->model_error = dr.model_error, r->gradient_error = dr.gradient_error;
    r->verified = dr.verified, r->evals = dr.nlopt_evals;
    r->algorithm = dr.algorithm, r->nlopt_message = dr.nlopt_message;
    snprintf(r->why, sizeof r->why, "%s", dr.why);
    st = t_goal(o, m.thickness, r);
  }
  cf_design_clear(&dr);
  cf_problem_clear(&pp);
  return st;
}

/* design.json, design.csv, overrides.txt (the designed thickness as a --set line) and, for the
 * profile goal, energy.png (E(t) before and after against E*), all written atomically */
void cf_tdesign_list(const cf_tdesign *r, char *out, size_t len)
{
  size_t L = 0;
  out[0] = 0;
  for (int k = 0; k < r->K && L + 30 < len; k++) L += (size_t)snprintf(out + L, len - L, "%s%.17g", k ? ", " : "", r->h[k]);
}
