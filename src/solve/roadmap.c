/* Least-cost paths on a sampled roadmap (the global phase of folding paths with more than two
 * parameters, path.c): nodes in R^D whose Euclidean distance is the metric, each joined to its k
 * nearest neighbours, edges evaluated lazily (an edge is checked and costed only when the search
 * reaches it, and at most once: a cache per node and neighbour).  The barrier is a minimax
 * search, then the least-integral path inside the sublevel set of its value (as on the grid,
 * grid.c); the integral a Dijkstra over the edges' integrals. */
#include "solve/solve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct cf_roadmap_plan {
  int n, k;
  int *nb;            /* n x k neighbour indices (-1: none) */
  signed char *known; /* n x k: 0 not evaluated, 1 feasible, -1 not */
  double *peak, *sum; /* n x k: the edge's largest energy and its integral */
  long edges_evaluated;
};

/* the slot of b among a's neighbours, -1 if none */
static int slot_of(const cf_roadmap_plan *pl, int a, int b)
{
  for (int j = 0; j < pl->k; j++)
    if (pl->nb[(long)a * pl->k + j] == b) return j;
  return -1;
}

cf_status cf_roadmap_plan_alloc(const cf_roadmap *g, cf_roadmap_plan **out)
{
  *out = NULL;
  if (g->n < 2 || g->D < 1 || g->k < 1) return CF_EINVAL;
  cf_roadmap_plan *pl = calloc(1, sizeof *pl);
  if (!pl) return CF_ENOMEM;
  /* symmetric k-nearest: a's list holds its k nearest, and b's list a when a is among b's (so the
   * graph is undirected); up to 2k per node */
  int n = g->n, k = g->k;
  pl->n = n;
  pl->k = 2 * k;
  size_t nk = (size_t)n * (size_t)pl->k;
  pl->nb = malloc(nk * sizeof *pl->nb);
  pl->known = calloc(nk, 1);
  pl->peak = malloc(nk * sizeof *pl->peak);
  pl->sum = malloc(nk * sizeof *pl->sum);
  double *bd = malloc((size_t)k * sizeof *bd);
  int *bi = malloc((size_t)k * sizeof *bi);
  int *cnt = calloc((size_t)n, sizeof *cnt);
  int *own = malloc((size_t)n * (size_t)k * sizeof *own);
  if (!pl->nb || !pl->known || !pl->peak || !pl->sum || !bd || !bi || !cnt || !own) {
    free(bd);
    free(bi);
    free(cnt);
    free(own);
    cf_roadmap_plan_free(pl);
    return CF_ENOMEM;
  }
  for (size_t i = 0; i < nk; i++) pl->nb[i] = -1;
  for (int a = 0; a < n; a++) {
    int m = 0;
    for (int b = 0; b < n; b++) {
      if (b == a) continue;
      double d2 = 0;
      for (int c = 0; c < g->D; c++) d2 += cf_sq(g->x[(long)a * g->D + c] - g->x[(long)b * g->D + c]);
      if (m < k) {
        bd[m] = d2, bi[m] = b, m++;
      } else {
        int w = 0;
        for (int j = 1; j < k; j++)
          if (bd[j] > bd[w]) w = j;
        if (d2 < bd[w]) bd[w] = d2, bi[w] = b;
      }
    }
    for (int j = 0; j < m; j++) own[(long)a * k + j] = bi[j];
    for (int j = m; j < k; j++) own[(long)a * k + j] = -1;
  }
  /* every node's own nearest first, then the back-links while there is room (a back-link that finds
   * no room leaves the edge one way: still a straight segment, searched from one end) */
  for (int a = 0; a < n; a++)
    for (int j = 0; j < k; j++)
      if (own[(long)a * k + j] >= 0) pl->nb[(long)a * pl->k + cnt[a]++] = own[(long)a * k + j];
  for (int a = 0; a < n; a++)
    for (int j = 0; j < k; j++) {
      int b = own[(long)a * k + j];
      if (b >= 0 && slot_of(pl, b, a) < 0 && cnt[b] < pl->k) pl->nb[(long)b * pl->k + cnt[b]++] = a;
    }
  free(bd);
  free(bi);
  free(cnt);
  free(own);
  *out = pl;
  return CF_OK;
}

void cf_roadmap_plan_free(cf_roadmap_plan *pl)
{
  if (!pl) return;
  free(pl->nb);
  free(pl->known);
  free(pl->peak);
  free(pl->sum);
  free(pl);
}

long cf_roadmap_edges_evaluated(const cf_roadmap_plan *pl)
{
  return pl->edges_evaluated;
}

/* the edge a-b through the cache (both directions share it) */
static int edge(const cf_roadmap *g, cf_roadmap_plan *pl, int a, int j, double *peak, double *sum)
{
  long ia = (long)a * pl->k + j;
  int b = pl->nb[ia];
  if (!pl->known[ia]) {
    double pk = 0, sm = 0;
    int ok = g->edge(g->data, a, b, &pk, &sm);
    pl->edges_evaluated++;
    pl->known[ia] = ok ? 1 : -1;
    pl->peak[ia] = pk, pl->sum[ia] = sm;
    int jb = slot_of(pl, b, a);
    if (jb >= 0) {
      long ib = (long)b * pl->k + jb;
      pl->known[ib] = pl->known[ia], pl->peak[ib] = pk, pl->sum[ib] = sm;
    }
  }
  *peak = pl->peak[ia];
  *sum = pl->sum[ia];
  return pl->known[ia] > 0;
}

/* Dijkstra: barrier (minimax of the edges' peaks) or the sum of the edges' integrals over edges
 * whose peak is at most emax; banned nodes (may be NULL) are not entered */
static void search(const cf_roadmap *g, cf_roadmap_plan *pl, int s0, int s1, int barrier, double emax,
                   const unsigned char *banned, double *cost, int *prev, cf_heap_item *heap, long cap)
{
  int n = pl->n;
  long hn = 0;
  for (int i = 0; i < n; i++) cost[i] = HUGE_VAL, prev[i] = -1;
  cost[s0] = barrier ? g->E0 : 0;
  cf_heap_push(heap, &hn, (cf_heap_item){cost[s0], s0});
  while (hn > 0) {
    cf_heap_item it = cf_heap_pop(heap, &hn);
    int u = it.node;
    if (it.key > cost[u]) continue;
    if (u == s1) break;
    for (int j = 0; j < pl->k; j++) {
      int v = pl->nb[(long)u * pl->k + j];
      if (v < 0 || (banned && banned[v] && v != s1)) continue;
      double pk, sm;
      if (!edge(g, pl, u, j, &pk, &sm) || pk > emax) continue;
      double nc = barrier ? fmax(cost[u], pk) : cost[u] + sm;
      if (nc < cost[v]) {
        cost[v] = nc;
        prev[v] = u;
        if (hn < cap) cf_heap_push(heap, &hn, (cf_heap_item){nc, v});
      }
    }
  }
}

cf_status cf_roadmap_search(const cf_roadmap *g, cf_roadmap_plan *pl, int s0, int s1, const unsigned char *banned,
                            double *value, int **nodes, int *nnodes)
{
  int n = pl->n;
  long cap = (long)n * pl->k + 1;
  *value = HUGE_VAL;
  *nodes = NULL;
  *nnodes = 0;
  double *cost = malloc((size_t)n * sizeof *cost);
  int *prev = malloc((size_t)n * sizeof *prev);
  cf_heap_item *heap = malloc((size_t)cap * sizeof *heap);
  cf_status st = CF_OK;
  if (!cost || !prev || !heap) {
    st = CF_ENOMEM;
    goto out;
  }
  search(g, pl, s0, s1, g->barrier, HUGE_VAL, banned, cost, prev, heap, cap);
  if (!isfinite(cost[s1])) {
    st = CF_ENOPATH;
    goto out;
  }
  *value = cost[s1];
  if (g->barrier) search(g, pl, s0, s1, 0, *value, banned, cost, prev, heap, cap);
  st = cf_prev_path(prev, s1, nodes, nnodes);
out:
  free(cost);
  free(prev);
  free(heap);
  return st;
}
