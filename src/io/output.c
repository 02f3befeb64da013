/* Meshes of the folded tiles and their files: VTK XML PolyData (ParaView), OBJ (Blender) and
 * FOLD (origami tools: crease pattern and folded form), all written atomically. */
#define _POSIX_C_SOURCE 200809L
#include "io/io.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>


/* ---------------------------------------------------------------- a growable text buffer */
typedef struct {
  char *b;
  size_t n, cap;
  int bad;
} buf;

static void bp(buf *o, const char *fmt, ...)
{
  if (o->bad) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(o->b ? o->b + o->n : NULL, o->b ? o->cap - o->n : 0, fmt, ap);
    va_end(ap);
    if (k < 0) {
      o->bad = 1;
      return;
    }
    if (o->b && o->n + (size_t)k < o->cap) {
      o->n += (size_t)k;
      return;
    }
    size_t nc = o->cap ? o->cap * 2 : 65536;
    while (nc < o->n + (size_t)k + 1) nc *= 2;
    char *nb = realloc(o->b, nc);
    if (!nb) {
      o->bad = 1;
      return;
    }
    o->b = nb;
    o->cap = nc;
  }
}

static cf_status finish(buf *o, const char *path)
{
  cf_status st = o->bad ? CF_ENOMEM : cf_write_atomic(path, o->b, o->n);
  free(o->b);
  return st;
}

static void vtk_array(buf *o, const char *name, int comps, const double *v, size_t n)
{
  bp(o, "        <DataArray type=\"Float64\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"ascii\">\n",
     name, comps);
  for (size_t i = 0; i < n; i++) {
    bp(o, "         ");
    for (int c = 0; c < comps; c++) bp(o, " %.17g", v[(size_t)comps * i + (size_t)c]);
    bp(o, "\n");
  }
  bp(o, "        </DataArray>\n");
}

cf_status cf_write_vtp(const cf_mesh *m, int folded, const char *path)
{
  buf o = {0};
  double *ref = malloc(3 * m->np * sizeof *ref);
  if (!ref) return CF_ENOMEM;
  for (size_t i = 0; i < m->np; i++) {
    ref[3 * i] = m->x[2 * i];
    ref[3 * i + 1] = m->x[2 * i + 1];
    ref[3 * i + 2] = 0;
  }
  bp(&o, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
  bp(&o, "  <PolyData>\n    <Piece NumberOfPoints=\"%zu\" NumberOfPolys=\"%zu\">\n", m->np, m->nt);
  bp(&o, "      <Points>\n");
  vtk_array(&o, "Points", 3, folded ? m->y : ref, m->np);
  bp(&o, "      </Points>\n      <PointData Scalars=\"energy_density\" Normals=\"normal\">\n");
  vtk_array(&o, "reference", 3, ref, m->np);
  if (folded) vtk_array(&o, "normal", 3, m->n, m->np);
  vtk_array(&o, "curvature", 1, m->lambda, m->np);
  vtk_array(&o, "energy_density", 1, m->density, m->np);
  if (m->h) vtk_array(&o, "thickness", 1, m->h, m->np);
  bp(&o, "      </PointData>\n      <CellData Scalars=\"tile\">\n");
  bp(&o, "        <DataArray type=\"Int32\" Name=\"tile\" format=\"ascii\">\n");
  for (size_t i = 0; i < m->nt; i++) bp(&o, " %d", m->tri_tile[i]);
  bp(&o, "\n        </DataArray>\n      </CellData>\n      <Polys>\n");
  bp(&o, "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
  for (size_t i = 0; i < m->nt; i++) bp(&o, " %d %d %d\n", m->tri[3 * i], m->tri[3 * i + 1], m->tri[3 * i + 2]);
  bp(&o, "        </DataArray>\n        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (size_t i = 0; i < m->nt; i++) bp(&o, " %zu", 3 * (i + 1));
  bp(&o, "\n        </DataArray>\n      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
  free(ref);
  return finish(&o, path);
}

cf_status cf_write_obj(const cf_mesh *m, const char *path)
{
  buf o = {0};
  bp(&o, "# curvefold %s: folded tiles (g left, g right); vt = reference (flat sheet) coordinates\n",
     CF_VERSION);
  for (size_t i = 0; i < m->np; i++) bp(&o, "v %.17g %.17g %.17g\n", m->y[3 * i], m->y[3 * i + 1], m->y[3 * i + 2]);
  for (size_t i = 0; i < m->np; i++) bp(&o, "vt %.17g %.17g\n", m->x[2 * i], m->x[2 * i + 1]);
  for (size_t i = 0; i < m->np; i++) bp(&o, "vn %.17g %.17g %.17g\n", m->n[3 * i], m->n[3 * i + 1], m->n[3 * i + 2]);
  for (int side = 0; side < 2; side++) {
    bp(&o, "g %s\n", side == 0 ? "left" : "right");
    for (size_t i = 0; i < m->nt; i++) {
      if (m->tri_tile[i] != side) continue;
      int a = m->tri[3 * i] + 1, b = m->tri[3 * i + 1] + 1, c = m->tri[3 * i + 2] + 1;
      bp(&o, "f %d/%d/%d %d/%d/%d %d/%d/%d\n", a, a, a, b, b, b, c, c, c);
    }
  }
  return finish(&o, path);
}

/* FOLD 1.1: the grid's edges with the crease as M or V, the outer rows and end rulings as B,
 * the other rulings and the diagonals as F; the folded form in the root frame, the crease
 * pattern in a second frame. */
/* FOLD 1.1 text: the folded form (vertices rep[0..nu-1] of the mesh, or all when rep is NULL;
 * faces through newid, collapsed ones left out), the edges and their assignments, the crease
 * pattern as a second frame */
static void fold_json(buf *o, const cf_mesh *m, int nu, const int *rep, const int *newid, size_t ne, const int *ev,
                      const char *ea)
{
  bp(o, "{\n  \"file_spec\": 1.1,\n  \"file_creator\": \"curvefold %s\",\n", CF_VERSION);
  bp(o, "  \"file_classes\": [\"singleModel\"],\n  \"frame_title\": \"folded form\",\n");
  bp(o, "  \"frame_classes\": [\"foldedForm\"],\n  \"frame_attributes\": [\"3D\"],\n");
  bp(o, "  \"vertices_coords\": [");
  for (int i = 0; i < nu; i++) {
    int k = rep ? rep[i] : i;
    bp(o, "%s[%.17g, %.17g, %.17g]", i ? ", " : "", m->y[3 * k], m->y[3 * k + 1], m->y[3 * k + 2]);
  }
  bp(o, "],\n  \"faces_vertices\": [");
  int first = 1;
  for (size_t t = 0; t < m->nt; t++) {
    int a = m->tri[3 * t], b = m->tri[3 * t + 1], c = m->tri[3 * t + 2];
    if (newid) a = newid[a], b = newid[b], c = newid[c];
    if (a == b || b == c || a == c) continue;
    bp(o, "%s[%d, %d, %d]", first ? "" : ", ", a, b, c);
    first = 0;
  }
  bp(o, "],\n  \"edges_vertices\": [");
  for (size_t e = 0; e < ne; e++) bp(o, "%s[%d, %d]", e ? ", " : "", ev[2 * e], ev[2 * e + 1]);
  bp(o, "],\n  \"edges_assignment\": [");
  for (size_t e = 0; e < ne; e++) bp(o, "%s\"%c\"", e ? ", " : "", ea[e]);
  bp(o, "],\n  \"file_frames\": [{\n    \"frame_title\": \"crease pattern\",\n");
  bp(o, "    \"frame_classes\": [\"creasePattern\"],\n    \"frame_attributes\": [\"2D\"],\n");
  bp(o, "    \"frame_inherit\": true,\n    \"frame_parent\": 0,\n    \"vertices_coords\": [");
  for (int i = 0; i < nu; i++) {
    int k = rep ? rep[i] : i;
    bp(o, "%s[%.17g, %.17g]", i ? ", " : "", m->x[2 * k], m->x[2 * k + 1]);
  }
  bp(o, "]\n  }]\n}\n");
}

/* Block meshes and structures: the vertices merged where the flat sheet puts them at the same
 * point (within 1e-10 of the sheet's size: neighbouring cells compute their shared creases
 * separately), the edges found from the triangles: one triangle 'B', two of one tile (of one cell,
 * or of two stacked cells) 'F', else a crease whose sense comes from the folded geometry: with the edge a -> b directed so
 * that triangle L lies to its left on the flat sheet and R to its right, and n_L, n_R their folded
 * normals (the images of +z), the fold is a valley seen from +z when (n_R x n_L).(y_b - y_a) > 0. */
/* a hash of the flat sheet's squares of side tol: each vertex looks for a representative within
 * tol in the 3 x 3 squares around its own (linear time, whatever the layout) */
static uint64_t sq_hash(long ix, long iy)
{
  uint64_t h = (uint64_t)ix * 0x9E3779B97F4A7C15ull ^ ((uint64_t)iy + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull;
  return h ^ (h >> 31);
}
typedef struct {
  int a, b, t0, t1, count;
} fedge;
static int cmp_edge(const void *pa, const void *pb)
{
  const fedge *x = pa, *y = pb;
  if (x->a != y->a) return (x->a > y->a) - (x->a < y->a);
  return (x->b > y->b) - (x->b < y->b);
}

/* the triangle's group: a block mesh's tile; a structure's tile in its cell */
static int tri_group(const cf_mesh *m, size_t t)
{
  if (m->nblock || m->ncopy[0] <= 0) return m->tri_tile[t];
  size_t per = (m->ns + 1) * (1 + 2 * m->nv);
  return 2 * (int)((size_t)m->tri[3 * t] / per) + m->tri_tile[t];
}

/* the folded normal of triangle t with its vertices taken counterclockwise on the flat sheet */
static void flat_ccw_normal(const cf_mesh *m, size_t t, double nn[3])
{
  int v[3] = {m->tri[3 * t], m->tri[3 * t + 1], m->tri[3 * t + 2]};
  double ar = (m->x[2 * v[1]] - m->x[2 * v[0]]) * (m->x[2 * v[2] + 1] - m->x[2 * v[0] + 1]) -
              (m->x[2 * v[1] + 1] - m->x[2 * v[0] + 1]) * (m->x[2 * v[2]] - m->x[2 * v[0]]);
  if (ar < 0) {
    int tmp = v[1];
    v[1] = v[2], v[2] = tmp;
  }
  double a[3], b[3];
  for (int i = 0; i < 3; i++) a[i] = m->y[3 * v[1] + i] - m->y[3 * v[0] + i], b[i] = m->y[3 * v[2] + i] - m->y[3 * v[0] + i];
  nn[0] = a[1] * b[2] - a[2] * b[1], nn[1] = a[2] * b[0] - a[0] * b[2], nn[2] = a[0] * b[1] - a[1] * b[0];
}

/* an edge of two or more triangles: 'F' within a tile, else the crease's sense from the geometry */
static char crease_assignment(const cf_mesh *m, const fedge *E, const int *rep, const int *newid)
{
  char c = 'B';
  if (E->count >= 2) {
    size_t t0 = (size_t)E->t0, t1 = (size_t)E->t1;
    /* one tile of one cell, or the same tile of two cells (stacked cells continue a tile
     * across their straight end rulings): no crease */
    if (tri_group(m, t0) == tri_group(m, t1) || m->tri_tile[t0] == m->tri_tile[t1]) c = 'F';
    else if (m->cell_tris && t0 / m->cell_tris != t1 / m->cell_tris) c = 'F'; /* smooth cells' sides */
    else {
      /* the representatives of the edge's ends; which triangle lies to the left of a -> b */
      int ra = rep[E->a], rb = rep[E->b], third = -1;
      for (int k = 0; k < 3; k++) {
        int v = newid[m->tri[3 * t0 + k]];
        if (v != E->a && v != E->b) third = rep[v];
      }
      double side = 0;
      if (third >= 0)
        side = (m->x[2 * rb] - m->x[2 * ra]) * (m->x[2 * third + 1] - m->x[2 * ra + 1]) -
               (m->x[2 * rb + 1] - m->x[2 * ra + 1]) * (m->x[2 * third] - m->x[2 * ra]);
      double nl[3], nr[3];
      flat_ccw_normal(m, side > 0 ? t0 : t1, nl);
      flat_ccw_normal(m, side > 0 ? t1 : t0, nr);
      double cr[3] = {nr[1] * nl[2] - nr[2] * nl[1], nr[2] * nl[0] - nr[0] * nl[2], nr[0] * nl[1] - nr[1] * nl[0]};
      double d = 0;
      for (int i = 0; i < 3; i++) d += cr[i] * (m->y[3 * rb + i] - m->y[3 * ra + i]);
      double sc = sqrt(nl[0] * nl[0] + nl[1] * nl[1] + nl[2] * nl[2]) * sqrt(nr[0] * nr[0] + nr[1] * nr[1] + nr[2] * nr[2]);
      /* a crease with no measurable angle: unfolded ('F') when the normals agree, folded flat
       * ('U': its sense is the layers' order, which the normals do not tell) when they oppose */
      double ndot = nl[0] * nr[0] + nl[1] * nr[1] + nl[2] * nr[2];
      c = fabs(d) <= 1e-12 * sc * sqrt((m->y[3 * rb] - m->y[3 * ra]) * (m->y[3 * rb] - m->y[3 * ra]) +
                                          (m->y[3 * rb + 1] - m->y[3 * ra + 1]) * (m->y[3 * rb + 1] - m->y[3 * ra + 1]) +
                                          (m->y[3 * rb + 2] - m->y[3 * ra + 2]) * (m->y[3 * rb + 2] - m->y[3 * ra + 2]))
              ? (ndot > 0 ? 'F' : 'U')
              : d > 0 ? 'V' : 'M';
    }
  }
  return c;
}

static cf_status write_fold_generic(const cf_mesh *m, const char *path)
{
  size_t np = m->np, nt = m->nt;
  int *rep = malloc(np * sizeof *rep), *newid = malloc(np * sizeof *newid);
  fedge *E = malloc(3 * nt * sizeof *E);
  if (!rep || !newid || !E) {
    free(rep), free(newid), free(E);
    return CF_ENOMEM;
  }
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (size_t i = 0; i < np; i++) {
    for (int k = 0; k < 2; k++) lo[k] = fmin(lo[k], m->x[2 * i + k]), hi[k] = fmax(hi[k], m->x[2 * i + k]);
  }
  double tol = 1e-10 * fmax(fmax(hi[0] - lo[0], hi[1] - lo[1]), 1e-300);
  size_t cap = 1;
  while (cap < 2 * np + 1) cap <<= 1;
  int *slot = malloc(cap * sizeof *slot); /* representatives (vertex indices), -1 empty */
  if (!slot) {
    free(rep), free(newid), free(E);
    return CF_ENOMEM;
  }
  for (size_t q = 0; q < cap; q++) slot[q] = -1;
  int nu = 0;
  for (size_t i = 0; i < np; i++) {
    int k = (int)i, found = -1;
    long ix = (long)floor((m->x[2 * i] - lo[0]) / tol), iy = (long)floor((m->x[2 * i + 1] - lo[1]) / tol);
    for (long dx = -1; dx <= 1 && found < 0; dx++)
      for (long dy = -1; dy <= 1 && found < 0; dy++) {
        long jx = ix + dx, jy = iy + dy;
        for (size_t q = sq_hash(jx, jy) & (cap - 1); slot[q] >= 0; q = (q + 1) & (cap - 1)) {
          int o = slot[q];
          long ox = (long)floor((m->x[2 * o] - lo[0]) / tol), oy = (long)floor((m->x[2 * o + 1] - lo[1]) / tol);
          if (ox == jx && oy == jy && fabs(m->x[2 * o] - m->x[2 * i]) <= tol && fabs(m->x[2 * o + 1] - m->x[2 * i + 1]) <= tol) {
            found = newid[o];
            break;
          }
        }
      }
    if (found >= 0) newid[k] = found;
    else {
      rep[nu] = k, newid[k] = nu++;
      size_t q = sq_hash(ix, iy) & (cap - 1);
      while (slot[q] >= 0) q = (q + 1) & (cap - 1);
      slot[q] = k;
    }
  }
  free(slot);
  size_t ne = 0;
  for (size_t t = 0; t < nt; t++)
    for (int e = 0; e < 3; e++) {
      int a = newid[m->tri[3 * t + e]], b = newid[m->tri[3 * t + (e + 1) % 3]];
      if (a == b) continue; /* a collapsed triangle at a Miura vertex */
      E[ne].a = a < b ? a : b, E[ne].b = a < b ? b : a, E[ne].t0 = (int)t, E[ne].t1 = -1, E[ne].count = 1;
      ne++;
    }
  qsort(E, ne, sizeof *E, cmp_edge);
  size_t nd = 0;
  for (size_t i = 0; i < ne; i++) {
    if (nd > 0 && E[nd - 1].a == E[i].a && E[nd - 1].b == E[i].b) {
      E[nd - 1].count++;
      E[nd - 1].t1 = E[i].t0;
    } else E[nd++] = E[i];
  }
  int *ev = malloc(2 * (nd + 1) * sizeof *ev);
  char *ea = malloc(nd + 1);
  if (!ev || !ea) {
    free(ev), free(ea), free(rep), free(newid), free(E);
    return CF_ENOMEM;
  }
  for (size_t e = 0; e < nd; e++) {
    ev[2 * e] = E[e].a, ev[2 * e + 1] = E[e].b;
    ea[e] = crease_assignment(m, &E[e], rep, newid);
  }
  buf o = {0};
  fold_json(&o, m, nu, rep, newid, nd, ev, ea);
  free(ev), free(ea), free(rep), free(newid), free(E);
  return finish(&o, path);
}

cf_status cf_write_fold(const cf_mesh *m, const char *path)
{
  if (m->nblock || m->ncopy[0] > 0) return write_fold_generic(m, path);
  buf o = {0};
  size_t ns = m->ns, nv = m->nv;
  size_t cap = (ns + 2 * (ns * nv + (ns + 1) * nv + ns * nv)) * (size_t)(m->ncopy[0] > 0 ? m->ncopy[0] * m->ncopy[1] : 1);
  int *ev = malloc(2 * cap * sizeof *ev);
  char *ea = malloc(cap);
  if (!ev || !ea) {
    free(ev);
    free(ea);
    return CF_ENOMEM;
  }
  size_t ne = 0;
#define EDGE(a, b, c)                \
  do {                               \
    ev[2 * ne] = (int)(a);           \
    ev[2 * ne + 1] = (int)(b);       \
    ea[ne++] = (c);                  \
  } while (0)
  /* a structure repeats the cell's layout; its shared creases (the cells' outer rows and end
   * rulings inside the structure) are creases of unassigned sense ('U'), the outermost ones 'B' */
  int c0 = m->ncopy[0] > 0 ? m->ncopy[0] : 1, c1 = m->ncopy[1] > 0 ? m->ncopy[1] : 1, structure = m->ncopy[0] > 0;
  size_t per = (ns + 1) * (1 + 2 * nv);
  for (int q = 0; q < c1; q++)
    for (int p = 0; p < c0; p++) {
      size_t base = per * (size_t)(q * c0 + p);
      for (size_t i = 0; i < ns; i++)
        EDGE(base + cf_mesh_vid(ns, nv, 0, i, 0), base + cf_mesh_vid(ns, nv, 0, i + 1, 0), structure ? 'U' : m->valley ? 'V' : 'M');
      for (int side = 0; side < 2; side++) {
        int outer_inside = structure && ((side == 1 && p < c0 - 1) || (side == 0 && p > 0));
        for (size_t i = 0; i < ns; i++)
          for (size_t j = 1; j <= nv; j++)
            EDGE(base + cf_mesh_vid(ns, nv, side, i, j), base + cf_mesh_vid(ns, nv, side, i + 1, j), j == nv ? (outer_inside ? 'U' : 'B') : 'F');
        for (size_t i = 0; i <= ns; i++) {
          int end_inside = structure && ((i == 0 && q > 0) || (i == ns && q < c1 - 1));
          for (size_t j = 0; j < nv; j++)
            EDGE(base + cf_mesh_vid(ns, nv, side, i, j), base + cf_mesh_vid(ns, nv, side, i, j + 1),
                 (i == 0 || i == ns) ? (end_inside ? 'U' : 'B') : 'F');
        }
        for (size_t i = 0; i < ns; i++)
          for (size_t j = 0; j < nv; j++) EDGE(base + cf_mesh_vid(ns, nv, side, i, j), base + cf_mesh_vid(ns, nv, side, i + 1, j + 1), 'F');
      }
    }
#undef EDGE
  fold_json(&o, m, (int)m->np, NULL, NULL, ne, ev, ea);
  free(ev);
  free(ea);
  return finish(&o, path);
}

/* ---------------------------------------------------------------- pictures */
cf_status cf_write_shape_png(const cf_mesh *m, const char *title, const char *path)
{
  size_t pl = strlen(path);
  char *dat = malloc(pl + 16), *png = malloc(pl + 16);
  if (!dat || !png) {
    free(dat);
    free(png);
    return CF_ENOMEM;
  }
  snprintf(dat, pl + 16, "%s.tmpXXXXXX", path);
  int fd = mkstemp(dat);
  cf_status st = CF_EIO;
  FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
  if (!f) {
    if (fd >= 0) close(fd);
    goto out;
  }
  /* one grid per tile (rows along the rulings, a blank line per s), tiles as data blocks; a
   * structure's cells one after the other (block 2c + side) */
  size_t ns = m->ns, nv = m->nv, per = (ns + 1) * (1 + 2 * nv);
  int ncells = m->ncopy[0] > 0 ? m->ncopy[0] * m->ncopy[1] : 1;
  /* a large mesh is drawn on every st-th row and column of its grids (the last always), so that
   * gnuplot draws about 1.5e5 points: the picture is for looking, the files keep every vertex */
  size_t sk = (size_t)ceil(sqrt((double)m->np / 1.5e5));
  if (sk < 1) sk = 1;
  /* a block mesh: its blocks as they are */
  for (size_t b = 0; b < m->nblock; b++) {
    size_t ni = m->blk[3 * b + 1], nj = m->blk[3 * b + 2];
    for (size_t i = 0; i < ni; i = (i + sk < ni || i + 1 == ni) ? i + sk : ni - 1) {
      for (size_t j = 0; j < nj; j = (j + sk < nj || j + 1 == nj) ? j + sk : nj - 1) {
        size_t k = m->blk[3 * b] + i * nj + j;
        fprintf(f, "%.9g %.9g %.9g %.9g %.9g %.9g\n", m->x[2 * k], m->x[2 * k + 1], m->y[3 * k], m->y[3 * k + 1],
                m->y[3 * k + 2], m->density[k]);
      }
      fprintf(f, "\n");
    }
    fprintf(f, "\n");
  }
  int nblocks = m->nblock ? (int)m->nblock : 2 * ncells;
  for (int blk = 0; m->nblock == 0 && blk < 2 * ncells; blk++) {
    int side = blk % 2;
    size_t base = per * (size_t)(blk / 2);
    for (size_t i = 0; i <= ns; i = (i + sk <= ns || i == ns) ? i + sk : ns) {
      for (size_t j = 0; j <= nv; j = (j + sk <= nv || j == nv) ? j + sk : nv) {
        size_t k = base + cf_mesh_vid(ns, nv, side, i, j);
        fprintf(f, "%.9g %.9g %.9g %.9g %.9g %.9g\n", m->x[2 * k], m->x[2 * k + 1], m->y[3 * k],
                m->y[3 * k + 1], m->y[3 * k + 2], m->density[k]);
      }
      fprintf(f, "\n");
    }
    fprintf(f, "\n");
  }
  if (fclose(f) != 0) goto out;
  snprintf(png, pl + 16, "%s.tmp.png", path);
  FILE *g = popen("gnuplot 2>/dev/null", "w");
  if (!g) goto out;
  /* the title is printed, not interpreted: quotes and backslashes are dropped */
  char safe[200];
  size_t q = 0;
  for (const char *c = title ? title : ""; *c && q + 1 < sizeof safe; c++)
    if (*c != '"' && *c != '\\' && *c != '\n') safe[q++] = *c;
  safe[q] = 0;
  fprintf(g,
          "set terminal pngcairo size 1400,640 font ',11'\n"
          "set output '%s'\n"
          "set multiplot layout 1,2 title \"%s\"\n"
          "set palette defined (0 '#2c3e91', 0.5 '#f7f7b0', 1 '#b2182b')\n"
          "set cblabel 'energy density (Em h^3/24) Lambda^2'\n"
          "set title 'flat sheet (crease pattern)'\n"
          "set view map\nset size ratio -1\nunset key\nset xlabel 'x'\nset ylabel 'y'\n"
          "splot for [b=0:%d] '%s' index b using 1:2:(0):6 with pm3d\n"
          "set title 'folded tiles'\nset view 60,30\nset size noratio\nset view equal xyz\n"
          "set xlabel 'X'\nset ylabel 'Y'\nset zlabel 'Z'\nset pm3d depthorder border lc rgb '#404040' lw 0.3\n"
          "splot for [b=0:%d] '%s' index b using 3:4:5:6 with pm3d\n"
          "unset multiplot\nset output\n",
          png, safe, nblocks - 1, dat, nblocks - 1, dat);
  int rc = pclose(g);
  if (rc == 0 && rename(png, path) == 0) st = CF_OK;
  else unlink(png);
out:
  unlink(dat);
  free(dat);
  free(png);
  return st;
}

/* ---------------------------------------------------------------- scans */
static void json_str(FILE *f, const char *s)
{
  fputc('"', f);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
    else if (c < 0x20) fprintf(f, "\\u%04x", c);
    else fputc(c, f);
  }
  fputc('"', f);
}

static const cf_status scan_causes[] = {CF_EKAPPA, CF_EFLAT, CF_ECROSS, CF_EMISS, CF_ETANGENT,
                                        CF_EINFLECT, CF_EINVAL, CF_EQUAD, CF_ENONFINITE, CF_ESOLVER};
#define NCAUSES (sizeof scan_causes / sizeof scan_causes[0])

cf_status cf_write_scan_json(const cf_scan *r, const char *problem, const char *const *sets,
                             size_t nsets, double t, const char *path)
{
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  fprintf(f, "{\n  \"curvefold\": \"%s\",\n  \"problem\": ", CF_VERSION);
  json_str(f, problem ? problem : "");
  fprintf(f, ",\n  \"overrides\": [");
  for (size_t i = 0; i < nsets; i++) {
    fprintf(f, "%s", i ? ", " : "");
    json_str(f, sets[i]);
  }
  fprintf(f, "],\n  \"t\": %.17g,\n  \"axes\": [", t);
  for (size_t k = 0; k < r->naxes; k++) {
    fprintf(f, "%s{\"key\": ", k ? ", " : "");
    json_str(f, r->axes[k].param.path);
    fprintf(f, ", \"from\": %.17g, \"to\": %.17g, \"n\": %ld}", r->axes[k].a, r->axes[k].b, r->axes[k].n);
  }
  fprintf(f, "],\n  \"order\": \"first axis fastest\",\n  \"points\": %ld,\n", r->npoints);
  fprintf(f, "  \"columns\": [");
  for (size_t k = 0; k < r->naxes; k++) {
    json_str(f, r->axes[k].param.path);
    fprintf(f, ", ");
  }
  fprintf(f, "\"status\", \"E_left\", \"E_right\", \"E_total\", \"abserr\", \"margin_rulings_left\", "
             "\"margin_rulings_right\", \"margin_kappa\", \"fail_s\"],\n");
  long ok = 0, best = -1;
  for (long i = 0; i < r->npoints; i++)
    if (r->status[i] == CF_OK) {
      ok++;
      if (best < 0 || r->energy[3 * i + 2] < r->energy[3 * best + 2]) best = i;
    }
  fprintf(f, "  \"status_counts\": {\"ok\": %ld", ok);
  for (size_t c = 0; c < NCAUSES; c++) {
    long n = 0;
    for (long i = 0; i < r->npoints; i++) n += r->status[i] == (int)scan_causes[c];
    if (n) fprintf(f, ", \"%s\": %ld", cf_status_name(scan_causes[c]), n);
  }
  fprintf(f, "},\n  \"min_total\": ");
  if (best < 0) fprintf(f, "null");
  else {
    fprintf(f, "{\"E_total\": %.17g, \"at\": [", r->energy[3 * best + 2]);
    for (size_t k = 0; k < r->naxes; k++) fprintf(f, "%s%.17g", k ? ", " : "", r->x[(size_t)best * r->naxes + k]);
    fprintf(f, "]}");
  }
  fprintf(f, ",\n  \"files\": [\"scan.csv\"");
  if (r->naxes == 1) fprintf(f, ", \"scan.png\"");
  if (r->naxes == 2) fprintf(f, ", \"total.png\", \"left.png\", \"right.png\"");
  fprintf(f, "]\n}\n");
  return cf_atomic_commit(f, tmp, path, 1);
}

static const char *cause_label(cf_status st)
{
  switch (st) {
  case CF_EKAPPA: return "|kappa0| >= |kappa|";
  case CF_EFLAT: return "flat state";
  case CF_ECROSS: return "rulings cross";
  case CF_EMISS: return "ruling misses boundary";
  case CF_ETANGENT: return "tangent surface";
  case CF_EINFLECT: return "kappa = 0";
  default: return "invalid or failed";
  }
}
static const char *cause_color(size_t c)
{
  static const char *colors[] = {"#3b3b3b", "#bdbdbd", "#8c8c8c", "#a6761d", "#7570b3", "#e7298a",
                                 "#ff00ff", "#ff00ff", "#ff00ff", "#ff00ff"};
  return colors[c];
}

static int cmp_dbl(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* gnuplot writes to a temporary name that is renamed when it succeeded */
static cf_status plot_commit(const char *tmp, const char *final, cf_status st)
{
  if (st == CF_OK && rename(tmp, final) == 0) return CF_OK;
  unlink(tmp);
  return CF_EIO;
}

typedef struct {
  char *dat, *msk, *cnt, *png, *fin, *script;
  size_t dl;
} plot_bufs;

static cf_status plot_scan_files(const cf_scan *r, const char *dir, const char *title, plot_bufs *b);

cf_status cf_plot_scan(const cf_scan *r, const char *dir, const char *title)
{
  if (r->naxes > 2) return CF_OK;
  plot_bufs b;
  b.dl = strlen(dir) + 64;
  b.dat = malloc(b.dl);
  b.msk = malloc(b.dl);
  b.cnt = malloc(b.dl);
  b.png = malloc(b.dl);
  b.fin = malloc(b.dl);
  b.script = malloc(65536);
  cf_status st = CF_ENOMEM;
  if (b.dat && b.msk && b.cnt && b.png && b.fin && b.script) {
    snprintf(b.dat, b.dl, "%s/.plot-grid.tmp", dir);
    snprintf(b.msk, b.dl, "%s/.plot-mask.tmp", dir);
    snprintf(b.cnt, b.dl, "%s/.plot-contours.tmp", dir);
    st = plot_scan_files(r, dir, title, &b);
    unlink(b.dat);
    unlink(b.msk);
    unlink(b.cnt);
  }
  free(b.dat);
  free(b.msk);
  free(b.cnt);
  free(b.png);
  free(b.fin);
  free(b.script);
  return st;
}

static cf_status plot_scan_files(const cf_scan *r, const char *dir, const char *title, plot_bufs *b)
{
  char *dat = b->dat, *msk = b->msk, *cnt = b->cnt, *png = b->png, *fin = b->fin, *script = b->script;
  size_t dl = b->dl;
  cf_status st;
  char safe[200];
  size_t q = 0;
  for (const char *c = title ? title : ""; *c && q + 1 < sizeof safe; c++)
    if (*c != '"' && *c != '\\' && *c != '\n' && *c != '\'') safe[q++] = *c;
  safe[q] = 0;
  const cf_axis *ax = &r->axes[0], *ay = r->naxes > 1 ? &r->axes[1] : NULL;
  FILE *f = fopen(dat, "w"), *m = fopen(msk, "w");
  if (!f || !m) {
    if (f) fclose(f);
    if (m) fclose(m);
    return CF_EIO;
  }
  /* grid: one block per y, NaN where the fold does not exist, and the mask's colour (alpha 0
   * where it folds); mask: one block per cause for the 1-D plot */
  long nx = ax->n, ny = ay ? ay->n : 1;
  /* a picture needs no more than about 300 x 300 cells (gnuplot contours a 10^6 grid for a
   * minute): larger grids are sampled; 1-D: 4000 points */
  long sx = ay ? (nx + 299) / 300 : (nx + 3999) / 4000, sy = (ny + 299) / 300;
  size_t present[NCAUSES] = {0};
  for (long j = 0; j < ny; j += sy) {
    for (long i = 0; i < nx; i += sx) {
      long k = i + nx * j;
      fprintf(f, "%.9g %.9g", r->x[(size_t)k * r->naxes], ay ? r->x[(size_t)k * r->naxes + 1] : 0.0);
      for (int e = 0; e < 3; e++)
        if (r->status[k] == CF_OK) fprintf(f, " %.9g", r->energy[3 * k + e]);
        else fprintf(f, " NaN");
      unsigned rgb = 0, alpha = 0;
      for (size_t c = 0; c < NCAUSES; c++)
        if (r->status[k] == (int)scan_causes[c]) {
          rgb = (unsigned)strtoul(cause_color(c) + 1, NULL, 16);
          alpha = 255;
          present[c]++;
        }
      fprintf(f, " %u %u %u %u\n", (rgb >> 16) & 255, (rgb >> 8) & 255, rgb & 255, alpha);
    }
    fprintf(f, "\n");
  }
  for (size_t c = 0; c < NCAUSES; c++) {
    fprintf(m, "# %s\n", cause_label(scan_causes[c]));
    for (long k = 0; k < r->npoints; k++)
      if (r->status[k] == (int)scan_causes[c])
        fprintf(m, "%.9g %.9g\n", r->x[(size_t)k * r->naxes], ay ? r->x[(size_t)k * r->naxes + 1] : 0.0);
    if (!present[c]) fprintf(m, "NaN NaN\n"); /* keep the block index */
    fprintf(m, "\n\n");
  }
  fclose(f);
  fclose(m);
  double dx = nx > 1 ? (double)sx * fabs(ax->b - ax->a) / (double)(nx - 1) : 1.0;
  double dy = ay && ny > 1 ? (double)sy * fabs(ay->b - ay->a) / (double)(ny - 1) : 1.0;
  const char *names[3] = {"left", "right", "total"}, *labels[3] = {"E_left", "E_right", "E_total"};
  st = CF_OK;
  if (!ay) {
    snprintf(png, dl, "%s/.scan.png.tmp", dir);
    snprintf(fin, dl, "%s/scan.png", dir);
    int n = snprintf(script, 65536,
                     "set terminal pngcairo size 1000,640 font ',11'\nset output '%s'\n"
                     "set title \"%s\" noenhanced\nset xlabel '%s' noenhanced\n"
                     "set ylabel 'energy (units of Em length^3)'\nset key outside right\nset grid\n"
                     "plot '%s' using 1:3 with lines lw 2 title 'E_left' noenhanced, '' using 1:4 with lines lw 2 title 'E_right' noenhanced, "
                     "'' using 1:5 with lines lw 3 lc rgb 'black' title 'E_total' noenhanced",
                     png, safe, ax->param.path, dat);
    for (size_t c = 0; c < NCAUSES; c++)
      if (present[c])
        n += snprintf(script + n, (size_t)(65536 - n), ", '%s' index %zu using 1:(0) with points pt 5 ps 0.8 lc rgb '%s' title '%s'",
                      msk, c, cause_color(c), cause_label(scan_causes[c]));
    snprintf(script + n, (size_t)(65536 - n), "\nset output\n");
    return plot_commit(png, fin, cf_gnuplot(script));
  }
  for (int e = 0; e < 3 && st == CF_OK; e++) {
    snprintf(png, dl, "%s/.%s.png.tmp", dir, names[e]);
    snprintf(fin, dl, "%s/%s.png", dir, names[e]);
    /* the colour range ends at the 98th percentile: the energy grows without bound where
     * the rulings are about to cross, and would wash out the rest of the map */
    double *v = malloc((size_t)r->npoints * sizeof *v);
    long nv = 0;
    for (long k = 0; v && k < r->npoints; k++)
      if (r->status[k] == CF_OK) v[nv++] = r->energy[3 * k + e];
    double top = 0;
    if (nv > 0) {
      qsort(v, (size_t)nv, sizeof *v, cmp_dbl);
      top = v[(long)(0.98 * (double)(nv - 1))];
    }
    free(v);
    char cbr[80] = "", lev[120] = "set cntrparam levels 12";
    if (top > 0) {
      snprintf(cbr, sizeof cbr, "set cbrange [0:%.6g]\n", top);
      snprintf(lev, sizeof lev, "set cntrparam levels incremental %.6g, %.6g, %.6g", top / 10, top / 10, top);
    }
    int n = snprintf(script, 65536,
                     "set terminal pngcairo size 1000,800 font ',11'\n"
                     "set contour base\n%s\nunset surface\nset table '%s'\n"
                     "splot '%s' using 1:2:%d with lines\nunset table\nunset contour\nset surface\n"
                     "set output '%s'\nset title \"%s: %s\" noenhanced\n"
                     "set xlabel '%s' noenhanced\nset ylabel '%s' noenhanced\n"
                     "set cblabel '%s (units of Em length^3)' noenhanced\n%s"
                     "set palette defined (0 '#2c3e91', 0.35 '#3f9fb5', 0.65 '#f7f7b0', 1 '#b2182b')\n"
                     "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\nset key outside bottom center horizontal\n"
                     "plot '%s' using 1:2:%d with image notitle, '' using 1:2:6:7:8:9 with rgbalpha notitle, "
                     "'%s' with lines lc rgb 'black' lw 0.8 notitle",
                     lev, cnt, dat, 3 + e, png, safe, labels[e], ax->param.path, ay->param.path, labels[e], cbr,
                     fmin(ax->a, ax->b) - dx / 2, fmax(ax->a, ax->b) + dx / 2, fmin(ay->a, ay->b) - dy / 2,
                     fmax(ay->a, ay->b) + dy / 2, dat, 3 + e, cnt);
    for (size_t c = 0; c < NCAUSES; c++)
      if (present[c])
        n += snprintf(script + n, (size_t)(65536 - n), ", NaN with boxes fs solid 1.0 lc rgb '%s' title '%s'",
                      cause_color(c), cause_label(scan_causes[c]));
    snprintf(script + n, (size_t)(65536 - n), "\nset output\n");
    st = plot_commit(png, fin, cf_gnuplot(script));
  }
  return st;
}

/* ---------------------------------------------------------------- paths */
static cf_status path_csv(const cf_path *r, const char *path)
{
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  fprintf(f, "u,%s", r->fixed ? "t," : r->quasistatic ? "progress,force," : "");
  for (int k = 0; k < r->modes_kappa; k++) fprintf(f, "kappa_c%d,", k);
  for (int k = 0; k < r->modes_tau; k++) fprintf(f, "tau_c%d,", k);
  fprintf(f, "image,status,E_left,E_right,E_total,margin_rulings,margin_kappa,margin_self,margin_tiles\n");
  char b[40];
  for (long i = 0; i < r->nsamples; i++) {
    const cf_path_sample *s = &r->samples[i];
    cf_fmt17(s->u, b);
    fprintf(f, "%s,", b);
    if (r->fixed || r->quasistatic) {
      cf_fmt17(s->t, b);
      fprintf(f, "%s,", b);
    }
    if (r->quasistatic) {
      cf_fmt17(s->force, b);
      fprintf(f, "%s,", b);
    }
    for (int k = 0; k < r->D; k++) {
      cf_fmt17(s->q[k], b);
      fprintf(f, "%s,", b);
    }
    fprintf(f, "%d,%s", s->image, cf_status_name((cf_status)s->status));
    for (int k = 0; k < 3; k++) {
      cf_fmt17(s->E[k], b);
      fprintf(f, ",%s", s->status == CF_OK ? b : "");
    }
    double m[4] = {s->margin_rulings, s->margin_kappa, s->margin_self, s->margin_tiles};
    for (int k = 0; k < 4; k++) {
      if (isfinite(m[k])) cf_fmt17(m[k], b);
      else b[0] = 0;
      fprintf(f, ",%s", b);
    }
    fprintf(f, "\n");
  }
  return cf_atomic_commit(f, tmp, path, 1);
}

static cf_status path_json(const cf_path *r, const cf_path_opts *o, const char *problem, const char *path)
{
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  fprintf(f, "{\n  \"curvefold\": \"%s\",\n  \"problem\": ", CF_VERSION);
  json_str(f, problem ? problem : "");
  fprintf(f, ",\n  \"kind\": \"%s\",\n", r->fixed ? "fixed" : r->quasistatic ? "quasi-static" : "optimised");
  if (r->quasistatic) {
    fprintf(f, "  \"progress\": \"%s\",\n", o->progress == CF_PROGRESS_FOLD_ANGLE ? "fold-angle" : "end-distance");
    if (o->progress == CF_PROGRESS_FOLD_ANGLE) fprintf(f, "  \"progress_s\": %.17g,\n", o->progress_s);
    fprintf(f, "  \"progress_from\": %.17g,\n  \"progress_to\": %.17g,\n  \"steps\": %ld,\n", r->progress_start,
            r->progress_end, r->nsamples - 1);
    fprintf(f, "  \"algorithm\": ");
    json_str(f, r->algorithm ? r->algorithm : "");
    fprintf(f, ",\n  \"evaluations\": {\"nlopt\": %d, \"energy\": %ld},\n  \"seconds\": %.6g,\n", r->nlopt_evals,
            r->energy_evals, r->seconds);
  } else if (!r->fixed) {
    fprintf(f, "  \"objective\": \"%s\",\n  \"objective_value\": %.17g,\n",
            o->objective == CF_PATH_BARRIER ? "barrier" : "integral", r->objective_value);
    fprintf(f, "  \"algorithm\": ");
    json_str(f, r->algorithm ? r->algorithm : "");
    fprintf(f, ",\n  \"nlopt_result\": ");
    json_str(f, r->nlopt_message ? r->nlopt_message : "");
    fprintf(f, ",\n  \"initial_path\": ");
    json_str(f, r->initial ? r->initial : "");
    fprintf(f, ",\n  \"images\": %d,\n  \"modes_kappa\": %d,\n  \"modes_tau\": %d,\n  \"samples_per_segment\": %d,\n",
            r->images, r->modes_kappa, r->modes_tau, r->samples_used);
    fprintf(f, "  \"margin_rulings\": %.17g,\n  \"margin_kappa\": %.17g,\n", o->margin_rulings, o->margin_kappa);
    fprintf(f, "  \"projection_deviation\": {\"start\": %.3g, \"end\": %.3g},\n", r->start_deviation, r->end_deviation);
    fprintf(f, "  \"evaluations\": {\"nlopt\": %d, \"energy\": %ld, \"recheck\": %ld},\n", r->nlopt_evals,
            r->energy_evals, r->check_evals);
    fprintf(f, "  \"seconds\": %.6g,\n", r->seconds);
  } else {
    fprintf(f, "  \"algorithm\": ");
    json_str(f, r->algorithm ? r->algorithm : "");
    fprintf(f, ",\n");
  }
  fprintf(f, "  \"peak_energy\": %.17g,\n", r->peak);
  if (!r->fixed) fprintf(f, "  \"integral\": %.17g,\n", r->integral);
  if (r->reference > 0 || r->ref_n > 0)
    fprintf(f, "  \"reference\": {\"value\": %.17g, \"grid_error\": %.3g, \"grid\": %d},\n", r->reference,
            r->reference_err, r->ref_grid);
  fprintf(f, "  \"worst_margin_self\": %.17g,\n  \"worst_margin_tiles\": %.17g,\n",
          isfinite(r->worst_margin_self) ? r->worst_margin_self : 0.0, isfinite(r->worst_margin_tiles) ? r->worst_margin_tiles : 0.0);
  fprintf(f, "  \"worst_margin_rulings\": %.17g,\n  \"worst_margin_kappa\": %.17g,\n",
          isfinite(r->worst_margin_rulings) ? r->worst_margin_rulings : 0.0,
          isfinite(r->worst_margin_kappa) ? r->worst_margin_kappa : 0.0);
  fprintf(f, "  \"samples\": %ld,\n  \"verified\": %s", r->nsamples, r->verified ? "true" : "false");
  if (!r->verified)
    fprintf(f, ",\n  \"failure\": {\"u\": %.17g, \"status\": \"%s\"}", r->fail_u, cf_status_name((cf_status)r->fail_status));
  fprintf(f, "\n}\n");
  return cf_atomic_commit(f, tmp, path, 1);
}

static cf_status path_energy_png(const cf_path *r, const char *dir)
{
  size_t dl = strlen(dir) + 64;
  char *dat = malloc(dl), *png = malloc(dl), *fin = malloc(dl), *script = malloc(4096);
  cf_status st = CF_ENOMEM;
  if (dat && png && fin && script) {
    snprintf(dat, dl, "%s/.path-energy.tmp", dir);
    snprintf(png, dl, "%s/.energy.png.tmp", dir);
    snprintf(fin, dl, "%s/energy.png", dir);
    FILE *f = fopen(dat, "w");
    st = CF_EIO;
    if (f) {
      for (long i = 0; i < r->nsamples; i++) {
        const cf_path_sample *s = &r->samples[i];
        double x = r->quasistatic ? s->t : s->u;
        if (s->status == CF_OK) fprintf(f, "%.9g %.9g %.9g %.9g %d %.9g\n", x, s->E[0], s->E[1], s->E[2], s->image, s->force);
        else fprintf(f, "%.9g NaN NaN NaN %d NaN\n", x, s->image);
      }
      fclose(f);
      if (r->quasistatic)
        snprintf(script, 4096,
                 "set terminal pngcairo size 1000,600 font ',11'\nset output '%s'\n"
                 "set title 'quasi-static actuation' noenhanced\nset xlabel 'progress coordinate c'\n"
                 "set ylabel 'energy (units of Em length^3)'\nset y2label 'force dE/dc'\nset y2tics\nset ytics nomirror\n"
                 "set grid\nset key outside right\n"
                 "plot '%s' using 1:4 with linespoints lw 2 pt 7 ps 0.5 lc rgb 'black' title 'E_total' noenhanced, "
                 "'' using 1:6 axes x1y2 with lines lw 2 lc rgb 'red' title 'dE/dc' noenhanced\nset output\n",
                 png, dat);
      else
      snprintf(script, 4096,
               "set terminal pngcairo size 1000,600 font ',11'\nset output '%s'\n"
               "set title 'energy along the %s path' noenhanced\nset xlabel 'progress u'\n"
               "set ylabel 'energy (units of Em length^3)'\nset grid\nset key outside right\n"
               "plot '%s' using 1:2 with lines lw 2 title 'E_left' noenhanced, '' using 1:3 with lines lw 2 title 'E_right' noenhanced, "
               "'' using 1:4 with lines lw 3 lc rgb 'black' title 'E_total' noenhanced, "
               "'' using ($5 > 0.5 ? $1 : NaN):4 with points pt 7 ps 0.7 lc rgb 'red' title 'images'\nset output\n",
               png, r->fixed ? "fixed" : "optimised", dat);
      st = plot_commit(png, fin, cf_gnuplot(script));
      unlink(dat);
    }
  }
  free(dat);
  free(png);
  free(fin);
  free(script);
  return st;
}

static cf_status path_landscape_png(const cf_problem *p, const cf_path *r, const cf_path_opts *o, const char *dir)
{
  double box[4];
  if (r->ref_grid > 0) memcpy(box, r->ref_box, sizeof box);
  else {
    box[0] = box[2] = HUGE_VAL, box[1] = box[3] = -HUGE_VAL;
    for (int i = 0; i < r->npts; i++) {
      box[0] = fmin(box[0], r->pts[2 * i]), box[1] = fmax(box[1], r->pts[2 * i]);
      box[2] = fmin(box[2], r->pts[2 * i + 1]), box[3] = fmax(box[3], r->pts[2 * i + 1]);
    }
    double pk = fmax(box[1] - box[0], 0.5) * 0.3, pt = fmax(box[3] - box[2], 0.5) * 0.3;
    box[0] -= pk, box[1] += pk, box[2] -= pt, box[3] += pt;
  }
  enum { G = 151 };
  double *E = malloc(G * G * sizeof *E);
  int *ok = malloc(G * G * sizeof *ok);
  size_t dl = strlen(dir) + 64;
  char *dat = malloc(dl), *pth = malloc(dl), *png = malloc(dl), *fin = malloc(dl), *script = malloc(8192);
  cf_status st = CF_ENOMEM;
  if (E && ok && dat && pth && png && fin && script && cf_path_grid(p, o, box, G, E, ok) == CF_OK) {
    snprintf(dat, dl, "%s/.land-grid.tmp", dir);
    snprintf(pth, dl, "%s/.land-path.tmp", dir);
    snprintf(png, dl, "%s/.landscape.png.tmp", dir);
    snprintf(fin, dl, "%s/landscape.png", dir);
    FILE *f = fopen(dat, "w"), *g = fopen(pth, "w");
    st = CF_EIO;
    if (f && g) {
      double *v = malloc(G * G * sizeof *v), top = 0;
      long nv = 0;
      for (int j = 0; j < G; j++) {
        for (int i = 0; i < G; i++) {
          int k = i + G * j;
          fprintf(f, "%.9g %.9g ", box[0] + (box[1] - box[0]) * i / (G - 1.0), box[2] + (box[3] - box[2]) * j / (G - 1.0));
          if (ok[k] == 1) fprintf(f, "%.9g 0 0 0 0\n", E[k]);
          else if (ok[k] == 0) fprintf(f, "NaN 140 140 140 255\n");
          else if (ok[k] == 2) fprintf(f, "%.9g 190 190 190 160\n", E[k]);
          else if (ok[k] == 4) fprintf(f, "%.9g 200 90 40 200\n", E[k]);
          else fprintf(f, "%.9g 120 60 160 200\n", E[k]);
          if (ok[k] == 1 && v) v[nv++] = E[k];
        }
        fprintf(f, "\n");
      }
      if (v && nv) {
        qsort(v, (size_t)nv, sizeof *v, cmp_dbl);
        top = v[(long)(0.98 * (double)(nv - 1))];
      }
      free(v);
      for (long i = 0; i < r->nsamples; i++) fprintf(g, "%.9g %.9g\n", r->samples[i].q[0], r->samples[i].q[1]);
      fprintf(g, "\n\n");
      for (int i = 1; i + 1 < r->npts; i++) fprintf(g, "%.9g %.9g\n", r->pts[2 * i], r->pts[2 * i + 1]);
      fprintf(g, "\n\n");
      for (int i = 0; i < r->ref_n; i++) fprintf(g, "%.9g %.9g\n", r->ref_path[2 * i], r->ref_path[2 * i + 1]);
      if (r->ref_n == 0) fprintf(g, "NaN NaN\n");
      fclose(f);
      fclose(g);
      f = g = NULL;
      char cbr[64] = "";
      if (top > 0) snprintf(cbr, sizeof cbr, "set cbrange [0:%.6g]\n", top);
      snprintf(script, 8192,
               "set terminal pngcairo size 1000,800 font ',11'\nset output '%s'\n"
               "set title 'the path on the energy landscape (grey: not a fold; light grey: outside the margins; purple: the crease meets itself; orange: the tiles meet)' noenhanced\n"
               "set xlabel 'kappa' noenhanced\nset ylabel 'tau' noenhanced\nset cblabel 'E_total' noenhanced\n%s"
               "set palette defined (0 '#2c3e91', 0.35 '#3f9fb5', 0.65 '#f7f7b0', 1 '#b2182b')\n"
               "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\nset key outside bottom center horizontal\n"
               "plot '%s' using 1:2:3 with image notitle, '' using 1:2:4:5:6:7 with rgbalpha notitle, "
               "'%s' index 2 with lines lw 1.5 dt 2 lc rgb 'white' title 'graph-search reference', "
               "'' index 0 with lines lw 3 lc rgb 'black' title 'path', "
               "'' index 1 with points pt 7 ps 1 lc rgb 'red' title 'images'\nset output\n",
               png, cbr, box[0], box[1], box[2], box[3], dat, pth);
      st = plot_commit(png, fin, cf_gnuplot(script));
    }
    if (f) fclose(f);
    if (g) fclose(g);
    unlink(dat);
    unlink(pth);
  }
  free(E);
  free(ok);
  free(dat);
  free(pth);
  free(png);
  free(fin);
  free(script);
  return st;
}

/* motion.pvd and frames/frame-NNNN.vtp, .obj: `frames` states evenly spaced in progress u, each
 * folded mesh built by mesh(data, k, u, &m, d) (a failure stops the motion with its status) */
typedef cf_status (*frame_mesh_fn)(const void *data, int k, double u, cf_mesh *m, cf_diag *d);

static cf_status write_motion(const char *dir, int frames, frame_mesh_fn mesh, const void *data, cf_diag *d)
{
  size_t dl = strlen(dir) + 64;
  char *fdir = malloc(dl), *name = malloc(dl);
  cf_status st = CF_ENOMEM;
  if (!fdir || !name) goto done;
  snprintf(fdir, dl, "%s/frames", dir);
  if (mkdir(fdir, 0777) != 0 && errno != EEXIST) {
    st = CF_EIO;
    goto done;
  }
  buf pvd = {0};
  bp(&pvd, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
  st = CF_OK;
  for (int k = 0; k < frames && st == CF_OK; k++) {
    double u = frames > 1 ? (double)k / (frames - 1) : 1.0;
    cf_mesh m;
    st = mesh(data, k, u, &m, d);
    if (st != CF_OK) break;
    snprintf(name, dl, "%s/frame-%04d.vtp", fdir, k);
    st = cf_write_vtp(&m, 1, name);
    snprintf(name, dl, "%s/frame-%04d.obj", fdir, k);
    if (st == CF_OK) st = cf_write_obj(&m, name);
    bp(&pvd, "    <DataSet timestep=\"%.9g\" group=\"\" part=\"0\" file=\"frames/frame-%04d.vtp\"/>\n", u, k);
    cf_mesh_clear(&m);
  }
  bp(&pvd, "  </Collection>\n</VTKFile>\n");
  snprintf(name, dl, "%s/motion.pvd", dir);
  if (st == CF_OK) st = finish(&pvd, name);
  else free(pvd.b);
done:
  free(fdir);
  free(name);
  return st;
}

typedef struct {
  const cf_problem *p;
  const cf_path *r;
} path_frame_data;

/* a single crease's frame: the path's state at u, meshed 48 x 12 */
static cf_status path_frame(const void *data, int k, double u, cf_mesh *m, cf_diag *d)
{
  const path_frame_data *fd = data;
  /* the flat sheet has no rulings: its frame is drawn a hair after the start */
  double uu = fmin(fmax(u, 1e-4), 1.0), t;
  cf_problem q;
  cf_status st = cf_path_state_problem(fd->p, fd->r, uu, &q, &t);
  if (st != CF_OK) return st;
  cf_plan *plan = NULL;
  cf_side fs = CF_LEFT;
  double fsv = 0;
  st = cf_plan_alloc(&q, &plan);
  if (st == CF_OK) st = cf_mesh_build(plan, &q, t, 48, 12, m, &fs, &fsv);
  if (st != CF_OK && d)
    snprintf(d->msg, sizeof d->msg, "frame %d (u = %.3g): %s in the %s tile at s=%.17g", k, u, cf_strerror(st),
             cf_side_name(fs), fsv);
  cf_plan_free(plan);
  cf_problem_clear(&q);
  return st;
}

cf_status cf_write_path_files(const cf_problem *p, const cf_path *r, const cf_path_opts *o, const char *problem_file,
                              const char *dir, int frames, cf_diag *d)
{
  size_t dl = strlen(dir) + 32;
  char *path = malloc(dl);
  if (!path) return CF_ENOMEM;
  snprintf(path, dl, "%s/path.csv", dir);
  cf_status st = path_csv(r, path);
  snprintf(path, dl, "%s/path.json", dir);
  if (st == CF_OK) st = path_json(r, o, problem_file, path);
  free(path);
  if (st != CF_OK) {
    if (d) snprintf(d->msg, sizeof d->msg, "cannot write path.csv or path.json in %s", dir);
    return st;
  }
  if (path_energy_png(r, dir) != CF_OK && d) snprintf(d->msg, sizeof d->msg, "no energy.png (gnuplot failed)");
  if (!r->fixed && !r->quasistatic && r->D == 2 && path_landscape_png(p, r, o, dir) != CF_OK && d)
    snprintf(d->msg, sizeof d->msg, "no landscape.png (gnuplot failed)");
  if (frames > 0) {
    path_frame_data fd = {p, r};
    st = write_motion(dir, frames, path_frame, &fd, d);
    if (st != CF_OK) return st;
  }
  return CF_OK;
}

/* ---------------------------------------------------------------- paths of structures and vertices */
static cf_status kpath_csv(const cf_kpath *r, const char *path)
{
  buf o = {0};
  bp(&o, "u");
  for (int k = 0; k < r->D; k++) bp(&o, ",%s", r->prm[k].path);
  bp(&o, ",status,E_left,E_right,E_total\n");
  char num[32];
  for (long i = 0; i < r->nsamples; i++) {
    const cf_kpath_sample *s = &r->samples[i];
    cf_fmt17(s->u, num);
    bp(&o, "%s", num);
    for (int k = 0; k < r->D; k++) {
      cf_fmt17(s->q[k], num);
      bp(&o, ",%s", num);
    }
    bp(&o, ",%s", cf_status_name((cf_status)s->status));
    for (int k = 0; k < 3; k++) {
      if (s->status == CF_OK) {
        cf_fmt17(s->E[k], num);
        bp(&o, ",%s", num);
      } else bp(&o, ",");
    }
    bp(&o, "\n");
  }
  return finish(&o, path);
}

static void json_num(buf *o, double v)
{
  if (isfinite(v)) bp(o, "%.17g", v);
  else bp(o, "null");
}

static cf_status kpath_json(const cf_kpath *r, const cf_kpath_opts *opt, const char *problem_file, const char *path)
{
  buf o = {0};
  bp(&o, "{\n  \"version\": \"%s\",\n  \"problem\": \"", CF_VERSION);
  for (const char *c = problem_file; *c; c++) bp(&o, *c == '"' || *c == '\\' ? "\\%c" : "%c", *c);
  bp(&o, "\",\n  \"keys\": [");
  for (int k = 0; k < r->D; k++) bp(&o, "%s\"%s\"", k ? ", " : "", r->prm[k].path);
  bp(&o, "],\n  \"from\": [");
  for (int k = 0; k < r->D; k++) bp(&o, "%s%.17g", k ? ", " : "", r->from[k]);
  bp(&o, "],\n  \"to\": [");
  for (int k = 0; k < r->D; k++) bp(&o, "%s%.17g", k ? ", " : "", r->to[k]);
  bp(&o, "],\n  \"scale\": [");
  for (int k = 0; k < r->D; k++) bp(&o, "%s%.17g", k ? ", " : "", opt->scale[k]);
  bp(&o, "],\n  \"objective\": \"%s\",\n  \"method\": \"%s\",\n  \"value\": ",
     opt->objective == CF_PATH_BARRIER ? "barrier" : "integral", r->method ? r->method : "");
  json_num(&o, r->value);
  bp(&o, ",\n  \"reference\": ");
  json_num(&o, r->reference);
  bp(&o, ",\n  \"reference_err\": ");
  json_num(&o, r->reference_err);
  bp(&o, ",\n  \"peak\": ");
  json_num(&o, r->peak);
  bp(&o, ",\n  \"length\": ");
  json_num(&o, r->length);
  bp(&o, ",\n  \"verified\": %s,\n  \"samples\": %ld,\n  \"states\": %ld", r->verified ? "true" : "false", r->nsamples,
     r->evals);
  if (r->D == 2)
    bp(&o, ",\n  \"grid\": {\"nodes\": [%d, %d], \"start\": [%.17g, %.17g], \"step\": [%.17g, %.17g], \"feasible\": %d}", r->nx,
       r->ny, r->a[0], r->a[1], r->h[0], r->h[1], r->feasible);
  if (!r->verified) {
    bp(&o, ",\n  \"failure\": {\"u\": ");
    json_num(&o, r->fail_u);
    bp(&o, ", \"status\": \"%s\", \"why\": \"", cf_status_name((cf_status)r->fail_status));
    for (const char *c = r->fail_why; *c; c++) bp(&o, *c == '"' || *c == '\\' ? "\\%c" : "%c", *c);
    bp(&o, "\"}");
  }
  bp(&o, "\n}\n");
  return finish(&o, path);
}

static cf_status kpath_pictures(const cf_kpath *r, const char *dir)
{
  size_t dl = strlen(dir) + 64;
  char *dat = malloc(dl), *pth = malloc(dl), *png = malloc(dl), *fin = malloc(dl), *script = malloc(8192);
  cf_status st = CF_ENOMEM;
  if (!dat || !pth || !png || !fin || !script) goto out;
  snprintf(dat, dl, "%s/.kpath-energy.tmp", dir);
  FILE *f = fopen(dat, "w");
  st = CF_EIO;
  if (!f) goto out;
  for (long i = 0; i < r->nsamples; i++) {
    const cf_kpath_sample *s = &r->samples[i];
    fprintf(f, "%.9g %.9g", s->u, s->q[0]);
    if (s->status == CF_OK) fprintf(f, " %.9g %.9g %.9g\n", s->E[0], s->E[1], s->E[2]);
    else fprintf(f, " NaN NaN NaN\n");
  }
  fclose(f);
  snprintf(png, dl, "%s/.energy.png.tmp", dir);
  snprintf(fin, dl, "%s/energy.png", dir);
  snprintf(script, 8192,
           "set terminal pngcairo size 1000,600 font ',11'\nset output '%s'\n"
           "set title 'energy along the path (%s)' noenhanced\nset xlabel 'progress u (metric length)'\nset format y '%%.3g'\n"
           "set ylabel 'energy (units of Em length^3)'\nset grid\nset key outside right\n"
           "plot '%s' using 1:3 with lines lw 2 title 'E_left' noenhanced, '' using 1:4 with lines lw 2 title 'E_right' noenhanced, "
           "'' using 1:5 with lines lw 3 lc rgb 'black' title 'E_total' noenhanced\nset output\n",
           png, r->method ? r->method : "", dat);
  st = plot_commit(png, fin, cf_gnuplot(script));
  snprintf(png, dl, "%s/.landscape.png.tmp", dir);
  snprintf(fin, dl, "%s/landscape.png", dir);
  if (st == CF_OK && r->D == 1) {
    snprintf(script, 8192,
             "set terminal pngcairo size 1000,600 font ',11'\nset output '%s'\n"
             "set title 'energy over %s' noenhanced\nset xlabel '%s' noenhanced\n"
             "set ylabel 'E_total' noenhanced\nset format y '%%.3g'\nset grid\nset key outside right\n"
             "plot '%s' using 2:5 with linespoints lw 2 pt 7 ps 0.4 lc rgb 'black' title 'E_total' noenhanced\nset output\n",
             png, r->prm[0].path, r->prm[0].path, dat);
    st = plot_commit(png, fin, cf_gnuplot(script));
  } else if (st == CF_OK && r->D >= 3) {
    /* three keys or more: each key (in the metric's units, from its start) against the progress */
    snprintf(pth, dl, "%s/.kpath-keys.tmp", dir);
    FILE *g = fopen(pth, "w");
    st = CF_EIO;
    if (g) {
      for (long i = 0; i < r->nsamples; i++) {
        fprintf(g, "%.9g", r->samples[i].u);
        for (int k = 0; k < r->D; k++) fprintf(g, " %.9g", r->samples[i].q[k]);
        fprintf(g, "\n");
      }
      fclose(g);
      int w = snprintf(script, 8192,
                       "set terminal pngcairo size 1000,600 font ',11'\nset output '%s'\n"
                       "set title 'the keys along the path' noenhanced\nset xlabel 'progress u (metric length)'\n"
                       "set ylabel 'key value' noenhanced\nset grid\nset key outside right\nplot ", png);
      for (int k = 0; k < r->D && w > 0 && w < 8000; k++)
        w += snprintf(script + w, 8192 - (size_t)w, "%s'%s' using 1:%d with lines lw 2 title '%s' noenhanced", k ? ", " : "",
                      pth, k + 2, r->prm[k].path);
      if (w > 0 && w < 8100) {
        snprintf(script + w, 8192 - (size_t)w, "\nset output\n");
        st = plot_commit(png, fin, cf_gnuplot(script));
      }
      remove(pth);
    }
  } else if (st == CF_OK && r->D == 2 && r->E) {
    char *grd = malloc(dl);
    snprintf(pth, dl, "%s/.kpath-path.tmp", dir);
    FILE *g = fopen(pth, "w");
    f = grd ? (snprintf(grd, dl, "%s/.kpath-grid.tmp", dir), fopen(grd, "w")) : NULL;
    st = CF_EIO;
    if (f && g) {
      for (int j = 0; j < r->ny; j++) {
        for (int i = 0; i < r->nx; i++) {
          long k = i + (long)r->nx * j;
          fprintf(f, "%.9g %.9g ", r->a[0] + r->h[0] * i, r->a[1] + r->h[1] * j);
          if (r->status[k] == CF_OK) fprintf(f, "%.9g 0 0 0 0\n", r->E[k]);
          else fprintf(f, "NaN 140 140 140 255\n");
        }
        fprintf(f, "\n");
      }
      for (long i = 0; i < r->nsamples; i++) fprintf(g, "%.9g %.9g\n", r->samples[i].q[0], r->samples[i].q[1]);
      fprintf(g, "\n\n");
      for (int i = 0; i < r->ngraph; i++)
        fprintf(g, "%.9g %.9g\n", r->a[0] + r->h[0] * (r->graph[i] % r->nx), r->a[1] + r->h[1] * (r->graph[i] / r->nx));
      if (r->ngraph == 0) fprintf(g, "NaN NaN\n");
      fprintf(g, "\n\n%.9g %.9g\n%.9g %.9g\n", r->from[0], r->from[1], r->to[0], r->to[1]);
      fclose(f);
      fclose(g);
      f = g = NULL;
      double x0 = r->a[0] - 0.5 * r->h[0], x1 = r->a[0] + r->h[0] * (r->nx - 0.5);
      double y0 = r->a[1] - 0.5 * r->h[1], y1 = r->a[1] + r->h[1] * (r->ny - 0.5);
      snprintf(script, 8192,
               "set terminal pngcairo size 1000,800 font ',11'\nset output '%s'\n"
               "set title 'the path on the energy map (grey: no valid state)' noenhanced\nset format cb '%%.3g'\n"
               "set xlabel '%s' noenhanced\nset ylabel '%s' noenhanced\nset cblabel 'E_total' noenhanced\n"
               "set palette defined (0 '#2c3e91', 0.35 '#3f9fb5', 0.65 '#f7f7b0', 1 '#b2182b')\n"
               "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\nset key outside bottom center horizontal\n"
               "plot '%s' using 1:2:3 with image notitle, '' using 1:2:4:5:6:7 with rgbalpha notitle, "
               "'%s' index 1 with lines lw 1.5 dt 2 lc rgb 'white' title 'graph path', "
               "'' index 0 with lines lw 3 lc rgb 'black' title 'path', "
               "'' index 2 with points pt 7 ps 1.5 lc rgb 'red' title 'start, end'\nset output\n",
               png, r->prm[0].path, r->prm[1].path, x0, x1, y0, y1, grd, pth);
      st = plot_commit(png, fin, cf_gnuplot(script));
    }
    if (f) fclose(f);
    if (g) fclose(g);
    if (grd) unlink(grd);
    unlink(pth);
    free(grd);
  }
  unlink(dat);
out:
  free(dat);
  free(pth);
  free(png);
  free(fin);
  free(script);
  return st;
}

typedef struct {
  const cf_problem *p;
  const cf_kpath *r;
} kpath_frame_data;

/* a structure's or vertex's frame: the path's state at u, meshed coarser than shape's (32 steps
 * along the crease, 4 across each tile) */
static cf_status kpath_frame(const void *data, int k, double u, cf_mesh *m, cf_diag *d)
{
  const kpath_frame_data *fd = data;
  cf_problem q;
  cf_status st = cf_kpath_state(fd->p, fd->r, u, &q);
  if (st != CF_OK) return st;
  cf_energy e;
  char why[300];
  st = cf_scene_energy(&q, &e, why, sizeof why);
  if (st == CF_OK && q.structure) st = cf_tstructure_mesh(q.structure, q.copies, 32, 4, m);
  else if (st == CF_OK) st = cf_miura_mesh(q.vertex, 32, 4, q.vertex->copies, m);
  else if (d) snprintf(d->msg, sizeof d->msg, "frame %d (u = %.3g) is not a valid state: %.200s", k, u, why);
  cf_problem_clear(&q);
  return st;
}

cf_status cf_write_kpath_files(const cf_problem *p, const cf_kpath *r, const cf_kpath_opts *o, const char *problem_file,
                               const char *dir, int frames, cf_diag *d)
{
  size_t dl = strlen(dir) + 32;
  char *path = malloc(dl);
  if (!path) return CF_ENOMEM;
  snprintf(path, dl, "%s/path.csv", dir);
  cf_status st = kpath_csv(r, path);
  snprintf(path, dl, "%s/path.json", dir);
  if (st == CF_OK) st = kpath_json(r, o, problem_file, path);
  free(path);
  if (st != CF_OK) {
    if (d) snprintf(d->msg, sizeof d->msg, "cannot write path.csv or path.json in %s", dir);
    return st;
  }
  if (kpath_pictures(r, dir) != CF_OK && d) snprintf(d->msg, sizeof d->msg, "no energy.png or landscape.png (gnuplot failed)");
  kpath_frame_data fd = {p, r};
  if (frames > 0 && r->verified) return write_motion(dir, frames, kpath_frame, &fd, d);
  return CF_OK;
}
