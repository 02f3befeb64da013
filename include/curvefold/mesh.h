/* curvefold/mesh.h: meshes of the folded tiles, distances and crossings.  Layer: core (src/core); part of curvefold.h. */
#ifndef CURVEFOLD_MESH_H
#define CURVEFOLD_MESH_H

#include <stddef.h>
#include "energy.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- meshes and outputs */
/* A triangulated mesh of both tiles: vertex 0..ns on the crease (shared by the tiles), then
 * each tile's rows v = vt j/nv, j = 1..nv.  Reference and folded coordinates per vertex. */
/* the largest single-crease mesh asked for: ns x nv cells per tile (2 x 10^6 vertices, about
 * 400 MB of files) */
#define CF_MESH_MAX_CELLS 1000000L
typedef struct {
  size_t np, nt, ns, nv;
  double *x;        /* 2 np: reference (flat sheet) coordinates */
  double *y;        /* 3 np: folded coordinates */
  double *n;        /* 3 np: folded unit normal (the image of +z) */
  double *lambda;   /* np: curvature Lambda of the tile at the vertex */
  double *density;  /* np: energy density (Em h^3/24) Lambda^2 per unit reference area */
  double *h;        /* np: thickness (at a crease vertex: the left tile's; the right tile's in twin) */
  int *tri;         /* 3 nt */
  int *tri_tile;    /* nt: 0 left, 1 right */
  int valley;       /* the crease is a valley fold (else mountain), seen from +z */
  int ncopy[2];     /* a structure: copies of the cell's layout along its two generators (0: one cell);
                     * copy (p, q) holds the vertices from (q ncopy[0] + p) (ns + 1)(1 + 2 nv) on */
  /* a block mesh (Miura vertices; nblock > 0, the layout above unused): block b is a grid of
   * blk[3b+1] x blk[3b+2] vertices from blk[3b] on, row-major; tri_tile numbers the tiles */
  size_t nblock;
  size_t *blk;
  /* a block mesh of cells meeting smoothly along their sides (a loop cell with axis: smooth): the
   * triangles of cell c are c cell_tris .. (c + 1) cell_tris - 1, and an edge between two cells is
   * no crease ('F' in FOLD, whatever the chords' angle); 0: unknown */
  size_t cell_tris;
  /* a layout mesh (nblock 0): the right tile's own values at each cell's crease vertices, where the
   * arrays above hold the left tile's: 6 per crease vertex (cell c, point i at [6 (c (ns + 1) + i)]):
   * normal (3), lambda, density, h.  The VTK writer gives each tile its own copy of the crease
   * vertices with them (the same positions), so that normals, energies and thicknesses are each
   * tile's on both sides of a crease.  NULL: no such values (the copies repeat the left tile's). */
  double *twin;
  /* a two-sheet crease (paper Fig. general_case): the right tile's own flat position of each crease
   * vertex, on its own sheet (2 per crease vertex, as twin); NULL: one sheet, where the tiles share
   * the crease's flat points */
  double *twin_x;
} cf_mesh;
/* A block mesh's arrays (np vertices, nt triangles, nblock blocks), zeroed. */
cf_status cf_mesh_alloc_blocks(cf_mesh *m, size_t np, size_t nt, size_t nblock);
/* Unit vertex normals: the triangles' normals summed at their vertices (at a crease vertex of a
 * mesh with twin values, each tile's own triangles: the left tile's in n, the right's in twin). */
void cf_mesh_normals(cf_mesh *m);
/* The mesh with each tile's own copy of the crease vertices (what the VTK files hold): the
 * vertices of m, then for each crease vertex its copy for the right tile, with the twin values
 * (positions bit for bit the same), the right tile's triangles using the copies.  A mesh without
 * twin values is copied as it is.  point_tile (when not NULL): malloc'd, per vertex of out the
 * tile whose values it carries (-1: shared by tiles, in a mesh without copies).  out is a plain
 * vertex list (not a layout mesh: no twin, no blocks). */
cf_status cf_mesh_split_tiles(const cf_mesh *m, cf_mesh *out, int *point_tile[]);
/* Where vertex v's twin values are (index c of twin[6 c]), or (size_t)-1: not a crease vertex of a
 * layout mesh with twin values. */
size_t cf_mesh_twin_index(const cf_mesh *m, size_t v);
/* One tile of a mesh as a mesh of its own (its triangles and vertices, the crease vertices with the
 * tile's own values and flat positions): a two-sheet crease's sheet, for its crease pattern and
 * cutting file.  A plain vertex list, like cf_mesh_split_tiles's. */
cf_status cf_mesh_tile(const cf_mesh *m, int tile, cf_mesh *out);

cf_status cf_mesh_build(cf_plan *plan, const cf_problem *p, double t, size_t ns, size_t nv,
                        cf_mesh *m, cf_side *fail_side, double *fail_s);
void cf_mesh_clear(cf_mesh *m);
/* The least distance between the folded tiles away from the crease (rows nearer than
 * band_frac of the ruling length left out), capped at cap (returned when nothing is closer):
 * vertex-to-triangle distances through a spatial hash of cell size cap. */
cf_status cf_mesh_tile_distance(const cf_mesh *m, double band_frac, double cap, double *dist);
/* Exact tests: do two triangles cross (an edge of one through the other)?  Do the two tiles,
 * away from the crease, cross anywhere (1), or not (0); -1: out of memory. */
int cf_triangles_intersect(const double *a0, const double *a1, const double *a2, const double *b0, const double *b1,
                           const double *b2);
int cf_mesh_tiles_intersect(const cf_mesh *m, double band_frac);
/* Whether a folded mesh of several pieces crosses itself: a triangle of one piece through a
 * triangle of another (patch[t]: triangle t's piece: a cell's tile, a vertex's sector), pairs that
 * share a vertex position within tol x the mesh's size skipped (neighbours along creases and at
 * vertices meet there), and pairs whose flat triangles lie within near x their longest flat edge
 * (at a sharp fold the chords of two tiles cross next to a curved crease where the surfaces do
 * not); a hierarchy of the triangles' boxes.  hit, the first pair's pieces and a point of it. */
cf_status cf_mesh_self_cross(const cf_mesh *m, const int *patch, double tol, double near, int *hit, int pair[2],
                             double where[3]);
double cf_point_triangle_distance(const double p[3], const double a[3], const double b[3], const double c[3]);

#ifdef __cplusplus
}
#endif
#endif
