/* curvefold/status.h: status codes and their messages.  Layer: base (src/base); part of curvefold.h. */
#ifndef CURVEFOLD_STATUS_H
#define CURVEFOLD_STATUS_H

#include <stddef.h>

#define CF_VERSION "0.1.0"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- status codes */
/* One list for every outcome.  Positive codes are domain outcomes (the requested state is
 * not an isometric fold); negative codes are usage or numerical failures. */
#define CF_STATUS_LIST(X)                                                                   \
  X(CF_OK, 0, "success")                                                                    \
  X(CF_EKAPPA, 1, "|kappa0| >= |kappa|: the crease cannot be folded isometrically")         \
  X(CF_EFLAT, 2, "flat state: |kappa0| = |kappa|, the rulings are undefined")               \
  X(CF_ECROSS, 3, "rulings cross inside the tile (1 + q <= 0)")                             \
  X(CF_EMISS, 4, "a ruling does not reach the tile boundary")                               \
  X(CF_ETANGENT, 5, "tangent surface at the crease (x0'.e_perp = 0): infinite energy")     \
  X(CF_EINFLECT, 6, "kappa = 0 on the folded crease: inflection without a defined ruling")  \
  X(CF_ENOPATH, 7, "no feasible path between the start and the end")                        \
  X(CF_ESELF, 8, "the folded crease comes closer to itself than the allowed gap")            \
  X(CF_ETILES, 9, "the folded tiles cross or come closer than the allowed gap")              \
  X(CF_EDESIGN, 10, "no thickness within the bounds and the budget reaches the design goal")  \
  X(CF_EANGLE, 11, "the fold angle exceeds its bound")                                       \
  X(CF_ECLOSE, 12, "the cells do not close: creases mismatch, a tile is not isometric or the group does not close") \
  X(CF_ESTRAIGHT, 13, "a straight crease segment (kappa = kappa0 = 0) cannot be closed: the planes of its tiles from its two sides differ, or no curved part fixes them") \
  X(CF_EINVAL, -1, "invalid argument")                                                      \
  X(CF_ENOMEM, -2, "out of memory")                                                         \
  X(CF_EEXPR, -3, "invalid expression")                                                     \
  X(CF_ESOLVER, -4, "ODE solver failure")                                                   \
  X(CF_EQUAD, -5, "quadrature did not reach its tolerance")                                 \
  X(CF_ENONFINITE, -6, "non-finite value in the computation")                               \
  X(CF_EIO, -7, "input/output error")                                                       \
  X(CF_ESTEP, -8, "an actuation step did not reach its progress under the constraints")

typedef enum {
#define CF_X(name, code, msg) name = code,
  CF_STATUS_LIST(CF_X)
#undef CF_X
} cf_status;

/* The message of a status code ("unknown status" for codes not in the list). */
const char *cf_strerror(cf_status status);
/* Nonzero for codes that mean "this state is not an isometric fold" (exit code 3 in the CLI). */
int cf_status_is_domain(cf_status status);

/* The short name of a status in CSV files: ok, kappa, flat, cross, miss, tangent, inflect, ..., straight */
const char *cf_status_name(cf_status st);

#ifdef __cplusplus
}
#endif
#endif
