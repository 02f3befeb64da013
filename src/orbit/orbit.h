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
cf_status cf_planar_check_reference(const cf_miura *m, cf_tcheck *r); /* as it was (tests/test_validate.c) */
/* (the meshes' normals only with normals: the crossing test does not read them) */
cf_status cf_planar_mesh(const cf_miura *m, size_t ns, size_t nv, int copies, cf_mesh *out, int normals);
cf_status cf_planar_validate(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len);
cf_status cf_planar_validate_reference(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len);
/* loops.c: curved Miura vertices with ruling loops (cf_miura with loops = 1): one vertex, and its
 * validation without the crossing test */
cf_status cf_loops_build(cf_miura *m, char *msg, size_t len);
cf_status cf_loops_check(const cf_miura *m, cf_tcheck *r, double *thm);
cf_status cf_loops_mesh(const cf_miura *m, size_t ns, size_t nv, cf_mesh *out, int normals);
cf_status cf_loops_validate(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len);
void cf_loops_areas(const cf_miura *m, double *A);

/* lcell.c: a loops vertex as the unit cell of a doubly periodic sheet (lcell = 1) */
cf_status cf_lcell_build(cf_miura *m, char *msg, size_t len);
cf_status cf_lcell_mesh(const cf_miura *m, size_t ns, size_t nv, const int copies[2], cf_mesh *out, int normals);
cf_status cf_lcell_validate(const cf_miura *m, char *msg, size_t len);

/* structure.c: the isometry checks' chords, d = (|dy| - |dx|)/|dy| from row 0's column j to row 1's
 * column j + off into out[j], j = 0..n-1 (n a multiple of 4, j + off < CF_CHORD_RW), rows of
 * points stored by coordinate (Y[CF_CHORD_RW a + j], a = 0..2; X likewise, a = 0..1): the values of
 * the plain formula bit for bit (vectors of IEEE operations; AVX where the processor has it) */
#define CF_CHORD_RW 12
void cf_chord_row(const double *Y0, const double *Y1, const double *X0, const double *X1, int off, int n, double *out);

/* structure.c: the validation's parts as they were before they were made fast (the reference of
 * tests/test_validate.c, which compares verdicts, messages and checks with them) */
cf_status cf_tstructure_check_reference(const cf_tcell *c, int copies, cf_tcheck *r);
cf_status cf_tstructure_overlap_reference(const cf_tcell *c, const int copies[2], int *overlap, int cells[2], double where[2]);
cf_status cf_tstructure_cross_reference(const cf_tcell *c, const int copies[2], int *hit, int cells[2], double where[3]);
cf_status cf_tstructure_validate_reference(const cf_tcell *c, const int copies[2], cf_tcheck *r, char *msg, size_t len);
/* vertex.c: cf_miura_validate as it was (the planar check; the crossing test's hash of cells) */
cf_status cf_miura_validate_reference(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len);

#endif
