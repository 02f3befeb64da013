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

#ifdef __cplusplus
extern "C" {
#endif

#define CF_VERSION "0.1.0"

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

/* ---------------------------------------------------------------- fields */
/* A scalar function f(s, t) with its first two s-derivatives: a number, an expression in
 * s and t (libmatheval, derivatives taken symbolically), or a table of samples in s
 * (cubic spline, natural ends).  A field is used by one thread at a time (it caches):
 * cf_field_clone gives another thread its own. */
typedef struct cf_field cf_field;
typedef enum { CF_FIELD_CONST, CF_FIELD_EXPR, CF_FIELD_TABLE, CF_FIELD_LEGENDRE, CF_FIELD_BERNSTEIN } cf_field_kind;

cf_field *cf_field_const(double value);
/* `vars` lists the allowed variable names, e.g. "st" for s and t, "s" for s only, "u".
 * On failure *out is NULL and `err` (if not NULL) holds a message of at most errlen bytes. */
/* Named parameters of a problem file (`parameters: {amp: 0.1}`): every expression of the file may
 * use them; scans and paths set them as the keys parameters.NAME. */
#define CF_MAX_PARAMETERS 32
typedef struct {
  int n;
  char name[CF_MAX_PARAMETERS][32];
  double value[CF_MAX_PARAMETERS];
} cf_parameters;
/* An expression that may use the parameters prm (NULL: none). */
cf_status cf_field_expr_with(const char *text, const char *vars, const cf_parameters *prm, cf_field **out, char *err,
                             size_t errlen);
/* Set parameter `name` in an expression field; 1 when the field uses it (0 for other fields). */
int cf_field_set_parameter(cf_field *f, const char *name, double v);
cf_status cf_field_expr(const char *text, const char *vars, cf_field **out, char *err,
                        size_t errlen);
/* n >= 2 strictly increasing abscissae (n >= 3 gives a cubic spline, n = 2 a line). */
cf_status cf_field_table(size_t n, const double *s, const double *values, cf_field **out,
                         char *err, size_t errlen);
/* A Legendre series sum c_k P_k(x), x = (2s - s1 - s2)/(s2 - s1) in [-1, 1], n >= 1 terms:
 * the states of folding paths.  cf_field_set_coefs changes the coefficients in place. */
cf_status cf_field_legendre(size_t n, const double *c, double s1, double s2, cf_field **out);
void cf_field_set_coefs(cf_field *f, const double *c);
/* A Bernstein series sum c_k B_k^{n-1}(x), x = (s - s1)/(s2 - s1), 1 <= n <= 64 terms (thickness
 * profiles: min c <= f <= max c on [s1, s2]).  cf_field_set_coefs works on it too. */
cf_status cf_field_bernstein(size_t n, const double *c, double s1, double s2, cf_field **out);
/* The n Bernstein basis values B_k^{n-1}(x), k = 0..n-1, at x in [0, 1]. */
void cf_bernstein_basis(size_t n, double x, double *B);
/* The coefficients and interval of a Legendre or Bernstein field (their number; 0 for others). */
size_t cf_field_coefs(const cf_field *f, const double **c, double *s1, double *s2);
/* The first n Legendre coefficients of f(., t) on [s1, s2] (64-point Gauss projection) and the
 * largest deviation of the series from f at the nodes. */
cf_status cf_field_project_legendre(const cf_field *f, double t, size_t n, double s1, double s2,
                                    double *c, double *resid);
/* A deep copy (expressions get their own evaluators, so the copy can live on another thread). */
cf_field *cf_field_clone(const cf_field *f);
void cf_field_free(cf_field *f);
cf_field_kind cf_field_get_kind(const cf_field *f);
/* A number field takes a new value in place (returns 1); other kinds are left alone (0). */
int cf_field_set_const(cf_field *f, double value);
/* Nonzero when the field does not depend on s (a number, or an expression without s). */
int cf_field_is_const_in_s(const cf_field *f);
/* The abscissae of a table (the knots, where the spline's third derivative jumps: the plan
 * splits its quadrature there); 0 for other fields. */
size_t cf_field_knots(const cf_field *f, const double **s);
/* d[0] = f, d[1] = df/ds, d[2] = d2f/ds2 at (s, t).  `order` = 0, 1 or 2 says how many
 * derivatives are needed (the others are left untouched). */
void cf_field_eval(const cf_field *f, double s, double t, int order, double d[3]);

/* ---------------------------------------------------------------- crease */
/* A crease: its arc-length interval, the folded curvature and torsion (T§1), and either the
 * reference curvature kappa0(s) (folding mode) or gamma(s) (design mode, T§2: the reference
 * crease is derived, kappa0 = kappa sin gamma).  The crease owns its fields. */
/* the longest crease (s2 - s1): the reference crease is tabulated on panels of 1/8 */
#define CF_CREASE_MAX_LENGTH 1e4
typedef struct {
  double s1, s2;            /* s1 < s2, s2 - s1 <= CF_CREASE_MAX_LENGTH */
  cf_field *kappa, *tau;    /* folded crease, functions of s and t */
  cf_field *kappa0;         /* reference curvature (folding mode), or NULL */
  cf_field *gamma;          /* design mode, or NULL */
  double start[2];          /* x0(s1) */
  double heading;           /* angle of x0'(s1) in radians */
  double y_start[3];        /* y0(s1) */
  double frame_T[3], frame_p[3]; /* right-handed initial frame; b = T x p */
} cf_crease;

/* Kinematics of the crease at one s (T§2). */
typedef struct {
  double s, t;
  double kappa, dkappa, ddkappa;
  double tau, dtau;
  double kappa0, dkappa0;
  double gamma, dgamma, ddgamma; /* gamma = asin(kappa0/kappa) and its s-derivatives */
  double cg, sg;                 /* cos(gamma) >= 0 and sin(gamma), accurate near the flat state */
} cf_crease_point;

/* Fills p; CF_EKAPPA when |kappa0| > |kappa| (1 + CF_FLAT_TOL), CF_EFLAT when
 * |kappa| - |kappa0| <= CF_FLAT_TOL |kappa| (cos(gamma) <= 1.4e-6: the two tiles coincide to
 * that angle and the rulings are undefined), CF_EINFLECT when kappa = 0, CF_ENONFINITE when a
 * field is not finite. */
#define CF_FLAT_TOL 1e-12
cf_status cf_crease_eval(const cf_crease *c, double s, double t, cf_crease_point *p);
void cf_crease_clear(cf_crease *c); /* frees the fields */

/* Ruling data of surface 1 or 2 at a crease point (T§2, T§3): alpha in the robust atan2
 * form, alpha' = d alpha/ds, a = x0'.e_perp = sin(alpha), b = e'.e_perp = kappa0 - alpha',
 * and |n'|^2. */
typedef struct {
  double alpha, dalpha, a, b, nprime2;
} cf_ruling;
void cf_ruling_eval(const cf_crease_point *p, int surface, cf_ruling *r);

/* L = int_{v1}^{v2} dv / |a + d b v| (T§3) with log1p and the b -> 0 limit.  CF_ECROSS when
 * a + d b v changes sign on [v1, v2] (1 + q <= 0), CF_ETANGENT when a = 0 and v1 = 0. */
cf_status cf_ruling_length_integral(double a, double b, double d, double v1, double v2,
                                    double *L);

/* ---------------------------------------------------------------- reference crease */
/* x0(s), x0'(s) = (cos theta0, sin theta0), theta0 = heading + int kappa0, evaluated in
 * closed form for constant kappa0 and by piecewise Chebyshev integration otherwise. */
typedef struct cf_refcrease cf_refcrease;
cf_status cf_refcrease_alloc(const cf_crease *c, double t, cf_refcrease **out);
/* Rebuild for another time t (only needed in design mode, where kappa0 depends on t). */
cf_status cf_refcrease_update(cf_refcrease *r, const cf_crease *c, double t);
void cf_refcrease_eval(const cf_refcrease *r, double s, double x0[2], double *theta0);
void cf_refcrease_free(cf_refcrease *r);

/* ---------------------------------------------------------------- folded frame */
/* The Frenet frame (T, p, b) and position y0 of the folded crease (T§1).  Three methods
 * behind one interface: the closed-form helix (constant kappa, tau), SUNDIALS CVODES
 * (Adams, fixed-point iteration) and a fixed-step 4th-order Magnus (Lie-group) stepper. */
typedef enum { CF_FRAME_AUTO, CF_FRAME_HELIX, CF_FRAME_CVODES, CF_FRAME_MAGNUS } cf_frame_method;
typedef struct {
  cf_frame_method method; /* AUTO: helix for constant kappa and tau, else CVODES */
  double rtol, atol;      /* CVODES tolerances (default 1e-12, 1e-14) */
  long max_steps;         /* CVODES step limit between outputs (default 100000) */
  double magnus_h;        /* Magnus step (default 1e-3) */
} cf_frame_opts;
void cf_frame_opts_default(cf_frame_opts *o);

typedef struct {
  double y[3], T[3], p[3], b[3];
} cf_frame_point;

typedef struct cf_frame cf_frame;
cf_status cf_frame_alloc(const cf_crease *c, const cf_frame_opts *o, cf_frame **out);
/* The frame at n nondecreasing s values in [s1, s2] at time t. */
cf_status cf_frame_solve(cf_frame *f, double t, size_t n, const double *s, cf_frame_point *out);
/* The method actually used (AUTO resolved), and the number of steps of the last solve. */
cf_frame_method cf_frame_get_method(const cf_frame *f);
long cf_frame_get_steps(const cf_frame *f);
void cf_frame_free(cf_frame *f);
const char *cf_frame_method_name(cf_frame_method m);

/* ---------------------------------------------------------------- boundaries */
/* The outer boundary of a tile in the reference plane: a list of pieces.  The ruling length
 * vtilde(s) is the distance from x0(s) along the ruling to the nearest piece it hits. */
typedef enum {
  CF_PIECE_CIRCLE,   /* center, radius */
  CF_PIECE_LINE,     /* point, direction (an infinite straight line) */
  CF_PIECE_CONSTANT, /* vtilde = length, whatever the geometry */
  CF_PIECE_SEGMENT,  /* from point p to q (a polyline is a list of segments) */
  CF_PIECE_CURVE     /* x(u), y(u) for u in [u1, u2], found by root bracketing */
} cf_piece_kind;

typedef struct {
  cf_piece_kind kind;
  double c[2], r;         /* circle */
  double p[2], q[2];      /* line: point p, direction q; segment: p -> q */
  double length;          /* constant */
  cf_field *x, *y;        /* curve (owned), variable u */
  double u1, u2;
  int samples;            /* curve: samples for root bracketing (default 64) */
  int item, sub;          /* position in the problem file: boundary list item, polyline segment */
} cf_piece;

typedef struct {
  size_t n;
  cf_piece *pieces;
} cf_boundary;
void cf_boundary_clear(cf_boundary *b);

/* The distance v > 0 along the unit direction w from x to the nearest piece, and the index
 * of that piece.  CF_EMISS when no piece is hit. */
cf_status cf_boundary_hit(const cf_boundary *b, const double x[2], const double w[2],
                          double *v, size_t *piece);

/* ---------------------------------------------------------------- problems */
typedef enum { CF_LEFT = 0, CF_RIGHT = 1 } cf_side;
typedef enum { CF_BRANCH_A = 0, CF_BRANCH_B = 1 } cf_branch;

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

void cf_problem_init(cf_problem *p); /* zero fields, defaults for options */
void cf_problem_clear(cf_problem *p);
/* A deep copy (its own fields and evaluators: for another thread). */
cf_status cf_problem_clone(const cf_problem *src, cf_problem *dst);



/* Surface (1 or 2) and direction d (+1 or -1) of a side under a branch (T§2). */
int cf_side_surface(cf_branch branch, cf_side side);
double cf_side_direction(cf_branch branch, cf_side side);
const char *cf_side_name(cf_side side);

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

/* ---------------------------------------------------------------- plans and energies */
typedef struct {
  cf_side side;
  int surface;
  double energy, abserr;
  int panels, evals;      /* quadrature work */
  size_t nkinks;          /* boundary switch points found */
  double margin_rulings;  /* min over the evaluated s of 1 + q (<= 0: rulings cross), or inf */
} cf_tile_energy;

typedef struct {
  cf_tile_energy tile[2];
  double total, abserr;
  cf_status status;       /* CF_OK or the first failure */
  cf_side fail_side;      /* where it failed (when status != CF_OK) */
  double fail_s;
  const char *method;     /* "constant integrand (exact)", "gauss-legendre panels", "gsl qag" */
  double margin_kappa;    /* min over the evaluated s of (|kappa| - |kappa0|)/|kappa| (<= 0: no fold) */
  double margin_kappa_max;/* its max over the evaluated s: 1 - |sin gamma| there, so the largest fold
                           * angle pi - 2|gamma| is pi - 2 asin(1 - margin_kappa_max) */
} cf_energy;

/* A plan owns everything one problem needs to be evaluated many times: quadrature tables,
 * the reference crease, scratch.  The problem must outlive the plan. */
typedef struct cf_plan cf_plan;
cf_status cf_plan_alloc(const cf_problem *p, cf_plan **out);
void cf_plan_free(cf_plan *plan);
/* After the problem changed (cf_param_set): rebuild what the plan derived from it. */
cf_status cf_plan_update(cf_plan *plan);
/* Energies at time t (T§3).  Never returns NaN or inf: a failure is a status in e->status
 * (also returned) with the side and s where it happened. */
cf_status cf_plan_energy(cf_plan *plan, double t, cf_energy *e);

/* The energy at t (into e) and its exact gradient with respect to perturbations of the folded
 * crease, kappa += c P_k(x) (gk, k < nk) and tau += c P_k(x) (gt, k < nt), P_k the Legendre
 * polynomials on [s1, s2] (the states of folding paths): the integrand's partials in kappa,
 * kappa', kappa'', tau, tau' by forward-mode differentiation, integrated on the engine's own
 * panels (src/gradient.c).  CF_EINVAL in design mode (gamma given), for sheet thickness fields,
 * or nk, nt > 64. */
cf_status cf_plan_energy_gradient(cf_plan *plan, double t, size_t nk, size_t nt, double *gk, double *gt, cf_energy *e);

/* The integrand h^3 |n'|^2 L at one s (without Em/24), with vtilde, for tests and outputs. */
cf_status cf_plan_integrand(cf_plan *plan, cf_side side, double s, double t, double *f,
                            double *vt);

/* A point of a tile: reference position x = x0 + v d e and, when fr is not NULL (the folded
 * frame at s), the folded position y = y0 + v d t_sigma and normal n_sigma.  v in [0, vt]. */
typedef struct {
  double x[2], y[3], n[3];
  double vt;              /* ruling length at this s */
  double lambda2;         /* squared curvature of the tile at the point, Lambda^2 */
} cf_tile_point;
cf_status cf_plan_tile_point(cf_plan *plan, cf_side side, double s, double t, double vfrac,
                             const cf_frame_point *fr, cf_tile_point *out);

/* ---------------------------------------------------------------- scans */
/* An axis: a numeric key (cf_param) taking n values a + (b - a) i/(n - 1), the last exactly b. */
typedef struct {
  cf_param param;
  double a, b;
  long n;
} cf_axis;
#define CF_SCAN_MAX_AXES 6

typedef struct {
  int threads;            /* OpenMP threads (0: the OpenMP default) */
  long chunk;             /* points per chunk file (0: chosen from the grid) */
  int resume;             /* keep the finished chunks of an interrupted scan */
  int rank, size;         /* this process computes the chunks c with c % size == rank */
  const char *signature;  /* identifies the scan (problem and axes); checked on resume */
  /* called from one thread now and then with the points done so far by this process */
  void (*progress)(void *data, long done, long total);
  void *progress_data;
} cf_scan_opts;
void cf_scan_opts_default(cf_scan_opts *o);

/* The result of a scan, point i = i0 + n0 (i1 + n1 (i2 + ...)): first axis fastest. */
typedef struct {
  size_t naxes;
  cf_axis axes[CF_SCAN_MAX_AXES];
  long npoints;
  double *x;              /* npoints x naxes axis values */
  int *status;            /* cf_status per point */
  double *energy;         /* npoints x 3: left, right, total (0 where status != CF_OK) */
  double *abserr;         /* npoints */
  double *margin;         /* npoints x 3: 1 + q left, right, (|kappa| - |kappa0|)/|kappa| */
  double *fail_s;         /* npoints: where it failed */
} cf_scan;

/* The value of axis k at index i. */
double cf_axis_value(const cf_axis *ax, long i);
/* Compute this process's chunks of the grid into DIR/chunks/ (each chunk file written
 * atomically; with resume, existing chunks of the same signature are kept). */
cf_status cf_scan_run(const cf_problem *p, size_t naxes, const cf_axis *axes, const cf_scan_opts *o,
                      const char *dir, cf_diag *d);
/* Read every chunk back (all ranks' chunks must exist) into r, and write DIR/scan.csv
 * atomically.  CF_EIO with d->msg when a chunk is missing or belongs to another scan. */
cf_status cf_scan_collect(size_t naxes, const cf_axis *axes, const cf_scan_opts *o, const char *dir,
                          cf_scan *r, cf_diag *d);
void cf_scan_clear(cf_scan *r);
/* The short name of a status in CSV files: ok, kappa, flat, cross, miss, tangent, inflect, ... */
const char *cf_status_name(cf_status st);

/* ---------------------------------------------------------------- folding paths */
/* A path of folded-crease states from a start (the flat sheet unless t_start is given) to the
 * end state (the problem's kappa, tau at t_end, default the problem's t): N interior images
 * joined by a Catmull-Rom spline in the state space; a state is the first modes_kappa and
 * modes_tau Legendre coefficients of kappa(s) and tau(s) on [s1, s2].
 *   barrier:  min z  s.t.  E(q(u_j)) <= z at every sample u_j (epigraph form);
 *   integral: min sum_j w_j E(q(u_j)) |q'(u_j)|_G, Gauss-Legendre nodes in every segment,
 *             |dq|_G^2 = int_{s1}^{s2} (d kappa^2 + d tau^2) ds = sum_k (s2 - s1)/(2k + 1) dc_k^2;
 * subject at every sample (the Gauss nodes of every segment and the images) to
 *   1 + q >= margin_rulings on both tiles,  (|kappa| - |kappa0|)/|kappa| > margin_kappa.
 * Gradients: the energy's exact (cf_plan_energy_gradient), the margins' by central differences in
 * the state (step fd_step, relative), carried to the images through the spline weights exactly. */
typedef enum { CF_PATH_BARRIER, CF_PATH_INTEGRAL } cf_path_objective;
/* Progress coordinates of quasi-static actuation: the distance between the crease's end
 * points, or the fold angle pi - 2|gamma(s)| (the angle between the tiles' normals) at s. */
typedef enum { CF_PROGRESS_END_DISTANCE, CF_PROGRESS_FOLD_ANGLE } cf_progress;
typedef struct {
  cf_path_objective objective;
  int images, modes_kappa, modes_tau, samples;
  double margin_rulings, margin_kappa;
  double self_gap;        /* the crease keeps this distance from itself (negative: 1 % of its length) */
  double tile_gap;        /* >= 0: the tiles, away from the crease, keep this distance at every
                           * sample (an optimiser constraint, costly: a mesh per evaluation);
                           * negative (default): only the re-check, which always requires that
                           * the tiles do not cross */
  const char *algorithm, *local_algorithm; /* NLopt names: LD_SLSQP, LD_CCSAQ, LD_MMA, LN_COBYLA, AUGLAG, GN_ISRES, ... */
  double xtol_rel, ftol_rel, maxtime;
  int maxeval;
  unsigned long seed;
  int recheck;            /* dense re-check: samples per segment (default 32) */
  double fd_step;
  int reference_n;        /* graph-search grid (n x n), two-parameter problems */
  double kappa_lo, kappa_hi, tau_lo, tau_hi; /* bounds on the first coefficients (NaN: derived) */
  int start_t_given;
  double t_start, t_end;  /* t_end NaN: the problem's t */
  cf_progress progress;   /* quasi-static actuation */
  double progress_s;      /* the s of the fold angle */
  double max_fold_angle;  /* a bound on the fold angle pi - 2|gamma(s)| at every s and sample, radians
                           * (NaN: none); in the constraints it joins the kappa margin as
                           * min(margin, margin_kappa + (1 - cos(A/2)) - margin_kappa_max) */
} cf_path_opts;
void cf_path_opts_default(cf_path_opts *o);

typedef struct {
  double u;               /* progress 0..1 along the path */
  double t;               /* fixed paths: the folding time */
  double q[32];           /* the state */
  double E[3];            /* left, right, total (0 where status != CF_OK) */
  double margin_rulings, margin_kappa, margin_self, margin_tiles;
  double force;           /* quasi-static: dE/dc along the steps */
  int status, image;
} cf_path_sample;

typedef struct {
  int modes_kappa, modes_tau, D, images, npts;
  double *pts;            /* npts x D: start, images, end */
  int start_flat, fixed, quasistatic;
  double progress_start, progress_end;
  double start_deviation, end_deviation; /* max |state - its Legendre projection| */
  /* the dense re-check */
  cf_path_sample *samples;
  long nsamples;
  int verified;           /* every re-checked sample folds with the margins */
  double fail_u;
  int fail_status;
  double peak, integral, worst_margin_rulings, worst_margin_kappa, worst_margin_self, worst_margin_tiles;
  /* the optimiser */
  const char *algorithm, *initial, *nlopt_message;
  int nlopt_result, nlopt_evals;
  long energy_evals, check_evals;
  double objective_value, seconds;
  int samples_used;       /* samples per segment after refinement */
  /* the graph-search reference */
  double reference;       /* barrier: minimax Dijkstra; integral: fast marching, extrapolated */
  double reference_err;   /* its difference to the grid of half the resolution */
  double reference_fine;  /* the value on the finest grid */
  double *ref_path;       /* ref_n x 2 */
  int ref_n, ref_grid;
  double ref_box[4];
} cf_path;

cf_status cf_path_optimize(const cf_problem *p, const cf_path_opts *o, cf_path *r, cf_diag *d);
/* Re-check r->pts densely (o->recheck samples per segment) into r->samples. */
cf_status cf_path_check(const cf_problem *p, cf_path *r, const cf_path_opts *o);
/* The problem's own motion kappa(s, t), tau(s, t) for t in [t0, t1] at n samples. */
cf_status cf_path_fixed(const cf_problem *p, double t0, double t1, int n, cf_path *r, cf_diag *d);
/* The exact reference of a two-parameter problem on an n x n grid (o->reference_n):
 * minimax Dijkstra for the barrier, Dijkstra with trapezoid edge costs on 16 neighbours for
 * the integral; r->reference and r->ref_path. */
cf_status cf_path_graph(const cf_problem *p, const cf_path_opts *o, cf_path *r, cf_diag *d);
void cf_path_clear(cf_path *r);
/* Quasi-static actuation: the progress coordinate o->progress is stepped from its value at the
 * start to its value at the end in `steps` steps; at each step the energy is minimised over the
 * state under the constraints and c(q) = c_k (NLopt SLSQP, COBYLA or AUGLAG; warm started from
 * the previous step).  samples[k].t is c_k, .force is dE/dc (central differences along the
 * steps): the curve an experiment would measure. */
cf_status cf_path_quasistatic(const cf_problem *p, const cf_path_opts *o, int steps, cf_path *r, cf_diag *d);
/* A copy of p in the state of the path at progress u in [0, 1] (a fixed path: p itself, at *t). */
cf_status cf_path_state_problem(const cf_problem *p, const cf_path *r, double u, cf_problem *out, double *t);
/* The total energy on an n x n grid of (kappa, tau) over box = {k_lo, k_hi, t_lo, t_hi}; ok: 1
 * feasible, 0 not a fold, 2 a fold outside the margins, 3 the crease meets itself. */
cf_status cf_path_grid(const cf_problem *p, const cf_path_opts *o, const double box[4], int n, double *E, int *ok);
/* Outputs: path.csv, path.json, energy.png (energy against progress), landscape.png (two
 * parameters: the path on the energy map), motion.pvd with frames/frame-NNNN.vtp and .obj. */
cf_status cf_write_path_files(const cf_problem *p, const cf_path *r, const cf_path_opts *o, const char *problem_file,
                              const char *dir, int frames, cf_diag *d);

/* ---------------------------------------------------------------- paths of structures and vertices */
/* A folding path of a group-orbit structure or a Miura vertex through the states of one to six
 * of its numeric keys (cf_param: t, material.*, structure.cell.*, vertex.*), from `from` to `to`
 * (src/kpath.c).  A state is feasible when its cell builds and passes the checks of `energy`
 * (cf_scene_energy).  One key: the states on the segment (the only path).  Two keys: every state
 * of a grid over the box [lo, hi] (nodes per axis o->grid, laid so that the start and the end are
 * nodes an even number of steps apart), the least barrier (minimax Dijkstra) or the least
 * integral of E |dq| (fast marching, Richardson against the grid of every other node: the
 * reference and its error); the integral's path descends the arrival times from the end (the
 * Dijkstra node path when that fails).  Every path is re-checked by the engine at o->recheck
 * states per grid step: the path's value is the trapezoid sum over them (barrier: their max),
 * verified when all are feasible.  The metric |dq|^2 = sum (dq_k / scale_k)^2.  Three keys or
 * more: the string method (o->grid nodes from the straight line between the ends, which must be
 * valid; lo, hi may be NULL or infinite: no box): the integral by L-BFGS on the nodes with the
 * gradient of the trapezoid sum by central differences of the exact energies, re-spaced at equal
 * length between rounds; the barrier by the minimum-energy-path string (the nodes move against
 * the energy's gradient across the path, re-spaced every step). */
#define CF_KPATH_MAX 6     /* keys of a path: 1 (the segment), 2 (a grid), 3..6 (the string method) */
typedef struct {
  cf_path_objective objective;
  int grid;               /* nodes per axis (two keys; default 41), states on the segment (one key; default
                           * 201) or nodes on the string (three keys or more; default 17) */
  int recheck;            /* re-check states per grid step (default 4) */
  double scale[CF_KPATH_MAX]; /* the metric's units per key (default 1) */
  int iterations;         /* the string method's most optimiser evaluations (default 400) */
  int threads;            /* OpenMP threads for the grid (0: all) */
} cf_kpath_opts;
void cf_kpath_opts_default(cf_kpath_opts *o);
typedef struct {
  double u, q[CF_KPATH_MAX], E[3]; /* progress 0..1 (metric length), the keys' values, left/right/total */
  int status;
} cf_kpath_sample;
typedef struct {
  int D;
  cf_param prm[CF_KPATH_MAX];
  double from[CF_KPATH_MAX], to[CF_KPATH_MAX];
  /* the grid (two keys): nx x ny states at a + h (i, j), E (0 where infeasible), status */
  int nx, ny;
  double a[2], h[2];
  double *E;
  int *status;
  int feasible;           /* feasible grid states */
  /* the path: npts x D points from the start to the end, and its re-check */
  int npts;
  double *pts;
  int *graph;             /* the Dijkstra node path (ngraph nodes) */
  int ngraph;
  cf_kpath_sample *samples;
  long nsamples;
  double value, peak, length; /* the objective by the engine along the path; the highest energy; the metric length */
  double reference, reference_err; /* the grid's value (integral: extrapolated) and its error estimate */
  const char *method;     /* "segment", "minimax Dijkstra", "fast marching, descent of the arrival times", ... */
  int verified;
  double fail_u;          /* the first infeasible re-check state (when not verified) */
  int fail_status;
  char fail_why[300];
  long evals;
  double seconds;
} cf_kpath;
/* CF_EINVAL with d->msg for a request that cannot be made (no structure or vertex, keys that are
 * not numbers of it, a start or end outside the box); CF_ENOPATH with d->msg (the state that
 * fails and why) when the start or the end is infeasible or no feasible path joins them. */
cf_status cf_kpath_run(const cf_problem *p, int D, const char *const keys[], const double lo[], const double hi[],
                       const double from[], const double to[], const cf_kpath_opts *o, cf_kpath *r, cf_diag *d);
void cf_kpath_clear(cf_kpath *r);
/* A copy of p in the path's state at progress u (between the re-check states: linear). */
cf_status cf_kpath_state(const cf_problem *p, const cf_kpath *r, double u, cf_problem *out);
/* Outputs: path.csv, path.json, energy.png, landscape.png (two keys: the path on the energy map;
 * one key: the energy against the key), motion.pvd with frames/frame-NNNN.vtp and .obj. */
cf_status cf_write_kpath_files(const cf_problem *p, const cf_kpath *r, const cf_kpath_opts *o, const char *problem_file,
                               const char *dir, int frames, cf_diag *d);

/* ---------------------------------------------------------------- thickness design */
/* Choose the tiles' thickness so that the sheet prefers a folding (T§3: E is linear in h^3 at
 * every quadrature node, so the energies of every state are recorded once as nodes, and each
 * design evaluation is a sum over them with exact gradients).
 *   tile:    one thickness per designed tile;
 *   profile: h(s) = sum c_k B_k(x), Bernstein of `coefs` terms on the crease, constant along each
 *            ruling of the state evaluated (bounds on c are bounds on h);
 *   sheet:   h(x, y) = sum c_ij X^i Y^j, i + j <= `coefs`, X, Y the flat sheet's coordinates
 *            scaled to [-1, 1] over the tile's box (bounds enforced at check points).
 * Goals:
 *   branch:    maximise min over the path of E_other / E_target (or E_other - E_target);
 *   stiffness: least squares of (M_i - T_i)/T_i over targets: the energy (of a tile or the total)
 *              at t_i, or its slope dE/dt (a 4-point central difference, step 1e-3);
 *   profile:   least squares of E(t_k) - E*(t_k) along the path, relative to sum E*^2.
 * Budget: the volume int h dA of the designed tiles over the rulings of the state at t1 (target
 * branch), fixed or bounded. */
typedef enum { CF_HMODEL_TILE, CF_HMODEL_PROFILE, CF_HMODEL_SHEET } cf_hmodel;
typedef enum { CF_GOAL_BRANCH, CF_GOAL_STIFFNESS, CF_GOAL_PROFILE } cf_design_goal;
typedef enum { CF_BUDGET_DEFAULT = -1, CF_BUDGET_NONE = 0, CF_BUDGET_FIXED = 1, CF_BUDGET_MAX = 2 } cf_budget;
#define CF_DESIGN_MAX_TARGETS 32
typedef struct {
  int slope;              /* 0: the energy at t, 1: dE/dt at t */
  int tile;               /* 0 left, 1 right, 2 total */
  double t, value;
} cf_design_target;
typedef struct {
  cf_hmodel model;
  int coefs;              /* profile: Bernstein terms per tile (1..64, default 4); sheet: degree (0..6, default 2) */
  int tiles;              /* designed tiles: bit 0 left, bit 1 right (default both) */
  double h_min, h_max;    /* bounds (NaN: 0.2 and 5 times material.thickness) */
  cf_budget budget;       /* DEFAULT: fixed for the branch goal, none for the others */
  double volume;          /* NaN: the volume of the file's thickness */
  cf_design_goal goal;
  int target;             /* the branch to prefer (branch goal) and of the targets: CF_BRANCH_A, B, or -1: the file's */
  int difference;         /* branch goal: 0 ratio (default), 1 difference */
  double t0, t1;          /* the path: the problem's motion at t0 + (t1 - t0) k/n, k = 1..n */
  int path_n;             /* (t1 NaN: the problem's t; default t0 = 0, n = 16) */
  int ntargets;
  cf_design_target targets[CF_DESIGN_MAX_TARGETS];
  const char *profile;    /* E*(t), an expression in t */
  const char *algorithm;  /* LD_SLSQP (default), LD_MMA, LD_CCSAQ (a fixed budget: one coefficient eliminated) */
  double xtol_rel, ftol_rel, goal_tol;
  int maxeval;
  int nodes;              /* Gauss-Legendre nodes per panel of the recording (0: from the model) */
  double tol;             /* re-check: model and engine agree to tol, relative (default 1e-9) */
} cf_design_opts;
void cf_design_opts_default(cf_design_opts *o);

typedef struct {
  double t;
  cf_branch branch;
  int role;               /* 0 target branch, 1 competing branch, 2 slope helper, 3 energy target */
  double before[3], after[3], model[3]; /* left, right, total: file, designed (engine), design model */
} cf_design_state;

typedef struct {
  const char *model_name, *goal_name;
  int nb;                 /* coefficients per designed tile */
  int designed[2];
  double *coef[2];        /* nb coefficients per designed tile (tile: the thickness) */
  double box[2][4];       /* sheet: cx, rx, cy, ry of X = (x - cx)/rx, Y = (y - cy)/ry */
  char *set[2];           /* the designed thickness as a --set value of tiles.SIDE.thickness */
  double volume_before, volume_after, volume_target;
  double h_lo[2], h_hi[2];/* least and largest designed thickness (dense check) */
  double goal_before, goal_after;  /* branch: the margin; stiffness/profile: the rms relative residual */
  double worst_residual;  /* stiffness: max |M_i - T_i|/|T_i| after */
  double target_model[CF_DESIGN_MAX_TARGETS], target_after[CF_DESIGN_MAX_TARGETS], target_before[CF_DESIGN_MAX_TARGETS];
  cf_design_state *states;
  int nstates;
  double model_error;     /* max relative difference model - engine over the states */
  double gradient_error;  /* exact gradient against central differences at the optimum (relative) */
  int verified;
  char why[512];          /* when not verified, or when the goal is not reached */
  int nlopt_result, nlopt_evals;
  const char *nlopt_message, *algorithm;
  long nodes;             /* recorded quadrature nodes over all states */
  double seconds, seconds_record, seconds_optimize;
} cf_design;

/* CF_EINVAL with d->msg for a request that is infeasible on its face (bounds, budget, targets);
 * CF_EDESIGN when the optimum misses the goal (a branch that stays dearer, a target not reached);
 * a state of the path that is not a fold: its status, with d->msg naming t, the branch and s. */
cf_status cf_design_run(const cf_problem *p, const cf_design_opts *o, cf_design *r, cf_diag *d);
/* A copy of p with the designed thickness. */
cf_status cf_design_apply(const cf_problem *p, const cf_design *r, cf_problem *out);
void cf_design_clear(cf_design *r);
/* DIR/design.json, design.csv, overrides.txt (lines KEY=VALUE for --set-file), thickness.vtp
 * (the flat sheet with the thickness), thickness.png (before and after), energy.png. */
cf_status cf_write_design_files(const cf_problem *p, const cf_design *r, const cf_design_opts *o,
                                const char *problem_file, const char *dir, cf_diag *d);

/* ---------------------------------------------------------------- group orbits (Sec. 4-5) */
/* The first layer of group-orbit structures (issue #7): Euclidean isometries g = (Q|c),
 * x -> Q x + c, their products (Q1|c1)(Q2|c2) = (Q1 Q2|c1 + Q1 c2) and integer powers; screws
 * (R|tau e + (I - R) z); the discreteness of helical groups; the curved Miura vertex condition. */
typedef struct {
  double Q[9]; /* row-major */
  double c[3];
} cf_isometry;
void cf_isometry_identity(cf_isometry *g);
void cf_isometry_compose(const cf_isometry *a, const cf_isometry *b, cf_isometry *out); /* a b: first b */
void cf_isometry_inverse(const cf_isometry *g, cf_isometry *out);
void cf_isometry_power(const cf_isometry *g, long p, cf_isometry *out);                 /* g^p, p in Z */
void cf_isometry_apply(const cf_isometry *g, const double x[3], double y[3]);
double cf_isometry_distance(const cf_isometry *a, const cf_isometry *b);                /* max |entry difference| */
/* The screw: rotation by theta about the axis along e through z, then tau along e. */
cf_status cf_screw(const double e[3], double theta, double tau, const double z[3], cf_isometry *g);
/* Its parameters back (theta in [0, pi], e oriented accordingly, z on the axis nearest the origin);
 * CF_EINVAL for a reflection (det Q = -1). */
cf_status cf_screw_params(const cf_isometry *g, double e[3], double *theta, double *tau, double z[3]);
/* A conformal map (eta R | t) (stored as a cf_isometry with Q = eta R, eta > 0, R in SO(3)):
 * eta = det(Q)^(1/3), R's axis e and angle theta in [0, pi], the fixed point c = (I - Q)^-1 t, so
 * that g = (eta R | (I - eta R) c) as in the paper.  CF_EINVAL when Q is not eta R or eta = 1.
 * (cf_isometry_inverse is for isometries only; powers p >= 0 and products hold for these too.) */
cf_status cf_conformal_params(const cf_isometry *g, double *eta, double e[3], double *theta, double c[3]);
/* A helical group with generators g1, g2 (screws about one axis) is discrete when integers
 * (p*, q*) give p* theta1 + q* theta2 = 2 pi and p* tau1 + q* tau2 = 0 (paper, eq. glob_comp): then
 * g1^p* g2^q* = I and the rolled-up structure closes without a seam.  Searches |p|, |q| <= maxpq;
 * CF_EINVAL with msg when none closes within tol (relative), or the axes differ. */
cf_status cf_helical_discrete(const cf_isometry *g1, const cf_isometry *g2, int maxpq, double tol, int *p, int *q,
                              double *resid, char *msg, size_t len);
/* The second generator's angle and pitch that close the group for a given (p*, q*), q* != 0. */
cf_status cf_helical_close(double theta1, double tau1, int p, int q, double *theta2, double *tau2);
/* Theorem 5.1 at a vertex where n creases meet: resid = max |P1 P2 ... Pn - I|, P_i = I - 2 b_i (x) b_i
 * (b_i the creases' binormals there, normalised here).  CF_EINVAL with msg for odd n or a zero b. */
cf_status cf_miura_vertex(size_t n, const double (*b)[3], double *resid, char *msg, size_t len);

/* ---------------------------------------------------------------- meshes and outputs */
/* A triangulated mesh of both tiles: vertex 0..ns on the crease (shared by the tiles), then
 * each tile's rows v = vt j/nv, j = 1..nv.  Reference and folded coordinates per vertex. */
typedef struct {
  size_t np, nt, ns, nv;
  double *x;        /* 2 np: reference (flat sheet) coordinates */
  double *y;        /* 3 np: folded coordinates */
  double *n;        /* 3 np: folded unit normal (the image of +z) */
  double *lambda;   /* np: curvature Lambda of the tile at the vertex */
  double *density;  /* np: energy density (Em h^3/24) Lambda^2 per unit reference area */
  double *h;        /* np: thickness (at a crease vertex: the left tile's) */
  int *tri;         /* 3 nt */
  int *tri_tile;    /* nt: 0 left, 1 right */
  int valley;       /* the crease is a valley fold (else mountain), seen from +z */
  int ncopy[2];     /* a structure: copies of the cell's layout along its two generators (0: one cell);
                     * copy (p, q) holds the vertices from (q ncopy[0] + p) (ns + 1)(1 + 2 nv) on */
  /* a block mesh (Miura vertices; nblock > 0, the layout above unused): block b is a grid of
   * blk[3b+1] x blk[3b+2] vertices from blk[3b] on, row-major; tri_tile numbers the tiles */
  size_t nblock;
  size_t *blk;
  /* a block mesh of cells meeting smoothly along their sides (a loop cell with axis: smooth): the
   * triangles of cell c are c cell_tris .. (c + 1) cell_tris - 1, and an edge between two cells is
   * no crease ('F' in FOLD, whatever the chords' angle); 0: unknown */
  size_t cell_tris;
} cf_mesh;
/* A block mesh's arrays (np vertices, nt triangles, nblock blocks), zeroed. */
cf_status cf_mesh_alloc_blocks(cf_mesh *m, size_t np, size_t nt, size_t nblock);
/* Unit vertex normals: the triangles' normals summed at their vertices. */
void cf_mesh_normals(cf_mesh *m);

cf_status cf_mesh_build(cf_plan *plan, const cf_problem *p, double t, size_t ns, size_t nv,
                        cf_mesh *m, cf_side *fail_side, double *fail_s);
void cf_mesh_clear(cf_mesh *m);
/* The least distance between the folded tiles away from the crease (rows nearer than
 * band_frac of the ruling length left out), capped at cap (returned when nothing is closer):
 * vertex-to-triangle distances through a spatial hash of cell size cap. */
cf_status cf_mesh_tile_distance(const cf_mesh *m, double band_frac, double cap, double *dist);
/* Exact tests: do two triangles cross (an edge of one through the other)?  Do the two tiles,
 * away from the crease, cross anywhere (1), or not (0); -1: out of memory. */
int cf_triangles_intersect(const double *a0, const double *a1, const double *a2, const double *b0, const double *b1,
                           const double *b2);
int cf_mesh_tiles_intersect(const cf_mesh *m, double band_frac);
/* Whether a folded mesh of several pieces crosses itself: a triangle of one piece through a
 * triangle of another (patch[t]: triangle t's piece: a cell's tile, a vertex's sector), pairs that
 * share a vertex position within tol x the mesh's size skipped (neighbours along creases and at
 * vertices meet there), and pairs whose flat triangles lie within near x their longest flat edge
 * (at a sharp fold the chords of two tiles cross next to a curved crease where the surfaces do
 * not); a 3-D hash of the triangles' boxes.  hit, the first pair's pieces and a point of it. */
cf_status cf_mesh_self_cross(const cf_mesh *m, const int *patch, double tol, double near, int *hit, int pair[2],
                             double where[3]);
double cf_point_triangle_distance(const double p[3], const double a[3], const double b[3], const double c[3]);

/* Writers.  Each writes to a temporary file in the same directory and renames it over
 * `path` only when complete: a failed write never leaves a partial file. */
cf_status cf_write_vtp(const cf_mesh *m, int folded, const char *path);
cf_status cf_write_obj(const cf_mesh *m, const char *path);
cf_status cf_write_fold(const cf_mesh *m, const char *path);
/* A PNG picture through gnuplot: the flat sheet and the folded tiles, coloured by the
 * energy density.  CF_EIO when gnuplot is missing or fails (nothing is left behind). */
cf_status cf_write_shape_png(const cf_mesh *m, const char *title, const char *path);
/* DIR/scan.json: what was scanned (problem, overrides, axes, t, version), the columns of
 * scan.csv, counts per status and the lowest total energy; no times or thread counts, so
 * that equal scans give equal files. */
cf_status cf_write_scan_json(const cf_scan *r, const char *problem, const char *const *sets,
                             size_t nsets, double t, const char *path);
/* Pictures of a scan through gnuplot: 1 axis: DIR/scan.png (energies against the axis, the
 * infeasible points marked by cause); 2 axes: DIR/total.png, left.png, right.png (heat maps
 * with contour lines and a colour bar, the infeasible region masked and labelled by cause).
 * More axes: no pictures (CF_OK).  CF_EIO when gnuplot fails. */
cf_status cf_plot_scan(const cf_scan *r, const char *dir, const char *title);
/* Write `len` bytes atomically (temporary file + rename). */
cf_status cf_write_atomic(const char *path, const char *data, size_t len);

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
  cf_field *phi1;         /* phi1(s) (owned by the problem when read from a file) */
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
  cf_field *X, *Y;        /* (owned by the problem when read from a file) */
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
void cf_tcell_clear(cf_tcell *c);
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

/* Thickness design of a structure or a Miura vertex (src/tdesign.c): one thickness per tile of the
 * unit cell (every copy; scaled conformal copies eta^p thicker) or per sector of the vertex, goals
 * stiffness (o->targets; TILE left = the cell's tile 1 / the sheet left of the vertex, right = tile
 * 2 / right of it) or profile (E*(t) = o->profile at o->t0 + (t1 - t0) k/path_n), bounds
 * o->h_min/h_max, budget none (default)/fixed/max on sum_k h_k (tile k's flat area over the
 * structure); E is exactly linear in h_k^3, so the states are built once with unit thickness and
 * the optimiser works on that model; the result is rebuilt by the engine (model vs engine <= 1e-9).
 * CF_EINVAL with d->msg for a request that cannot be made (a branch goal, another model, no
 * targets), CF_EDESIGN when a state does not build or the targets are not reached. */
typedef struct {
  double t;
  int slope, tile;        /* energy or dE/dt; tile 0, 1 or 2 (total) */
  double target, before, model, after;
} cf_tdesign_row;
typedef struct {
  int K;                  /* designed tiles: a structure's 2 cell tiles, a vertex's n sectors */
  double h[16];           /* their thickness (16 = CF_MIURA_MAX) */
  int nrows;
  cf_tdesign_row *rows;
  double goal_before, goal_after, worst; /* rms relative misfit before/after; the worst after */
  double volume_before, volume_after, volume_target;
  double model_error, gradient_error;
  int verified, evals;
  const char *algorithm, *nlopt_message;
  char why[512];
} cf_tdesign;
cf_status cf_tdesign_run(const cf_problem *p, const cf_design_opts *o, cf_tdesign *r, cf_diag *d);
void cf_tdesign_clear(cf_tdesign *r);
cf_status cf_write_tdesign_files(const cf_tdesign *r, const cf_design_opts *o, const char *problem_file, const char *dir,
                                 int vertex);
/* the designed thicknesses as "h1, h2, ..." */
void cf_tdesign_list(const cf_tdesign *r, char *out, size_t len);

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
  cf_field *X, *Y;                 /* the directrix (owned by the problem when read from a file) */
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
  cf_field *speedf[CF_MIURA_MAX], *bend; /* (owned by the problem when read from a file) */
  double length;
  /* lsheet = 1: a given flat sheet folds.  flatk[k](sigma) is flat crease k's curvature against its
   * arc length (> 0 turning counterclockwise); the bending and the speeds are solved so that the
   * folded creases develop onto these curves (th_k' = c_k flatk[k](sigma_k), c_0 = 1: s is crease
   * 0's arc length), and the fold angle moves the one sheet */
  int lsheet;
  cf_field *flatk[CF_MIURA_MAX];
  cf_field *foldf;                 /* the fold as an expression in t (NULL: lfold[1]); owned by the problem */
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
void cf_miura_clear(cf_miura *m);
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

#ifdef __cplusplus
}
#endif
#endif
