/* Least-energy paths on a grid of states (the references of folding paths, path.c, and the paths
 * of structures and vertices over their numeric keys, kpath.c): a minimax Dijkstra for the
 * barrier, a Dijkstra with trapezoid edge costs for the integral's node path, and fast marching
 * (first-order upwind, |grad T| = E) for the integral's value and its arrival times, which
 * converge to the continuous optimum as the grid is refined where a graph search keeps the
 * anisotropy of its stencil. */
#include "solve/solve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* fast marching from s0 until s1 is accepted: T (nn) the arrival times, HUGE_VAL unreached */
static void march(const cf_grid *g, int s0, int s1, double *T, cf_heap_item *heap, long cap)
{
  int nx = g->nx, ny = g->ny;
  long nn = (long)nx * ny, hn = 0;
  char *done = calloc((size_t)nn, 1);
  for (long k = 0; k < nn; k++) T[k] = HUGE_VAL;
  if (!done) return;
  const double hx = g->H[0], hy = g->H[1];
  T[s0] = 0;
  cf_heap_push(heap, &hn, (cf_heap_item){0, s0});
  while (hn > 0) {
    cf_heap_item it = cf_heap_pop(heap, &hn);
    int u = it.node;
    if (done[u] || it.key > T[u]) continue;
    done[u] = 1;
    if (u == s1) break;
    int ux = u % nx, uy = u / nx;
    static const int nb4[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int k = 0; k < 4; k++) {
      int vx = ux + nb4[k][0], vy = uy + nb4[k][1];
      if (vx < 0 || vy < 0 || vx >= nx || vy >= ny) continue;
      int v = vx + nx * vy;
      if (!g->ok[v] || done[v]) continue;
      double ta = HUGE_VAL, tb = HUGE_VAL;
      /* upwind neighbours joined to v by a feasible edge */
#define JOINED(w) (done[w] && (!g->edge_ok || g->edge_ok(g->edge_data, w, v)))
      if (vx > 0 && JOINED(v - 1)) ta = fmin(ta, T[v - 1]);
      if (vx < nx - 1 && JOINED(v + 1)) ta = fmin(ta, T[v + 1]);
      if (vy > 0 && JOINED(v - nx)) tb = fmin(tb, T[v - nx]);
      if (vy < ny - 1 && JOINED(v + nx)) tb = fmin(tb, T[v + nx]);
#undef JOINED
      double f = g->E[v], tv;
      if (ny == 1) {
        tv = ta + f * hx; /* one dimension: the trapezoid would be second order, this is the march */
      } else if (isfinite(ta) && isfinite(tb)) {
        /* ((T - ta)/hx)^2 + ((T - tb)/hy)^2 = f^2 */
        double A = 1 / (hx * hx) + 1 / (hy * hy);
        double B = -2 * (ta / (hx * hx) + tb / (hy * hy));
        double C = ta * ta / (hx * hx) + tb * tb / (hy * hy) - f * f;
        double disc = B * B - 4 * A * C;
        tv = disc >= 0 ? (-B + sqrt(disc)) / (2 * A) : HUGE_VAL;
        if (!(tv >= fmax(ta, tb))) tv = fmin(ta + f * hx, tb + f * hy);
      } else {
        tv = fmin(isfinite(ta) ? ta + f * hx : HUGE_VAL, isfinite(tb) ? tb + f * hy : HUGE_VAL);
      }
      if (tv < T[v]) {
        T[v] = tv;
        if (hn < cap) cf_heap_push(heap, &hn, (cf_heap_item){tv, v});
      }
    }
  }
  free(done);
}

/* Dijkstra from s0 until s1 is settled over the nodes that are ok and (emax finite) have E <= emax:
 * minimax (barrier) or trapezoid edge costs (the integral) */
static void dijkstra(const cf_grid *g, int s0, int s1, int barrier, double emax, double *cost, int *prev,
                     cf_heap_item *heap, long cap)
{
  int nx = g->nx, ny = g->ny;
  long nn = (long)nx * ny, hn = 0;
  for (long k = 0; k < nn; k++) cost[k] = HUGE_VAL, prev[k] = -1;
  /* 16-neighbour stencil: the integral's metric length is then within 3% of Euclidean in every
   * direction (8 neighbours: 8%) */
  static const int nb[16][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1},
                                {2, 1}, {2, -1}, {-2, 1}, {-2, -1}, {1, 2}, {1, -2}, {-1, 2}, {-1, -2}};
#define USABLE(v) (g->ok[v] && !(g->E[v] > emax))
  cost[s0] = barrier ? g->E[s0] : 0;
  cf_heap_push(heap, &hn, (cf_heap_item){cost[s0], s0});
  while (hn > 0) {
    cf_heap_item it = cf_heap_pop(heap, &hn);
    int u = it.node;
    if (it.key > cost[u]) continue;
    if (u == s1) break;
    int ux = u % nx, uy = u / nx;
    for (int k = 0; k < 16; k++) {
      int vx = ux + nb[k][0], vy = uy + nb[k][1];
      if (vx < 0 || vy < 0 || vx >= nx || vy >= ny) continue;
      int v = vx + nx * vy;
      if (!USABLE(v)) continue;
      /* knight moves pass between two nodes: both must be feasible */
      if (k >= 8) {
        int mx = ux + nb[k][0] / 2, my = uy + nb[k][1] / 2;
        int m1 = (abs(nb[k][0]) == 2 ? ux + nb[k][0] / 2 : ux) + nx * (abs(nb[k][1]) == 2 ? uy + nb[k][1] / 2 : uy);
        int m2 = (abs(nb[k][0]) == 2 ? mx : vx) + nx * (abs(nb[k][1]) == 2 ? my : vy);
        if (!USABLE(m1) || !USABLE(m2)) continue;
      }
      if (g->edge_ok && !g->edge_ok(g->edge_data, u, v)) continue;
      double len = hypot(nb[k][0] * g->H[0], nb[k][1] * g->H[1]);
      double nc = barrier ? fmax(cost[u], g->E[v]) : cost[u] + 0.5 * (g->E[u] + g->E[v]) * len;
      if (nc < cost[v]) {
        cost[v] = nc;
        prev[v] = u;
        if (hn < cap) cf_heap_push(heap, &hn, (cf_heap_item){nc, v});
      }
    }
  }
#undef USABLE
}

cf_status cf_grid_search(const cf_grid *g, int s0, int s1, double *value, int **nodes, int *nnodes, double *T)
{
  int nx = g->nx, ny = g->ny;
  long nn = (long)nx * ny, cap = nn * 16;
  *value = HUGE_VAL;
  if (nodes) *nodes = NULL;
  if (nnodes) *nnodes = 0;
  if (nx < 1 || ny < 1 || s0 < 0 || s1 < 0 || s0 >= nn || s1 >= nn) return CF_EINVAL;
  if (!g->ok[s0] || !g->ok[s1]) return CF_ENOPATH;
  double *cost = malloc((size_t)nn * sizeof *cost);
  int *prev = malloc((size_t)nn * sizeof *prev);
  cf_heap_item *heap = malloc((size_t)cap * sizeof *heap);
  cf_status st = CF_OK;
  if (!cost || !prev || !heap) {
    st = CF_ENOMEM;
    goto out;
  }
  int barrier = g->barrier;
  dijkstra(g, s0, s1, barrier, HUGE_VAL, cost, prev, heap, cap);
  if (!isfinite(cost[s1])) {
    st = CF_ENOPATH;
    goto out;
  }
  *value = cost[s1];
  /* the barrier's value fixes the peak, not the path: of the many paths below it, the node path is
   * the one of least integral inside the sublevel set {E <= value} (a short path, the same for
   * every grid that resolves the set: the optimiser's start, which a wandering minimax path is not) */
  if (barrier && nodes) dijkstra(g, s0, s1, 0, *value, cost, prev, heap, cap);
  if (nodes && (st = cf_prev_path(prev, s1, nodes, nnodes)) != CF_OK) goto out;
  if (!barrier || T) {
    double *Tm = T ? T : cost;
    march(g, s0, s1, Tm, heap, cap);
    if (!barrier) *value = Tm[s1];
    if (!isfinite(Tm[s1])) st = CF_ENOPATH;
  }
out:
  free(cost);
  free(prev);
  free(heap);
  return st;
}
