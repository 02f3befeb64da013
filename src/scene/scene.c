/* One energy for every kind of scene: a structure's or a vertex's state rebuilt and validated as
 * `energy` validates it (a single crease's energy is the plan's, src/core/energy.c). */
#include "scene/scene.h"

#include <math.h>
#include <string.h>

/* an energy record without margins (structures, vertices, failed points): the margins infinite,
 * no failing s */
void cf_energy_no_margins(cf_energy *e)
{
  memset(e, 0, sizeof *e);
  e->tile[0].margin_rulings = e->tile[1].margin_rulings = e->margin_kappa = HUGE_VAL;
  e->fail_s = NAN;
}

/* a structure's point: the cell rebuilt at the point's t, modulus and thickness and validated as
 * energy validates it (cf_tstructure_validate); the tiles' energies summed over the cells (E_left:
 * every cell's tile 1, E_right: tile 2); no margins; the error estimate |S_h - S_2h|/15 of the
 * cell's Simpson rule (4096 steps, O(h^4)) over the copies */
static cf_status structure_energy(cf_problem *q, cf_energy *e, char *msg, size_t len)
{
  cf_energy_no_margins(e);
  cf_tcell *c = q->structure;
  c->t = q->t;
  c->modulus = q->modulus;
  c->thickness = q->thickness;
  cf_status st = cf_tcell_build(c, msg, len);
  if (st == CF_OK) st = cf_tstructure_validate(c, q->copies, NULL, msg, len);
  e->status = st;
  if (st != CF_OK) return st;
  double tile[2];
  e->total = cf_tstructure_energy(c, q->copies, tile); /* as `energy` reports it, bit for bit */
  e->tile[0].energy = tile[0];
  e->tile[1].energy = tile[1];
  /* the error estimate: the cell's Simpson rule against every other point, over the copies */
  double f = cf_tstructure_factor(c, q->copies, -1);
  for (int k = 0; k < 2; k++) e->tile[k].abserr = f * c->energy_err[k];
  e->abserr = e->tile[0].abserr + e->tile[1].abserr;
  e->method = c->kind == CF_CELL_CONFORMAL ? "conical tiles, exact 1-D log-form integral" : "cylindrical tiles, exact 1-D integral";
  return CF_OK;
}

/* a Miura vertex's point: rebuilt at the point's t and material and validated (cf_miura_validate);
 * E_left, E_right the sheet on either side of the vertex's ruling (all sectors' parts there),
 * E_total the sectors' sum */
static cf_status vertex_energy(cf_problem *q, cf_energy *e, char *msg, size_t len)
{
  cf_energy_no_margins(e);
  cf_miura *m = q->vertex;
  m->t = q->t;
  m->modulus = q->modulus;
  m->thickness = q->thickness;
  cf_status st = cf_miura_build(m, msg, len);
  if (st == CF_OK) st = cf_miura_validate(m, NULL, NULL, msg, len);
  e->status = st;
  if (st != CF_OK) return st;
  /* the cells: a column's copies, or a loop cell's lcopies */
  double cells = cf_miura_cells(m);
  e->tile[0].energy = cells * m->side_energy[0];
  e->tile[1].energy = cells * m->side_energy[1];
  e->total = cf_miura_energy(m); /* as `energy` reports it: the same number bit for bit */
  e->abserr = cells * m->energy_err;
  e->method = m->loops ? "ruling loops, exact log-form 1-D integral" : "cylindrical sectors, exact 1-D integral";
  return CF_OK;
}

cf_status cf_scene_energy(cf_problem *q, cf_energy *e, char *msg, size_t len)
{
  if (msg && len) msg[0] = 0;
  if (q->vertex) return vertex_energy(q, e, msg, len);
  if (q->structure) return structure_energy(q, e, msg, len);
  return CF_EINVAL;
}

const char *cf_scene_method(const cf_problem *q)
{
  if (q->vertex) return q->vertex->loops ? "ruling loops, exact log-form 1-D integral (CVODES quadrature)"
                                         : "cylindrical sectors, exact 1-D integral (Simpson on the grid)";
  if (q->structure) return q->structure->kind == CF_CELL_CONFORMAL
                               ? "conical tiles, exact 1-D log-form integral (Simpson on the grid of the cell)"
                               : "cylindrical tiles, exact 1-D integral (Simpson on the grid of the cell)";
  return "";
}
