/* curvefold/problem_file.h: problem files, their keys, and a problem's lifecycle (it owns its structure or vertex).  Layer: scene (src/scene); part of curvefold.h. */
#ifndef CURVEFOLD_PROBLEM_FILE_H
#define CURVEFOLD_PROBLEM_FILE_H

#include <stddef.h>
#include "vertex.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- a problem's lifecycle */
void cf_problem_init(cf_problem *p); /* zero fields, defaults for options */
void cf_problem_clear(cf_problem *p);
/* A deep copy (its own fields and evaluators: for another thread). */
cf_status cf_problem_clone(const cf_problem *src, cf_problem *dst);

/* ---------------------------------------------------------------- problem files */
/* Where an input error is: file (or "--set"), line and column (1-based, 0 if unknown), the
 * key path (e.g. "tiles.left.boundary.circle.radius") and a message "what is wrong; what
 * was expected". */
typedef struct {
  char file[256];
  int line, col;
  char key[160];
  char msg[512];
} cf_diag;

/* Read a YAML problem (format in README.md), apply overrides "key.path=value" (the value is
 * YAML: a number, a string, or a flow sequence/mapping), and validate every key, type and
 * range.  On failure p is left cleared and d says what and where (CF_EINVAL, CF_EEXPR,
 * CF_EIO). */
cf_status cf_problem_load(const char *path, const char *const *sets, size_t nsets,
                          cf_problem *p, cf_diag *d);
/* The bytes of a problem file (malloc'd into *text, NUL-terminated, *len of them; at most 64 MiB),
 * read once: a caller that also hashes or stores them (a scan's identity, scan.nc) uses the bytes it
 * parses with cf_problem_parse, never a second read (a pipe or a FIFO reads once). */
cf_status cf_problem_read(const char *path, char **text, size_t *len, cf_diag *d);
cf_status cf_problem_parse(const char *text, size_t len, const char *name,
                           const char *const *sets, size_t nsets, cf_problem *p, cf_diag *d);

/* A numeric key of the problem file, resolved once so that it can be set many times (scans):
 * "t", "material.modulus", "crease.folded.kappa", "tiles.left.boundary.circle.radius",
 * "tiles.right.boundary.1.line.point.0", ...  Setting a field key (kappa, tau, kappa0, gamma,
 * a thickness) to a number replaces what the file had there by that constant. */
typedef struct {
  int kind, side, item, member, index;
  char path[160];
} cf_param;
/* CF_EINVAL with d->msg when the key does not exist or is not numeric. */
cf_status cf_param_resolve(const cf_problem *p, const char *path, cf_param *out, cf_diag *d);
/* Is v allowed for this key (for example a radius > 0)?  CF_EINVAL with a message if not. */
cf_status cf_param_check(const cf_param *prm, double v, char *msg, size_t len);
/* Set the key in p (p may be a clone of the problem it was resolved on).  "t" is not a
 * problem value: it sets p->t. */
cf_status cf_param_set(cf_problem *p, const cf_param *prm, double v);
/* Its value in p: t, the material and the numbers of a structure or vertex (CF_EINVAL for a single
 * crease's field and boundary keys, and for a cell's angle that is an expression). */
cf_status cf_param_get(const cf_problem *p, const cf_param *prm, double *v);

/* The method a structure's or a vertex's energy names ("cylindrical tiles, exact 1-D integral
 * (Simpson on the grid of the cell)", ...; "" for a single crease, whose plan names its own). */
const char *cf_scene_method(const cf_problem *p);

#ifdef __cplusplus
}
#endif
#endif
