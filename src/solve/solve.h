/* src/solve: the solve layer: the one NLopt driver, the grid searches and sampled roadmaps. Internal to the library
 * (not installed); a module includes the header of its own layer, which includes those of the
 * layers below. */
#ifndef CF_SOLVE_INTERNAL_H
#define CF_SOLVE_INTERNAL_H

#include "base/base.h"
#include <stdlib.h>

/* nlopt.c: one NLopt minimisation (the callbacks have NLopt's signatures).  Success codes are
 * reported, not trusted: the caller re-checks the result. */
typedef struct {
  const char *algorithm; /* NLopt name: LD_MMA, LD_CCSAQ, LD_SLSQP, LN_COBYLA, AUGLAG (local MMA) */
  unsigned n, m_ineq, m_eq;
  const double *lb, *ub;
  double (*objective)(unsigned n, const double *x, double *grad, void *data);
  void (*ineq)(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data); /* res <= 0 */
  void (*eq)(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data);   /* res = 0 */
  void *data;
  double ctol, xtol_rel, ftol_rel; /* ctol: every constraint's tolerance */
  int maxeval;
  double maxtime;                   /* seconds; 0: no limit */
  /* the local optimiser of AUGLAG and MLSL: its name (NULL: LD_MMA), its tolerances (0: the main
   * one's, negative: NLopt's default) and evaluations (0: no limit) */
  const char *local_algorithm;
  double local_xtol_rel, local_ftol_rel;
  int local_maxeval;
  int seeded;                       /* nlopt_srand(seed) first (the stochastic algorithms) */
  unsigned long seed;
} cf_nlopt_problem;
typedef struct {
  int result, evals;
  const char *message;
  int ran; /* NLopt ran (result and evals are its); 0: refused or out of memory before it */
} cf_nlopt_report;
/* CF_EINVAL: unknown algorithm, or equality constraints for one that cannot take them. */
cf_status cf_nlopt_minimize(const cf_nlopt_problem *q, double *x, double *fmin, cf_nlopt_report *rep);
/* NLopt's result codes that the callers test (nlopt.h stays in nlopt.c) */
#define CF_NLOPT_ROUNDOFF_LIMITED (-4)
#define CF_NLOPT_FORCED_STOP (-5)
/* a name NLopt knows; one that takes equality constraints; one that needs no finite box (local
 * and augmented-Lagrangian algorithms); two names of one algorithm */
int cf_nlopt_known(const char *name);
int cf_nlopt_takes_equality(const char *name);
int cf_nlopt_unboxed(const char *name);
int cf_nlopt_same(const char *a, const char *b);
/* ---------------------------------------------------------------- the searches' shared parts */
/* a binary min-heap of (key, node), for the Dijkstra and fast-marching searches (grid.c, roadmap.c) */
typedef struct {
  double key;
  int node;
} cf_heap_item;

static inline void cf_heap_push(cf_heap_item *h, long *n, cf_heap_item it)
{
  long i = (*n)++;
  h[i] = it;
  while (i > 0) {
    long p = (i - 1) / 2;
    if (h[p].key <= h[i].key) break;
    cf_heap_item t = h[p];
    h[p] = h[i];
    h[i] = t;
    i = p;
  }
}

static inline cf_heap_item cf_heap_pop(cf_heap_item *h, long *n)
{
  cf_heap_item top = h[0];
  h[0] = h[--(*n)];
  long i = 0;
  for (;;) {
    long l = 2 * i + 1, r = l + 1, m = i;
    if (l < *n && h[l].key < h[m].key) m = l;
    if (r < *n && h[r].key < h[m].key) m = r;
    if (m == i) break;
    cf_heap_item t = h[m];
    h[m] = h[i];
    h[i] = t;
    i = m;
  }
  return top;
}

/* the node path that ends at s1 through prev[] (-1: the start), start first, malloc'd */
static inline cf_status cf_prev_path(const int *prev, int s1, int **nodes, int *nnodes)
{
  int len = 0;
  for (int v = s1; v >= 0; v = prev[v]) len++;
  int *pn = malloc((size_t)len * sizeof *pn);
  if (!pn) return CF_ENOMEM;
  int i = len - 1;
  for (int v = s1; v >= 0; v = prev[v], i--) pn[i] = v;
  *nodes = pn;
  *nnodes = len;
  return CF_OK;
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
  /* optional (NULL: every edge between feasible nodes is feasible): the straight edge u-v is
   * feasible along its length */
  int (*edge_ok)(void *data, int u, int v);
  void *edge_data;
} cf_grid;
/* From node s0 to s1 through feasible nodes: *value the barrier's minimax (Dijkstra, 16
 * neighbours) or the integral's fast-marching value; *nodes (malloc'd, may be NULL) the Dijkstra
 * node path, start first; T (nn, may be NULL) the fast-marching arrival times (HUGE_VAL where
 * unreached).  CF_ENOPATH when s1 cannot be reached. */
cf_status cf_grid_search(const cf_grid *g, int s0, int s1, double *value, int **nodes, int *nnodes, double *T);

/* ---------------------------------------------------------------- sampled roadmaps (roadmap.c) */
/* n nodes x (n x D, the metric's coordinates: Euclidean distance is the metric's), each joined to
 * its k nearest; edge(data, a, b, &peak, &integral) checks the straight edge a-b (1 feasible, 0
 * not) and gives its largest energy and its energy integral; E0 the start node's energy. */
typedef struct {
  int n, D, k;
  const double *x;
  int (*edge)(void *data, int a, int b, double *peak, double *integral);
  void *data;
  int barrier;
  double E0;
} cf_roadmap;
typedef struct cf_roadmap_plan cf_roadmap_plan;
/* the neighbour lists (symmetric k-nearest, brute force O(n^2 D)) and the edge cache */
cf_status cf_roadmap_plan_alloc(const cf_roadmap *g, cf_roadmap_plan **out);
void cf_roadmap_plan_free(cf_roadmap_plan *pl);
/* From node s0 to s1 avoiding the banned nodes (may be NULL): *value the barrier's minimax or the
 * integral's least sum; *nodes (malloc'd) the node path, start first (the barrier's: the
 * least-integral path below its value).  CF_ENOPATH when s1 cannot be reached.  Edges are
 * evaluated when first reached and cached in the plan for later searches. */
cf_status cf_roadmap_search(const cf_roadmap *g, cf_roadmap_plan *pl, int s0, int s1, const unsigned char *banned,
                            double *value, int **nodes, int *nnodes);
long cf_roadmap_edges_evaluated(const cf_roadmap_plan *pl);

#endif
