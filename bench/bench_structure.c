/* Group-orbit structures and Miura vertices: the time to build one state (the cell or the vertex
 * on its 4096-step grid, its energies and error estimate), the check, and the mesh.  One line per
 * problem file:  file  kind  build_ms  check_ms  mesh_ms  validate_ms  energy  abserr (validate: all of
 * energy's checks, the flat overlaps and the crossings in space)
 * Each timing is the median of `reps` runs.  Then paths over two keys of the Miura vertex (grid
 * 21 and 41, one and two threads): seconds, states computed, states per second.  Run: make bench DIR=problems (never a timed test).
 * validate_ms measured (docs/SPEED.md, issue #21, third pass; 2-core x86_64 VM, Debian 12, gcc 12, the
 * default RelWithDebInfo build, the host busy; median of three runs): translation 0.99,
 * buckled-cylinder 1.83, helical 1.17, conformal 0.80, buckled-cone 2.33, rotation 0.90, rotation-cone
 * 0.87, rotation-rings 2.09, miura-vertex 1.10, miura-loops 0.60, miura-sheet 0.57, miura-cell 1.66,
 * miura-tube 1.72 ms. */
#define _POSIX_C_SOURCE 200809L
#include "curvefold.h"

#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

#define REPS 21

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const char *dir = argc > 1 ? argv[1] : "problems";
  const char *files[] = {"translation.yaml", "buckled-cylinder.yaml", "helical.yaml", "conformal.yaml", "buckled-cone.yaml", "rotation.yaml", "rotation-cone.yaml", "rotation-rings.yaml",
                         "miura-vertex.yaml", "miura-loops.yaml", "miura-sheet.yaml", "miura-cell.yaml", "miura-tube.yaml"};
  printf("# file kind build_ms check_ms mesh_ms validate_ms energy abserr (median of %d)\n", REPS);
  for (size_t f = 0; f < sizeof files / sizeof *files; f++) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, files[f]);
    cf_problem p;
    cf_diag d;
    if (cf_problem_load(path, NULL, 0, &p, &d) != CF_OK) {
      fprintf(stderr, "bench_structure: %s: %s\n", path, d.msg);
      return 1;
    }
    double tb[REPS], tc[REPS], tm[REPS], tv[REPS], E = 0, err = 0;
    const char *kind = p.vertex ? "vertex" : "structure";
    for (int r = 0; r < REPS; r++) {
      double t0 = now();
      cf_status st = p.vertex ? cf_miura_build(p.vertex, NULL, 0) : cf_tcell_build(p.structure, NULL, 0);
      double t1 = now();
      if (st != CF_OK) {
        fprintf(stderr, "bench_structure: %s does not build\n", path);
        return 1;
      }
      cf_tcheck c;
      cf_mesh m;
      if (p.vertex) {
        cf_miura_check(p.vertex, &c);
        double t2 = now();
        cf_miura_mesh(p.vertex, 64, 8, p.vertex->copies, &m);
        tm[r] = now() - t2;
        tc[r] = t2 - t1;
        E = c.energy, err = p.vertex->energy_err;
      } else {
        cf_tstructure_check(p.structure, p.copies[0], &c);
        double t2 = now();
        cf_tstructure_mesh(p.structure, p.copies, 64, 8, &m);
        tm[r] = now() - t2;
        tc[r] = t2 - t1;
        E = cf_tstructure_energy(p.structure, p.copies, NULL), err = cf_tstructure_energy_err(p.structure, p.copies);
      }
      cf_mesh_clear(&m);
      tb[r] = t1 - t0;
      /* energy's whole validation: the checks, the flat overlaps, the crossings in space */
      double t3 = now();
      if (p.vertex) cf_miura_validate(p.vertex, &c, NULL, NULL, 0);
      else cf_tstructure_validate(p.structure, p.copies, &c, NULL, 0);
      tv[r] = now() - t3;
    }
    qsort(tv, REPS, sizeof *tv, cmp);
    qsort(tb, REPS, sizeof *tb, cmp);
    qsort(tc, REPS, sizeof *tc, cmp);
    qsort(tm, REPS, sizeof *tm, cmp);
    printf("%-22s %-9s %8.3f %8.3f %8.3f %8.3f  %.12g  %.2g\n", files[f], kind, 1e3 * tb[REPS / 2], 1e3 * tc[REPS / 2],
           1e3 * tm[REPS / 2], 1e3 * tv[REPS / 2], E, err);
    cf_problem_clear(&p);
  }
  /* paths over keys (src/kpath.c): every grid node is a full state (build, checks, energy), so the
   * time is states x the state's cost / threads; one line per grid and thread count */
  printf("# path file grid threads seconds states states_per_s value\n");
  {
    char path[1024];
    snprintf(path, sizeof path, "%s/miura-vertex.yaml", dir);
    cf_problem p;
    cf_diag d;
    if (cf_problem_load(path, NULL, 0, &p, &d) != CF_OK) {
      fprintf(stderr, "bench_structure: %s: %s\n", path, d.msg);
      return 1;
    }
    const char *keys[2] = {"vertex.creases.1.direction", "vertex.sheet.width"};
    double from[2] = {-0.45, 1.5}, to[2] = {0.45, 1.5}, lo[2] = {-0.5, 1.2}, hi[2] = {0.5, 1.6};
    int grids[2] = {21, 41};
    for (int g = 0; g < 2; g++)
      for (int th = 1; th <= 2; th++) {
        cf_kpath_opts o;
        cf_kpath_opts_default(&o);
        o.objective = CF_PATH_INTEGRAL;
        o.grid = grids[g];
        o.threads = th;
        cf_path r;
        double t0 = now();
        cf_status st = cf_kpath_run(&p, 2, keys, lo, hi, from, to, &o, &r, &d);
        double t = now() - t0;
        if (st == CF_OK)
          printf("path  miura-vertex.yaml %4d %d %8.3f %6ld %8.0f  %.12g\n", grids[g], th, t, r.energy_evals, r.energy_evals / t, r.value);
        else
          fprintf(stderr, "bench_structure: path: %s\n", d.msg);
        cf_path_clear(&r);
      }
    /* three keys: the string method (9 and 17 nodes, two threads); value against the catenary */
    const char *k3[3] = {"vertex.creases.0.direction", "vertex.creases.1.direction", "vertex.sheet.width"};
    double f3[3] = {-0.6, -0.45, 1.5}, t3[3] = {-0.7, 0.45, 1.5};
    int nodes[2] = {9, 17};
    printf("# string file nodes threads seconds states states_per_s value\n");
    for (int g = 0; g < 2; g++) {
      cf_kpath_opts o;
      cf_kpath_opts_default(&o);
      o.objective = CF_PATH_INTEGRAL;
      o.grid = nodes[g];
      o.threads = 2;
      cf_path r;
      double t0 = now();
      cf_status st = cf_kpath_run(&p, 3, k3, NULL, NULL, f3, t3, &o, &r, &d);
      double t = now() - t0;
      if (st == CF_OK)
        printf("string miura-vertex.yaml %4d %d %8.3f %6ld %8.0f  %.12g\n", nodes[g], 2, t, r.energy_evals, r.energy_evals / t, r.value);
      else
        fprintf(stderr, "bench_structure: string: %s\n", d.msg);
      cf_path_clear(&r);
    }
    cf_problem_clear(&p);
  }
  return 0;
}
