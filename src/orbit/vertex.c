/* The vertex interface: one entry for every kind of curved Miura vertex, so that the kinds do not
 * call each other.  A vertex is planar (src/orbit/miura.c: planar creases by reflections), a ruling
 * loop vertex (src/orbit/loops.c, Algorithm 6) or a loop vertex as the unit cell of a doubly
 * periodic sheet (src/orbit/lcell.c, built on loops.c).  This file dispatches on the kind and
 * composes what all kinds share: the crossing test of the folded sheet. */
#include "orbit/orbit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

cf_status cf_miura_build(cf_miura *m, char *msg, size_t len)
{
  cf_status st = m->loops ? (m->lcell ? cf_lcell_build(m, msg, len) : cf_loops_build(m, msg, len)) : cf_planar_build(m, msg, len);
  /* an energy beyond doubles (material.modulus x thickness^3 near 1e308) is refused, never an inf
   * or NaN result */
  int finite = isfinite(m->side_energy[0]) && isfinite(m->side_energy[1]) && isfinite(m->energy_err);
  for (int j = 0; j < m->n && j < CF_MIURA_MAX; j++) finite &= isfinite(m->energy[j]) != 0;
  if (st == CF_OK && !finite) {
    if (msg)
      snprintf(msg, len, "the vertex's energy is not finite: material.modulus %g x thickness %g cubed is beyond doubles; "
               "expected values in range (other units)", m->modulus, m->thickness);
    return CF_EINVAL;
  }
  return st;
}

cf_status cf_miura_check(const cf_miura *m, cf_tcheck *r)
{
  if (m->loops) return cf_loops_check(m, r, NULL);
  return cf_planar_check(m, r);
}

static cf_status vertex_mesh(const cf_miura *m, size_t ns, size_t nv, int copies, cf_mesh *out, int normals)
{
  /* a loops cell: its own copies (lcopies) */
  if (m->loops)
    return m->lcell ? cf_lcell_mesh(m, ns, nv, m->lcopies, out, normals) : copies == 1 ? cf_loops_mesh(m, ns, nv, out, normals) : CF_EINVAL;
  return cf_planar_mesh(m, ns, nv, copies, out, normals);
}

cf_status cf_miura_mesh(const cf_miura *m, size_t ns, size_t nv, int copies, cf_mesh *out)
{
  return vertex_mesh(m, ns, nv, copies, out, 1);
}

/* the folded sectors crossing each other: a 32 x 4 block mesh of the column, triangles of
 * different blocks tested, neighbours along creases and at the vertex skipped */
static cf_status miura_cross(const cf_miura *m, int *hit, double where[3], int reference)
{
  *hit = 0;
  cf_mesh me;
  int copies = m->copies < 64 ? m->copies : 64;
  /* a loops cell: its first 8 x 8 copies (a closing group has at most p* x q* distinct ones) */
  int lc[2] = {m->lcopies[0] < 8 ? m->lcopies[0] : 8, m->lcopies[1] < 8 ? m->lcopies[1] : 8};
  /* room for the mesh and the test's buffers (~1000 triangles a cell, ~1 kB each: cf_heap_reserve) */
  cf_heap_reserve((size_t)(m->loops && m->lcell ? lc[0] * lc[1] : copies) * 1024 * 1024);
  cf_status st = m->loops && m->lcell ? cf_lcell_mesh(m, 32, 4, lc, &me, 0) : vertex_mesh(m, 32, 4, copies, &me, 0);
  if (st != CF_OK) return st;
  int *patch = malloc((me.nt + 1) * sizeof *patch);
  if (!patch) {
    cf_mesh_clear(&me);
    return CF_ENOMEM;
  }
  cf_mesh_block_patches(&me, patch);
  int pair[2];
  st = (reference ? cf_mesh_self_cross_reference : cf_mesh_self_cross)(&me, patch, 1e-9, 1, hit, pair, where);
  free(patch);
  cf_mesh_clear(&me);
  return st;
}

cf_status cf_miura_cross(const cf_miura *m, int *hit, double where[3])
{
  return miura_cross(m, hit, where, 0);
}

static cf_status validate(const cf_miura *m, cf_tcheck *r_out, double *thm, char *msg, size_t len, int reference)
{
  cf_tcheck rr, *r = r_out ? r_out : &rr;
  cf_status st;
  if (m->loops) {
    st = cf_loops_validate(m, r, thm, msg, len);
    if (st == CF_OK && m->lcell) st = cf_lcell_validate(m, msg, len);
    if (st != CF_OK) return st;
    int hit = 0;
    double hx[3];
    if (miura_cross(m, &hit, hx, reference) == CF_OK && hit) {
      if (m->lcell)
        snprintf(msg, len, "the folded tiles cross each other near (%.6g, %.6g, %.6g): the sheet of %d x %d cells would pass "
                 "through itself; expected fewer copies, another vertex.loops.cell.axis, or other folds or bending", hx[0],
                 hx[1], hx[2], m->lcopies[0], m->lcopies[1]);
      else
        snprintf(msg, len, "the folded tiles cross each other near (%.6g, %.6g, %.6g): the sheet would pass through itself; "
                 "expected other folds, branch or bending", hx[0], hx[1], hx[2]);
      return CF_ETILES;
    }
    return CF_OK;
  }
  if ((st = reference ? cf_planar_validate_reference(m, r, thm, msg, len) : cf_planar_validate(m, r, thm, msg, len)) != CF_OK)
    return st;
  int hit = 0;
  double hx[3];
  if (miura_cross(m, &hit, hx, reference) == CF_OK && hit) {
    snprintf(msg, len, "the folded sectors cross each other near (%.6g, %.6g, %.6g): the sheet would pass through itself "
             "(a degree-4 vertex folds 3:1 when it does not); expected other crease directions or axis", hx[0], hx[1], hx[2]);
    return CF_ETILES;
  }
  return CF_OK;
}

cf_status cf_miura_validate(const cf_miura *m, cf_tcheck *r_out, double *thm, char *msg, size_t len)
{
  return validate(m, r_out, thm, msg, len, 0);
}

/* the validation as it was (tests/test_validate.c): the planar check and the crossing test's hash */
cf_status cf_miura_validate_reference(const cf_miura *m, cf_tcheck *r_out, double *thm, char *msg, size_t len)
{
  return validate(m, r_out, thm, msg, len, 1);
}
