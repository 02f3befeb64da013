/* curvefold/structure.h: group-orbit structures (translation, helical, circle, conformal, rotation cells).  Layer: orbit (src/orbit); part of curvefold.h. */
#ifndef CURVEFOLD_STRUCTURE_H
#define CURVEFOLD_STRUCTURE_H

#include <stddef.h>
#include "group.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- translation structures */
/* The translation group's unit cell (Sec. 4.3, Algorithm 3; src/structure.c): two cylindrical
 * tiles with constant rulings t1, t2 and planar normals n_s = cos phi_s u_s + sin phi_s (t_s x u_s);
 * phi1(s) given, phi2 from the developability condition (n1 x n2).(n1' + n2') = 0, the crease
 * y1' = n1 x n2/|n1 x n2|; outer creases y0 = y1 + v1 t1, y2 = y1 + v2 t2; generator g = (I | v2 t2 -
 * v1 t1) on the folded structure and (I | v2 e2 - v1 e1) on the flat sheet. */
typedef enum {
  CF_CELL_TRANSLATION = 0, CF_CELL_CIRCLE = 1, CF_CELL_HELICAL = 2, CF_CELL_CONFORMAL = 3,
  CF_CELL_ROTATION = 4 /* circle groups on the sheet and on the folded state (Sec. 4.4, Algorithm 4) */
} cf_cell_kind;
typedef struct cf_tcell {
  cf_cell_kind kind;
  /* input */
  double s1, s2;
  double t1[3], u1[3], t2[3], u2[3];
  cf_field *phi1;         /* phi1(s) (owned by the cell: cf_tcell_destroy) */
  double phi2_start;      /* phi2(s1) */
  double v1, v2;          /* ruling lengths: the cell's width on each side */
  double y_start[3], x_start[2];
  double modulus, thickness;
  double htile[2];        /* the tiles' own thickness (cell.thickness; <= 0: thickness) */
  double t;               /* the folding time at which the fields (phi1, X, Y) are evaluated (default 0) */
  /* circle group (Sec. 4.2, Algorithm 2): the planar crease y1 = origin + X(s) p1 + Y(s) p2, tile 1's
   * constant ruling t1 (tile 2's is t2 = -P1 t1, P1 = I - 2 b1 (x) b1), the group's order n_order;
   * the outer creases cut the tiles with the planes through the origin + a t1 (normal b0) and + b t2
   * (normal b2), b0 the binormal rotated by pi/n about e_R = t1 x t2/|t1 x t2|, b2 = -P1 b0 */
  double origin[3], p1[3], p2[3];
  cf_field *X, *Y;        /* (owned by the cell: cf_tcell_destroy) */
  int order;
  double a, b;
  /* helical group (Sec. 4.1, Algorithm 1): the same planar crease and ruling t1, and the constant
   * normal b0 of the cut plane through y1(s1) (tile 1; tile 2 is cut through y1(s2) by b2 = -P1 b0);
   * close[0], close[1] = (p*, q*) != (0, 0): b0 is adjusted (Newton on its two angles) until
   * p* theta1 + q* theta2 = 2 pi and p* tau1 + q* tau2 = 0 */
  double b0[3];
  int close[2];
  /* conformal group (Sec. 4.5, Algorithm 5): tile 1 is the cone from `apex` over the planar crease
   * y1, cut by the plane of normal b0 through apex + a (y1(s1) - apex) (the crease y0); tile 2 is
   * its mirror image in the crease's plane, cut where the dilatation eta carries y0: the generator
   * g = (eta P1 P0 | ...) maps y0 onto y2 and the flat generator is the homothety by eta about the
   * flat cone's apex.  scaled = 1: copy p has thickness eta^p h (the elasticity scaling law: the
   * same dilatation on the flat and the folded cell, energy eta^(3p) E); 0: the uniform sheet h
   * (the bending energy is scale-invariant: every copy stores E) */
  double apex[3], eta;
  int scaled;
  /* circle groups on both the sheet and the folded state (Sec. 4.4, Algorithm 4; kind ROTATION): the
   * flat crease x1(s) = (X(s), Y(s)) on the sheet around the common centre (the origin), tile k's
   * straight rulings leaving it into the tile at the constant angle rulings[k] (rad, on the sheet:
   * cylindrical tiles), the cell spans sheet_angle (<= 0: 2 pi/order, a full disc) and the folded
   * cells turn by `turn` about the axis (<= 0: 2 pi/order, a ring that closes; given, the cells
   * make an open fan that folds as the turn grows from sheet_angle, and order may be 0);
   * branch_unfolded = 1 takes the root of the folding condition continuous with the flat sheet
   * (0: the folded one); use_alpha = 1: the folded rulings' angle alpha_in is given instead (from
   * tile 2's ruling to tile 1's; beta on the sheet, so alpha_in = beta is the flat fan) and the turn
   * follows, tan(theta2/2) = sin(alpha)/(K - cos(alpha)), K = sin(theta1/2 + beta)/sin(theta1/2):
   * the fan's folding motion, one state per alpha, through both roots */
  double sheet_angle, rulings[2], turn, alpha_in;
  int use_alpha;
  int rings;              /* rotation (output): x1(s2) = eta x1(s1), so rings of cells stack (copies[1] > 1)
                           * by the homothety eta (gen2; fixed: its centre on the axis) */
  int branch_unfolded;
  /* output of cf_tcell_build: a grid of n points in s */
  size_t n;
  double *s, *y1, *x1, *T, *phi2, *dphi; /* dphi: phi1', phi2' per point (translation) */
  double *vlen;           /* the two ruling lengths per point */
  double *lam;            /* the two tiles' curvature Lambda per point */
  cf_isometry gen;        /* the generator: copy p of the cell is gen^p(cell) */
  double stack[3], stackflat[2]; /* the second generator: a translation along the straight end rulings */
  double axis[3];         /* circle and helical groups: the rotation axis e_R */
  cf_isometry gen2;       /* the second generator: copy (p, q) is gen^p gen2^q (cell) */
  double theta[2], tau[2];/* helical: the generators' angles and pitches */
  int pq[2];              /* helical: (p*, q*) that close the group, (0, 0) if none within |p|, |q| <= 50 */
  double b0_used[3];      /* helical: the cut normal used (after the closing solve) */
  double t1n[3], t2n[3], e1[2], e2[2], psi2;
  double g[3], gflat[2];  /* translation: gen's translation; the flat generator's translation (both kinds) */
  double developability;  /* spread of acos(T.t1) + acos(T.t2) over s (0: the flat tiles glue) */
  double min_sin;         /* least sine between the crease and a ruling (transversality) */
  double energy[2];       /* per tile, one cell */
  double energy_err[2];   /* their error estimate: Simpson on the grid against Simpson on every other point, /15 */
  /* conformal cells: per point the tiles' rulings (folded, 2 x 3; flat, 2 x 2) and the signed
   * distance (y1 - apex).t of the crease from each tile's apex along its ruling (NULL otherwise:
   * cylindrical tiles, constant rulings) */
  double *tdir, *edir, *rcone;
  double fixed[3];        /* conformal: the accumulation point c of g (the flat one is the origin) */
  double rmin[2];         /* conformal: the cell's least distance from the accumulation point, flat, folded */
  double sector;          /* conformal: the flat cone's angle phi(s2) - phi(s1) */
  double rot[2];          /* rotation: the cell's angle on the sheet and folded (theta1, theta2) */
  double alpha, beta;     /* rotation: the angle from tile 2's ruling to tile 1's folded and on the sheet */
} cf_tcell;
void cf_tcell_opts_default(cf_tcell *c);
/* CF_EINVAL with msg for degenerate input (parallel normals, n1.t2 = 0, tangent rulings). */
cf_status cf_tcell_build(cf_tcell *c, char *msg, size_t len);
/* Ownership (one rule, wherever the cell came from): the cell owns its input fields (phi1, X, Y)
 * and what a build computes.  cf_tcell_clear frees what a build computed (a rebuild calls it; the
 * inputs stay); cf_tcell_destroy frees the inputs too.  The struct itself is the caller's. */
void cf_tcell_clear(cf_tcell *c);
void cf_tcell_destroy(cf_tcell *c);
/* copies[0] cells along the generator g and copies[1] along the crease (the second generator,
 * y1(s2) - y1(s1), whose straight ruling creases always match): folded and flat coordinates,
 * curvature and energy density per vertex (ns must divide the grid's n - 1). */
cf_status cf_tstructure_mesh(const cf_tcell *c, const int copies[2], size_t ns, size_t nv, cf_mesh *m);
typedef struct {
  double position, flat_position; /* max mismatch of shared creases between neighbouring cells */
  double isometry;                /* max relative difference of grid edge lengths, folded vs flat */
  double developability;          /* as in cf_tcell */
  double energy;                  /* copies x the cell's energy (isometries preserve it) */
  double stack_position;          /* the end rulings of cells stacked along the crease */
  double closure;                 /* circle group: max |gen^n - I| */
} cf_tcheck;
cf_status cf_tstructure_check(const cf_tcell *c, int copies, cf_tcheck *r);
/* Whether the flat cells overlap (the sheet would lie on itself): a mesh's triangles' corners and
 * centroids against the other cells' and tiles' triangles, over the first min(copies, 16) cells
 * along each generator; the first pair of cells (numbered q min(copies[0], 16) + p) and the point. */
cf_status cf_tstructure_overlap(const cf_tcell *c, const int copies[2], int *overlap, int cells[2], double where[2]);
/* The structure's energy: copies[0] x copies[1] cells of the cell's energy (isometries preserve
 * it); for a conformal cell the sum over the copies p = 0..copies[0]-1 of eta^(3p) E (scaled) or
 * E (uniform).  tile[2] (may be NULL) gets the tiles' shares. */
double cf_tstructure_energy(const cf_tcell *c, const int copies[2], double tile[2]);
/* the copies' factor f of that total, E = f (cell's E): copies[0] x copies[1], or for a conformal
 * cell sum_p eta^(3p) (scaled; scaled < 0: as the cell says) or copies[0] (uniform), x copies[1] */
double cf_tstructure_factor(const cf_tcell *c, const int copies[2], int scaled);
/* the error estimate of that total (the cell's energy_err over the copies) */
double cf_tstructure_energy_err(const cf_tcell *c, const int copies[2]);
/* Whether a built cell makes a valid structure of copies[0] x copies[1] cells (what energy, shape,
 * check and path demand): the cell glues (developability, crease mismatch, closure <= 1e-9,
 * isometry <= 1e-7), stacked cells match, a closed helical group or a ring of conformal cells
 * does not place a cell twice, conformal copies stay within doubles, the flat cells do not lie on
 * each other, the folded cells do not cross in space.  CF_ECLOSE (the cell does not close or
 * stacked cells do not match), CF_EINVAL (the copies overlap) or CF_ETILES (the folded cells cross)
 * with msg; r (may be NULL) gets the checks. */
cf_status cf_tstructure_validate(const cf_tcell *c, const int copies[2], cf_tcheck *r, char *msg, size_t len);
/* Whether the folded cells cross each other in space (part of the validation: CF_ETILES): a
 * mesh of the first min(copies, 64) cells along each generator, 32 x 4 per tile (coarser for many
 * cells), every pair of triangles of different cells or tiles that do not meet at a crease. */
cf_status cf_tstructure_cross(const cf_tcell *c, const int copies[2], int *hit, int cells[2], double where[3]);
/* A circle structure as a buckled cylinder (paper Sec. 7): a full ring of n cells stacked `stacks`
 * times along the axis.  The flat sheet rolled up is a cylinder of radius r = n |gflat|/(2 pi) and
 * height L; buckled its height is H; the stored energy (exact, tile by tile) and the paper's
 * mid-line estimate pi r Em h^3/12 int_0^H Lambda^2 dx. */
typedef struct {
  double radius, L, H, shortening; /* shortening = Delta L / L = 1 - H/L */
  double energy, midline;
  double off_axis;                 /* |stack's part across the axis| / |stack| (0 for a stackable cell) */
  double radius2, half_angle;      /* cones: the radius at the large end; the smooth cone's half angle */
} cf_buckling;
cf_status cf_tcell_buckling(const cf_tcell *c, int stacks, cf_buckling *b);
/* A conformal structure with copies[1] cells around its axis making one full turn (the crease
 * periodic around the axis, the cut plane parallel to the crease's) as a buckled cone: the flat
 * sheet is an annular sector of angle Phi = copies[1] |sector| that rolls up into a cone of half
 * angle asin(Phi/2 pi); L its axial length (the mean slant length x cos), H the buckled height
 * (the axial distance between the sheet's first and last creases, mean over s), Delta L/L = 1 -
 * H/L, the radii at both ends and the energy.  CF_EINVAL when the cells do not make a full ring. */
/* A rotation structure (kind ROTATION) with its full ring of `order` cells on a sector of the sheet
 * (order x sheet_angle < 2 pi) is a buckled cone too: the half angle asin(Phi/2 pi), L = the crease's
 * radial extent on the sheet x cos, H = the folded crease's rise along the axis (copies [order, 1]). */
cf_status cf_tcell_cone(const cf_tcell *c, const int copies[2], cf_buckling *b);


/* The cut-out around a conformal structure's accumulation point: the copies' least distance from
 * it, flat and folded (the cell's rmin, shrunk by eta^(copies[0] - 1) for a conformal structure) */
void cf_tstructure_cutout(const cf_tcell *c, const int copies[2], double *flat, double *folded);
/* A built rotation cell's folded crease: its rise along the axis and its largest distance from it */
void cf_tcell_rise_reach(const cf_tcell *c, double *rise, double *reach);

#ifdef __cplusplus
}
#endif
#endif
