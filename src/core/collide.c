/* The distance between the two folded tiles away from their shared crease: on the meshes of
 * cf_mesh_build, the least distance from a vertex of one tile to a triangle of the other
 * (exact point-triangle distances), found through a spatial hash of the triangles (cells of
 * a triangle's size, sorted keys).  Rows of
 * the mesh nearer the crease than band_frac of the ruling length are left out: there the
 * tiles meet by construction. */
#include "core/core.h"

#include <math.h>
#if defined(CF_HAVE_AVX)
#include <immintrin.h>
#endif
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5) */
static double point_triangle(const double *p, const double *a, const double *b, const double *c)
{
  double ab[3], ac[3], ap[3], q[3];
  for (int i = 0; i < 3; i++) ab[i] = b[i] - a[i], ac[i] = c[i] - a[i], ap[i] = p[i] - a[i];
#define DOT(u, v) ((u)[0] * (v)[0] + (u)[1] * (v)[1] + (u)[2] * (v)[2])
  double d1 = DOT(ab, ap), d2 = DOT(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    memcpy(q, a, sizeof q);
    goto done;
  }
  double bp[3] = {p[0] - b[0], p[1] - b[1], p[2] - b[2]};
  double d3 = DOT(ab, bp), d4 = DOT(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    memcpy(q, b, sizeof q);
    goto done;
  }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    for (int i = 0; i < 3; i++) q[i] = a[i] + v * ab[i];
    goto done;
  }
  double cp[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  double d5 = DOT(ab, cp), d6 = DOT(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    memcpy(q, c, sizeof q);
    goto done;
  }
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double w = d2 / (d2 - d6);
    for (int i = 0; i < 3; i++) q[i] = a[i] + w * ac[i];
    goto done;
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    for (int i = 0; i < 3; i++) q[i] = b[i] + w * (c[i] - b[i]);
    goto done;
  }
  {
    double den = 1 / (va + vb + vc), v = vb * den, w = vc * den;
    for (int i = 0; i < 3; i++) q[i] = a[i] + ab[i] * v + ac[i] * w;
  }
done:;
  double d[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
  return sqrt(DOT(d, d));
#undef DOT
}

double cf_point_triangle_distance(const double p[3], const double a[3], const double b[3], const double c[3])
{
  return point_triangle(p, a, b, c);
}

/* the row j (distance index along the ruling) of a mesh vertex */
static size_t row(const cf_mesh *m, size_t k)
{
  if (k <= m->ns) return 0;
  return (k - (m->ns + 1)) % m->nv + 1;
}

typedef struct {
  uint64_t key;
  int tri;
} cell_entry;

static uint64_t cell_key(long x, long y, long z)
{
  return ((uint64_t)(x & 0x1fffff) << 42) | ((uint64_t)(y & 0x1fffff) << 21) | (uint64_t)(z & 0x1fffff);
}

/* the entries sorted by key: LSD radix on the 63-bit keys, 16 bits a pass (qsort's comparator
 * calls were a quarter of the crossing test on a cone of 32 cells); CF_ENOMEM without its buffer */
static cf_status sort_entries(cell_entry *e, size_t n)
{
  cell_entry *tmp = malloc((n + 1) * sizeof *tmp);
  size_t *cnt = malloc(65537 * sizeof *cnt);
  if (!tmp || !cnt) {
    free(tmp);
    free(cnt);
    return CF_ENOMEM;
  }
  cell_entry *src = e, *dst = tmp;
  for (int pass = 0; pass < 4; pass++) {
    int sh = 16 * pass;
    memset(cnt, 0, 65537 * sizeof *cnt);
    for (size_t i = 0; i < n; i++) cnt[((src[i].key >> sh) & 0xffff) + 1]++;
    for (size_t b = 1; b <= 65536; b++) cnt[b] += cnt[b - 1];
    for (size_t i = 0; i < n; i++) dst[cnt[(src[i].key >> sh) & 0xffff]++] = src[i];
    cell_entry *t = src;
    src = dst;
    dst = t;
  }
  /* four passes: the sorted entries are back in e */
  free(tmp);
  free(cnt);
  return CF_OK;
}

/* a growing list of (cell, triangle) entries: triangle t in every cell of the box l..h */
typedef struct {
  cell_entry *e;
  size_t n, cap;
} cell_list;

static cf_status cells_add(cell_list *c, const long l[3], const long h[3], int t)
{
  for (long x = l[0]; x <= h[0]; x++)
    for (long y = l[1]; y <= h[1]; y++)
      for (long z = l[2]; z <= h[2]; z++) {
        if (c->n == c->cap) {
          size_t nc = c->cap ? 2 * c->cap : 4096;
          cell_entry *ne = realloc(c->e, nc * sizeof *ne);
          if (!ne) return CF_ENOMEM;
          c->e = ne;
          c->cap = nc;
        }
        c->e[c->n].key = cell_key(x, y, z);
        c->e[c->n].tri = t;
        c->n++;
      }
  return CF_OK;
}

cf_status cf_mesh_tile_distance(const cf_mesh *m, double band_frac, double cap, double *dist)
{
  int vk, tv[3];
  return cf_mesh_tile_distance_pair(m, band_frac, cap, dist, &vk, tv);
}

cf_status cf_mesh_tile_distance_pair(const cf_mesh *m, double band_frac, double cap, double *dist, int *vk, int tv[3])
{
  *dist = cap;
  *vk = -1;
  if (!(cap > 0)) return CF_EINVAL;
  /* cells of the size of the cap: every triangle within cap of a point overlaps one of the 27
   * cells around the point's cell (smaller cells, R > 1 of them around, cost (2R + 1)^3 lookups
   * per point and measured slower: the lookups, not the distance tests, dominated) */
  double cell = cap;
  long R = 1;
  size_t jb = (size_t)ceil(band_frac * (double)m->nv);
  /* the triangles of each tile away from the crease */
  cell_entry *cells = NULL;
  size_t ncells = 0, capc = 0;
  cf_status st = CF_OK;
  /* per triangle: its box, and the last query that tested it (a triangle sits in several cells) */
  double (*tbox)[6] = malloc(m->nt * sizeof *tbox);
  long *stamp = malloc(m->nt * sizeof *stamp);
  if (!tbox || !stamp) {
    free(tbox);
    free(stamp);
    return CF_ENOMEM;
  }
  for (size_t t = 0; t < m->nt; t++) {
    stamp[t] = -1;
    const int *v = &m->tri[3 * t];
    for (int i = 0; i < 3; i++) {
      tbox[t][i] = fmin(fmin(m->y[3 * v[0] + i], m->y[3 * v[1] + i]), m->y[3 * v[2] + i]);
      tbox[t][3 + i] = fmax(fmax(m->y[3 * v[0] + i], m->y[3 * v[1] + i]), m->y[3 * v[2] + i]);
    }
  }
  for (int target = 0; target < 2 && st == CF_OK; target++) {
    ncells = 0;
    for (size_t t = 0; t < m->nt; t++) {
      if (m->tri_tile[t] != target) continue;
      const int *v = &m->tri[3 * t];
      if (row(m, (size_t)v[0]) < jb || row(m, (size_t)v[1]) < jb || row(m, (size_t)v[2]) < jb) continue;
      /* a triangle goes into the cells its box overlaps; a query looks at the cells within R of
       * its point, which hold every triangle within R cell sizes (>= cap) */
      double lo[3], hi[3];
      for (int i = 0; i < 3; i++) {
        lo[i] = fmin(fmin(m->y[3 * v[0] + i], m->y[3 * v[1] + i]), m->y[3 * v[2] + i]);
        hi[i] = fmax(fmax(m->y[3 * v[0] + i], m->y[3 * v[1] + i]), m->y[3 * v[2] + i]);
      }
      long l[3], h[3];
      for (int i = 0; i < 3; i++) l[i] = (long)floor(lo[i] / cell), h[i] = (long)floor(hi[i] / cell);
      cell_list cl = {cells, ncells, capc};
      st = cells_add(&cl, l, h, (int)t);
      cells = cl.e, ncells = cl.n, capc = cl.cap;
      if (st != CF_OK) goto out;
    }
    if ((st = sort_entries(cells, ncells)) != CF_OK) goto out;
    /* the vertices of the other tile, away from the crease */
    for (size_t k = m->ns + 1; k < m->np; k++) {
      int side = (int)((k - (m->ns + 1)) / ((m->ns + 1) * m->nv));
      if (side == target || row(m, k) < jb) continue;
      const double *p = &m->y[3 * k];
      long cx = (long)floor(p[0] / cell), cy = (long)floor(p[1] / cell), cz = (long)floor(p[2] / cell);
      for (long dx = -R; dx <= R; dx++)
        for (long dy = -R; dy <= R; dy++)
          for (long dz = -R; dz <= R; dz++) {
            uint64_t key = cell_key(cx + dx, cy + dy, cz + dz);
            size_t lo = 0, hi = ncells;
            while (lo < hi) {
              size_t mid = (lo + hi) / 2;
              if (cells[mid].key < key) lo = mid + 1;
              else hi = mid;
            }
            for (size_t e = lo; e < ncells && cells[e].key == key; e++) {
              int t = cells[e].tri;
              if (stamp[t] == (long)k) continue;
              stamp[t] = (long)k;
              /* the distance to the box bounds the distance to the triangle from below */
              /* (plain comparisons: fmax is a library call here, and this loop is the hot one) */
              double bd = 0;
              for (int i = 0; i < 3; i++) {
                double g1 = tbox[t][i] - p[i], g2 = p[i] - tbox[t][3 + i];
                double g = g1 > g2 ? g1 : g2;
                if (g > 0) bd += g * g;
              }
              if (bd >= *dist * *dist) continue;
              const int *v = &m->tri[3 * t];
              double d = point_triangle(p, &m->y[3 * v[0]], &m->y[3 * v[1]], &m->y[3 * v[2]]);
              if (d < *dist) {
                *dist = d;
                *vk = (int)k;
                tv[0] = v[0], tv[1] = v[1], tv[2] = v[2];
              }
            }
          }
    }
  }
out:
  free(cells);
  free(tbox);
  free(stamp);
  return st;
}

/* a triangle's plane as the segment test computes it: a its first corner, e1 = b - a, e2 = c - a, the
 * normal e1 x e2 and its length, 2% of |e1| */
typedef struct {
  const double *a;
  double e1[3], e2[3], nrm[3], nn, eps;
} tri_plane;

static inline void tri_plane_of(const double *a, const double *b, const double *c, tri_plane *T)
{
  double *e1 = T->e1, *e2 = T->e2;
  T->a = a;
  for (int i = 0; i < 3; i++) e1[i] = b[i] - a[i], e2[i] = c[i] - a[i];
  T->nrm[0] = e1[1] * e2[2] - e1[2] * e2[1], T->nrm[1] = e1[2] * e2[0] - e1[0] * e2[2], T->nrm[2] = e1[0] * e2[1] - e1[1] * e2[0];
  T->nn = sqrt(T->nrm[0] * T->nrm[0] + T->nrm[1] * T->nrm[1] + T->nrm[2] * T->nrm[2]);
  T->eps = 0.02 * sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
}

/* segment_triangle after its plane test: Moller-Trumbore */
static int segment_mt(const tri_plane *T, const double *p, const double *q)
{
  const double *a = T->a, *e1 = T->e1, *e2 = T->e2;
  double d[3], h[3], s[3], qq[3];
  for (int i = 0; i < 3; i++) d[i] = q[i] - p[i];
  h[0] = d[1] * e2[2] - d[2] * e2[1];
  h[1] = d[2] * e2[0] - d[0] * e2[2];
  h[2] = d[0] * e2[1] - d[1] * e2[0];
  double det = e1[0] * h[0] + e1[1] * h[1] + e1[2] * h[2];
  if (fabs(det) < 1e-300) return 0;
  double inv = 1 / det;
  for (int i = 0; i < 3; i++) s[i] = p[i] - a[i];
  double u = inv * (s[0] * h[0] + s[1] * h[1] + s[2] * h[2]);
  if (u < 0 || u > 1) return 0;
  qq[0] = s[1] * e1[2] - s[2] * e1[1];
  qq[1] = s[2] * e1[0] - s[0] * e1[2];
  qq[2] = s[0] * e1[1] - s[1] * e1[0];
  double v = inv * (d[0] * qq[0] + d[1] * qq[1] + d[2] * qq[2]);
  if (v < 0 || u + v > 1) return 0;
  double t = inv * (e2[0] * qq[0] + e2[1] * qq[1] + e2[2] * qq[2]);
  return t >= 0 && t <= 1;
}

/* p's signed distance to T's plane (T->nn > 0) */
static inline double plane_dist(const tri_plane *T, const double *p)
{
  const double *a = T->a, *n = T->nrm;
  return ((p[0] - a[0]) * n[0] + (p[1] - a[1]) * n[1] + (p[2] - a[2]) * n[2]) / T->nn;
}

/* segment pq against triangle abc (Moller-Trumbore on the segment's parameter in [0, 1]) */
static int segment_triangle(const double *p, const double *q, const double *a, const double *b, const double *c)
{
  /* a touch is not a crossing: the segment must pass from one side of the triangle's plane to the
   * other, each end at least 2% of the triangle's edge off it.  A segment lying in the plane (two
   * tiles meeting along a straight piece of crease) has det ~ rounding and u, v, t are then noise
   * (-0.0 passed every test); the layers of a curved sheet folded flat lie on each other, and their
   * chords, a sagitta L^2 kappa/8 off the surface, cross each other there (2% of L: kappa L < 0.16,
   * triangles spanning less than 9 degrees of the tiles' curvature) */
  tri_plane T;
  tri_plane_of(a, b, c, &T);
  if (!(T.nn > 0)) return 0; /* a degenerate triangle */
  double dp = plane_dist(&T, p), dq = plane_dist(&T, q), eps = T.eps;
  if (!((dp > eps && dq < -eps) || (dp < -eps && dq > eps))) return 0;
  return segment_mt(&T, p, q);
}

int cf_triangles_intersect(const double *a0, const double *a1, const double *a2, const double *b0, const double *b1,
                           const double *b2)
{
  const double *A[3] = {a0, a1, a2}, *B[3] = {b0, b1, b2};
  for (int i = 0; i < 3; i++) {
    if (segment_triangle(A[i], A[(i + 1) % 3], b0, b1, b2)) return 1;
    if (segment_triangle(B[i], B[(i + 1) % 3], a0, a1, a2)) return 1;
  }
  return 0;
}

/* The same verdict with each triangle's plane computed once (segment_triangle computes it for each
 * of the three segments against it) and each corner's distance to the other's plane once (a
 * segment's end is the next one's start): the same operations on the same values, so the same
 * bits; the six segment tests are pure, so their order does not change the verdict.  Here: the three
 * segments of triangle P against triangle T's plane. */
static int segments_cross(const tri_plane *T, const double *const P[3])
{
  if (!(T->nn > 0)) return 0; /* a degenerate triangle */
  double dist[3], eps = T->eps;
  for (int k = 0; k < 3; k++) dist[k] = plane_dist(T, P[k]);
  for (int i = 0; i < 3; i++) {
    double dp = dist[i], dq = dist[(i + 1) % 3];
    if (((dp > eps && dq < -eps) || (dp < -eps && dq > eps)) && segment_mt(T, P[i], P[(i + 1) % 3])) return 1;
  }
  return 0;
}

int cf_triangles_intersect_fast(const double *a0, const double *a1, const double *a2, const double *b0, const double *b1,
                                const double *b2)
{
  tri_plane ta, tb;
  const double *A[3] = {a0, a1, a2}, *B[3] = {b0, b1, b2};
  tri_plane_of(b0, b1, b2, &tb);
  if (segments_cross(&tb, A)) return 1;
  tri_plane_of(a0, a1, a2, &ta);
  return segments_cross(&ta, B);
}

/* every pair of triangles of the two tiles away from the crease whose boxes overlap */
int cf_mesh_tiles_intersect(const cf_mesh *m, double band_frac)
{
  size_t jb = (size_t)ceil(band_frac * (double)m->nv);
  int *ta = malloc(m->nt * sizeof *ta), *tb = malloc(m->nt * sizeof *tb), na = 0, nb = 0;
  double (*box)[6] = malloc(m->nt * sizeof *box);
  int hit = 0;
  if (!ta || !tb || !box) {
    hit = -1;
    goto out;
  }
  for (size_t t = 0; t < m->nt; t++) {
    const int *v = &m->tri[3 * t];
    if (row(m, (size_t)v[0]) < jb || row(m, (size_t)v[1]) < jb || row(m, (size_t)v[2]) < jb) continue;
    for (int i = 0; i < 3; i++) {
      box[t][i] = fmin(fmin(m->y[3 * v[0] + i], m->y[3 * v[1] + i]), m->y[3 * v[2] + i]);
      box[t][3 + i] = fmax(fmax(m->y[3 * v[0] + i], m->y[3 * v[1] + i]), m->y[3 * v[2] + i]);
    }
    if (m->tri_tile[t] == 0) ta[na++] = (int)t;
    else tb[nb++] = (int)t;
  }
  for (int i = 0; i < na && !hit; i++)
    for (int j = 0; j < nb && !hit; j++) {
      const double *p = box[ta[i]], *q = box[tb[j]];
      if (p[0] > q[3] || q[0] > p[3] || p[1] > q[4] || q[1] > p[4] || p[2] > q[5] || q[2] > p[5]) continue;
      const int *u = &m->tri[3 * ta[i]], *w = &m->tri[3 * tb[j]];
      hit = cf_triangles_intersect(&m->y[3 * u[0]], &m->y[3 * u[1]], &m->y[3 * u[2]], &m->y[3 * w[0]],
                                   &m->y[3 * w[1]], &m->y[3 * w[2]]);
    }
out:
  free(ta);
  free(tb);
  free(box);
  return hit;
}

/* ---------------------------------------------------------------- a structure crossing itself */
/* The folded tiles meet only along their creases, but their triangles are chords: at a sharp fold
 * two tiles' triangles within a step or two of a curved crease can cross where the surfaces do not
 * (measured on the buckled cylinder: 13 such pairs at 64 x 2, 638 at 8 x 16, none at 16 x 1).  A
 * sheet passes through itself only where parts far apart on the flat sheet meet in space, so pairs
 * whose flat triangles lie within `near` of their longest flat edges are not tested. */
static int share_vertex(const cf_mesh *m, const int *a, const int *b, double tol2)
{
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      if (a[i] == b[j]) return 1;
      const double *p = &m->y[3 * a[i]], *q = &m->y[3 * b[j]];
      double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      if (dx * dx + dy * dy + dz * dz <= tol2) return 1;
    }
  return 0;
}

static double flat_gap(const double *a, const double *b)
{
  double g = 0;
  for (int i = 0; i < 2; i++) {
    double d = fmax(a[i] - b[2 + i], b[i] - a[2 + i]);
    if (d > 0) g += d * d;
  }
  return sqrt(g);
}

/* the crossing test as it was (a hash of cells; the reference of tests/test_validate.c) */
cf_status cf_mesh_self_cross_reference(const cf_mesh *m, const int *patch, double tol, double near, int *hit, int pair[2],
                                       double where[3])
{
  *hit = 0;
  if (m->nt == 0) return CF_OK;
  /* cells of about two triangles' size: a triangle sits in a few cells, a cell holds a few
   * triangles; each pair is tested in the first cell both touch (the lowest key) only */
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, diag = 0;
  double (*tbox)[6] = malloc(m->nt * sizeof *tbox), (*fbox)[5] = malloc(m->nt * sizeof *fbox);
  if (!tbox || !fbox) {
    free(tbox);
    free(fbox);
    return CF_ENOMEM;
  }
  for (size_t t = 0; t < m->nt; t++) {
    const int *v = &m->tri[3 * t];
    /* the flat box and the longest flat edge */
    fbox[t][4] = 0;
    for (int i = 0; i < 2; i++) {
      fbox[t][i] = fmin(fmin(m->x[2 * v[0] + i], m->x[2 * v[1] + i]), m->x[2 * v[2] + i]);
      fbox[t][2 + i] = fmax(fmax(m->x[2 * v[0] + i], m->x[2 * v[1] + i]), m->x[2 * v[2] + i]);
    }
    for (int e = 0; e < 3; e++) {
      const double *p = &m->x[2 * v[e]], *q = &m->x[2 * v[(e + 1) % 3]];
      fbox[t][4] = fmax(fbox[t][4], hypot(p[0] - q[0], p[1] - q[1]));
    }
    double d2 = 0;
    for (int i = 0; i < 3; i++) {
      tbox[t][i] = fmin(fmin(m->y[3 * v[0] + i], m->y[3 * v[1] + i]), m->y[3 * v[2] + i]);
      tbox[t][3 + i] = fmax(fmax(m->y[3 * v[0] + i], m->y[3 * v[1] + i]), m->y[3 * v[2] + i]);
      lo[i] = fmin(lo[i], tbox[t][i]), hi[i] = fmax(hi[i], tbox[t][3 + i]);
      d2 += (tbox[t][3 + i] - tbox[t][i]) * (tbox[t][3 + i] - tbox[t][i]);
    }
    diag += sqrt(d2);
  }
  double size = fmax(fmax(hi[0] - lo[0], hi[1] - lo[1]), hi[2] - lo[2]);
  double cell = fmax(2 * diag / (double)m->nt, size / 1e6), tol2 = tol * size * tol * size;
  cell_entry *cells = NULL;
  size_t ncells = 0, capc = 0;
  cf_status st = CF_OK;
  for (size_t t = 0; t < m->nt; t++) {
    long l[3], h[3];
    for (int i = 0; i < 3; i++) l[i] = (long)floor((tbox[t][i] - lo[i]) / cell), h[i] = (long)floor((tbox[t][3 + i] - lo[i]) / cell);
    cell_list cl = {cells, ncells, capc};
    st = cells_add(&cl, l, h, (int)t);
    cells = cl.e, ncells = cl.n, capc = cl.cap;
    if (st != CF_OK) goto out;
  }
  if ((st = sort_entries(cells, ncells)) != CF_OK) goto out;
  for (size_t a = 0; a < ncells && !*hit;) {
    size_t b = a;
    while (b < ncells && cells[b].key == cells[a].key) b++;
    for (size_t i = a; i < b && !*hit; i++)
      for (size_t j = i + 1; j < b && !*hit; j++) {
        int t = cells[i].tri, u = cells[j].tri;
        if (patch[t] == patch[u]) continue;
        const double *p = tbox[t], *q = tbox[u];
        if (p[0] > q[3] || q[0] > p[3] || p[1] > q[4] || q[1] > p[4] || p[2] > q[5] || q[2] > p[5]) continue;
        /* the pair's first common cell only: the lowest cell of the boxes' intersection */
        long cx = (long)floor((fmax(p[0], q[0]) - lo[0]) / cell), cy = (long)floor((fmax(p[1], q[1]) - lo[1]) / cell);
        long cz = (long)floor((fmax(p[2], q[2]) - lo[2]) / cell);
        if (cell_key(cx, cy, cz) != cells[a].key) continue;
        const int *va = &m->tri[3 * t], *vb = &m->tri[3 * u];
        /* the cheaper skip first: neighbours on the sheet, then along a crease or at a vertex */
        if (flat_gap(fbox[t], fbox[u]) < near * fmax(fbox[t][4], fbox[u][4])) continue;
        if (share_vertex(m, va, vb, tol2)) continue;
        if (cf_triangles_intersect(&m->y[3 * va[0]], &m->y[3 * va[1]], &m->y[3 * va[2]], &m->y[3 * vb[0]], &m->y[3 * vb[1]],
                                   &m->y[3 * vb[2]])) {
          *hit = 1;
          pair[0] = patch[t], pair[1] = patch[u];
          for (int k = 0; k < 3; k++) where[k] = (m->y[3 * va[0] + k] + m->y[3 * va[1] + k] + m->y[3 * va[2] + k]) / 3;
        }
      }
    a = b;
  }
out:
  free(cells);
  free(tbox);
  free(fbox);
  return st;
}

/* ---------------------------------------------------------------- bounding-volume hierarchy */
void cf_bvh_clear(cf_bvh *b)
{
  free(b->box); /* the one block */
  memset(b, 0, sizeof *b);
}

/* node id over items lo..hi-1: the parent of l and r (the node array does not move: it is allocated
 * for every node beforehand; the boxes come later, cf_bvh_build_mesh) */
static int bvh_join(cf_bvh *b, int id, int l, int r, int lo, int hi)
{
  cf_bvh_node *nd = &b->node[id];
  nd->left = l, nd->right = r, nd->first = lo, nd->count = hi - lo;
  nd->patch = b->node[l].patch == b->node[r].patch ? b->node[l].patch : -1;
  return id;
}

/* ---------------------------------------------------------------- a hierarchy over a mesh's grids */
/* A hierarchy in O(n), from what a mesh's order tells: the triangles of one patch come
 * as a grid of quads (two triangles a quad, row-major; a loop vertex's first row a fan of one a
 * quad), so a node of a patch is a range of rows and columns, halved along the one whose quads lie
 * further apart (the items' first corners at its ends), with no sorting; the patches above it are
 * split at the median of their corners' centres along the widest spread.  Any grouping gives the
 * same pairs to a traversal (a node's box holds its items'); this one only makes it a good one. */
typedef struct {
  int first, count, rows, cols, kind; /* kind 0: two triangles a quad; 1: the first row a fan; 2: one a row */
  int patch;
  double cen[3]; /* the centre of its triangles' first corners */
  double sp[2];  /* the squared spacing of its rows and of its columns (first corners) */
} grid_piece;

typedef struct {
  cf_bvh *b;
  grid_piece *pc;
  int leaf, npos;
} grid_ctx;

/* the triangles of quad (i, j) of a piece: their number (1 or 2), the first in *t */
static inline int quad_tris(const grid_piece *p, int i, int j, int *t)
{
  if (p->kind == 2) return *t = p->first + i, 1;
  if (p->kind == 1) {
    if (i == 0) return *t = p->first + j, 1;
    return *t = p->first + p->cols + 2 * ((i - 1) * p->cols + j), 2;
  }
  return *t = p->first + 2 * (i * p->cols + j), 2;
}

static inline int range_tris(const grid_piece *p, int i0, int i1, int j0, int j1)
{
  int n = (i1 - i0) * (j1 - j0);
  if (p->kind == 2) return n;
  return 2 * n - (p->kind == 1 && i0 == 0 ? j1 - j0 : 0);
}

/* squared distance of the first corners of two triangles (a heuristic only; not a number: 0) */
static double corner_d2(const cf_mesh *m, const double *pos, int pdim, int t, int u)
{
  const double *a = &pos[(size_t)pdim * (size_t)m->tri[3 * (size_t)t]], *c = &pos[(size_t)pdim * (size_t)m->tri[3 * (size_t)u]];
  double d2 = 0;
  for (int i = 0; i < pdim; i++) d2 += (a[i] - c[i]) * (a[i] - c[i]);
  return d2 == d2 ? d2 : 0;
}

static int grid_node(grid_ctx *x, const grid_piece *p, int i0, int i1, int j0, int j1)
{
  cf_bvh *b = x->b;
  int id = b->nnode++;
  cf_bvh_node *nd = &b->node[id];
  if (range_tris(p, i0, i1, j0, j1) > x->leaf && (i1 - i0 > 1 || j1 - j0 > 1)) {
    /* halve the direction in which the node spans more: rows times the piece's row spacing against
     * columns times its column spacing */
    double ni = (double)(i1 - i0), nj = (double)(j1 - j0);
    int l, r;
    if (j1 - j0 == 1 || (i1 - i0 > 1 && !(nj * nj * p->sp[1] > ni * ni * p->sp[0]))) {
      int im = (i0 + i1) / 2;
      l = grid_node(x, p, i0, im, j0, j1), r = grid_node(x, p, im, i1, j0, j1);
    } else {
      int jm = (j0 + j1) / 2;
      l = grid_node(x, p, i0, i1, j0, jm), r = grid_node(x, p, i0, i1, jm, j1);
    }
    int first = b->node[l].first, hi = b->node[r].first + b->node[r].count;
    return bvh_join(b, id, l, r, first, hi);
  }
  /* a leaf: its quads' triangles in order */
  nd->left = nd->right = -1, nd->first = x->npos, nd->patch = p->patch;
  for (int i = i0; i < i1; i++)
    for (int j = j0; j < j1; j++) {
      int t, k = quad_tris(p, i, j, &t);
      for (int q = t; q < t + k; q++) b->order[x->npos++] = q;
    }
  nd->count = x->npos - nd->first;
  return id;
}

/* pieces lo..hi-1 (by their numbers in ids), split at the median of the centres along their widest
 * spread (a quickselect) */
static int pieces_node(grid_ctx *x, int *ids, int lo, int hi)
{
  if (hi - lo == 1) {
    const grid_piece *p = &x->pc[ids[lo]];
    return grid_node(x, p, 0, p->rows, 0, p->cols);
  }
  int id = x->b->nnode++, ax = 0;
  double cl[3] = {INFINITY, INFINITY, INFINITY}, ch[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int q = lo; q < hi; q++)
    for (int i = 0; i < 3; i++) {
      double c = x->pc[ids[q]].cen[i];
      cl[i] = c < cl[i] ? c : cl[i], ch[i] = c > ch[i] ? c : ch[i];
    }
  for (int i = 1; i < 3; i++)
    if (ch[i] - cl[i] > ch[ax] - cl[ax]) ax = i;
  int mid = lo + (hi - lo) / 2, a = lo, c = hi - 1;
  while (a < c) { /* Hoare's selection: ids[mid] in its place, none after it below it, none before above */
    double pv = x->pc[ids[(a + c) / 2]].cen[ax];
    int i = a, j = c;
    while (i <= j) {
      while (x->pc[ids[i]].cen[ax] < pv) i++;
      while (x->pc[ids[j]].cen[ax] > pv) j--;
      if (i <= j) {
        int t = ids[i];
        ids[i] = ids[j], ids[j] = t;
        i++, j--;
      }
    }
    if (mid <= j) c = j;
    else if (mid >= i) a = i;
    else break;
  }
  int l = pieces_node(x, ids, lo, mid), r = pieces_node(x, ids, mid, hi);
  /* the leaves take their positions in order as they are made: a node's items are contiguous */
  return bvh_join(x->b, id, l, r, x->b->node[l].first, x->b->node[r].first + x->b->node[r].count);
}

cf_status cf_bvh_build_mesh(cf_bvh *b, const cf_mesh *m, const int *patch, int dim, const double *pos, int pdim, int leaf)
{
  memset(b, 0, sizeof *b);
  int n = (int)m->nt;
  if (n < 1 || dim < 0 || pdim < 1 || pdim > 3 || leaf < 2 || m->nt > (size_t)(INT32_MAX / 4)) return CF_EINVAL;
  b->dim = dim;
  int np = 1;
  for (int t = 1; t < n; t++) np += patch[t] != patch[t - 1];
  size_t nnode = 2 * (size_t)n;
  char *mem = malloc(nnode * 2 * (size_t)dim * sizeof(double) + nnode * sizeof(cf_bvh_node) + (size_t)n * sizeof(int) +
                     (size_t)np * (sizeof(grid_piece) + sizeof(int)));
  if (!mem) return CF_ENOMEM;
  b->box = (double *)mem;
  b->node = (cf_bvh_node *)(mem + nnode * 2 * (size_t)dim * sizeof(double));
  b->order = (int *)(b->node + nnode);
  grid_piece *pc = (grid_piece *)(b->order + n);
  int *ids = (int *)(pc + np);
  /* the runs of one patch, each a grid when its length is that of the mesh's layout or block */
  int k = 0;
  for (int t = 0; t < n; k++) {
    int u = t;
    while (u < n && patch[u] == patch[t]) u++;
    grid_piece *p = &pc[k];
    long L = u - t, R = 0, C = 0;
    p->first = t, p->count = (int)L, p->patch = patch[t], p->kind = 2, p->rows = (int)L, p->cols = 1;
    if (m->nblock) {
      size_t bl = (size_t)patch[t];
      if (bl < m->nblock) R = (long)m->blk[3 * bl + 1] - 1, C = (long)m->blk[3 * bl + 2] - 1;
    } else
      R = (long)m->ns, C = (long)m->nv;
    if (R > 0 && C > 0 && L == 2 * R * C) p->kind = 0, p->rows = (int)R, p->cols = (int)C;
    else if (R > 1 && C > 0 && L == (2 * R - 1) * C) p->kind = 1, p->rows = (int)R, p->cols = (int)C;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int q = t; q < u; q++) {
      const double *c = &pos[(size_t)pdim * (size_t)m->tri[3 * (size_t)q]];
      for (int i = 0; i < pdim; i++) lo[i] = c[i] < lo[i] ? c[i] : lo[i], hi[i] = c[i] > hi[i] ? c[i] : hi[i];
    }
    for (int i = 0; i < 3; i++) {
      double c = i < pdim ? 0.5 * lo[i] + 0.5 * hi[i] : 0;
      p->cen[i] = c == c ? c : 0; /* (a heuristic: a NaN centre sorts as 0) */
    }
    ids[k] = k;
    t = u;
    /* the spacing: along the middle column and along the middle row, end to end */
    p->sp[0] = p->sp[1] = 0;
    if (p->rows > 1) {
      int ta, tb;
      quad_tris(p, p->rows > 2 ? 1 : 0, p->cols / 2, &ta), quad_tris(p, p->rows - 1, p->cols / 2, &tb);
      p->sp[0] = corner_d2(m, pos, pdim, ta, tb) / ((double)(p->rows - 1 - (p->rows > 2)) * (p->rows - 1 - (p->rows > 2)));
    }
    if (p->cols > 1) {
      int ta, tb;
      quad_tris(p, p->rows / 2, 0, &ta), quad_tris(p, p->rows / 2, p->cols - 1, &tb);
      p->sp[1] = corner_d2(m, pos, pdim, ta, tb) / ((double)(p->cols - 1) * (p->cols - 1));
    }
  }
  grid_ctx x = {b, pc, leaf, 0};
  pieces_node(&x, ids, 0, np);
  return CF_OK;
}

/* ---------------------------------------------------------------- the tests on one hierarchy */
/* The flat overlaps of cf_tstructure_overlap_reference and the crossings of
 * cf_mesh_self_cross_reference, pair for pair: every pair of triangles of different patches whose
 * boxes meet (closed comparisons, the flat boxes for the overlaps, the folded ones for the
 * crossings) gets the same tests; the pairs are found through one hierarchy over each patch's
 * triangles in their order (no pair within one patch is visited), whose nodes carry both boxes, in
 * one descent that follows a pair of nodes while either test's boxes meet.  Each test keeps the
 * least of what it finds in the reference's order (for the overlaps: triangle, point, other
 * triangle; for the crossings: the key of the reference's cell, then the triangles), so the order
 * of the visit does not matter. */

/* off only in tests (cf_avx_set), set before any thread reads it */
static int avx_off;

void cf_avx_set(int on) { avx_off = !on; }

int cf_avx(void)
{
#if defined(CF_HAVE_AVX)
  return !avx_off && __builtin_cpu_supports("avx");
#else
  return 0;
#endif
}

int cf_all_finite(const double *a, size_t n)
{
  /* x - x is 0 for a finite x and NaN otherwise: one sum, no branch an element */
  double z0 = 0, z1 = 0, z2 = 0, z3 = 0;
  size_t i = 0;
  for (; i + 4 <= n; i += 4) z0 += a[i] - a[i], z1 += a[i + 1] - a[i + 1], z2 += a[i + 2] - a[i + 2], z3 += a[i + 3] - a[i + 3];
  for (; i < n; i++) z0 += a[i] - a[i];
  return (z0 + z1 + z2 + z3) == 0;
}

/* Room for a test's buffers: a block of `bytes` taken and given back at once.  glibc serves a block
 * above its mmap threshold by mmap and raises the threshold (and the heap's trim threshold, to twice
 * it) when such a block is freed; after the first call the test's own buffers then come from the
 * heap and stay mapped between calls, instead of being mapped, faulted in page by page and unmapped
 * on every call (measured: 40% of a crossing test of 32 cells in the kernel).  Elsewhere harmless. */
void cf_heap_reserve(size_t bytes)
{
  if (bytes > (size_t)32 << 20) bytes = (size_t)32 << 20; /* glibc's highest threshold: above it, no use */
  void *volatile p = malloc(bytes);
  free(p);
}

/* the three flat corners at one point (every edge of length 0) */
static inline int flat_degenerate(const cf_mesh *m, const int *v)
{
  const double *a = &m->x[2 * v[0]], *b = &m->x[2 * v[1]], *c = &m->x[2 * v[2]];
  return a[0] == b[0] && a[1] == b[1] && a[0] == c[0] && a[1] == c[1];
}

/* the reference's fbox[t][4]: its longest flat edge */
static double longest_flat_edge(const cf_mesh *m, const int *v)
{
  double e = 0;
  for (int k = 0; k < 3; k++) {
    const double *p = &m->x[2 * v[k]], *q = &m->x[2 * v[(k + 1) % 3]];
    e = fmax(e, hypot(p[0] - q[0], p[1] - q[1]));
  }
  return e;
}

/* the same by sqrt(dx^2 + dy^2): within 2.5u of it (u = 2^-53; hypot's error below an ulp) when
 * the longest edge lies within 1e-150..1e150 (no square under- or overflows) */
static double longest_flat_edge_fast(const cf_mesh *m, const int *v)
{
  double e2 = 0;
  for (int k = 0; k < 3; k++) {
    const double *p = &m->x[2 * v[k]], *q = &m->x[2 * v[(k + 1) % 3]];
    double dx = p[0] - q[0], dy = p[1] - q[1], d2 = dx * dx + dy * dy;
    e2 = d2 > e2 ? d2 : e2;
  }
  return sqrt(e2);
}

/* By the hierarchy's items' positions, coordinates apart (LEAF positions past the end: empty boxes,
 * never read as pairs): S[k][q] the folded box (lo x, y, z, hi x, y, z) of the item at position q,
 * F[k][q] its flat box (lo x, y, hi x, y), D[q] 1 when its flat corners are one point
 * (flat_degenerate), E[0][q], E[1][q] its longest flat edge by longest_flat_edge_fast and by
 * longest_flat_edge (-1 until a pair needs it); Q[q] the flat overlap's points of the item. */
#define LEAF 8
typedef struct {
  double px[4], py[4]; /* the points tested from the triangle: its corners k[e] (3: the centroid) */
  int vid[4];          /* their vertices (-1: the centroid) */
  int t, np;
  unsigned char k[4];
} qpts;

typedef struct leaf_soa leaf_soa;
typedef uint64_t (*leaf_pairs_fn)(const leaf_soa *L, int ia, int na, int ic, int nc);
/* of the points of items ia.. (na), the other leaf's items ic.. (nc) whose flat boxes hold each and
 * of which it is not a corner: bits j of in[4 i + e] (none for an item whose points' box is apart
 * from the other leaf's flat box fc); returned, the entries of in[] that are not 0 as bits 4 i + e.  A point that is a corner of the other triangle (the same
 * vertex: a crease's points, shared by the two tiles of a cell) needs no test: there in_tri's l1
 * and l2 are ((by - cy)(ax - cx) + (cx - bx)(ay - cy))/d = d/d = 1 and ((cy - ay)(ax - cx) + (ax -
 * cx)(ay - cy))/d = 0 exactly (at corner a; at b or c l1 is 0), so it fails by any margin >= 0. */
typedef uint32_t (*leaf_points_fn)(const leaf_soa *L, int ia, int na, int ic, int nc, const double *fc, unsigned char *in);
struct leaf_soa {
  double *S[6], *F[4], *D, *E[2], *QB[4]; /* QB: the box of the points of Q */
  double *V[3];                           /* the item's corners' vertex numbers */
  qpts *Q;
  int near1;          /* near >= 1 */
  const double *cbox; /* the second leaf's folded box */
  leaf_pairs_fn pairs;
  leaf_points_fn points;
};

/* the reference's skip of two triangles near on the sheet, the items at positions i and j: flat gap
 * < near max(e_t, e_u), from their flat boxes' gap and longest edges.  The fast edges decide unless
 * the two sides lie within 1e-13 of each other (well beyond their 2.5u and the rounding of the
 * product): then the reference's */
static int flat_near(const cf_mesh *m, const leaf_soa *L, int i, int j, const int *va, const int *vb, double near)
{
  double *const *F = L->F, *E0 = L->E[0], *E1 = L->E[1];
  double g = 0;
  for (int k = 0; k < 2; k++) {
    double d1 = F[k][i] - F[2 + k][j], d2 = F[k][j] - F[2 + k][i], d = d1 > d2 ? d1 : d2;
    if (d > 0) g += d * d;
  }
  /* gap 0 (its square 0): 0 < near max(e_t, e_u) exactly when a flat edge of either has a length */
  if (g == 0 && near >= 1) return !flat_degenerate(m, va) || !flat_degenerate(m, vb);
  double gap = sqrt(g);
  if (near > 0 && near < 1e100) {
    if (E0[i] < 0) E0[i] = longest_flat_edge_fast(m, va);
    if (E0[j] < 0) E0[j] = longest_flat_edge_fast(m, vb);
    double e = E0[i] > E0[j] ? E0[i] : E0[j];
    if (e > 1e-150 && e < 1e150) {
      double lim = near * e;
      if (gap < lim * (1 - 1e-13)) return 1;
      if (gap > lim * (1 + 1e-13)) return 0;
    }
  }
  if (E1[i] < 0) E1[i] = longest_flat_edge(m, va);
  if (E1[j] < 0) E1[j] = longest_flat_edge(m, vb);
  return gap < near * (E1[i] > E1[j] ? E1[i] : E1[j]);
}

/* The crossings' first tests of two leaves (at most 8 items each): of the pairs (ia + i, ic + j),
 * those whose folded boxes meet (closed comparisons, as the reference) and that flat_near does not
 * skip for their flat boxes touching (the square of their gap 0, near >= 1 and a flat edge of either
 * with a length), as bits 8 i + j: flat_near decides the rest. */
static uint64_t leaf_pairs3_plain(const leaf_soa *L, int ia, int na, int ic, int nc)
{
  double *const *S = L->S, *const *F = L->F;
  uint64_t mk = 0;
  for (int i = 0; i < na; i++)
    for (int j = 0; j < nc; j++) {
      int p = ia + i, q = ic + j;
      int apart = (S[0][p] > S[3][q]) | (S[0][q] > S[3][p]) | (S[1][p] > S[4][q]) | (S[1][q] > S[4][p]) | (S[2][p] > S[5][q]) |
                  (S[2][q] > S[5][p]);
      if (apart) continue;
      double g = 0;
      for (int k = 0; k < 2; k++) {
        double d1 = F[k][p] - F[2 + k][q], d2 = F[k][q] - F[2 + k][p], d = d1 > d2 ? d1 : d2;
        if (d > 0) g += d * d;
      }
      if (g == 0 && L->near1 && !(L->D[p] != 0 && L->D[q] != 0)) continue;
      mk |= (uint64_t)1 << (LEAF * i + j);
    }
  return mk;
}

/* the overlaps' points in the boxes, one by one (closed comparisons: neither below nor above) */
static uint32_t leaf_points_plain(const leaf_soa *L, int ia, int na, int ic, int nc, const double *fc, unsigned char *in)
{
  double *const *F = L->F, *const *QB = L->QB;
  uint32_t any = 0;
  for (int i = 0; i < na; i++) {
    int p = ia + i;
    const qpts *e = &L->Q[p];
    if ((QB[0][p] > fc[2]) | (fc[0] > QB[2][p]) | (QB[1][p] > fc[3]) | (fc[1] > QB[3][p])) continue;
    for (int k = 0; k < e->np; k++) {
      unsigned w = 0;
      double vk = e->vid[k];
      for (int j = 0; j < nc; j++) {
        int q = ic + j;
        w |= (unsigned)(!(e->px[k] < F[0][q]) & !(e->px[k] > F[2][q]) & !(e->py[k] < F[1][q]) & !(e->py[k] > F[3][q]) &
                        (vk != L->V[0][q]) & (vk != L->V[1][q]) & (vk != L->V[2][q]))
             << j;
      }
      in[4 * i + k] = (unsigned char)w;
      any |= (uint32_t)(w != 0) << (4 * i + k);
    }
  }
  return any;
}

#if defined(CF_HAVE_AVX)
__attribute__((target("avx"))) static uint64_t leaf_pairs3_avx(const leaf_soa *L, int ia, int na, int ic, int nc)
{
  double *const *S = L->S, *const *F = L->F;
  __m256d c[2][6], f[2][4], dc[2];
  for (int h = 0; h < 2; h++) {
    for (int k = 0; k < 6; k++) c[h][k] = _mm256_loadu_pd(&S[k][ic + 4 * h]);
    for (int k = 0; k < 4; k++) f[h][k] = _mm256_loadu_pd(&F[k][ic + 4 * h]);
    dc[h] = _mm256_cmp_pd(_mm256_loadu_pd(&L->D[ic + 4 * h]), _mm256_setzero_pd(), _CMP_NEQ_UQ);
  }
  const __m256d zero = _mm256_setzero_pd(), ones = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  const __m256d near1 = L->near1 ? ones : zero;
  uint64_t mk = 0;
  unsigned lanes = (1u << nc) - 1;
  const double *cb = L->cbox;
  for (int i = 0; i < na; i++) {
    int p = ia + i;
    /* an item apart from the other leaf's box meets none of its items */
    if ((S[0][p] > cb[3]) | (cb[0] > S[3][p]) | (S[1][p] > cb[4]) | (cb[1] > S[4][p]) | (S[2][p] > cb[5]) | (cb[2] > S[5][p])) continue;
    unsigned row = 0;
    __m256d dp = L->D[p] != 0 ? ones : zero;
    for (int h = 0; h < 2 && 4 * h < nc; h++) {
      __m256d ap = zero;
      for (int k = 0; k < 3; k++) {
        ap = _mm256_or_pd(ap, _mm256_cmp_pd(_mm256_set1_pd(S[k][p]), c[h][3 + k], _CMP_GT_OQ));
        ap = _mm256_or_pd(ap, _mm256_cmp_pd(c[h][k], _mm256_set1_pd(S[3 + k][p]), _CMP_GT_OQ));
      }
      __m256d g = zero;
      for (int k = 0; k < 2; k++) {
        __m256d d1 = _mm256_sub_pd(_mm256_set1_pd(F[k][p]), f[h][2 + k]), d2 = _mm256_sub_pd(f[h][k], _mm256_set1_pd(F[2 + k][p]));
        __m256d d = _mm256_max_pd(d1, d2); /* d1 > d2 ? d1 : d2 */
        g = _mm256_add_pd(g, _mm256_and_pd(_mm256_cmp_pd(d, zero, _CMP_GT_OQ), _mm256_mul_pd(d, d)));
      }
      __m256d skip = _mm256_andnot_pd(_mm256_and_pd(dp, dc[h]), _mm256_and_pd(near1, _mm256_cmp_pd(g, zero, _CMP_EQ_OQ)));
      row |= (unsigned)_mm256_movemask_pd(_mm256_or_pd(ap, skip)) << (4 * h);
    }
    mk |= (uint64_t)(~row & lanes) << (LEAF * i);
  }
  return mk;
}

/* the same, each point against four boxes at a time (not less than and not greater than: the plain
 * version's comparisons, unordered for a NaN as theirs) */
__attribute__((target("avx"))) static uint32_t leaf_points_avx(const leaf_soa *L, int ia, int na, int ic, int nc,
                                                               const double *fc, unsigned char *in)
{
  double *const *F = L->F, *const *QB = L->QB;
  __m256d f[2][4], v[2][3];
  for (int h = 0; h < 2; h++) {
    for (int k = 0; k < 4; k++) f[h][k] = _mm256_loadu_pd(&F[k][ic + 4 * h]);
    for (int k = 0; k < 3; k++) v[h][k] = _mm256_loadu_pd(&L->V[k][ic + 4 * h]);
  }
  unsigned lanes = (1u << nc) - 1, items = 0;
  uint32_t any = 0;
  /* the items whose points' box meets the other leaf's flat box, four at a time */
  for (int h = 0; h < 2 && 4 * h < na; h++) {
    int p = ia + 4 * h;
    __m256d out = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(_mm256_loadu_pd(&QB[0][p]), _mm256_set1_pd(fc[2]), _CMP_GT_OQ),
                                            _mm256_cmp_pd(_mm256_set1_pd(fc[0]), _mm256_loadu_pd(&QB[2][p]), _CMP_GT_OQ)),
                               _mm256_or_pd(_mm256_cmp_pd(_mm256_loadu_pd(&QB[1][p]), _mm256_set1_pd(fc[3]), _CMP_GT_OQ),
                                            _mm256_cmp_pd(_mm256_set1_pd(fc[1]), _mm256_loadu_pd(&QB[3][p]), _CMP_GT_OQ)));
    items |= (unsigned)_mm256_movemask_pd(out) << (4 * h);
  }
  for (items = ~items & ((1u << na) - 1); items; items &= items - 1) {
    int i = __builtin_ctz(items);
    const qpts *e = &L->Q[ia + i];
    for (int k = 0; k < e->np; k++) {
      __m256d x = _mm256_set1_pd(e->px[k]), y = _mm256_set1_pd(e->py[k]), vk = _mm256_set1_pd(e->vid[k]);
      unsigned w = 0;
      for (int h = 0; h < 2 && 4 * h < nc; h++) {
        __m256d out = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(x, f[h][0], _CMP_LT_OQ), _mm256_cmp_pd(x, f[h][2], _CMP_GT_OQ)),
                                   _mm256_or_pd(_mm256_cmp_pd(y, f[h][1], _CMP_LT_OQ), _mm256_cmp_pd(y, f[h][3], _CMP_GT_OQ)));
        out = _mm256_or_pd(out, _mm256_or_pd(_mm256_cmp_pd(vk, v[h][0], _CMP_EQ_OQ),
                                             _mm256_or_pd(_mm256_cmp_pd(vk, v[h][1], _CMP_EQ_OQ), _mm256_cmp_pd(vk, v[h][2], _CMP_EQ_OQ))));
        w |= (unsigned)_mm256_movemask_pd(out) << (4 * h);
      }
      w = ~w & lanes;
      in[4 * i + k] = (unsigned char)w;
      any |= (uint32_t)(w != 0) << (4 * i + k);
    }
  }
  return any;
}
#endif

/* the reference's cell size of the crossings: twice the mean diagonal of the folded boxes (their
 * sum in its order), at least size/1e6 */
static double cross_cell(const cf_mesh *m, double size)
{
  double diag = 0;
  for (size_t t = 0; t < m->nt; t++) {
    const int *v = &m->tri[3 * t];
    double d2 = 0;
    for (int i = 0; i < 3; i++) {
      double a = m->y[3 * v[0] + i], b = m->y[3 * v[1] + i], c = m->y[3 * v[2] + i];
      double lo = a < b ? a : b, hi = a > b ? a : b;
      lo = lo < c ? lo : c, hi = hi > c ? hi : c;
      d2 += (hi - lo) * (hi - lo);
    }
    diag += sqrt(d2);
  }
  return fmax(2 * diag / (double)m->nt, size / 1e6);
}

/* in_tri of cf_tstructure_overlap_reference (p inside triangle v by more than margin in barycentric
 * terms), l2 and l3 only when l1 passes (the same verdict: all three must pass) */
static inline int in_tri(const double *x, const int *v, const double p[2], double margin)
{
  double ax = x[2 * v[0]], ay = x[2 * v[0] + 1], bx = x[2 * v[1]], by = x[2 * v[1] + 1], cx = x[2 * v[2]], cy = x[2 * v[2] + 1];
  double d = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy);
  if (!(fabs(d) > 0)) return 0;
  double l1 = ((by - cy) * (p[0] - cx) + (cx - bx) * (p[1] - cy)) / d;
  if (!(l1 > margin)) return 0;
  double l2 = ((cy - ay) * (p[0] - cx) + (ax - cx) * (p[1] - cy)) / d;
  double l3 = 1 - l1 - l2;
  return l2 > margin && l3 > margin;
}

/* a node of the descent: its folded box (lo x, y, z, hi x, y, z: its items'), its flat one (lo x, y,
 * hi x, y: its items' flat boxes and points), as the hierarchy's node (one block: one or two cache
 * lines a node) */
typedef struct {
  double b[10];
  int left, right, first, count, patch;
} tnode;

/* both tests' state over the leaf pairs */
typedef struct {
  const cf_mesh *m;
  const int *order; /* the hierarchy's items by position */
  const tnode *N;
  leaf_soa *L;
  /* the overlaps found first: the least (triangle, point, other triangle) */
  int ofound, ot, ok, ou;
  double op[2];
  /* the crossings: the least (key of the reference's cell, triangles) */
  const double *lo;
  double size, cell, tol2, near;
  int cfound, ct, cu;
  uint64_t ckey;
} tests_ctx;

/* the points of leaf a's items against the triangles of leaf c: the reference's test of a point in
 * a triangle of another piece whose flat box holds it (but of which it is not a corner) */
static void overlap_leaves(tests_ctx *x, int a, int c)
{
  const tnode *na = &x->N[a], *nc = &x->N[c];
  const leaf_soa *L = x->L;
  const cf_mesh *m = x->m;
  unsigned char in[4 * LEAF];
  for (uint32_t any = L->points(L, na->first, na->count, nc->first, nc->count, nc->b + 6, in); any; any &= any - 1) {
    int i = __builtin_ctz(any) / 4, k = __builtin_ctz(any) % 4;
    const qpts *e = &L->Q[na->first + i];
    int t = e->t;
    if (x->ofound && t > x->ot) continue;
    for (unsigned w = in[4 * i + k]; w; w &= w - 1) {
      int u = x->order[nc->first + __builtin_ctz(w)], kk = e->k[k];
      if (x->ofound && t == x->ot && (kk > x->ok || (kk == x->ok && u > x->ou))) continue;
      const double p[2] = {e->px[k], e->py[k]};
      if (in_tri(m->x, &m->tri[3 * u], p, 1e-9)) x->ofound = 1, x->ot = t, x->ok = kk, x->ou = u, x->op[0] = p[0], x->op[1] = p[1];
    }
  }
}

/* two leaves (each of one patch, different ones): their pairs whose folded boxes meet, less those
 * near on the sheet, through the reference's skips and crossing test */
static void cross_leaves(tests_ctx *x, int a, int c)
{
  const cf_mesh *m = x->m;
  const tnode *na = &x->N[a], *nc = &x->N[c];
  leaf_soa *L = x->L;
  L->cbox = nc->b;
  for (uint64_t mk = L->pairs(L, na->first, na->count, nc->first, nc->count); mk; mk &= mk - 1) {
    int bit = __builtin_ctzll(mk), i = na->first + bit / LEAF, j = nc->first + bit % LEAF;
    int t0 = x->order[i], u0 = x->order[j];
    int t = t0 < u0 ? t0 : u0, u = t0 < u0 ? u0 : t0;
    const int *va = &m->tri[3 * t], *vb = &m->tri[3 * u];
    if (flat_near(m, L, t0 < u0 ? i : j, t0 < u0 ? j : i, va, vb, x->near)) continue;
    /* the reference's cell of this pair: its key orders the crossings (its size only once one is
     * found: before, any crossing is the least so far) */
    uint64_t key = 0;
    if (x->cfound) {
      const double *lo = x->lo;
      long cx = (long)floor((fmax(L->S[0][i], L->S[0][j]) - lo[0]) / x->cell);
      long cy = (long)floor((fmax(L->S[1][i], L->S[1][j]) - lo[1]) / x->cell);
      long cz = (long)floor((fmax(L->S[2][i], L->S[2][j]) - lo[2]) / x->cell);
      key = cell_key(cx, cy, cz);
      if (key > x->ckey || (key == x->ckey && (t > x->ct || (t == x->ct && u > x->cu)))) continue;
    }
    if (share_vertex(m, va, vb, x->tol2)) continue;
    if (!cf_triangles_intersect_fast(&m->y[3 * va[0]], &m->y[3 * va[1]], &m->y[3 * va[2]], &m->y[3 * vb[0]], &m->y[3 * vb[1]],
                                     &m->y[3 * vb[2]]))
      continue;
    if (!x->cfound) {
      if (x->cell == 0) x->cell = cross_cell(m, x->size);
      const double *lo = x->lo;
      long cx = (long)floor((fmax(L->S[0][i], L->S[0][j]) - lo[0]) / x->cell);
      long cy = (long)floor((fmax(L->S[1][i], L->S[1][j]) - lo[1]) / x->cell);
      long cz = (long)floor((fmax(L->S[2][i], L->S[2][j]) - lo[2]) / x->cell);
      key = cell_key(cx, cy, cz);
    }
    x->cfound = 1, x->ct = t, x->cu = u, x->ckey = key;
  }
}

/* the tests whose boxes meet of f (1: the flat boxes, the overlaps; 2: the folded ones, the
 * crossings) for two nodes of different patches: all comparisons, no branches (the outcome is hard
 * to predict) */
static inline int nodes_meet(const tnode *A, const tnode *C, int f)
{
  if (A->patch >= 0 && A->patch == C->patch) return 0;
  const double *p = A->b, *q = C->b;
  int apart3 = (p[0] > q[3]) | (q[0] > p[3]) | (p[1] > q[4]) | (q[1] > p[4]) | (p[2] > q[5]) | (q[2] > p[5]);
  int apart2 = (p[6] > q[8]) | (q[6] > p[8]) | (p[7] > q[9]) | (q[7] > p[9]);
  return f & ~(apart3 << 1 | apart2);
}

/* a node's pairs within itself: of more than one patch and split */
static inline int node_mixed(const tnode *A) { return A->patch < 0 && A->left >= 0; }

/* the descent: every pair of leaves of different patches whose folded boxes meet (crossings, flag
 * 2) or whose flat boxes meet (overlaps, flag 1), each once, the node of more items split first; a
 * node of one patch is not paired with itself.  A pair is tested before it is kept (the stack holds
 * pairs that meet, with the tests they meet for). */
static cf_status tests_descend(tests_ctx *x, int flags)
{
  const tnode *N = x->N;
  size_t cap = 1024, top = 0;
  int (*stack)[3] = malloc(cap * sizeof *stack);
  if (!stack) return CF_ENOMEM;
#define PUSH(a_, c_, f_) (stack[top][0] = (a_), stack[top][1] = (c_), stack[top][2] = (f_), top++)
  if (node_mixed(&N[0])) PUSH(0, 0, flags);
  while (top > 0) {
    top--;
    int a = stack[top][0], c = stack[top][1], f = stack[top][2], g;
    if (top + 3 > cap) {
      int (*ns)[3] = realloc(stack, 2 * cap * sizeof *ns);
      if (!ns) {
        free(stack);
        return CF_ENOMEM;
      }
      stack = ns, cap *= 2;
    }
    const tnode *na = &N[a], *nc = &N[c];
    if (a == c) {
      int l = na->left, r = na->right;
      if (node_mixed(&N[l])) PUSH(l, l, f);
      if (node_mixed(&N[r])) PUSH(r, r, f);
      if ((g = nodes_meet(&N[l], &N[r], f))) PUSH(l, r, g);
      continue;
    }
    if (na->left >= 0 && (nc->left < 0 || na->count >= nc->count)) {
      if ((g = nodes_meet(&N[na->left], nc, f))) PUSH(na->left, c, g);
      if ((g = nodes_meet(&N[na->right], nc, f))) PUSH(na->right, c, g);
      continue;
    }
    if (nc->left >= 0) {
      if ((g = nodes_meet(na, &N[nc->left], f))) PUSH(a, nc->left, g);
      if ((g = nodes_meet(na, &N[nc->right], f))) PUSH(a, nc->right, g);
      continue;
    }
    if (f & 1) overlap_leaves(x, a, c), overlap_leaves(x, c, a);
    if (f & 2) cross_leaves(x, a, c);
  }
#undef PUSH
  free(stack);
  return CF_OK;
}

cf_status cf_mesh_tests_run(const cf_mesh *m, const int *patch, cf_mesh_tests *q)
{
  q->ofound = q->cfound = q->creference = 0;
  int nt = (int)m->nt, ov = q->first != NULL, cr = q->cross;
  if (m->nt < 1 || m->nt > (size_t)(INT32_MAX / 4)) return CF_ENONFINITE;
  if (ov && !cf_all_finite(m->x, 2 * m->np)) return CF_ENONFINITE;
  /* the crossings: every coordinate finite (of every vertex: a mesh's triangles use them all; one
   * that does not only sends an unused point's infinity to the reference) */
  if (cr && !(cf_all_finite(m->x, 2 * m->np) && cf_all_finite(m->y, 3 * m->np))) cr = 0, q->creference = 1;
  if (!ov && !cr) return CF_OK;
  cf_heap_reserve((size_t)nt * 512);
  cf_bvh b;
  cf_status st = cf_bvh_build_mesh(&b, m, patch, 0, cr ? m->y : m->x, cr ? 3 : 2, LEAF);
  if (st != CF_OK) return st;
  /* one block: the descent's nodes; by position 20 arrays of nt + LEAF (S 6, F 4, D, E 2, QB 4, V
   * 3), the points (Q); per vertex x/3 (the centroids' terms, as the reference sums them) and the
   * overlap's second triangle */
  size_t ncol = (size_t)nt + LEAF;
  char *mem = malloc((size_t)b.nnode * sizeof(tnode) + 20 * ncol * sizeof(double) + ncol * sizeof(qpts) +
                     (ov ? m->np * (2 * sizeof(double) + sizeof(int)) : 0));
  if (!mem) {
    cf_bvh_clear(&b);
    return CF_ENOMEM;
  }
  tnode *N = (tnode *)mem;
  double *col = (double *)(N + b.nnode);
  leaf_soa L;
  for (int k = 0; k < 20; k++) {
    double *a = col + (size_t)k * ncol;
    if (k < 6) L.S[k] = a;
    else if (k < 10) L.F[k - 6] = a;
    else if (k == 10) L.D = a;
    else if (k < 13) L.E[k - 11] = a;
    else if (k < 17) L.QB[k - 13] = a;
    else L.V[k - 17] = a;
  }
  L.Q = (qpts *)(col + 20 * ncol);
  double *x3 = (double *)(L.Q + ncol);
  int *second = (int *)(x3 + 2 * m->np);
  L.near1 = q->near >= 1;
  int *first = q->first;
  if (ov) {
    for (size_t i = 0; i < 2 * m->np; i++) x3[i] = m->x[i] / 3;
    /* A vertex off the crease (-1) is tested from its first triangle only (the reference's rule: the
     * others around it are of the same piece, the same tests).  One on the crease (-2) is tested
     * by the reference from every triangle holding it; here from the first of each piece only:
     * those of one piece test its point against the same triangles (of the other pieces, whose
     * boxes hold it) with the same verdicts, so the least (triangle, point, other triangle) of
     * their overlaps is the first triangle's.  first[v]: its first triangle t (-3 - t on the
     * crease); second[v]: a crease vertex's first triangle of another piece (-1: none yet; -2: of a
     * third piece, then from every triangle as the reference) */
    for (size_t v = 0; v < m->np; v++) second[v] = -1;
    for (int t = 0; t < nt; t++) {
      const int *v = &m->tri[3 * t];
      for (int k = 0; k < 3; k++) {
        int f = first[v[k]], *sc = &second[v[k]];
        if (f == -1) first[v[k]] = t;
        else if (f == -2) first[v[k]] = -3 - t;
        else if (f <= -3 && patch[t] != patch[-3 - f] && *sc != -2) {
          if (*sc == -1) *sc = t;
          else if (patch[t] != patch[*sc]) *sc = -2;
        }
      }
    }
  }
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  int fold = cr; /* the folded boxes are filled */
  for (int p = 0; p < nt; p++) {
    int t = b.order[p];
    const int *v = &m->tri[3 * t];
    const double *x0 = &m->x[2 * v[0]], *x1 = &m->x[2 * v[1]], *x2 = &m->x[2 * v[2]];
    for (int i = 0; i < 2; i++) {
      double a = x0[i] < x1[i] ? x0[i] : x1[i], c = x0[i] > x1[i] ? x0[i] : x1[i];
      L.F[i][p] = a < x2[i] ? a : x2[i], L.F[2 + i][p] = c > x2[i] ? c : x2[i];
    }
    L.E[0][p] = L.E[1][p] = -1;
    if (fold) {
      const double *y0 = &m->y[3 * v[0]], *y1 = &m->y[3 * v[1]], *y2 = &m->y[3 * v[2]];
      for (int i = 0; i < 3; i++) {
        double a = y0[i] < y1[i] ? y0[i] : y1[i], c = y0[i] > y1[i] ? y0[i] : y1[i];
        a = a < y2[i] ? a : y2[i], c = c > y2[i] ? c : y2[i];
        L.S[i][p] = a, L.S[3 + i][p] = c;
        lo[i] = a < lo[i] ? a : lo[i], hi[i] = c > hi[i] ? c : hi[i];
      }
      L.D[p] = flat_degenerate(m, v);
    }
    if (ov) {
      /* a corner from the first triangle holding it, on the crease of each piece; the centroid; the
       * box of these points (a corner left out counts as the centroid: no change) */
      qpts *e = &L.Q[p];
      double c0 = 0, c1 = 0;
      for (int a = 0; a < 3; a++) c0 += x3[2 * v[a]], c1 += x3[2 * v[a] + 1];
      double l0 = c0, l1 = c1, h0 = c0, h1 = c1;
      int np = 0;
      for (int k = 0; k < 3; k++) { /* (written at np, kept by counting it: no branch) */
        int f = first[v[k]], sc = second[v[k]], in = f >= 0 ? f == t : (t == -3 - f) | (t == sc) | (sc == -2);
        double px = m->x[2 * v[k]], py = m->x[2 * v[k] + 1], bx = in ? px : c0, by = in ? py : c1;
        e->k[np] = (unsigned char)k, e->vid[np] = v[k], e->px[np] = px, e->py[np] = py;
        np += in;
        l0 = bx < l0 ? bx : l0, h0 = bx > h0 ? bx : h0, l1 = by < l1 ? by : l1, h1 = by > h1 ? by : h1;
        L.V[k][p] = v[k];
      }
      e->k[np] = 3, e->vid[np] = -1, e->px[np] = c0, e->py[np] = c1, e->t = t, e->np = np + 1;
      L.QB[0][p] = l0, L.QB[1][p] = l1, L.QB[2][p] = h0, L.QB[3][p] = h1;
    } else
      for (int k = 0; k < 4; k++) L.QB[k][p] = L.F[k][p];
  }
  for (int p = nt; p < nt + LEAF; p++) { /* (past the end: empty boxes, never read as pairs) */
    for (int k = 0; k < 6; k++) L.S[k][p] = k < 3 ? HUGE_VAL : -HUGE_VAL;
    for (int k = 0; k < 4; k++) L.F[k][p] = L.QB[k][p] = k < 2 ? HUGE_VAL : -HUGE_VAL;
    L.D[p] = 0, L.E[0][p] = L.E[1][p] = -1, L.V[0][p] = L.V[1][p] = L.V[2][p] = -1;
  }
  tests_ctx x;
  memset(&x, 0, sizeof x);
  x.m = m, x.order = b.order, x.N = N, x.L = &L, x.lo = lo, x.near = q->near;
  if (cr) {
    x.size = fmax(fmax(hi[0] - lo[0], hi[1] - lo[1]), hi[2] - lo[2]), x.tol2 = q->tol * x.size * q->tol * x.size;
    /* the reference's cell (its key orders the crossings) when a crossing needs it: it is positive
     * and finite for such a size (each diagonal at most 2 size), else computed now and the
     * reference taken where it is not */
    if (!(x.size / 1e6 > 0 && x.size < 1e150)) x.cell = cross_cell(m, x.size);
    if ((x.cell != 0 && (!(x.cell > 0) || !isfinite(x.cell))) || !(x.size / 1e6 > 0 || x.cell > 0) || !isfinite(x.tol2))
      cr = 0, q->creference = 1;
  }
  /* the nodes' boxes, children before parents (a node's children are made after it) */
  for (int id = b.nnode - 1; id >= 0; id--) {
    const cf_bvh_node *nd = &b.node[id];
    tnode *tn = &N[id];
    tn->left = nd->left, tn->right = nd->right, tn->first = nd->first, tn->count = nd->count, tn->patch = nd->patch;
    double *bx = tn->b, *fx = tn->b + 6;
    if (nd->left >= 0) {
      const double *l = N[nd->left].b, *r = N[nd->right].b;
      for (int i = 0; i < 3; i++) bx[i] = l[i] < r[i] ? l[i] : r[i], bx[3 + i] = l[3 + i] > r[3 + i] ? l[3 + i] : r[3 + i];
      for (int i = 6; i < 8; i++) bx[i] = l[i] < r[i] ? l[i] : r[i], bx[2 + i] = l[2 + i] > r[2 + i] ? l[2 + i] : r[2 + i];
      continue;
    }
    double s[6] = {INFINITY, INFINITY, INFINITY, -INFINITY, -INFINITY, -INFINITY}, g[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (int p = nd->first; p < nd->first + nd->count; p++) {
      if (fold) /* (the folded boxes: when the crossings are tested) */
        for (int i = 0; i < 3; i++) s[i] = L.S[i][p] < s[i] ? L.S[i][p] : s[i], s[3 + i] = L.S[3 + i][p] > s[3 + i] ? L.S[3 + i][p] : s[3 + i];
      for (int i = 0; i < 2; i++) {
        double a = L.F[i][p] < L.QB[i][p] ? L.F[i][p] : L.QB[i][p], c = L.F[2 + i][p] > L.QB[2 + i][p] ? L.F[2 + i][p] : L.QB[2 + i][p];
        g[i] = a < g[i] ? a : g[i], g[2 + i] = c > g[2 + i] ? c : g[2 + i];
      }
    }
    memcpy(bx, s, sizeof s), memcpy(fx, g, sizeof g);
  }
  L.pairs = leaf_pairs3_plain, L.points = leaf_points_plain;
#if defined(CF_HAVE_AVX)
  if (cf_avx()) L.pairs = leaf_pairs3_avx, L.points = leaf_points_avx;
#endif
  int flags = (ov ? 1 : 0) | (cr ? 2 : 0);
  if (flags) st = tests_descend(&x, flags);
  if (st == CF_OK) {
    q->ofound = x.ofound, q->ot = x.ot, q->ou = x.ou, q->op[0] = x.op[0], q->op[1] = x.op[1];
    q->cfound = x.cfound, q->ct = x.ct, q->cu = x.cu;
  }
  cf_bvh_clear(&b);
  free(mem);
  return st;
}

cf_status cf_mesh_self_cross(const cf_mesh *m, const int *patch, double tol, double near, int *hit, int pair[2], double where[3])
{
  *hit = 0;
  if (m->nt == 0) return CF_OK;
  cf_mesh_tests q;
  memset(&q, 0, sizeof q);
  q.cross = 1, q.tol = tol, q.near = near;
  cf_status st = cf_mesh_tests_run(m, patch, &q);
  if (st == CF_ENONFINITE || (st == CF_OK && q.creference)) return cf_mesh_self_cross_reference(m, patch, tol, near, hit, pair, where);
  if (st == CF_OK && q.cfound) {
    *hit = 1;
    pair[0] = patch[q.ct], pair[1] = patch[q.cu];
    const int *va = &m->tri[3 * q.ct];
    for (int k = 0; k < 3; k++) where[k] = (m->y[3 * va[0] + k] + m->y[3 * va[1] + k] + m->y[3 * va[2] + k]) / 3;
  }
  return st;
}
