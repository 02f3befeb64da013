/* Internal declarations shared between the library's modules (not installed). */
#ifndef CF_INTERNAL_H
#define CF_INTERNAL_H

#include "curvefold.h"

/* expr.c: the libmatheval wrapper. */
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

/* path.c: one NLopt minimisation (the callbacks have NLopt's signatures).  Success codes are
 * reported, not trusted: the caller re-checks the result. */
typedef struct {
  const char *algorithm; /* NLopt name: LD_MMA, LD_CCSAQ, LD_SLSQP, LN_COBYLA, AUGLAG (local MMA) */
  unsigned n, m_ineq, m_eq;
  const double *lb, *ub;
  double (*objective)(unsigned n, const double *x, double *grad, void *data);
  void (*ineq)(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data); /* res <= 0 */
  void (*eq)(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data);   /* res = 0 */
  void *data;
  double ctol, xtol_rel, ftol_rel;
  int maxeval;
} cf_nlopt_problem;
typedef struct {
  int result, evals;
  const char *message;
} cf_nlopt_report;
/* CF_EINVAL: unknown algorithm, or equality constraints for one that cannot take them. */
cf_status cf_nlopt_minimize(const cf_nlopt_problem *q, double *x, double *fmin, cf_nlopt_report *rep);
cf_status cf_gnuplot(const char *script);
/* path.c: seconds on the monotonic clock, for the timings reports print */
double cf_now_s(void);

/* group.c: a plane's orthonormal axes (Gram-Schmidt on a1, a2) and unit normal p1 x p2; CF_EINVAL
 * with msg ("the WHAT plane's ...") for a zero or parallel pair.  A planar curve origin + X(s) p1 +
 * Y(s) p2 and its first two derivatives at (s, t). */
cf_status cf_plane_axes(const double a1[3], const double a2[3], double p1[3], double p2[3], double n[3], const char *what,
                        char *msg, size_t len);
void cf_planar_jet(const cf_field *X, const cf_field *Y, const double origin[3], const double p1[3], const double p2[3],
                   double s, double t, double y[3], double d1[3], double d2[3]);

/* output.c: a zeroed mesh of `cells` copies of the (ns, nv) layout (CF_ENOMEM: nothing held) */
cf_status cf_mesh_alloc(cf_mesh *m, size_t ns, size_t nv, size_t cells);

/* output.c: a temporary file next to `path`, renamed over it by commit when ok (else removed). */
#include <stdio.h>
FILE *cf_atomic_open(const char *path, char **tmpname);
cf_status cf_atomic_commit(FILE *f, char *tmpname, const char *path, int ok);

/* fmt.c: exactly printf's "%.17g", faster; returns the length written (at most 25 + 1). */
int cf_fmt17(double v, char *out);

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

#define CF_PI 3.14159265358979323846

static inline double cf_sq(double x) { return x * x; }

/* Copy a string, cut to the buffer (messages and labels only). */
#include <string.h>
static inline void cf_copy_str(char *dst, size_t cap, const char *src)
{
  size_t n = strlen(src);
  if (n >= cap) n = cap - 1;
  memcpy(dst, src, n);
  dst[n] = 0;
}

/* ---------------------------------------------------------------- grid searches (grid.c) */
/* States on an nx x ny grid (node i + nx j), energies E and feasibility ok; H the steps in the
 * metric's units (an edge (di, dj) has length |(H0 di, H1 dj)|). */
typedef struct {
  int nx, ny;
  double H[2];
  const double *E;
  const int *ok;
  int barrier;
} cf_grid;
/* From node s0 to s1 through feasible nodes: *value the barrier's minimax (Dijkstra, 16
 * neighbours) or the integral's fast-marching value; *nodes (malloc'd, may be NULL) the Dijkstra
 * node path, start first; T (nn, may be NULL) the fast-marching arrival times (HUGE_VAL where
 * unreached).  CF_ENOPATH when s1 cannot be reached. */
cf_status cf_grid_search(const cf_grid *g, int s0, int s1, double *value, int **nodes, int *nnodes, double *T);

/* A structure's or a vertex's state (scan.c): q's cell rebuilt at q's t and material, validated as
 * energy validates it, its energies into e (E_left/E_right: tile 1/2 over the cells, or the sheet
 * left/right of the vertex); the failure's status in e->status and returned, its reason in msg. */
cf_status cf_scene_energy(cf_problem *q, cf_energy *e, char *msg, size_t len);

/* loops.c: curved Miura vertices with ruling loops (cf_miura with loops = 1; miura.c dispatches) */
cf_status cf_loops_build(cf_miura *m, char *msg, size_t len);
void cf_loops_clear(cf_miura *m);
cf_status cf_loops_check(const cf_miura *m, cf_tcheck *r, double *thm);
cf_status cf_loops_mesh(const cf_miura *m, size_t ns, size_t nv, cf_mesh *out);
cf_status cf_loops_validate(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len);
void cf_loops_areas(const cf_miura *m, double *A);
/* one build of the vertex (cf_loops_build fits a cell's speeds around it) */
cf_status cf_loops_build_one(cf_miura *m, char *msg, size_t len);

/* lcell.c: a loops vertex as the unit cell of a doubly periodic sheet (lcell = 1) */
cf_status cf_lcell_build(cf_miura *m, char *msg, size_t len);
cf_status cf_lcell_mesh(const cf_miura *m, size_t ns, size_t nv, const int copies[2], cf_mesh *out);
cf_status cf_lcell_validate(const cf_miura *m, char *msg, size_t len);

#endif
