/* curvefold/frame.h: the folded frame of the crease.  Layer: core (src/core); part of curvefold.h. */
#ifndef CURVEFOLD_FRAME_H
#define CURVEFOLD_FRAME_H

#include <stddef.h>
#include "crease.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- folded frame */
/* The Frenet frame (T, p, b) and position y0 of the folded crease (T§1).  Three methods
 * behind one interface: the closed-form helix (constant kappa, tau), SUNDIALS CVODES
 * (Adams, fixed-point iteration) and a fixed-step 4th-order Magnus (Lie-group) stepper. */
typedef enum { CF_FRAME_AUTO, CF_FRAME_HELIX, CF_FRAME_CVODES, CF_FRAME_MAGNUS } cf_frame_method;
typedef struct {
  cf_frame_method method; /* AUTO: helix for constant kappa and tau, else CVODES */
  double rtol, atol;      /* CVODES tolerances (default 1e-12, 1e-14) */
  long max_steps;         /* CVODES step limit between outputs (default 100000) */
  double magnus_h;        /* Magnus step (default 1e-3) */
} cf_frame_opts;
void cf_frame_opts_default(cf_frame_opts *o);

typedef struct {
  double y[3], T[3], p[3], b[3];
} cf_frame_point;

typedef struct cf_frame cf_frame;
cf_status cf_frame_alloc(const cf_crease *c, const cf_frame_opts *o, cf_frame **out);
/* The frame at n nondecreasing s values in [s1, s2] at time t. */
cf_status cf_frame_solve(cf_frame *f, double t, size_t n, const double *s, cf_frame_point *out);
/* The method actually used (AUTO resolved), and the number of steps of the last solve. */
cf_frame_method cf_frame_get_method(const cf_frame *f);
long cf_frame_get_steps(const cf_frame *f);
void cf_frame_free(cf_frame *f);
const char *cf_frame_method_name(cf_frame_method m);

#ifdef __cplusplus
}
#endif
#endif
