/* Meshes of the folded tiles: allocation, normals, and the mesh of a single crease's two tiles
 * (reference and folded positions of every vertex). */
#include "core/core.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void cf_mesh_clear(cf_mesh *m)
{
  free(m->x);
  free(m->y);
  free(m->n);
  free(m->lambda);
  free(m->density);
  free(m->h);
  free(m->tri);
  free(m->tri_tile);
  free(m->blk);
  free(m->twin);
  free(m->twin_x);
  memset(m, 0, sizeof *m);
}

cf_status cf_mesh_alloc_blocks(cf_mesh *m, size_t np, size_t nt, size_t nblock)
{
  memset(m, 0, sizeof *m);
  m->np = np;
  m->nt = nt;
  m->nblock = nblock;
  m->x = calloc(2 * np, sizeof *m->x);
  m->y = calloc(3 * np, sizeof *m->y);
  m->n = calloc(3 * np, sizeof *m->n);
  m->lambda = calloc(np, sizeof *m->lambda);
  m->density = calloc(np, sizeof *m->density);
  m->h = calloc(np, sizeof *m->h);
  m->tri = calloc(3 * nt, sizeof *m->tri);
  m->tri_tile = calloc(nt, sizeof *m->tri_tile);
  m->blk = calloc(3 * nblock + 1, sizeof *m->blk); /* + 1: a plain vertex list has no blocks */
  if (!m->x || !m->y || !m->n || !m->lambda || !m->density || !m->h || !m->tri || !m->tri_tile || !m->blk) {
    cf_mesh_clear(m);
    return CF_ENOMEM;
  }
  return CF_OK;
}

size_t cf_mesh_twin_index(const cf_mesh *m, size_t v)
{
  if (!m->twin || m->nblock) return (size_t)-1;
  size_t per = (m->ns + 1) * (1 + 2 * m->nv), i = v % per;
  return i <= m->ns ? (v / per) * (m->ns + 1) + i : (size_t)-1;
}

static void unit3(double *n)
{
  double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (nn > 0)
    for (int i = 0; i < 3; i++) n[i] /= nn;
}

void cf_mesh_normals(cf_mesh *m)
{
  memset(m->n, 0, 3 * m->np * sizeof *m->n);
  size_t nc = m->twin ? m->np / ((m->ns + 1) * (1 + 2 * m->nv)) * (m->ns + 1) : 0;
  for (size_t c = 0; c < nc; c++) memset(&m->twin[6 * c], 0, 3 * sizeof *m->twin);
  for (size_t t = 0; t < m->nt; t++) {
    const int *v = &m->tri[3 * t];
    double a[3], b[3];
    for (int i = 0; i < 3; i++) a[i] = m->y[3 * v[1] + i] - m->y[3 * v[0] + i], b[i] = m->y[3 * v[2] + i] - m->y[3 * v[0] + i];
    double nn[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    for (int k = 0; k < 3; k++) {
      /* at a crease vertex the right tile's triangles make its own normal */
      size_t tw = m->tri_tile[t] == 1 ? cf_mesh_twin_index(m, (size_t)v[k]) : (size_t)-1;
      double *dst = tw != (size_t)-1 ? &m->twin[6 * tw] : &m->n[3 * v[k]];
      for (int i = 0; i < 3; i++) dst[i] += nn[i];
    }
  }
  for (size_t k = 0; k < m->np; k++) unit3(&m->n[3 * k]);
  for (size_t c = 0; c < nc; c++) unit3(&m->twin[6 * c]);
}

cf_status cf_mesh_split_tiles(const cf_mesh *m, cf_mesh *out, int *point_tile_out[])
{
  memset(out, 0, sizeof *out);
  if (point_tile_out) *point_tile_out = NULL;
  size_t per = (m->ns + 1) * (1 + 2 * m->nv);
  size_t ntw = m->twin && !m->nblock && per ? m->np / per * (m->ns + 1) : 0, np = m->np + ntw;
  out->np = np, out->nt = m->nt, out->ns = m->ns, out->nv = m->nv, out->valley = m->valley;
  out->x = malloc(2 * np * sizeof *out->x + 1);
  out->y = malloc(3 * np * sizeof *out->y + 1);
  out->n = malloc(3 * np * sizeof *out->n + 1);
  out->lambda = malloc(np * sizeof *out->lambda + 1);
  out->density = malloc(np * sizeof *out->density + 1);
  out->h = m->h ? malloc(np * sizeof *out->h + 1) : NULL;
  out->tri = malloc(3 * m->nt * sizeof *out->tri + 1);
  out->tri_tile = malloc(m->nt * sizeof *out->tri_tile + 1);
  int *pt = malloc(np * sizeof *pt + 1);
  if (!out->x || !out->y || !out->n || !out->lambda || !out->density || (m->h && !out->h) || !out->tri ||
      !out->tri_tile || !pt) {
    free(pt);
    cf_mesh_clear(out);
    return CF_ENOMEM;
  }
  memcpy(out->x, m->x, 2 * m->np * sizeof *out->x);
  memcpy(out->y, m->y, 3 * m->np * sizeof *out->y);
  memcpy(out->n, m->n, 3 * m->np * sizeof *out->n);
  memcpy(out->lambda, m->lambda, m->np * sizeof *out->lambda);
  memcpy(out->density, m->density, m->np * sizeof *out->density);
  if (m->h) memcpy(out->h, m->h, m->np * sizeof *out->h);
  memcpy(out->tri_tile, m->tri_tile, m->nt * sizeof *out->tri_tile);
  for (size_t c = 0; c < ntw; c++) {
    /* copy c is crease point c % (ns + 1) of cell c / (ns + 1) (the layout: each cell's crease row first) */
    size_t i = m->np + c, v = (c / (m->ns + 1)) * per + c % (m->ns + 1);
    for (int q = 0; q < 2; q++) out->x[2 * i + q] = m->twin_x ? m->twin_x[2 * c + q] : m->x[2 * v + q];
    for (int q = 0; q < 3; q++) out->y[3 * i + q] = m->y[3 * v + q], out->n[3 * i + q] = m->twin[6 * c + q];
    out->lambda[i] = m->twin[6 * c + 3], out->density[i] = m->twin[6 * c + 4];
    if (out->h) out->h[i] = m->twin[6 * c + 5];
  }
  for (size_t i = 0; i < np; i++) pt[i] = -2;
  for (size_t t = 0; t < m->nt; t++)
    for (int k = 0; k < 3; k++) {
      size_t v = (size_t)m->tri[3 * t + k], tw = m->tri_tile[t] == 1 ? cf_mesh_twin_index(m, v) : (size_t)-1;
      if (tw != (size_t)-1 && tw < ntw) v = m->np + tw;
      out->tri[3 * t + k] = (int)v;
      pt[v] = pt[v] == -2 || pt[v] == m->tri_tile[t] ? m->tri_tile[t] : -1;
    }
  for (size_t i = 0; i < np; i++)
    if (pt[i] == -2) pt[i] = 0; /* in no triangle */
  if (point_tile_out) *point_tile_out = pt;
  else free(pt);
  return CF_OK;
}

cf_status cf_mesh_tile(const cf_mesh *m, int tile, cf_mesh *out)
{
  cf_mesh sp;
  int *pt = NULL;
  memset(out, 0, sizeof *out);
  cf_status st = cf_mesh_split_tiles(m, &sp, &pt);
  if (st != CF_OK) return st;
  size_t np = 0, nt = 0;
  int *id = malloc(sp.np * sizeof *id + 1);
  if (!id) {
    free(pt);
    cf_mesh_clear(&sp);
    return CF_ENOMEM;
  }
  for (size_t i = 0; i < sp.np; i++) id[i] = -1;
  for (size_t t = 0; t < sp.nt; t++) { /* the tile's vertices marked, */
    if (sp.tri_tile[t] != tile) continue;
    nt++;
    for (int k = 0; k < 3; k++) id[sp.tri[3 * t + k]] = 0;
  }
  for (size_t i = 0; i < sp.np; i++) /* then numbered in their order in sp (a vertex list: no layout, no twin) */
    if (id[i] >= 0) id[i] = (int)np++;
  st = cf_mesh_alloc_blocks(out, np, nt, 0);
  if (st == CF_OK) {
    out->ns = sp.ns, out->nv = sp.nv, out->valley = sp.valley;
    for (size_t i = 0; i < sp.np; i++) {
      if (id[i] < 0) continue;
      size_t k = (size_t)id[i];
      memcpy(&out->x[2 * k], &sp.x[2 * i], 2 * sizeof *out->x);
      memcpy(&out->y[3 * k], &sp.y[3 * i], 3 * sizeof *out->y);
      memcpy(&out->n[3 * k], &sp.n[3 * i], 3 * sizeof *out->n);
      out->lambda[k] = sp.lambda[i], out->density[k] = sp.density[i];
      out->h[k] = sp.h ? sp.h[i] : 0;
    }
    size_t q = 0;
    for (size_t t = 0; t < sp.nt; t++) {
      if (sp.tri_tile[t] != tile) continue;
      for (int k = 0; k < 3; k++) out->tri[3 * q + k] = id[sp.tri[3 * t + k]];
      out->tri_tile[q++] = tile;
    }
  }
  free(id);
  free(pt);
  cf_mesh_clear(&sp);
  return st;
}

cf_status cf_mesh_alloc(cf_mesh *m, size_t ns, size_t nv, size_t cells)
{
  memset(m, 0, sizeof *m);
  m->ns = ns;
  m->nv = nv;
  m->np = (ns + 1) * (1 + 2 * nv) * cells;
  m->nt = 2 * 2 * ns * nv * cells;
  m->x = calloc(2 * m->np, sizeof *m->x);
  m->y = calloc(3 * m->np, sizeof *m->y);
  m->n = calloc(3 * m->np, sizeof *m->n);
  m->lambda = calloc(m->np, sizeof *m->lambda);
  m->density = calloc(m->np, sizeof *m->density);
  m->h = calloc(m->np, sizeof *m->h);
  m->tri = calloc(3 * m->nt, sizeof *m->tri);
  m->tri_tile = calloc(m->nt, sizeof *m->tri_tile);
  m->twin = calloc(6 * (ns + 1) * cells, sizeof *m->twin);
  if (!m->x || !m->y || !m->n || !m->lambda || !m->density || !m->h || !m->tri || !m->tri_tile || !m->twin) {
    cf_mesh_clear(m);
    return CF_ENOMEM;
  }
  return CF_OK;
}

cf_status cf_mesh_build(cf_plan *plan, const cf_problem *p, double t, size_t ns, size_t nv,
                        cf_mesh *m, cf_side *fail_side, double *fail_s)
{
  memset(m, 0, sizeof *m);
  if (ns < 1 || nv < 1 || ns > 100000 || nv > 100000) return CF_EINVAL;
  const cf_crease *c = &p->crease;
  cf_status st = cf_mesh_alloc(m, ns, nv, 1);
  if (st != CF_OK) return st;
  if (cf_crease_two_sheets(c) && !(m->twin_x = calloc(2 * (ns + 1), sizeof *m->twin_x))) {
    cf_mesh_clear(m);
    return CF_ENOMEM;
  }
  double *s = calloc(ns + 1, sizeof *s), *send = calloc(ns + 1, sizeof *send);
  cf_frame_point *fr = calloc(ns + 1, sizeof *fr), *frend = calloc(ns + 1, sizeof *frend);
  size_t *which = calloc(ns + 1, sizeof *which), nend = 0; /* a straight segment's point: its end's frame */
  cf_frame *frame = NULL;
  st = CF_ENOMEM;
  if (!s || !fr || !send || !frend || !which) goto out;
  for (size_t i = 0; i <= ns; i++) s[i] = i == ns ? c->s2 : c->s1 + (c->s2 - c->s1) * (double)i / (double)ns;
  if ((st = cf_frame_alloc(c, &p->frame, &frame)) != CF_OK) goto out;
  if ((st = cf_frame_solve(frame, t, ns + 1, s, fr)) != CF_OK) goto out;
  /* the points on straight segments: planar tiles, placed by the frame at the segment's bounding
   * end (one rigid motion per tile and segment); the ends increase with i, so the list is sorted */
  for (size_t i = 0; i <= ns; i++) {
    int on;
    double se;
    which[i] = (size_t)-1;
    if ((st = cf_plan_straight_at(plan, s[i], t, &on, &se)) != CF_OK) {
      if (fail_side) *fail_side = (cf_side)on; /* the segment's side and s, not the grid point's */
      if (fail_s) *fail_s = se;
      goto out;
    }
    if (!on) continue;
    if (nend == 0 || send[nend - 1] != se) send[nend++] = se;
    which[i] = nend - 1;
  }
  if (nend && (st = cf_frame_solve(frame, t, nend, send, frend)) != CF_OK) goto out;
  double nL[3] = {0}, tR[3] = {0};
  for (int side = 0; side < 2; side++) {
    for (size_t i = 0; i <= ns; i++) {
      double h = p->tile[side].thickness;
      if (p->tile[side].h) {
        double hd[3];
        cf_field_eval(p->tile[side].h, s[i], t, 0, hd);
        h = hd[0];
      }
      for (size_t j = 0; j <= nv; j++) {
        cf_tile_point tp;
        st = which[i] != (size_t)-1
                 ? cf_plan_planar_point(plan, (cf_side)side, s[i], t, (double)j / (double)nv, &frend[which[i]], &tp)
                 : cf_plan_tile_point(plan, (cf_side)side, s[i], t, (double)j / (double)nv, &fr[i], &tp);
        if (st != CF_OK) {
          if (fail_side) *fail_side = (cf_side)side;
          if (fail_s) *fail_s = s[i];
          goto out;
        }
        size_t k = cf_mesh_vid(ns, nv, side, i, j);
        if (j == 0 && side == 1) {
          /* the crease vertex is shared: the left tile's values in the arrays, the right tile's in
           * twin (its normal, curvature, energy density and thickness there) */
          double *tw = &m->twin[6 * i];
          for (int q = 0; q < 3; q++) tw[q] = tp.n[q];
          if (m->twin_x) m->twin_x[2 * i] = tp.x[0], m->twin_x[2 * i + 1] = tp.x[1]; /* its own sheet's point */
          tw[3] = sqrt(tp.lambda2);
          double hh = h;
          if (p->tile[side].hx) {
            double hd[3];
            cf_field_eval(p->tile[side].hx, tp.x[0], tp.x[1], 0, hd);
            hh = hd[0];
          }
          tw[5] = hh;
          tw[4] = p->modulus * hh * hh * hh / 24.0 * tp.lambda2;
          if (i == ns / 2 && nv >= 1) {
            cf_tile_point t1;
            st = which[i] != (size_t)-1 ? cf_plan_planar_point(plan, CF_RIGHT, s[i], t, 1.0, &frend[which[i]], &t1)
                                        : cf_plan_tile_point(plan, CF_RIGHT, s[i], t, 1.0, &fr[i], &t1);
            if (st != CF_OK) goto out;
            for (int q = 0; q < 3; q++) tR[q] = t1.y[q] - tp.y[q];
          }
          continue;
        }
        m->x[2 * k] = tp.x[0];
        m->x[2 * k + 1] = tp.x[1];
        for (int q = 0; q < 3; q++) {
          m->y[3 * k + q] = tp.y[q];
          m->n[3 * k + q] = tp.n[q];
        }
        if (j == 0 && i == ns / 2)
          for (int q = 0; q < 3; q++) nL[q] = tp.n[q];
        m->lambda[k] = sqrt(tp.lambda2);
        if (p->tile[side].hx) {
          double hd[3];
          cf_field_eval(p->tile[side].hx, tp.x[0], tp.x[1], 0, hd);
          h = hd[0];
        }
        m->h[k] = h;
        m->density[k] = p->modulus * h * h * h / 24.0 * tp.lambda2;
      }
    }
  }
  /* valley when the right tile rises to the front (+z image) side of the left tile */
  m->valley = nL[0] * tR[0] + nL[1] * tR[1] + nL[2] * tR[2] > 0;
  size_t q = 0;
  for (int side = 0; side < 2; side++)
    for (size_t i = 0; i < ns; i++)
      for (size_t j = 0; j < nv; j++) {
        int a = (int)cf_mesh_vid(ns, nv, side, i, j), b = (int)cf_mesh_vid(ns, nv, side, i + 1, j);
        int cc = (int)cf_mesh_vid(ns, nv, side, i + 1, j + 1), d = (int)cf_mesh_vid(ns, nv, side, i, j + 1);
        /* counter-clockwise in the reference plane: the left tile lies at +v to the left */
        int ccw = (side == 0);
        int t1[3] = {a, b, cc}, t2[3] = {a, cc, d};
        if (!ccw) {
          t1[1] = cc, t1[2] = b;
          t2[1] = d, t2[2] = cc;
        }
        memcpy(&m->tri[3 * q], t1, sizeof t1);
        m->tri_tile[q++] = side;
        memcpy(&m->tri[3 * q], t2, sizeof t2);
        m->tri_tile[q++] = side;
      }
  st = CF_OK;
out:
  cf_frame_free(frame);
  free(s);
  free(fr);
  free(send);
  free(frend);
  free(which);
  if (st != CF_OK) cf_mesh_clear(m);
  return st;
}
