/* curvefold/vertex.h: curved Miura vertices (planar creases, ruling loops, loop cells).  Layer: orbit (src/orbit); part of curvefold.h. */
#ifndef CURVEFOLD_VERTEX_H
#define CURVEFOLD_VERTEX_H

#include <stddef.h>
#include "structure.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- curved Miura vertices */
/* n curved creases meeting at a vertex (paper Sec. 5, Theorem 5.1; src/miura.c): tile A's folded
 * shape is the generalised cylinder {c(u) + w e} over the planar directrix c(u) = origin + X(u) p1 +
 * Y(u) p2 (e = p1 x p2), |w| <= b, u in [u1, u2]; the vertex V = c(uv).  Crease i is where the
 * cylinder meets the plane through V of normal cos(angle_i) r + sin(angle_i) (axis x r) (all planes
 * hold the line through V along axis; r = ref made perpendicular to it), on the side side_i = +1
 * (u > uv) or -1 of V.  Each sector between two creases is reflected in the planes of the creases
 * crossed from the bottom sector (which stays in place); the sheet closes around V exactly when
 * the reflections' product is I (Theorem 5.1, n even), refused otherwise. */
#define CF_MIURA_MAX 16
typedef struct cf_miura {
  /* input */
  double origin[3], p1[3], p2[3];
  cf_field *X, *Y;                 /* the directrix (owned by the vertex: cf_miura_destroy) */
  double u1, u2, uv, b;
  double axis[3], ref[3];
  int n;
  double angle[CF_MIURA_MAX];      /* the planes' angles about the axis (outputs when use_dir) */
  int side[CF_MIURA_MAX];
  int use_dir;                     /* 1: the creases are given by dir, their direction at V on the flat
                                    * sheet (rad from the directrix's direction towards e), which sets
                                    * angle (the plane through the axis and that direction) and side */
  double dir[CF_MIURA_MAX];
  int adjust;                      /* with use_dir: this crease's dir (a guess) is set so that the sheet
                                    * closes (Theorem 5.1), keeping its place among the others; -1 none */
  int copies;                      /* cells in the column along the rulings (default 1) */
  double hsec[CF_MIURA_MAX];       /* the sectors' own thickness (vertex.thickness, in the order of
                                    * energy[]; <= 0: thickness) */
  double modulus, thickness, t;
  /* output of cf_miura_build: a grid of np points in u (index kv at the vertex) */
  size_t np, kv;
  double *u, *sig, *c, *kap, *speed, *w; /* w: n per point, the creases' ruling coordinates */
  int order[CF_MIURA_MAX];         /* the creases counterclockwise on the flat sheet, from the bottom */
  cf_isometry M[CF_MIURA_MAX];     /* sector j (between creases order[j] and order[j+1]) folded */
  double energy[CF_MIURA_MAX];     /* per sector */
  double side_energy[2];           /* the sheet left (u < uv) and right of the vertex's ruling */
  double sector_side[CF_MIURA_MAX][2]; /* each sector's share of those */
  double energy_err;               /* the total's error estimate (Simpson at h against 2h, /15) */
  double fold[CF_MIURA_MAX];       /* per crease: the fold angle at V (0: flat) */
  int valley[CF_MIURA_MAX];        /* per crease: 1 valley, 0 mountain (seen from the sheet's +N side) */
  double binormal[CF_MIURA_MAX][3];/* per crease: the folded crease plane's normal (its binormal) */
  double closure;                  /* |product of the reflections - I| */
  double vertex[3], e[3];
  int top;                         /* the sector holding the sheet's edge w = b */
  cf_isometry gen;                 /* M_top (. + 2b e): copy p of the cell is gen^p(cell), a column
                                    * along the rulings (a screw: the helical cell with n creases) */
  /* ruling loops (loops = 1; paper Sec. 5, Algorithm 6; src/loops.c): the rulings of the n tiles
   * meet at the creases and close into loops around the vertex, the creases are space curves and
   * the tiles general developables.  Tile j lies between creases j and j+1 (mod n) with normal N_j
   * (the image of the sheet's +z); crease k is y_k' = c_k T_k, T_k = +-(N_(k-1) x N_k)/|..|, and
   * N_j' = beta_j N_j x r_j (r_j the unit ruling from crease j to j+1) with beta_0 = bend(s) and
   * beta_k = rho_k beta_(k-1), rho_k = -(T_k.(N_(k-1) x r_(k-1)))/(T_k.(N_k x r_k)) (the
   * developability of crease k); crease 0 is developable when the loop condition G = rho_0 ...
   * rho_(n-1) = 1 holds (measured: closure).  Input: the flat sector angles (sector[n-1] = 2 pi -
   * the rest), the tangent cone's fold angles at creases 1..n-3 (lfold), its branch (+1/-1), the
   * speeds c_0 .. c_(n-1) (fields of s), the bending and the length: s in [0, length]. */
  int loops;
  double sector[CF_MIURA_MAX], lfold[CF_MIURA_MAX];
  int lbranch;
  cf_field *speedf[CF_MIURA_MAX], *bend; /* (owned by the vertex: cf_miura_destroy) */
  double length;
  /* lsheet = 1: a given flat sheet folds.  flatk[k](sigma) is flat crease k's curvature against its
   * arc length (> 0 turning counterclockwise); the bending and the speeds are solved so that the
   * folded creases develop onto these curves (th_k' = c_k flatk[k](sigma_k), c_0 = 1: s is crease
   * 0's arc length), and the fold angle moves the one sheet */
  int lsheet;
  cf_field *flatk[CF_MIURA_MAX];
  cf_field *foldf;                 /* the fold as an expression in t (NULL: lfold[1]); owned by the vertex */
  /* output (np grid points, u = s): per point the creases y (3n), normals N (3n), flat creases x
   * (2n) and their directions th (n), speeds c (n), beta (n), G; ldev: the largest relative misfit
   * of the developability condition T_k.(N_(k-1)' + N_k') / (|N_(k-1)'| + |N_k'|) */
  double *ly, *lN, *lx, *lth, *lc, *lbeta, *lG, *lsig; /* lsig: the creases' arc lengths (n per point) */
  double *lkap;                    /* the flat creases' curvature th_k'/c_k (n per point): the sheet to cut */
  double ldev;
  /* The vertex as the unit cell of a doubly periodic sheet (lcell = 1; vertex.loops.cell;
   * src/lcell.c; paper Sec. 5, Fig. 4fold_helical: the translation group on the flat cells, a
   * helical group on the folded ones).  On the flat sheet the outer loop (s = length) x_0 x_1 x_2
   * x_3 must be a parallelogram (the speeds lfit[0], lfit[1] are scaled until it is): t_A = x_3 -
   * x_0 and t_B = x_1 - x_0 tile the plane.  Folded, the screws g_A (y_0 -> y_3, y_1 -> y_2) and g_B
   * (y_0 -> y_1, y_3 -> y_2) about one axis place copy (p, q) as g_A^p g_B^q (cell); the cells meet
   * along the outer rulings, straight creases of constant fold (ledge; 0: smooth).  The outer
   * loop has equal opposite sides (the tiles are isometric), so a half-turn about the line through
   * its diagonals' midpoints swaps y_0, y_2 and y_1, y_3; the axes that serve cross that line at
   * right angles, one for each angle laxis about it (measured from the edge y_0 y_3's direction). */
  int lcell;
  int lcopies[2];                  /* cells along g_A and g_B (>= 1) */
  int lfit[3];                     /* the speeds scaled to make the loop a parallelogram (two) or a rectangle
                                    * (three); -1: none */
  double laxis;                    /* (output when lsmooth) */
  int lsmooth;                     /* 1: laxis such that the cells meet smoothly across their sides (the
                                    * axis normal to the plane of the four binormals at s = length) */
  double lscale[CF_MIURA_MAX];     /* output: the speeds' factors (1 unless fitted) */
  double lpar;                     /* output: |x_0 + x_2 - x_1 - x_3| / the loop's perimeter */
  double lgmap;                    /* output: the generators' misfit on the corners and g_A g_B - g_B g_A,
                                    * relative to the loop's size */
  cf_isometry lgen[2];             /* output: g_A, g_B */
  double ltrans[2][2];             /* output: t_A, t_B on the flat sheet */
  double ltheta[2], ltau[2];       /* output: the screws' angles (about laxe) and advances */
  double laxe[3], lpoint[3], lradius; /* output: the axis's direction, a point of it, the corners' radius */
  double ledge[2];                 /* output: the fold across y_3 y_2 (tile 3 against g_A's tile 1) and
                                    * across y_1 y_2 (tile 2 against g_B's tile 4), rad, 0: smooth */
  int lpq[2];                      /* output: (p*, q*) with g_A^p* g_B^q* = I when the group closes; 0 0: open */
  double lcorner;                  /* output: with smooth sides, |P1 P2 P3 P4 - I| of the four creases meeting
                                    * at a corner (Theorem 5.1 there); -1: the sides fold (not a Miura vertex) */
  /* lclose = 1: two of the cell's quantities (lvary: CF_LVARY_*) are adjusted by Newton until
   * g_A^p g_B^q = I for lcpq = (p, q): p theta_A + q theta_B = 2 pi k (k != 0, the nearest at the
   * start) and p tau_A + q tau_B = 0 -- the sheet rolls up into a closed tube */
  int lclose, lcpq[2], lvary[2];
  double lbscale;                  /* the bending's factor (1; a vary quantity) */
  double lvary_from[2], lvary_to[2]; /* the varied quantities as given (kept at the first build) and solved */
  int lvary_init;
  double lclosure;                 /* output: |g_A^p g_B^q - I| (relative) */
  int lclose_k;                    /* (the closure's turn k, fixed at a build's start) */
} cf_miura;
/* the quantities a closing cell may vary */
enum { CF_LVARY_FOLD = 1, CF_LVARY_BENDING, CF_LVARY_LENGTH, CF_LVARY_AXIS, CF_LVARY_SECTOR0, CF_LVARY_SECTOR1,
       CF_LVARY_SECTOR2 };
/* its name in vertex.loops.cell.vary (fold, bending, length, axis, sectors.0 .. sectors.2); NULL: none */
const char *cf_lvary_name(int code);
void cf_miura_opts_default(cf_miura *m);
cf_status cf_miura_build(cf_miura *m, char *msg, size_t len);
/* Ownership (one rule, wherever the vertex came from): the vertex owns its input fields (X, Y,
 * speedf, flatk, bend, foldf) and what a build computes.  cf_miura_clear frees what a build
 * computed (a rebuild calls it; the inputs stay); cf_miura_destroy frees the inputs too.  The
 * struct itself is the caller's. */
void cf_miura_clear(cf_miura *m);
void cf_miura_destroy(cf_miura *m);
/* The ruling at grid point k among the sectors: [lo[j], hi[j]] inside sector j (lo = hi: none). */
void cf_miura_intervals(const cf_miura *m, size_t k, double lo[], double hi[]);
/* position: the creases as placed by both neighbouring sectors; isometry: chords folded against
 * the flat sheet (sigma, w), Richardson as for the structures; closure; energy: the sum over the
 * sectors and copies; stack_position: gen's image of the edge w = -b against the edge w = b. */
cf_status cf_miura_check(const cf_miura *m, cf_tcheck *r);
/* Whether a built vertex is valid (what energy, shape, check and path demand): creases placed alike
 * by both sectors (<= 1e-9), isometric (<= 1e-7), P1 ... Pn = I (<= 1e-9), stacked cells' edges
 * matching, sectors not crossing in space.  CF_ECLOSE (CF_ETILES: the sectors cross) with msg
 * otherwise; r (may be NULL) gets the checks, *thm (may be NULL)
 * |P1 ... Pn - I| on the folded binormals. */
cf_status cf_miura_validate(const cf_miura *m, cf_tcheck *r, double *thm, char *msg, size_t len);
/* Whether the folded sectors cross each other (part of the validation: CF_ETILES): a 32 x 4 block
 * mesh of the column's first min(copies, 64) cells. */
cf_status cf_miura_cross(const cf_miura *m, int *hit, double where[3]);
/* The block of each triangle of a block mesh (its pieces for cf_mesh_self_cross). */
void cf_mesh_block_patches(const cf_mesh *m, int *patch);
/* the sectors' energies summed, times the copies (the total that energy, check and scan report) */
double cf_miura_energy(const cf_miura *m);
/* the cells that total counts: the column's copies, or a loop cell's lcopies[0] x lcopies[1] */
double cf_miura_cells(const cf_miura *m);
/* ns (even) points along u (ns/2 on each side of V, grid points), nv across each sector; copies
 * cells gen^p(cell), p = 0..copies-1 (flat: moved by 2b p along the rulings). */
cf_status cf_miura_mesh(const cf_miura *m, size_t ns, size_t nv, int copies, cf_mesh *out);

/* The screw of a planar vertex's column: gen is proper (a screw) when an even number of
 * reflections folds the top sector, else improper (the cells alternate with their mirror images)
 * and gen^2 is the column's screw.  With copies > 1: its axis e through point, turn theta, advance
 * pitch, and the vertex's distance from the axis (radius); zeros otherwise. */
typedef struct {
  int improper;
  double axis[3], point[3], theta, pitch, radius;
} cf_miura_screw;
void cf_miura_column_screw(const cf_miura *m, cf_miura_screw *s);

#ifdef __cplusplus
}
#endif
#endif
