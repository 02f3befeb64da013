/* energy_demo.c: load a problem file, evaluate the energy at a few folding times, sweep one key
 * of the file through the same plan, and write the folded tiles (docs/API.md explains each step).
 * usage: energy_demo [PROBLEM.yaml [OUT.vtp]] */
#include <stdio.h>
#include "curvefold.h"

int main(int argc, char **argv) {
  const char *file = argc > 1 ? argv[1] : "problems/annulus.yaml";
  const char *sets[] = {"crease.folded.tau=0.3*t"}; /* like --set on the command line */
  cf_problem p;
  cf_diag d;
  cf_status st = cf_problem_load(file, sets, 1, &p, &d);
  if (st != CF_OK) { /* p is left cleared: nothing to free */
    fprintf(stderr, "%s:%d:%d: %s\n", d.file, d.line, d.col, d.msg);
    return 2;
  }
  cf_plan *plan = NULL;
  st = cf_plan_alloc(&p, &plan); /* p must outlive the plan */
  if (st != CF_OK) {
    fprintf(stderr, "plan: %s\n", cf_strerror(st));
    cf_problem_clear(&p);
    return 1;
  }
  /* the file's motion kappa = 1 + t, tau = 0.3 t from the flat sheet (t = 0) to t = 1 */
  for (int i = 0; i <= 4; i++) {
    double t = 0.25 * i;
    cf_energy e;
    st = cf_plan_energy(plan, t, &e); /* never NaN: a failure is a status */
    if (st == CF_OK)
      printf("t = %.2f  left %.12f  right %.12f  total %.12f  (%s)\n", t, e.tile[CF_LEFT].energy,
             e.tile[CF_RIGHT].energy, e.total, e.method);
    else
      printf("t = %.2f  %s (%s tile, s = %.4g)%s\n", t, cf_strerror(st), cf_side_name(e.fail_side), e.fail_s,
             cf_status_is_domain(st) ? "" : " [numerical failure]");
  }
  /* a numeric key of the file, resolved once and set many times (what scan does) */
  cf_param radius;
  if (cf_param_resolve(&p, "tiles.left.boundary.circle.radius", &radius, &d) == CF_OK) {
    for (int i = 0; i < 3; i++) {
      double r = 0.3 + 0.2 * i;
      cf_energy e;
      if (cf_param_set(&p, &radius, r) != CF_OK || cf_plan_update(plan) != CF_OK) break;
      st = cf_plan_energy(plan, 1.0, &e);
      printf("inner radius %.1f at t = 1: total %.12f  %s\n", r, e.total, cf_strerror(st));
    }
  }
  /* the folded tiles at t = 1 (inner radius 0.7, the last value set) as a mesh of 64 x 16
   * divisions, as `curvefold shape` makes it, written for ParaView */
  cf_mesh m;
  cf_side fail_side;
  double fail_s;
  st = cf_mesh_build(plan, &p, 1.0, 64, 16, &m, &fail_side, &fail_s);
  const char *out = argc > 2 ? argv[2] : "folded.vtp";
  if (st == CF_OK) st = cf_write_vtp(&m, 1, out); /* 1: folded, 0: flat */
  printf("mesh: %zu vertices, %zu triangles -> %s: %s\n", m.np, m.nt, out, cf_strerror(st));
  cf_mesh_clear(&m);
  cf_plan_free(plan);
  cf_problem_clear(&p);
  return 0;
}
