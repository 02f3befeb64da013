/* curvefold: curved-tile origami.  The public API of libcurvefold: this header includes one header
 * per module (include/curvefold/NAME.h); include this one, or only the modules you use.
 *
 * The layers, bottom to top (the folders of src/; each calls only the layers below it, and the
 * calls between modules form no cycle: tests/check_layers.py derives them from the built objects
 * and make check fails on an upward call or include):
 *   base   status codes, number formatting, clocks, atomic files      status.h atomic.h
 *   core   fields, crease kinematics, frames, tiles, the scene of one  field.h crease.h frame.h
 *          crease, energy and gradients, meshes and collisions         tile.h problem.h energy.h mesh.h
 *   orbit  groups, group-orbit structures, curved Miura vertices       group.h structure.h vertex.h
 *   scene  problem files, their keys, a problem's lifecycle, one       problem_file.h
 *          energy for every kind of scene
 *   solve  the one NLopt driver, searches on grids of states           (internal)
 *   app    scans, folding paths, paths over keys, thickness design     scan.h path.h kpath.h design.h
 *   io     VTK, OBJ, FOLD, CSV and JSON writers, pictures              output.h
 *   embed  handles and plain arrays for host programs and bindings     embed.h
 *   cli    the curvefold command (src/cli)
 *
 * Conventions and formulas: docs/THEORY.md (cited as T§n); the library's use: docs/API.md.
 * Every function that can fail returns a cf_status; results come through out-pointers.  The
 * library never prints, aborts or exits.  A plan is not thread-safe: use one per thread.
 *
 * Ownership, one rule whatever built the data (a problem file or your code): a struct owns the
 * fields (cf_field *) and arrays its members point to, and the function named for it frees them:
 * cf_problem_clear (the crease's and tiles' fields, boundaries, and the structure or vertex it
 * points to), cf_tcell_destroy and cf_miura_destroy (a cell's or vertex's input fields and what
 * its build computed; their _clear frees only what a build computed, as a rebuild does), and
 * cf_*_clear for every result (cf_scan_clear, cf_path_clear, cf_design_clear, cf_mesh_clear, ...).
 * So a field handed to a struct is the struct's: do not free it yourself.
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
#include "curvefold/embed.h"


#endif
