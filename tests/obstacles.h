/* The obstacle suite of folding paths (issue #17): cases whose straight path is blocked or whose
 * optimal path presses against a constraint, each with a reference computed independently of the
 * optimiser (a graph search on a fine grid of the two parameters, every edge checked along its
 * length, at two resolutions: the difference is the reference's error estimate).  Shared by
 * tests/test_obstacles.c (the fast cases, make check) and bench/bench_obstacles.c (all, timed).
 *
 * The crease of every case is a quarter annulus (kappa0 = 1, length pi/2) folded from
 * (kappa, tau) = (K, T) at t = 0 to (K, -T) at t = 1 unless said otherwise: at tau = 0 the folded
 * crease is a circle of radius 1/kappa, shorter than the crease for kappa > 4, so it passes through
 * itself; with the gap (1 % of the length by default) the infeasible set is a slit along tau = 0
 * from kappa ~ 3.96 outwards, and every path must go around its tip. */
#ifndef CF_TEST_OBSTACLES_H
#define CF_TEST_OBSTACLES_H

#include "curvefold.h"
#include "base/base.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct {
  const char *name, *what;
  double K, T;           /* the end states (K, T) -> (K, -T) */
  double r_in, r_out;    /* the tiles' boundary circles */
  const char *branch;
  double self_gap;       /* < 0: the default (1 % of the length) */
  double tile_gap;       /* < 0: not an optimiser constraint */
  double max_fold_deg;   /* 0: none */
  int modes_kappa, modes_tau;
  double box[4];         /* the reference grid's box (kappa, tau) and the optimiser's bounds */
  int fast;              /* in make check */
  int ref_max;           /* the reference grid's most nodes per axis (0: no limit): the tiles' case
                          * builds a mesh per node */
} obstacle_case;

static const obstacle_case obstacle_cases[] = {
    {"slit-4.5", "the crease's self-contact slit, kappa 4.5, tiles 0.5..1.5, branch A",
     4.5, 0.6, 0.5, 1.5, "A", -1, -1, 0, 1, 1, {3.4, 5.0, -0.75, 0.75}, 1, 0},
    {"slit-6-B", "the slit at kappa 6, tiles 0.8..1.2, branch B", 6.0, 0.6, 0.8, 1.2, "B", -1, -1, 0, 1, 1,
     {3.4, 6.5, -0.75, 0.75}, 1, 0},
    {"slit-thin", "a thin slit (gap 0.2 % of the length), kappa 5, tiles 0.2..1.1", 5.0, 0.5, 0.2, 1.1, "A", 0.00314,
     -1, 0, 1, 1, {3.4, 5.5, -0.6, 0.6}, 0, 0},
    {"tiles", "the slit with the tiles' gap 0.02 a constraint, tiles 0.7..1.3 (the tiles meet beyond kappa ~ 5)",
     4.6, 0.6, 0.7, 1.3, "A", -1, 0.02, 0, 1, 1, {3.4, 5.0, -0.75, 0.75}, 0, 201},
    {"wall", "the slit inside a wall of the fold angle (at most 155 degrees: kappa <= 4.62)", 4.5, 0.6, 0.5, 1.5,
     "A", -1, -1, 155, 1, 1, {3.4, 4.7, -0.75, 0.75}, 1, 0},
    {"rulings", "no slit (kappa 2.5): the integral's path bends towards low kappa into the region where rulings cross",
     2.5, 1.2, 0.5, 1.5, "A", -1, -1, 0, 1, 1, {1.0, 3.0, -1.4, 1.4}, 1, 0},
    {"slit-3p", "the slit with three parameters (kappa's first two Legendre coefficients and tau's mean)", 4.5, 0.6,
     0.5, 1.5, "A", -1, -1, 0, 2, 1, {3.4, 5.0, -0.75, 0.75}, 0, 0},
};
#define N_OBSTACLE_CASES (sizeof obstacle_cases / sizeof obstacle_cases[0])

static int obstacle_problem(const obstacle_case *c, cf_problem *p)
{
  char text[1024];
  snprintf(text, sizeof text,
           "crease: {s: [0, 1.5707963267948966], reference: {kappa0: 1, start: [1, 0], heading_deg: 90},\n"
           "         folded: {kappa: %.17g, tau: \"%.17g - %.17g*t\"}}\n"
           "tiles: {left: {boundary: {circle: {center: [0, 0], radius: %.17g}}},\n"
           "        right: {boundary: {circle: {center: [0, 0], radius: %.17g}}}}\n"
           "branch: %s\nt: 1\n",
           c->K, c->T, 2 * c->T, c->r_in, c->r_out, c->branch);
  cf_diag d;
  if (cf_problem_parse(text, strlen(text), c->name, NULL, 0, p, &d) != CF_OK) {
    printf("%s: %s\n", c->name, d.msg);
    return -1;
  }
  return 0;
}

static void obstacle_opts(const obstacle_case *c, cf_path_objective obj, cf_path_opts *o)
{
  cf_path_opts_default(o);
  o->objective = obj;
  o->start_t_given = 1;
  o->t_start = 0;
  o->modes_kappa = c->modes_kappa;
  o->modes_tau = c->modes_tau;
  o->self_gap = c->self_gap;
  o->tile_gap = c->tile_gap;
  if (c->max_fold_deg > 0) o->max_fold_angle = c->max_fold_deg * 3.14159265358979323846 / 180;
  o->kappa_lo = c->box[0], o->kappa_hi = c->box[1], o->tau_lo = c->box[2], o->tau_hi = c->box[3];
}

/* The reference of a case (two parameters; a three-parameter case: its two-parameter restriction,
 * an upper bound of its optimum) on an n x n grid of its box: the value, its error estimate (the
 * difference to the grid of half the resolution). */
static int obstacle_reference(const obstacle_case *c, cf_path_objective obj, int n, double *ref, double *err)
{
  cf_problem p;
  if (obstacle_problem(c, &p)) return -1;
  cf_path_opts o;
  obstacle_opts(c, obj, &o);
  o.modes_kappa = o.modes_tau = 1;
  o.reference_n = c->ref_max > 0 && n > c->ref_max ? c->ref_max : n;
  cf_path g;
  cf_diag d;
  cf_status st = cf_path_graph(&p, &o, &g, &d);
  if (st != CF_OK) printf("%s: reference: %s\n", c->name, d.msg);
  *ref = g.reference;
  *err = g.reference_err;
  cf_path_clear(&g);
  cf_problem_clear(&p);
  return st == CF_OK ? 0 : -1;
}

/* The structure case: the curved Miura vertex (problems/miura-vertex.yaml) from crease 1's
 * direction -0.45 to 0.45 with the sheet's half-width 1.2 at both ends, over the box direction
 * [-0.5, 0.5] x width [1.0, 1.3]: at small widths and some directions the sheet's edge cuts a
 * crease (no valid vertex), and the path must keep clear of that region.  Its reference is the
 * path module's own grid search (minimax Dijkstra; fast marching, extrapolated), independent of the
 * NLopt polish of the integral's path. */
static int obstacle_structure(const char *problems_dir, cf_path_objective obj, cf_path *r, double *secs)
{
  char path[4096];
  snprintf(path, sizeof path, "%s/miura-vertex.yaml", problems_dir);
  cf_problem p;
  cf_diag d;
  if (cf_problem_load(path, NULL, 0, &p, &d) != CF_OK) {
    printf("%s\n", d.msg);
    return -1;
  }
  const char *keys[2] = {"vertex.creases.1.direction", "vertex.sheet.width"};
  double lo[2] = {-0.5, 1.0}, hi[2] = {0.5, 1.3}, from[2] = {-0.45, 1.2}, to[2] = {0.45, 1.2};
  cf_kpath_opts o;
  cf_kpath_opts_default(&o);
  o.objective = obj;
  double t0 = cf_now_s();
  cf_status st = cf_kpath_run(&p, 2, keys, lo, hi, from, to, &o, r, &d);
  *secs = cf_now_s() - t0;
  if (st != CF_OK) printf("miura-vertex: %s\n", d.msg);
  cf_problem_clear(&p);
  return st == CF_OK ? 0 : -1;
}

#endif
