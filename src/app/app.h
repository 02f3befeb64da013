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



#endif
