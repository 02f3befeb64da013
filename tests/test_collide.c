/* The tiles' distance and crossing tests: point-triangle distances against dense sampling,
 * the hashed mesh distance against all pairs, exact triangle crossings, and the rule the
 * path re-check relies on (crossing tiles have a vertex within a triangle's size of the
 * other tile). */
#include "check.h"
#include "curvefold.h"

#include <stdlib.h>
#include <string.h>

static double rnd(unsigned long long *s)
{
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

static size_t row(const cf_mesh *m, size_t k) { return k <= m->ns ? 0 : (k - (m->ns + 1)) % m->nv + 1; }

int main(void)
{
  unsigned long long seed = 7;
  /* point-triangle: never above the best of 200 x 200 barycentric samples, and below it by at
   * most the sampling's resolution */
  int bad = 0;
  for (int c = 0; c < 300; c++) {
    double a[3], b[3], cc[3], p[3];
    for (int i = 0; i < 3; i++) a[i] = rnd(&seed), b[i] = rnd(&seed), cc[i] = rnd(&seed), p[i] = 2 * rnd(&seed) - 0.5;
    double d = cf_point_triangle_distance(p, a, b, cc), best = 1e300, diam = 0;
    for (int i = 0; i < 3; i++) diam = fmax(diam, fabs(a[i] - b[i]) + fabs(b[i] - cc[i]) + fabs(a[i] - cc[i]));
    for (int u = 0; u <= 200; u++)
      for (int v = 0; u + v <= 200; v++) {
        double x = u / 200.0, y = v / 200.0, q[3], s2 = 0;
        for (int i = 0; i < 3; i++) q[i] = a[i] + x * (b[i] - a[i]) + y * (cc[i] - a[i]), s2 += (q[i] - p[i]) * (q[i] - p[i]);
        best = fmin(best, sqrt(s2));
      }
    if (!(d <= best + 1e-12 && d >= best - diam / 200)) bad++;
  }
  check_int(bad, 0, "point-triangle distances agree with dense sampling of the triangle");

  /* a folded mesh: the hashed distance equals the all-pairs distance */
  cf_problem p;
  cf_diag dg;
  const char *sets[] = {"crease.folded.kappa=4.12", "crease.folded.tau=0.5", "tiles.right.boundary.circle.radius=3", "t=0"};
  cf_problem_load(PROBLEMS "/annulus.yaml", sets, 4, &p, &dg);
  cf_plan *plan;
  cf_plan_alloc(&p, &plan);
  cf_mesh m;
  check_int(cf_mesh_build(plan, &p, 0, 24, 6, &m, NULL, NULL), CF_OK, "the folded mesh is built");
  double cap = 10, d;
  check_int(cf_mesh_tile_distance(&m, 0.1, cap, &d), CF_OK, "the tiles' distance is computed");
  size_t jb = 1; /* ceil(0.1 * 6) */
  double brute = cap;
  for (size_t k = m.ns + 1; k < m.np; k++) {
    int side = (int)((k - (m.ns + 1)) / ((m.ns + 1) * m.nv));
    if (row(&m, k) < jb) continue;
    for (size_t t = 0; t < m.nt; t++) {
      if (m.tri_tile[t] == side) continue;
      const int *v = &m.tri[3 * t];
      if (row(&m, (size_t)v[0]) < jb || row(&m, (size_t)v[1]) < jb || row(&m, (size_t)v[2]) < jb) continue;
      brute = fmin(brute, cf_point_triangle_distance(&m.y[3 * k], &m.y[3 * v[0]], &m.y[3 * v[1]], &m.y[3 * v[2]]));
    }
  }
  printf("tiles' distance %.6g (all pairs %.6g)\n", d, brute);
  check_true(d == brute, "the hashed distance equals the all-pairs distance, to the bit");
  check_int(cf_mesh_tiles_intersect(&m, 0.1), 0, "the folded tiles do not cross");

  /* push the right tile through the left one: the exact test sees the crossing, and a vertex
   * of one tile is then within a triangle's size of the other */
  double nrm[3] = {0, 0, 0};
  for (size_t k = m.ns + 1; k < m.ns + 1 + (m.ns + 1) * m.nv; k++)
    for (int i = 0; i < 3; i++) nrm[i] += m.n[3 * k + i];
  double L = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
  int crossed = 0;
  for (double shift = -2; shift < 2 && !crossed; shift += 0.02) {
    cf_mesh q = m;
    q.y = malloc(3 * m.np * sizeof *q.y);
    memcpy(q.y, m.y, 3 * m.np * sizeof *q.y);
    for (size_t k = m.ns + 1 + (m.ns + 1) * m.nv; k < m.np; k++)
      for (int i = 0; i < 3; i++) q.y[3 * k + i] -= shift * nrm[i] / L;
    if (cf_mesh_tiles_intersect(&q, 0.1) == 1) {
      crossed = 1;
      double diam = 0, dq;
      for (size_t t = 0; t < q.nt; t++)
        for (int e = 0; e < 3; e++) {
          const double *a = &q.y[3 * q.tri[3 * t + e]], *b = &q.y[3 * q.tri[3 * t + (e + 1) % 3]];
          diam = fmax(diam, sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2])));
        }
      cf_mesh_tile_distance(&q, 0.1, 10, &dq);
      check_true(dq <= diam, "crossing tiles have a vertex within a triangle's size of the other tile");
    }
    free(q.y);
  }
  check_true(crossed, "moving one tile through the other is detected as a crossing");

  /* single triangles */
  double A0[3] = {0, 0, 0}, A1[3] = {1, 0, 0}, A2[3] = {0, 1, 0};
  double B0[3] = {0.2, 0.2, -1}, B1[3] = {0.2, 0.2, 1}, B2[3] = {0.9, 0.9, 0.5};
  double C0[3] = {0.2, 0.2, 0.1}, C1[3] = {0.2, 0.2, 1}, C2[3] = {0.9, 0.9, 0.5};
  check_int(cf_triangles_intersect(A0, A1, A2, B0, B1, B2), 1, "a triangle through another crosses it");
  check_int(cf_triangles_intersect(A0, A1, A2, C0, C1, C2), 0, "a triangle above another does not cross it");
  cf_mesh_clear(&m);
  cf_plan_free(plan);
  cf_problem_clear(&p);
  /* a structure crossing itself (cf_mesh_self_cross, the test every structure's validation runs) */
  {
    /* two tiles meeting along a straight piece of a crease (an inflection of the buckled
     * cylinder's crease): a segment in the other triangle's plane is a touch, not a crossing; the
     * old absolute det test reported it (u, v, t came out -0.0) */
    double A[3][3] = {{1.2246467991473533e-17, 0, 0.5}, {-0.0098017140329560593, 0, 0.515625},
                      {0.043611235648506864, 0.13738620516572631, 0.515625}};
    double B[3][3] = {{0.0098017140329560836, 0, 0.484375}, {-0.054353663171501018, 0.13980586289508393, 0.5},
                      {-0.04361123564850683, 0.13738620516572628, 0.484375}};
    check_int(cf_triangles_intersect(A[0], A[1], A[2], B[0], B[1], B[2]), 0,
              "triangles touching along the line of a straight crease piece do not cross");
    cf_problem q;
    cf_diag dq;
    if (cf_problem_load(PROBLEMS "/buckled-cylinder.yaml", NULL, 0, &q, &dq) == CF_OK) {
      cf_tcell *c = q.structure;
      char msg[300];
      cf_tcell_build(c, msg, sizeof msg);
      int hit = 1, cells[2];
      double where[3];
      check_int(cf_tstructure_cross(c, q.copies, &hit, cells, where), CF_OK, "the buckled cylinder's crossing test runs");
      check_int(hit, 0, "the buckled cylinder's 24 cells do not cross each other in space");
      cf_mesh sm;
      size_t ns = 32, nv = 4, per = (ns + 1) * (1 + 2 * nv);
      if (cf_tstructure_mesh(c, q.copies, ns, nv, &sm) == CF_OK) {
        int *patch = malloc(sm.nt * sizeof *patch), pair[2] = {-1, -1};
        for (size_t t = 0; t < sm.nt; t++) patch[t] = 2 * (int)((size_t)sm.tri[3 * t] / per) + sm.tri_tile[t];
        cf_mesh_self_cross(&sm, patch, 1e-9, 1, &hit, pair, where);
        check_int(hit, 0, "its mesh does not cross itself");
        /* cell 1 moved a third of the way onto cell 0 passes through it */
        double c0[3] = {0, 0, 0}, c1[3] = {0, 0, 0};
        for (size_t v = 0; v < per; v++)
          for (int k = 0; k < 3; k++) c0[k] += sm.y[3 * v + k] / per, c1[k] += sm.y[3 * (per + v) + k] / per;
        for (size_t v = per; v < 2 * per; v++)
          for (int k = 0; k < 3; k++) sm.y[3 * v + k] -= (c1[k] - c0[k]) / 3;
        cf_mesh_self_cross(&sm, patch, 1e-9, 1, &hit, pair, where);
        if (!check_true(hit && (pair[0] / 2 == 1 || pair[1] / 2 == 1) && pair[0] / 2 != pair[1] / 2,
                        "a cell moved a third of the way onto its neighbour is found crossing another cell"))
          printf("  hit %d, cells %d and %d\n", hit, pair[0] / 2, pair[1] / 2);
        free(patch);
        cf_mesh_clear(&sm);
      }
      cf_problem_clear(&q);
    }
  }
  return check_summary();
}
