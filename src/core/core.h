/* src/core: the core layer: expressions, fields, crease kinematics, frames, tiles, energy,
 * gradients, meshes, collisions. Internal to the library (not installed); a module includes the
 * header of its own layer, which includes those of the layers below. */
#ifndef CF_CORE_INTERNAL_H
#define CF_CORE_INTERNAL_H

#include "base/base.h"
#include "curvefold/field.h"
#include "curvefold/crease.h"
#include "curvefold/frame.h"
#include "curvefold/tile.h"
#include "curvefold/problem.h"
#include "curvefold/energy.h"
#include "curvefold/mesh.h"

/* expr.c: expressions (our own parser, tape and forward-mode jets). */
typedef struct cf_expr cf_expr;
cf_status cf_expr_alloc(const char *text, const char *vars, cf_expr **out, char *err,
                        size_t errlen);
/* with named parameters (prm, may be NULL): a name of prm in the text reads its slot */
cf_status cf_expr_alloc_with(const char *text, const char *vars, const cf_parameters *prm, cf_expr **out, char *err,
                             size_t errlen);
/* set the parameter's slot (1 when the expression uses it) */
int cf_expr_set_param(cf_expr *e, const char *name, double v);
/* a function's or a constant's name */
int cf_expr_reserved(const char *name);
cf_expr *cf_expr_clone(const cf_expr *e);
void cf_expr_free(cf_expr *e);
int cf_expr_uses(const cf_expr *e, char var);
void cf_expr_eval(const cf_expr *e, double s, double t, int order, double d[3]);

/* tile.c: the hit with an id that distinguishes root brackets of curves (for kinks). */
cf_status cf_boundary_hit_id(const cf_boundary *b, const double x[2], const double w[2], double *v,
                             size_t *id);
cf_status cf_boundary_piece_hit(const cf_boundary *b, size_t i, const double x[2], const double w[2], double *v);

/* energy.c: the quadrature nodes of an energy, for thickness design (design.c).  At node i of a
 * tile, E = (Em/24) sum_i w_i nprime2_i L_i H_i with H_i = h(s_i)^3 for a profile, or the mean of
 * h^3 along the ruling x0 + v dir, v = cf_ruling_v(A, B, L, u), u in [0, 1], for a sheet field. */
typedef struct {
  double s, w;
  double x0[2], dir[2]; /* the crease point and the tile's ruling direction d e */
  double A, B, L, vt;   /* |a + d b v| = A + B v; L = int_0^vt dv/(A + B v) */
  double nprime2;
} cf_qnode;
typedef struct {
  cf_qnode *v;
  size_t n, cap;
} cf_qnodes;
/* The energy at t with unit thickness on both tiles (into e), by adaptive Gauss-Legendre panels
 * with `nodes` points (2..64; the exact constant-integrand path is not taken), keeping the nodes
 * of every accepted panel and tanh-sinh segment in rec[side] (reused: rec[k].n is reset). */
cf_status cf_plan_record(cf_plan *plan, double t, int nodes, cf_qnodes rec[2], cf_energy *e);
double cf_ruling_v(double A, double B, double L, double u);
const cf_problem *cf_plan_problem(const cf_plan *plan);
int cf_plan_closed(const cf_plan *plan, int side); /* the side's integrand is constant in s */
/* L * (this H) = int_0^vt h(x0 + v dir)^3 dv / (A + B v): adaptive Gauss-Legendre in u */
cf_status cf_ruling_mean_h3(const cf_field *hx, const double x0[2], const double dir[2], double A, double B,
                            double L, double rtol, double *H, double *relerr);

/* collide.c: cf_mesh_tile_distance with the closest pair: vertex vk and triangle tv (vk = -1 when
 * nothing is closer than the cap) */
cf_status cf_mesh_tile_distance_pair(const cf_mesh *m, double band_frac, double cap, double *dist, int *vk, int tv[3]);

/* collide.c: cf_mesh_self_cross as it was, through a hash of cells (the reference of
 * tests/test_validate.c: cf_mesh_self_cross reports the same crossing, or none) */
cf_status cf_mesh_self_cross_reference(const cf_mesh *m, const int *patch, double tol, double near, int *hit, int pair[2],
                                       double where[3]);
/* collide.c: cf_triangles_intersect's verdict bit for bit, each triangle's plane computed once */
int cf_triangles_intersect_fast(const double *a0, const double *a1, const double *a2, const double *b0, const double *b1,
                                const double *b2);
/* collide.c: every one of a[0 .. n-1] finite */
int cf_all_finite(const double *a, size_t n);
/* collide.c: room for a test's buffers of about `bytes` (a block taken and freed: with glibc the
 * buffers then stay mapped from one call to the next) */
void cf_heap_reserve(size_t bytes);
/* x86 with GCC's or clang's target attributes: a function may be compiled for AVX and taken when
 * the processor has it (__builtin_cpu_supports("avx"), at run time) */
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define CF_HAVE_AVX 1
#endif
/* collide.c: the AVX versions are taken (built with them, the processor has AVX, and not turned
 * off); cf_avx_set(0) turns them off, for the tests of the plain versions (before any thread) */
int cf_avx(void);
void cf_avx_set(int on);
/* collide.c: a bounding-volume hierarchy over a mesh's triangles with patches patch[t]: each node's
 * items order[first .. first + count - 1] (contiguous) and their patch when they share one (else
 * -1); a leaf (left = right = -1) holds at most `leaf` >= 2 items of one run of a patch; node 0 is
 * the root, a node's children come after it; room for boxes of `dim` >= 0 coordinates per node (box[2 dim
 * node ..], lo then hi), left to the caller.
 * Built in O(n) without sorting: each run of one patch is split as a grid of quads when its length
 * is that of the mesh's layout (2 ns nv) or its block (a loop vertex's fan row included), the runs
 * by the centres of their triangles' first corners (pos: pdim coordinates per vertex, 1 to 3). */
typedef struct {
  int left, right, first, count, patch;
} cf_bvh_node;
typedef struct {
  cf_bvh_node *node;
  double *box;
  int *order;
  int nnode, dim;
} cf_bvh;
cf_status cf_bvh_build_mesh(cf_bvh *b, const cf_mesh *m, const int *patch, int dim, const double *pos, int pdim, int leaf);
void cf_bvh_clear(cf_bvh *b);
/* collide.c: a mesh's flat overlaps and crossings in space between triangles of different patches,
 * on one hierarchy in one descent.  The overlaps (when first is not NULL: per vertex -2 when it is
 * tested from every triangle holding it, else -1, then its first triangle, filled in) as
 * cf_tstructure_overlap_reference tests them: the least (triangle ot, its point k, triangle ou) with
 * the point op; the crossings (when cross) as cf_mesh_self_cross_reference: its pair ct < cu.
 * CF_ENONFINITE (nothing tested) for no triangles, too many, or with overlaps and flat coordinates
 * that are not all finite; creference when the crossings need the reference (not tested). */
typedef struct {
  int *first;
  int cross;
  double tol, near;
  int ofound, ot, ou, cfound, ct, cu, creference;
  double op[2];
} cf_mesh_tests;
cf_status cf_mesh_tests_run(const cf_mesh *m, const int *patch, cf_mesh_tests *q);

/* mesh.c: a zeroed mesh of `cells` copies of the (ns, nv) layout (CF_ENOMEM: nothing held) */
cf_status cf_mesh_alloc(cf_mesh *m, size_t ns, size_t nv, size_t cells);

/* frame.c: int_a^b f as a CVODES quadrature. */
cf_status cf_cvodes_integrate(double (*f)(double, void *), void *data, double a, double b, double rtol, double atol,
                              double *result, long *steps);
/* frame.c: y' = f(s, y) (dim components; f returns nonzero to stop) from s0 through the increasing
 * points s[0..n-1] > s0, the states into out (n x dim); CVODES Adams with rtol, atol and at most
 * max_steps steps.  CF_ESOLVER when it stops: *fail_s where, and the state there in the slot of
 * the point it did not reach. */
cf_status cf_cvodes_system(int (*f)(double, const double *, double *, void *), void *data, int dim, double s0,
                           const double *y0, size_t n, const double *s, double rtol, double atol, long max_steps,
                           double *out, double *fail_s);

/* mesh.c: the index of vertex (i, j) of a single crease's mesh: j = 0 on the crease (shared by the
 * tiles), then side's rows j = 1..nv */
static inline size_t cf_mesh_vid(size_t ns, size_t nv, int side, size_t i, size_t j)
{
  if (j == 0) return i;
  return (ns + 1) + (size_t)side * (ns + 1) * nv + i * nv + (j - 1);
}

#endif
