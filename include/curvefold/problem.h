/* curvefold/problem.h: the scene of one crease: tiles, material, options (its lifecycle and files: problem_file.h).  Layer: core (src/core); part of curvefold.h. */
#ifndef CURVEFOLD_PROBLEM_H
#define CURVEFOLD_PROBLEM_H

#include <stddef.h>
#include "tile.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- problems */
typedef enum { CF_LEFT = 0, CF_RIGHT = 1 } cf_side;
/* A branch is a letter per tile (A or B), which picks the tile's surface and direction (T§2).  One
 * sheet folds in A (both tiles A) or B; the mixed branches AB (left A, right B) and BA exist with
 * two sheets (paper Fig. "general_case", its four branches).  A and B keep the values they had
 * before the mixed branches existed. */
typedef enum { CF_BRANCH_A = 0, CF_BRANCH_B = 1, CF_BRANCH_AB = 2, CF_BRANCH_BA = 3 } cf_branch;

typedef struct {
  cf_boundary boundary;
  double thickness;       /* used when h is NULL */
  cf_field *h;            /* thickness profile h(s), constant along each ruling, or NULL */
  cf_field *hx;           /* or a thickness field h(x, y) over the flat sheet (an expression in x
                           * and y: cf_field_eval(hx, x, y, ...)), or NULL; at most one of h, hx */
  int h_given;            /* the file gave this tile a thickness (else material.thickness) */
} cf_tile;

typedef enum { CF_QUAD_GAUSS, CF_QUAD_ADAPTIVE, CF_QUAD_CVODES } cf_quad_method;
typedef struct {
  cf_quad_method method;  /* Gauss-Legendre panels (default), GSL adaptive (qag, 21 pts), or a
                           * CVODES quadrature (for comparisons) */
  int nodes;              /* Gauss-Legendre nodes per panel (default 16) */
  double rtol;            /* target relative error (default 1e-13) */
  double atol;            /* target absolute error (default 1e-300) */
  int max_panels;         /* per tile (default 4096) */
  int kink_samples;       /* samples for locating boundary switches and checks (default 64) */
} cf_quad_opts;
void cf_quad_opts_default(cf_quad_opts *o);

typedef struct {
  double modulus;         /* plate modulus Em = Young / (1 - nu^2) */
  double young, poisson;  /* when the file gave Young's modulus (young > 0), else 0 */
  double thickness;       /* material.thickness: the default of tiles without their own */
  cf_crease crease;
  cf_tile tile[2];        /* indexed by cf_side */
  cf_branch branch;
  double t;               /* default folding time */
  cf_quad_opts quad;
  cf_frame_opts frame;
  /* a group-orbit structure instead of one crease (the file's `structure:`): its unit cell and
   * copies along the generators; NULL for a single crease */
  struct cf_tcell *structure;
  int copies[2];
  /* a curved Miura vertex instead (the file's `vertex:`; src/miura.c), or NULL */
  struct cf_miura *vertex;
  cf_parameters params;   /* the file's named parameters (`parameters:`), used by its expressions */
} cf_problem;

/* Surface (1 or 2) and direction d (+1 or -1) of a side under a branch (T§2). */
int cf_side_surface(cf_branch branch, cf_side side);
double cf_side_direction(cf_branch branch, cf_side side);
const char *cf_side_name(cf_side side);
/* "A", "B", "AB", "BA" */
const char *cf_branch_name(cf_branch branch);
/* The branch with each tile's letter changed: A <-> B, AB <-> BA (the competitor of a design). */
cf_branch cf_branch_other(cf_branch branch);

#ifdef __cplusplus
}
#endif
#endif
