/* src/orbit: the orbit layer: groups, structures, curved Miura vertices, ruling loops, loop cells.
 * Internal to the library (not installed); a module includes the header of its own layer, which
 * includes those of the layers below. */
#ifndef CF_ORBIT_INTERNAL_H
#define CF_ORBIT_INTERNAL_H

#include "core/core.h"
#include "curvefold/group.h"
#include "curvefold/structure.h"
#include "curvefold/vertex.h"

/* group.c: a plane's orthonormal axes (Gram-Schmidt on a1, a2) and unit normal p1 x p2; CF_EINVAL
 * with msg ("the WHAT plane's ...") for a zero or parallel pair.  A planar curve origin + X(s) p1 +
 * Y(s) p2 and its first two derivatives at (s, t). */
cf_status cf_plane_axes(const double a1[3], const double a2[3], double p1[3], double p2[3], double n[3], const char *what,
                        char *msg, size_t len);
void cf_planar_jet(const cf_field *X, const cf_field *Y, const double origin[3], const double p1[3], const double p2[3],
                   double s, double t, double y[3], double d1[3], double d2[3]);

/* The kinds of curved Miura vertex behind the interface of vertex.c (cf_miura_build, _check, _mesh,
 * _validate dispatch to them; the kinds do not call each other, except lcell.c building on loops.c).
 * miura.c: planar creases by reflections; also the data every kind shares (cf_miura_clear, ...) */
cf_status cf_planar_build(cf_miura *m, char *msg, size_t len);
cf_status cf_planar_check(const cf_miura *m, cf_tcheck *r);
cf_status cf_planar_mesh(const cf_miura *m, size_t ns, size_t nv, int copies, cf_mesh *out);
cf_status cf_planar_validate(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len);
/* loops.c: curved Miura vertices with ruling loops (cf_miura with loops = 1): one vertex, and its
 * validation without the crossing test */
cf_status cf_loops_build(cf_miura *m, char *msg, size_t len);
cf_status cf_loops_check(const cf_miura *m, cf_tcheck *r, double *thm);
cf_status cf_loops_mesh(const cf_miura *m, size_t ns, size_t nv, cf_mesh *out);
cf_status cf_loops_validate(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len);
void cf_loops_areas(const cf_miura *m, double *A);

/* lcell.c: a loops vertex as the unit cell of a doubly periodic sheet (lcell = 1) */
cf_status cf_lcell_build(cf_miura *m, char *msg, size_t len);
cf_status cf_lcell_mesh(const cf_miura *m, size_t ns, size_t nv, const int copies[2], cf_mesh *out);
cf_status cf_lcell_validate(const cf_miura *m, char *msg, size_t len);

#endif
