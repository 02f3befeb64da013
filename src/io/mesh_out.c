/* Meshes as files: VTK XML PolyData (ParaView), OBJ (Blender), FOLD (origami tools: crease
 * pattern and folded form) and a PNG picture through gnuplot, all written atomically. */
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

/* A DataArray, ASCII (%.17g) or binary: VTK's inline "binary" format with the zlib compressor and
 * UInt64 headers, i.e. base64 of the header [blocks, block size, last block's size (0: full),
 * each block's compressed size] followed by base64 of the compressed blocks (32 KiB each).  The
 * values are the same bits either way; binary files are 4-10x smaller. */
typedef struct {
  int ascii;
} vtk_fmt;

static void b64(cf_buf *o, const unsigned char *d, size_t n)
{
  static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  char line[4 * 1024 + 8];
  size_t k = 0;
  for (size_t i = 0; i < n; i += 3) {
    unsigned v = (unsigned)d[i] << 16 | (i + 1 < n ? (unsigned)d[i + 1] << 8 : 0) | (i + 2 < n ? d[i + 2] : 0);
    line[k++] = tab[v >> 18 & 63];
    line[k++] = tab[v >> 12 & 63];
    line[k++] = i + 1 < n ? tab[v >> 6 & 63] : '=';
    line[k++] = i + 2 < n ? tab[v & 63] : '=';
    if (k >= 4 * 1024) {
      line[k] = 0;
      cf_bp(o, "%s", line);
      k = 0;
    }
  }
  line[k] = 0;
  cf_bp(o, "%s", line);
}

static void vtk_data(cf_buf *o, const vtk_fmt *f, const char *type, const char *name, int comps, const void *data,
                     size_t count, size_t elem)
{
  cf_bp(o, "        <DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"%s\">\n", type, name, comps,
        f->ascii ? "ascii" : "binary");
  if (f->ascii) {
    for (size_t i = 0; i < count; i++) {
      cf_bp(o, "         ");
      for (int c = 0; c < comps; c++) {
        size_t k = (size_t)comps * i + (size_t)c;
        if (elem == sizeof(double)) cf_bp(o, " %.17g", ((const double *)data)[k]);
        else cf_bp(o, " %d", ((const int32_t *)data)[k]);
      }
      cf_bp(o, "\n");
    }
  } else {
    const size_t bs = 32768;
    size_t bytes = count * (size_t)comps * elem, nb = (bytes + bs - 1) / bs;
    uint64_t *hdr = malloc((3 + nb) * sizeof *hdr);
    unsigned char *all = NULL;
    size_t alln = 0;
    if (!hdr) {
      o->bad = 1;
      return;
    }
    hdr[0] = nb, hdr[1] = bs, hdr[2] = bytes % bs;
    for (size_t i = 0; i < nb && !o->bad; i++) {
      size_t n = i + 1 < nb || bytes % bs == 0 ? bs : bytes % bs;
      unsigned char *z;
      size_t zn;
      if (cf_deflate((const unsigned char *)data + i * bs, n, &z, &zn) != CF_OK) {
        o->bad = 1;
        break;
      }
      unsigned char *na = realloc(all, alln + zn);
      if (!na) {
        free(z);
        o->bad = 1;
        break;
      }
      all = na;
      memcpy(all + alln, z, zn);
      alln += zn;
      hdr[3 + i] = zn;
      free(z);
    }
    if (!o->bad) {
      cf_bp(o, "         ");
      b64(o, (const unsigned char *)hdr, (3 + nb) * sizeof *hdr);
      b64(o, all, alln);
      cf_bp(o, "\n");
    }
    free(hdr);
    free(all);
  }
  cf_bp(o, "        </DataArray>\n");
}

/* a triangle of no area on the folded form (where the flat sheet collapses a row onto a vertex,
 * at a Miura vertex): left out of every file, it has no normal and no use to a renderer */
static int tri_degenerate(const cf_mesh *m, size_t t)
{
  const double *a = &m->y[3 * m->tri[3 * t]], *b = &m->y[3 * m->tri[3 * t + 1]], *c = &m->y[3 * m->tri[3 * t + 2]];
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double w[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  double area2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  double scale = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return !(area2 > 1e-24 * scale) || scale == 0;
}

/* triangle t is a face of the FOLD file: its corners three points after merging (newid), with an
 * area (fold_json writes it; its edges are the file's) */
static int fold_face(const cf_mesh *m, const int *newid, size_t t)
{
  int a = newid[m->tri[3 * t]], b = newid[m->tri[3 * t + 1]], c = newid[m->tri[3 * t + 2]];
  return !(a == b || b == c || a == c || tri_degenerate(m, t));
}

/* VTK PolyData.  At a crease each tile has its own copy of the crease vertices
 * (cf_mesh_split_tiles: the same positions bit for bit, each with its tile's normal, curvature,
 * energy density and thickness), so that a renderer's shading and colours are each tile's up to
 * the crease on both sides; "point_tile" says whose values a point carries. */
cf_status cf_write_vtp_format(const cf_mesh *m_in, int folded, int ascii, const char *path)
{
  cf_mesh sm, *m = &sm;
  int *ptile = NULL;
  cf_status st = cf_mesh_split_tiles(m_in, &sm, &ptile);
  if (st != CF_OK) return st;
  cf_buf o = {0};
  vtk_fmt f = {ascii};
  size_t nkeep = 0;
  for (size_t i = 0; i < m->nt; i++) nkeep += !tri_degenerate(m, i);
  double *ref = malloc(3 * m->np * sizeof *ref + 1);
  int32_t *tile = malloc(nkeep * sizeof *tile + 1), *conn = malloc(3 * nkeep * sizeof *conn + 1),
          *off = malloc(nkeep * sizeof *off + 1), *pt32 = malloc(m->np * sizeof *pt32 + 1);
  if (!ref || !tile || !conn || !off || !pt32) {
    free(ref), free(tile), free(conn), free(off), free(pt32), free(ptile);
    cf_mesh_clear(&sm);
    return CF_ENOMEM;
  }
  for (size_t i = 0; i < m->np; i++) {
    ref[3 * i] = m->x[2 * i];
    ref[3 * i + 1] = m->x[2 * i + 1];
    ref[3 * i + 2] = 0;
    pt32[i] = ptile[i];
  }
  size_t k = 0;
  for (size_t i = 0; i < m->nt; i++) {
    if (tri_degenerate(m, i)) continue;
    tile[k] = m->tri_tile[i];
    for (int c = 0; c < 3; c++) conn[3 * k + c] = m->tri[3 * i + c];
    off[k] = (int32_t)(3 * (k + 1));
    k++;
  }
  cf_bp(&o, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\"%s>\n",
        ascii ? "" : " header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\"");
  cf_bp(&o, "  <PolyData>\n    <Piece NumberOfPoints=\"%zu\" NumberOfPolys=\"%zu\">\n", m->np, nkeep);
  cf_bp(&o, "      <Points>\n");
  vtk_data(&o, &f, "Float64", "Points", 3, folded ? m->y : ref, m->np, sizeof(double));
  cf_bp(&o, "      </Points>\n      <PointData Scalars=\"energy_density\"%s>\n", folded ? " Normals=\"normal\"" : "");
  vtk_data(&o, &f, "Float64", "reference", 3, ref, m->np, sizeof(double));
  if (folded) vtk_data(&o, &f, "Float64", "normal", 3, m->n, m->np, sizeof(double));
  vtk_data(&o, &f, "Float64", "curvature", 1, m->lambda, m->np, sizeof(double));
  vtk_data(&o, &f, "Float64", "energy_density", 1, m->density, m->np, sizeof(double));
  if (m->h) vtk_data(&o, &f, "Float64", "thickness", 1, m->h, m->np, sizeof(double));
  vtk_data(&o, &f, "Int32", "point_tile", 1, pt32, m->np, sizeof(int32_t));
  cf_bp(&o, "      </PointData>\n      <CellData Scalars=\"tile\">\n");
  vtk_data(&o, &f, "Int32", "tile", 1, tile, nkeep, sizeof(int32_t));
  cf_bp(&o, "      </CellData>\n      <Polys>\n");
  vtk_data(&o, &f, "Int32", "connectivity", 1, conn, 3 * nkeep, sizeof(int32_t));
  vtk_data(&o, &f, "Int32", "offsets", 1, off, nkeep, sizeof(int32_t));
  cf_bp(&o, "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
  free(ref), free(tile), free(conn), free(off), free(pt32), free(ptile);
  cf_mesh_clear(&sm);
  return cf_buf_finish(&o, path);
}

cf_status cf_write_vtp(const cf_mesh *m, int folded, const char *path)
{
  return cf_write_vtp_format(m, folded, 0, path);
}

/* the unit normal of triangle t on the folded form, its area twice (the weight) */
static double tri_normal(const cf_mesh *m, size_t t, double n[3])
{
  const double *a = &m->y[3 * m->tri[3 * t]], *b = &m->y[3 * m->tri[3 * t + 1]], *c = &m->y[3 * m->tri[3 * t + 2]];
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
  double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (l > 0) n[0] /= l, n[1] /= l, n[2] /= l;
  return l;
}

/* OBJ: every triangle of positive area, grouped by tile ("left", "right" for a crease; "tile_K"
 * for the tiles of vertices, loops and cells); vt the flat sheet's coordinates; a normal per face
 * corner, the area-weighted mean over the triangles of the same tile at that vertex (a vertex on a
 * crease belongs to the tiles on both sides, each with its own normal, so that smooth shading
 * does not bend across the crease), every face wound counterclockwise on the flat sheet so that
 * its normal is the image of +z, as the mesh's normals. */
/* the flat point of triangle t's corner k: its own sheet's (a two-sheet crease's right tile has its
 * own flat crease points, twin_x) */
static const double *flat_corner(const cf_mesh *m, size_t t, int k)
{
  size_t v = (size_t)m->tri[3 * t + k], tw = m->twin_x && m->tri_tile[t] == 1 ? cf_mesh_twin_index(m, v) : (size_t)-1;
  return tw != (size_t)-1 ? &m->twin_x[2 * tw] : &m->x[2 * v];
}

cf_status cf_write_obj(const cf_mesh *m, const char *path)
{
  size_t np = m->np, nt = m->nt;
  /* vertex -> triangles (CSR) */
  size_t *start = calloc(np + 1, sizeof *start), *list = malloc((3 * nt + 1) * sizeof *list), *fill = calloc(np + 1, sizeof *fill);
  double *fn = malloc((3 * nt + 1) * sizeof *fn), *fa = malloc((nt + 1) * sizeof *fa);
  if (!start || !list || !fill || !fn || !fa) {
    free(start), free(list), free(fill), free(fn), free(fa);
    return CF_ENOMEM;
  }
  int maxtile = 0;
  for (size_t t = 0; t < nt; t++) {
    fa[t] = tri_degenerate(m, t) ? 0 : tri_normal(m, t, &fn[3 * t]);
    /* the image of +z: the normal of the triangle taken counterclockwise on the flat sheet (an
     * isometry keeps the orientation); a triangle clockwise there is written b, a, c */
    const double *x[3];
    for (int k = 0; k < 3; k++) x[k] = flat_corner(m, t, k);
    double ar = (x[1][0] - x[0][0]) * (x[2][1] - x[0][1]) - (x[1][1] - x[0][1]) * (x[2][0] - x[0][0]);
    if (fa[t] > 0 && ar < 0) {
      for (int k = 0; k < 3; k++) fn[3 * t + k] = -fn[3 * t + k];
      fa[t] = -fa[t];
    }
    if (m->tri_tile[t] > maxtile) maxtile = m->tri_tile[t];
    for (int k = 0; k < 3; k++) start[m->tri[3 * t + k] + 1]++;
  }
  for (size_t i = 0; i < np; i++) start[i + 1] += start[i];
  for (size_t t = 0; t < nt; t++)
    for (int k = 0; k < 3; k++) {
      size_t v = (size_t)m->tri[3 * t + k];
      list[start[v] + fill[v]++] = t;
    }
  cf_buf o = {0};
  int crease = !m->nblock && m->ncopy[0] <= 0;
  cf_bp(&o, "# curvefold %s: folded tiles (g per tile); vt = reference (flat sheet) coordinates; vn per face corner\n",
        CF_VERSION);
  for (size_t i = 0; i < np; i++) cf_bp(&o, "v %.17g %.17g %.17g\n", m->y[3 * i], m->y[3 * i + 1], m->y[3 * i + 2]);
  for (size_t i = 0; i < np; i++) cf_bp(&o, "vt %.17g %.17g\n", m->x[2 * i], m->x[2 * i + 1]);
  /* two sheets: the right tile's own flat points of the crease vertices, after the others */
  size_t ntx = m->twin_x ? m->ns + 1 : 0;
  for (size_t c = 0; c < ntx; c++) cf_bp(&o, "vt %.17g %.17g\n", m->twin_x[2 * c], m->twin_x[2 * c + 1]);
  long nvn = 0;
  for (int tile = 0; tile <= maxtile; tile++) {
    int any = 0;
    for (size_t t = 0; t < nt && !any; t++) any = m->tri_tile[t] == tile && fa[t] != 0;
    if (!any) continue;
    if (crease && tile <= 1) cf_bp(&o, "g %s\n", tile == 0 ? "left" : "right");
    else cf_bp(&o, "g tile_%d\n", tile);
    for (size_t t = 0; t < nt; t++) {
      if (m->tri_tile[t] != tile || fa[t] == 0) continue;
      long id[3];
      for (int k = 0; k < 3; k++) {
        size_t v = (size_t)m->tri[3 * t + k];
        double n[3] = {0, 0, 0};
        for (size_t q = start[v]; q < start[v + 1]; q++) {
          size_t u = list[q];
          if (m->tri_tile[u] != tile || fa[u] == 0) continue;
          for (int c = 0; c < 3; c++) n[c] += fabs(fa[u]) * fn[3 * u + c];
        }
        double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(l > 0)) l = 1, n[0] = fn[3 * t], n[1] = fn[3 * t + 1], n[2] = fn[3 * t + 2];
        cf_bp(&o, "vn %.17g %.17g %.17g\n", n[0] / l, n[1] / l, n[2] / l);
        id[k] = ++nvn;
      }
      int a = m->tri[3 * t] + 1, b = m->tri[3 * t + 1] + 1, c = m->tri[3 * t + 2] + 1;
      size_t vt[3];
      for (int k = 0; k < 3; k++) {
        size_t v = (size_t)m->tri[3 * t + k], tw = ntx && m->tri_tile[t] == 1 ? cf_mesh_twin_index(m, v) : (size_t)-1;
        vt[k] = tw != (size_t)-1 ? np + tw + 1 : v + 1;
      }
      if (fa[t] > 0) cf_bp(&o, "f %d/%zu/%ld %d/%zu/%ld %d/%zu/%ld\n", a, vt[0], id[0], b, vt[1], id[1], c, vt[2], id[2]);
      else cf_bp(&o, "f %d/%zu/%ld %d/%zu/%ld %d/%zu/%ld\n", b, vt[1], id[1], a, vt[0], id[0], c, vt[2], id[2]);
    }
  }
  free(start), free(list), free(fill), free(fn), free(fa);
  return cf_buf_finish(&o, path);
}

/* FOLD 1.1 as origami tools read it: the root frame is the flat crease pattern (2-D coordinates,
 * every face counterclockwise on it, edges with their assignments and fold angles: positive for
 * a valley, negative for a mountain, in degrees, 0 for the others), the folded form a child frame
 * (frame 1, "foldedForm", inheriting the topology, 3-D coordinates).  Vertices rep[0..nu-1] of the
 * mesh; faces through newid, collapsed or degenerate ones left out. */
static void fold_json(cf_buf *o, const cf_mesh *m, int nu, const int *rep, const int *newid, size_t ne, const int *ev,
                      const char *ea, const double *angle)
{
  cf_bp(o, "{\n  \"file_spec\": 1.1,\n  \"file_creator\": \"curvefold %s\",\n", CF_VERSION);
  cf_bp(o, "  \"file_classes\": [\"singleModel\"],\n  \"frame_title\": \"crease pattern\",\n");
  cf_bp(o, "  \"frame_classes\": [\"creasePattern\"],\n  \"frame_attributes\": [\"2D\"],\n");
  cf_bp(o, "  \"vertices_coords\": [");
  for (int i = 0; i < nu; i++) {
    int k = rep[i];
    cf_bp(o, "%s[%.17g, %.17g]", i ? ", " : "", m->x[2 * k], m->x[2 * k + 1]);
  }
  cf_bp(o, "],\n  \"faces_vertices\": [");
  int first = 1;
  for (size_t t = 0; t < m->nt; t++) {
    int a = newid[m->tri[3 * t]], b = newid[m->tri[3 * t + 1]], c = newid[m->tri[3 * t + 2]];
    if (!fold_face(m, newid, t)) continue;
    const double *pa = &m->x[2 * rep[a]], *pb = &m->x[2 * rep[b]], *pc = &m->x[2 * rep[c]];
    double ar = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]);
    if (ar < 0) {
      int tmp = b;
      b = c, c = tmp;
    }
    cf_bp(o, "%s[%d, %d, %d]", first ? "" : ", ", a, b, c);
    first = 0;
  }
  cf_bp(o, "],\n  \"edges_vertices\": [");
  for (size_t e = 0; e < ne; e++) cf_bp(o, "%s[%d, %d]", e ? ", " : "", ev[2 * e], ev[2 * e + 1]);
  cf_bp(o, "],\n  \"edges_assignment\": [");
  for (size_t e = 0; e < ne; e++) cf_bp(o, "%s\"%c\"", e ? ", " : "", ea[e]);
  cf_bp(o, "],\n  \"edges_foldAngle\": [");
  for (size_t e = 0; e < ne; e++) cf_bp(o, "%s%.10g", e ? ", " : "", angle[e]);
  cf_bp(o, "],\n  \"file_frames\": [{\n    \"frame_title\": \"folded form\",\n");
  cf_bp(o, "    \"frame_classes\": [\"foldedForm\"],\n    \"frame_attributes\": [\"3D\"],\n");
  cf_bp(o, "    \"frame_inherit\": true,\n    \"frame_parent\": 0,\n    \"vertices_coords\": [");
  for (int i = 0; i < nu; i++) {
    int k = rep[i];
    cf_bp(o, "%s[%.17g, %.17g, %.17g]", i ? ", " : "", m->y[3 * k], m->y[3 * k + 1], m->y[3 * k + 2]);
  }
  cf_bp(o, "]\n  }]\n}\n");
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
static char crease_assignment(const cf_mesh *m, const fedge *E, const int *rep, const int *newid, double *angle)
{
  char c = 'B';
  *angle = 0;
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
      /* the fold angle: the angle between the two faces' normals, signed by the sense */
      if (c == 'V' || c == 'M') {
        double crn = sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
        double ang = atan2(crn, ndot) * 180 / CF_PI;
        *angle = c == 'V' ? ang : -ang;
      }
    }
  }
  return c;
}

static void svg_pattern(cf_buf *o, const cf_mesh *m, int nu, const int *rep, size_t ne, const int *ev, const char *ea,
                        double mm);

/* The edges of the mesh on the flat sheet (vertices merged, assignments, fold angles), then the
 * FOLD file, or (svg_mm > 0) the cutting pattern at svg_mm millimetres per unit length */
static cf_status write_fold_generic(const cf_mesh *m, const char *path, double svg_mm)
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
  for (size_t t = 0; t < nt; t++) {
    /* the faces' edges only: a triangle fold_json leaves out (merged corners, no area) adds none
     * (its edges made a boundary edge of the helical cell count twice, F instead of B, and left out
     * of the cutting pattern; its zero normal made a crease U at angle 0; found by a red-team helper) */
    if (!fold_face(m, newid, t)) continue;
    for (int e = 0; e < 3; e++) {
      int a = newid[m->tri[3 * t + e]], b = newid[m->tri[3 * t + (e + 1) % 3]];
      E[ne].a = a < b ? a : b, E[ne].b = a < b ? b : a, E[ne].t0 = (int)t, E[ne].t1 = -1, E[ne].count = 1;
      ne++;
    }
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
  double *ang = malloc((nd + 1) * sizeof *ang);
  if (!ev || !ea || !ang) {
    free(ev), free(ea), free(ang), free(rep), free(newid), free(E);
    return CF_ENOMEM;
  }
  for (size_t e = 0; e < nd; e++) {
    ev[2 * e] = E[e].a, ev[2 * e + 1] = E[e].b;
    ea[e] = crease_assignment(m, &E[e], rep, newid, &ang[e]);
  }
  cf_buf o = {0};
  if (svg_mm > 0) svg_pattern(&o, m, nu, rep, nd, ev, ea, svg_mm);
  else fold_json(&o, m, nu, rep, newid, nd, ev, ea, ang);
  free(ev), free(ea), free(ang), free(rep), free(newid), free(E);
  return cf_buf_finish(&o, path);
}

cf_status cf_write_fold(const cf_mesh *m, const char *path)
{
  return write_fold_generic(m, path, 0);
}

/* The cutting pattern as SVG in millimetres (mm per unit length of the sheet, y up as on the sheet):
 * the outer boundary (FOLD's B edges) as cut lines, black; mountain creases red, dash-dot; valley
 * creases blue, dashed; creases of no sense (U: folded flat) green; each group an id a cutter's
 * software can select ("cut", "mountain", "valley", "unassigned").  Rulings and mesh diagonals (F)
 * are not drawn: the tiles bend freely between the creases. */
static void svg_pattern(cf_buf *o, const cf_mesh *m, int nu, const int *rep, size_t ne, const int *ev, const char *ea,
                        double mm)
{
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL}, pad = 5;
  for (int i = 0; i < nu; i++)
    for (int k = 0; k < 2; k++) lo[k] = fmin(lo[k], m->x[2 * rep[i] + k]), hi[k] = fmax(hi[k], m->x[2 * rep[i] + k]);
  double W = (hi[0] - lo[0]) * mm + 2 * pad, H = (hi[1] - lo[1]) * mm + 2 * pad;
  cf_bp(o, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  cf_bp(o, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.6fmm\" height=\"%.6fmm\" viewBox=\"0 0 %.6f %.6f\">\n", W, H,
        W, H);
  cf_bp(o, "  <title>curvefold %s: cutting pattern, %.6g mm per unit length</title>\n", CF_VERSION, mm);
  static const struct {
    char a;
    const char *id, *style;
  } groups[4] = {{'B', "cut", "stroke=\"#000000\" stroke-width=\"0.1\""},
                 {'M', "mountain", "stroke=\"#e00000\" stroke-width=\"0.2\" stroke-dasharray=\"3 1 0.5 1\""},
                 {'V', "valley", "stroke=\"#0000e0\" stroke-width=\"0.2\" stroke-dasharray=\"2 1\""},
                 {'U', "unassigned", "stroke=\"#00a000\" stroke-width=\"0.2\""}};
  for (int g = 0; g < 4; g++) {
    cf_bp(o, "  <g id=\"%s\" fill=\"none\" stroke-linecap=\"round\" %s>\n", groups[g].id, groups[g].style);
    for (size_t e = 0; e < ne; e++) {
      if (ea[e] != groups[g].a) continue;
      const double *p = &m->x[2 * rep[ev[2 * e]]], *q = &m->x[2 * rep[ev[2 * e + 1]]];
      cf_bp(o, "    <line x1=\"%.4f\" y1=\"%.4f\" x2=\"%.4f\" y2=\"%.4f\"/>\n", (p[0] - lo[0]) * mm + pad,
            (hi[1] - p[1]) * mm + pad, (q[0] - lo[0]) * mm + pad, (hi[1] - q[1]) * mm + pad);
    }
    cf_bp(o, "  </g>\n");
  }
  cf_bp(o, "</svg>\n");
}

cf_status cf_write_svg(const cf_mesh *m, double mm_per_unit, const char *path)
{
  if (!(mm_per_unit > 0) || !isfinite(mm_per_unit)) return CF_EINVAL;
  return write_fold_generic(m, path, mm_per_unit);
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
  /* the title is printed, not interpreted: quotes and backslashes are dropped */
  char safe[200];
  size_t q = 0;
  for (const char *c = title ? title : ""; *c && q + 1 < sizeof safe; c++)
    if (*c != '"' && *c != '\\' && *c != '\n') safe[q++] = *c;
  safe[q] = 0;
  /* the folded view's tics: about four per axis at a round step (gnuplot's own choice crowded a
   * short axis seen at an angle with overlapping labels) */
  char tics[200];
  {
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, step[3];
    for (size_t k = 0; k < m->np; k++)
      for (int a = 0; a < 3; a++) lo[a] = fmin(lo[a], m->y[3 * k + a]), hi[a] = fmax(hi[a], m->y[3 * k + a]);
    for (int a = 0; a < 3; a++) {
      double r = hi[a] - lo[a];
      if (!(r > 0) || !isfinite(r)) r = 1;
      double raw = r / 3, p = pow(10, floor(log10(raw))), mant = raw / p;
      step[a] = (mant <= 1 ? 1 : mant <= 2 ? 2 : mant <= 5 ? 5 : 10) * p;
    }
    /* Y's labels begin a quarter step in: its first sat on X's last, in the corner they share */
    double y0 = ceil((lo[1] + 0.25 * step[1]) / step[1]) * step[1];
    snprintf(tics, sizeof tics, "set xtics %.3g\nset ytics %.6g, %.3g\nset ztics %.3g\n", step[0], y0, step[1], step[2]);
  }
  cf_gpq gq = {0};
  const char *qpng = cf_gpq_str(&gq, png), *qsafe = cf_gpq_str(&gq, safe), *qdat = cf_gpq_str(&gq, dat);
  size_t cap = strlen(qpng) + strlen(qsafe) + 2 * strlen(qdat) + 2048;
  char *script = malloc(cap);
  if (script) {
    snprintf(script, cap,
             "set terminal pngcairo size 1400,640 font ',11'\n"
             "set output %s\n"
             "set multiplot layout 1,2 title %s\n"
             "set palette defined (0 '#2c3e91', 0.5 '#f7f7b0', 1 '#b2182b')\n"
             "set cblabel 'energy density (Em h^3/24) Lambda^2'\n"
             "set title 'flat sheet (crease pattern)'\n"
             "set view map\nset size ratio -1\nunset key\nset xlabel 'x'\nset ylabel 'y'\n"
             "splot for [b=0:%d] %s index b using 1:2:(0):6 with pm3d\n"
             "set title 'folded tiles'\nset view 60,30\nset size noratio\nset view equal xyz\n%s"
             "set xlabel 'X'\nset ylabel 'Y'\nset zlabel 'Z'\nset pm3d depthorder border lc rgb '#404040' lw 0.3\n"
             "splot for [b=0:%d] %s index b using 3:4:5:6 with pm3d\n"
             "unset multiplot\nset output\n",
             qpng, qsafe, nblocks - 1, qdat, tics, nblocks - 1, qdat);
    st = cf_plot_commit(png, path, cf_gnuplot(script));
    free(script);
  }
  cf_gpq_free(&gq);
out:
  unlink(dat);
  free(dat);
  free(png);
  return st;
}
