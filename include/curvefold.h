/* curvefold: curved-tile origami. Public API of libcurvefold.
 *
 * The module stack (nothing calls upward):
 *   field (numbers, expressions, tables)  -> crease kinematics (kappa, tau, kappa0, gamma)
 *   -> reference crease (x0, theta0) and folded frame (helix, CVODES, Magnus)
 *   -> tiles (rulings, boundaries, ruling lengths) -> energy (quadrature) -> plan
 *   -> problem files (YAML) and outputs (VTK, OBJ, FOLD) -> the curvefold CLI.
 *
 * Conventions and formulas: shared/THEORY.md (cited below as T§n).
 * Every function that can fail returns a cf_status; results come through out-pointers.
 * The library never prints, aborts or exits.  A plan is not thread-safe: use one per thread.
 */
#ifndef CURVEFOLD_H
#define CURVEFOLD_H

#include <stddef.h>

#include "curvefold/status.h"
#include "curvefold/atomic.h"
#include "curvefold/field.h"
#include "curvefold/crease.h"
#include "curvefold/frame.h"
#include "curvefold/tile.h"
#include "curvefold/problem.h"
#include "curvefold/energy.h"
#include "curvefold/mesh.h"
#include "curvefold/group.h"
#include "curvefold/structure.h"
#include "curvefold/vertex.h"
#include "curvefold/problem_file.h"
#include "curvefold/scan.h"
#include "curvefold/path.h"
#include "curvefold/kpath.h"
#include "curvefold/design.h"
#include "curvefold/output.h"


#endif
