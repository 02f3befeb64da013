/* src/app: the application layer: scans, crease paths, structure and vertex paths, design.
 * Internal to the library (not installed); a module includes the header of its own layer, which
 * includes those of the layers below. */
#ifndef CF_APP_INTERNAL_H
#define CF_APP_INTERNAL_H

#include "scene/scene.h"
#include "solve/solve.h"
#include "curvefold/scan.h"
#include "curvefold/path.h"
#include "curvefold/kpath.h"
#include "curvefold/design.h"

/* A thickness design of K pieces of one thickness each (a structure's two cell tiles, a vertex's
 * n sectors) as a model of the design module (design.c), the optimiser of every design: the
 * pieces' energies at t with thickness h by the engine, per selection (E[sel][k]: piece k's part
 * of the energy left (0), right (1) of the sheet and of the total (2)), the pieces' areas (the
 * volume sum_k h_k area_k), the file's thickness h0 (which the undesigned keep) and the default
 * bounds' scale.  cf_design_pieces fills r as cf_design_run does (states, targets, goal, volumes,
 * model and gradient errors, NLopt's report; no coefficients) and the pieces' thickness into h;
 * CF_EINVAL with d->msg for a request it refuses, CF_EDESIGN when a state does not build. */
typedef cf_status (*cf_piece_engine)(void *ctx, double t, const double *h, double E[3][CF_MIURA_MAX]);
typedef struct {
  int K, designed[CF_MIURA_MAX];
  double h0[CF_MIURA_MAX], area[CF_MIURA_MAX];
  double thickness;       /* bounds 0.2 and 5 times this unless given */
  double t;               /* the path's end unless given */
  const char *what;       /* "the vertex", "the structure's cell": the messages' subject */
  cf_piece_engine engine;
  void *ctx;
} cf_pieces;
cf_status cf_design_pieces(const cf_pieces *m, const cf_design_opts *o, cf_design *r, double *h, cf_diag *d);



#endif
