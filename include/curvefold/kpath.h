/* curvefold/kpath.h: paths of structures and vertices over their numeric keys.  Layer: app (src/app); part of curvefold.h. */
#ifndef CURVEFOLD_KPATH_H
#define CURVEFOLD_KPATH_H

#include <stddef.h>
#include "path.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- paths of structures and vertices */
/* A folding path of a group-orbit structure or a Miura vertex through the states of one to six
 * of its numeric keys (cf_param: t, material.*, structure.cell.*, vertex.*), from `from` to `to`
 * (src/kpath.c).  A state is feasible when its cell builds and passes the checks of `energy`
 * (cf_scene_energy).  One key: the states on the segment (the only path).  Two keys: every state
 * of a grid over the box [lo, hi] (nodes per axis o->grid, laid so that the start and the end are
 * nodes an even number of steps apart), the least barrier (minimax Dijkstra) or the least
 * integral of E |dq| (fast marching, Richardson against the grid of every other node: the
 * reference and its error); the integral's path descends the arrival times from the end (the
 * Dijkstra node path when that fails).  Every path is re-checked by the engine at o->recheck
 * states per grid step: the path's value is the trapezoid sum over them (barrier: their max),
 * verified when all are feasible.  The metric |dq|^2 = sum (dq_k / scale_k)^2.  Three keys or
 * more: the string method (o->grid nodes from the straight line between the ends, which must be
 * valid; lo, hi may be NULL or infinite: no box): the integral by L-BFGS on the nodes with the
 * gradient of the trapezoid sum by central differences of the exact energies, re-spaced at equal
 * length between rounds; the barrier by the minimum-energy-path string (the nodes move against
 * the energy's gradient across the path, re-spaced every step).  The result is a cf_path of kind
 * CF_PATH_KEYS (path.h): cf_path_state_problem, cf_write_path_files and cf_path_clear take it. */
/* CF_EINVAL with d->msg for a request that cannot be made (no structure or vertex, keys that are
 * not numbers of it, a start or end outside the box); CF_ENOPATH with d->msg (the state that
 * fails and why) when the start or the end is infeasible or no feasible path joins them. */
cf_status cf_kpath_run(const cf_problem *p, int D, const char *const keys[], const double lo[], const double hi[],
                       const double from[], const double to[], const cf_kpath_opts *o, cf_path *r, cf_diag *d);

#ifdef __cplusplus
}
#endif
#endif
