/* The curvefold command-line tool: argument parsing, messages and exit codes; no numerics.
 *
 * Exit codes: 0 success; 1 internal or numerical failure; 2 bad usage or invalid input;
 * 3 the requested state is not an isometric fold. */
#define _POSIX_C_SOURCE 200809L
#include "curvefold.h"
#include "mpi_glue.h"

#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define M_PI_CF 3.14159265358979323846
#include <time.h>
#include <unistd.h>

enum { EXIT_OK = 0, EXIT_INTERNAL = 1, EXIT_USAGE = 2, EXIT_DOMAIN = 3 };
static int json_errors; /* --json: failures also as JSON on stdout (json_error) */
#define MAX_SETS 256
#define MAX_SET_FILES 16
/* a --set-file holds at most MAX_SETS lines of overrides: 1 MiB is far more than they need, and
 * a device or a huge file given by mistake is refused before it fills the memory */
#define MAX_SET_FILE_BYTES (1L << 20)

static const char *usage_main =
    "usage: curvefold COMMAND FILE [options]\n"
    "\n"
    "Curved-tile origami: fold a flat sheet along a curved crease and compute the\n"
    "Kirchhoff bending energy of both tiles exactly; a file may also give a group-orbit\n"
    "structure (helical, circle, translation, conformal, rotation) or a curved Miura vertex (planar\n"
    "creases by reflections, or four space curves whose rulings close into loops: vertex.loops, also\n"
    "as the unit cell of a doubly periodic sheet rolled up by a helical group: vertex.loops.cell) for\n"
    "every command.\n"
    "\n"
    "commands:\n"
    "  energy FILE   print the energy of each tile and the total (or of a structure's cells)\n"
    "  shape FILE    write the flat sheet and folded tiles (VTK .vtp, OBJ, FOLD)\n"
    "  check FILE    validate a problem file\n"
    "  scan FILE     energy landscape over one or more keys (CSV, JSON, PNG)\n"
    "  path FILE     minimum-energy folding path from the flat sheet to the file's state (a\n"
    "                structure or vertex: through the states of one to six of its keys)\n"
    "  design FILE   choose the tiles' thickness so that the sheet prefers a folding (or a\n"
    "                structure meets energy targets)\n"
    "\n"
    "Run 'curvefold COMMAND --help' for a command's options.\n"
    "exit codes: 0 ok, 1 internal/numerical failure, 2 bad usage or input, 3 not an isometric fold\n";

static const char *usage_energy =
    "usage: curvefold energy FILE [--t T] [--set KEY.PATH=VALUE]... [--json]\n"
    "  --t T          folding time (default: the file's t, else 0)\n"
    "  --set K=V      override a value of the file, e.g. --set crease.folded.kappa=2\n"
    "  --json         print one JSON object instead of text (a failure: {\"schema_version\":1,\"error\":{...}})\n";
static const char *usage_shape =
    "usage: curvefold shape FILE [--t T] [--set KEY.PATH=VALUE]... --out DIR [--ns N] [--nv N] [--ascii] [--svg-scale MM]\n"
    "  --out DIR      output folder (created if missing): flat.vtp folded.vtp folded.obj shape.fold\n"
    "                 pattern.svg shape.png (two sheets: sheet-left.fold pattern-left.svg sheet-right.fold\n"
    "                 pattern-right.svg in place of shape.fold and pattern.svg)\n"
    "  --ns N, --nv N mesh divisions along the crease (default 64) and along rulings (default 16)\n"
    "  --ascii        the VTK files as text (default: binary, zlib-compressed; the same values)\n"
    "  --svg-scale MM the cutting pattern(s) at MM millimetres per unit length (default 100)\n"
    "  --t T, --set   as for energy\n";
static const char *usage_scan =
    "usage: curvefold scan FILE --x KEY=A:B:N [--y KEY=A:B:N] [--axis KEY=A:B:N]... --out DIR\n"
    "                      [--t T] [--set KEY.PATH=VALUE]... [--threads N] [--resume] [--quiet]\n"
    "                      [--csv | --no-csv] [--no-plots] [--keep-chunks]\n"
    "  --x, --y, --axis  an axis: a numeric key of the file (or t, the folding time) taking N\n"
    "                    values from A to B; the first axis varies fastest; at most 6 axes\n"
    "  --out DIR         scan.nc (NetCDF-4), scan.json, scan.csv (up to 100000 points), pictures\n"
    "                    (1 axis: scan.png; 2 axes: total.png, left.png, right.png), chunks/ (the\n"
    "                    pieces of an unfinished scan, removed when it is done)\n"
    "  --csv, --no-csv   scan.csv whatever the grid's size, or none\n"
    "  --no-plots        no pictures\n"
    "  --keep-chunks     keep chunks/ after the scan (to --resume it later with more output)\n"
    "  --threads N       OpenMP threads, at most 1024 (default: all cores); under mpirun each runs N\n"
    "  --resume          finish an interrupted scan, keeping its finished chunks\n"
    "  --chunk N         points per chunk file (default: about 1/64 of the grid)\n"
    "  --quiet           no progress bar (it is shown only when stderr is a terminal)\n";
static const char *usage_path =
    "usage: curvefold path FILE --out DIR [options]\n"
    "  the path of least energy from the flat sheet (or --start-t T) to the state of FILE at\n"
    "  its t (or --t T), or with --fixed the file's own motion kappa(s,t), tau(s,t)\n"
    "  --objective barrier|integral  the peak energy (default) or the energy integrated along\n"
    "                    the path's length\n"
    "  --images N        interior images (default 16, at most 1000)\n"
    "  --modes-kappa M, --modes-tau M  Legendre coefficients of kappa(s), tau(s) (default 1)\n"
    "  --samples N       samples per segment for the objective and constraints (default 4;\n"
    "                    doubled while the dense re-check finds a violation)\n"
    "  --algorithm NAME  NLopt algorithm: LD_SLSQP (default), LD_CCSAQ, LD_MMA, LN_COBYLA,\n"
    "                    AUGLAG, GN_ISRES, G_MLSL_LDS, ...; --local-algorithm NAME for\n"
    "                    AUGLAG and MLSL (default LD_MMA); --maxeval N; --seed N\n"
    "  --margin-rulings X  1 + q >= X on every sample (default 0.01)\n"
    "  --margin-kappa X    (|kappa| - |kappa0|)/|kappa| > X (default 0)\n"
    "  --gap-self X      the folded crease keeps X from itself (default 1% of its length)\n"
    "  --gap-tiles X     the tiles keep X from each other away from the crease (an optimiser\n"
    "                    constraint; without it only the re-check, which refuses crossing tiles)\n"
    "  --max-fold-angle DEG  the fold angle pi - 2|gamma(s)| stays below DEG at every s and sample\n"
    "  --kappa-range A:B, --tau-range A:B  bounds on the states' first coefficients (the mean\n"
    "                    kappa and tau; default: the end points' box widened)\n"
    "  --reference N     also solve on an N x N grid (two-parameter problems): minimax Dijkstra\n"
    "                    for the barrier, fast marching for the integral\n"
    "  --fixed           evaluate the file's motion from --t0 (default 0) to t\n"
    "  --quasistatic N   quasi-static actuation in N steps of a progress coordinate: at each\n"
    "                    step the energy is minimised with the coordinate fixed; writes the\n"
    "                    energy and the force dE/dc against it\n"
    "  --progress end-distance|fold-angle:S  the coordinate: the distance between the crease's\n"
    "                    end points (default), or the fold angle pi - 2|gamma| at s = S\n"
    "  --frames N        shape frames of the motion (default 21, at most 2000; 0: none)\n"
    "  --t T, --set K=V  as for energy\n"
    "  structures and vertices: the path through the states of one to six numeric keys\n"
    "  --key KEY=TO | KEY=FROM:TO | KEY=FROM:TO:LO:HI  a key (t, material.*, structure.*,\n"
    "                    vertex.*), from the file's value or FROM to TO; with two keys LO:HI is\n"
    "                    the box searched (default: the start and end and half their distance);\n"
    "                    with three or more (the string method) a bound (default: none)\n"
    "  --grid N          nodes per axis (two keys, default 41), states (one key, default 201) or\n"
    "                    nodes on the string (three keys or more, default 17)\n"
    "  --recheck N       engine states per grid step along the path found (default 4)\n"
    "  --scale S1[,S2,...]  the metric |dq|^2 = sum (dq_k/S_k)^2 (default 1: the keys' units)\n";
static const char *usage_design =
    "usage: curvefold design FILE --out DIR [options]\n"
    "  Choose the thickness of the tiles (E ~ h^3 at every quadrature node, exact gradients, NLopt)\n"
    "  and re-check the result with the engine.\n"
    "  --model M          tile (one thickness per tile, default), profile[:N] (h(s), N Bernstein\n"
    "                     coefficients per tile, default 4), sheet[:P] (h(x, y), degree P, default 2)\n"
    "  --tiles T          left, right or both (default): the tiles designed; the others keep theirs\n"
    "  --h-range A:B      thickness bounds (default 0.2 and 5 times material.thickness)\n"
    "  --volume V         fix the volume int h dA of the designed tiles (default for the branch goal:\n"
    "                     the file's); --volume-max V bounds it; --no-budget drops it\n"
    "  --goal G           branch (default): the target branch cheaper than the other along the path;\n"
    "                     stiffness: --target values; profile: E(t) close to --profile\n"
    "  --target-branch B  A or B, with two sheets also AB or BA (default: the file's branch)\n"
    "  --margin M         ratio (E_other/E_target, default) or difference (E_other - E_target)\n"
    "  --path T0:T1:N     the path: the file's motion at T0 + (T1 - T0) k/N, k = 1..N (default 0:t:16)\n"
    "  --target SPEC      stiffness target KIND[:TILE]@T=VALUE: KIND energy or slope (dE/dt),\n"
    "                     TILE left, right or total (default); e.g. energy:left@1=0.2 (repeatable)\n"
    "  --profile EXPR     the target energy profile E*(t) (an expression in t)\n"
    "  --algorithm NAME   LD_SLSQP (default), LD_MMA, LD_CCSAQ\n"
    "  --maxeval N        NLopt evaluation limit (default 2000)\n"
    "  --goal-tol X       stiffness: largest relative miss of a target (default 1e-6)\n"
    "  --nodes N          Gauss-Legendre nodes per panel of the recorded energies (default: by model)\n"
    "  --t T              the design state (default: the file's t)\n"
    "  --set KEY.PATH=VALUE, --set-file F (one KEY=VALUE per line, as written to DIR/overrides.txt)\n"
    "  Outputs: design.json, design.csv, overrides.txt, thickness.png, thickness.vtp, energy.png\n"
    "  A structure (structure: in FILE): one thickness per cell tile (structure.cell.thickness),\n"
    "  goals stiffness and profile, TILE left/right = the cell's tile 1/2; outputs design.json,\n"
    "  design.csv, overrides.txt (and energy.png for a profile)\n"
    "  Exit codes: 0 designed and verified; 1 the re-check failed; 2 bad input or a request that\n"
    "  cannot be met on its face (budget vs bounds); 3 the goal is not reached, or a state is no fold\n";

static const char *usage_check =
    "usage: curvefold check FILE [--set KEY.PATH=VALUE]... [--json]\n"
    "  validates FILE: keys, types, ranges, expressions; prints a summary\n"
    "  --json         the summary, or the error, as one JSON object on stdout\n";

typedef struct {
  const char *cmd, *file, *out;
  const char *axis[CF_SCAN_MAX_AXES + 1];
  size_t naxis;
  int threads, resume, quiet;
  int csv, no_plots, keep_chunks; /* scan: csv 1 --csv, -1 --no-csv, 0 by the grid's size */
  const char *text;                /* the problem file's bytes, read once (main): parsed, hashed, stored */
  size_t textlen;
  long chunk;
  cf_path_opts po;
  cf_design_opts dopt;
  char *setfile_buf[MAX_SET_FILES]; /* every --set-file's text: its overrides point into it */
  int nsetfiles;
  int fixed, has_t0, frames, has_start_t, quasistatic;
  const char *given[64]; /* the options given but --set, --set-file (at most 64): what a mode does not read is refused */
  int ngiven;
  double t0, start_t;
  const char *sets[MAX_SETS];
  size_t nsets;
  int json, has_t;
  double t;
  long ns, nv;
  int ascii;     /* shape: the VTK files as text */
  double svg_mm; /* shape: the cutting pattern's millimetres per unit length (0: 100) */
  const char *key[CF_KPATH_MAX]; /* path over a structure's or vertex's numeric keys */
  int nkey, grid, recheck;
  double scale[CF_KPATH_MAX];
} args;

static int usage_error(const char *usage, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int usage_error(const char *usage, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "curvefold: ");
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fprintf(stderr, "\n%s", usage);
  return EXIT_USAGE;
}

static int parse_double(const char *s, double *v)
{
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return *s && !*end && !errno && isfinite(*v);
}

static int parse_long(const char *s, long *v)
{
  char *end;
  errno = 0;
  *v = strtol(s, &end, 10);
  return *s && !*end && !errno;
}

/* --set-file F: one KEY.PATH=VALUE per line (blank lines and # comments skipped), what `design`
 * writes to overrides.txt */
static void free_set_files(args *a)
{
  for (int k = 0; k < a->nsetfiles; k++) free(a->setfile_buf[k]);
  a->nsetfiles = 0;
}

static int read_set_file(const char *path, args *a, const char *usage)
{
  if (a->nsetfiles == MAX_SET_FILES) return usage_error(usage, "too many --set-file options (at most %d)", MAX_SET_FILES);
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "curvefold: cannot read --set-file %s: %s\n", path, strerror(errno));
    return EXIT_USAGE;
  }
  struct stat sb;
  if (fstat(fileno(f), &sb) != 0 || S_ISDIR(sb.st_mode)) {
    fclose(f);
    fprintf(stderr, "curvefold: --set-file %s is a folder; expected a file of KEY.PATH=VALUE lines\n", path);
    return EXIT_USAGE;
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  int c, nul = 0;
  while (buf && (c = fgetc(f)) != EOF) {
    if (n >= (size_t)MAX_SET_FILE_BYTES) {
      fclose(f);
      free(buf);
      fprintf(stderr, "curvefold: --set-file %s is larger than 1 MiB; expected at most %d lines KEY.PATH=VALUE\n", path,
              MAX_SETS);
      return EXIT_USAGE;
    }
    if (n + 2 > cap) {
      char *nb = realloc(buf, cap *= 2);
      if (!nb) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = nb;
    }
    if (c == 0 && !nul) nul = (int)n + 1;
    buf[n++] = (char)c;
  }
  int rerr = ferror(f);
  fclose(f);
  if (!buf) return usage_error(usage, "out of memory reading %s", path);
  if (rerr) {
    free(buf);
    fprintf(stderr, "curvefold: cannot read --set-file %s\n", path);
    return EXIT_USAGE;
  }
  if (nul) {
    free(buf);
    fprintf(stderr, "curvefold: --set-file %s has a NUL byte at byte %d; expected text lines KEY.PATH=VALUE\n", path, nul);
    return EXIT_USAGE;
  }
  buf[n] = 0;
  a->setfile_buf[a->nsetfiles++] = buf; /* kept to the end: the overrides point into it */
  int line = 0;
  for (char *p = buf, *next; p && *p; p = next) {
    line++;
    next = strchr(p, '\n');
    if (next) *next++ = 0;
    size_t L = strlen(p);
    while (L && (p[L - 1] == '\r' || p[L - 1] == ' ')) p[--L] = 0;
    while (*p == ' ') p++;
    if (!*p || *p == '#') continue;
    if (!strchr(p, '=')) {
      fprintf(stderr, "%s:%d: \"%s\" is not KEY.PATH=VALUE\n", path, line, p);
      return EXIT_USAGE;
    }
    if (a->nsets == MAX_SETS) return usage_error(usage, "too many --set options (at most %s)", "256");
    a->sets[a->nsets++] = p;
  }
  return -1;
}

static int parse_design_option(int argc, char **argv, int *ip, args *a, const char *usage)
{
  int i = *ip;
  const char *o = argv[i];
  const char *v = i + 1 < argc ? argv[i + 1] : NULL;
  int known = cf_design_opt_known(o + 2);
  if (known == 1) {
    cf_design_opts_set(&a->dopt, o + 2, NULL, NULL, 0);
    return -1;
  }
  if (!v) return usage_error(usage, "%s needs a value", o);
  *ip = i + 1;
  if (known) { /* the library's parser: the same names and messages for a binding (cf_embed_design) */
    char msg[400];
    if (cf_design_opts_set(&a->dopt, o + 2, v, msg, sizeof msg) != CF_OK) return usage_error(usage, "%s", msg);
    return -1;
  }
  if (strcmp(o, "--t") == 0) {
    if (!parse_double(v, &a->t)) return usage_error(usage, "--t needs a finite number, got \"%s\"", v);
    a->has_t = 1;
  } else if (strcmp(o, "--set") == 0) {
    if (!strchr(v, '=')) return usage_error(usage, "--set needs KEY.PATH=VALUE, got \"%s\"", v);
    if (a->nsets == MAX_SETS) return usage_error(usage, "too many --set options (at most %s)", "256");
    a->sets[a->nsets++] = argv[i + 1];
  } else if (strcmp(o, "--help") == 0) {
    fputs(usage, stdout);
    return EXIT_OK; /* no exit(): the caller frees what the arguments read */
  } else {
    return usage_error(usage, "unknown option \"%s\"", o);
  }
  return -1;
}

/* the first of the options in list that was given, else NULL */
static const char *given_any(const args *a, const char *const *list, size_t n)
{
  for (int i = 0; i < a->ngiven; i++)
    for (size_t k = 0; k < n; k++)
      if (strcmp(a->given[i], list[k]) == 0) return a->given[i];
  return NULL;
}
#define GIVEN_ANY(a_, ...) given_any((a_), (const char *const[]){__VA_ARGS__}, sizeof((const char *const[]){__VA_ARGS__}) / sizeof(const char *))
/* the options only a crease's searched path reads (optimised or quasi-static): --fixed and a path
 * over keys read none of them */
#define CREASE_PATH_OPTIONS                                                                                            \
  "--images", "--modes-kappa", "--modes-tau", "--samples", "--algorithm", "--local-algorithm", "--maxeval", "--seed", \
      "--margin-rulings", "--margin-kappa", "--gap-self", "--gap-tiles", "--max-fold-angle", "--kappa-range",        \
      "--tau-range", "--reference", "--quasistatic", "--progress", "--start-t"

static int parse_args(int argc, char **argv, args *a, const char *usage)
{
  for (int i = 2; i < argc; i++) {
    const char *o = argv[i];
    int more = i + 1 < argc;
    /* (the overrides are not a mode's options and may be many: not kept; any other beyond 64 is
     * refused, so that no mode's refusal misses one) */
    if (strncmp(o, "--", 2) == 0 && strcmp(o, "--set") != 0 && strcmp(o, "--set-file") != 0) {
      if (a->ngiven == 64) return usage_error(usage, "more than 64 options besides --set and --set-file%s", "");
      a->given[a->ngiven++] = o;
    }
    if (strcmp(o, "--help") == 0 || strcmp(o, "-h") == 0) {
      fputs(usage, stdout);
      return EXIT_OK; /* no exit(): the caller frees what the arguments read (found by fuzz_cli) */
    } else if (strcmp(o, "--json") == 0 && (a->cmd[0] == 'e' || strcmp(a->cmd, "check") == 0)) {
      a->json = 1;
      json_errors = 1;
    } else if (strcmp(o, "--t") == 0 && strcmp(a->cmd, "check") != 0) {
      if (!more || !parse_double(argv[++i], &a->t))
        return usage_error(usage, "--t needs a finite number, got \"%s\"", more ? argv[i] : "");
      a->has_t = 1;
    } else if (strcmp(o, "--set") == 0) {
      if (!more || !strchr(argv[i + 1], '='))
        return usage_error(usage, "--set needs KEY.PATH=VALUE, got \"%s\"", more ? argv[i + 1] : "");
      if (a->nsets == MAX_SETS) return usage_error(usage, "too many --set options (at most %s)", "256");
      a->sets[a->nsets++] = argv[++i];
    } else if ((strcmp(o, "--x") == 0 || strcmp(o, "--y") == 0 || strcmp(o, "--axis") == 0) &&
               strcmp(a->cmd, "scan") == 0) {
      if (!more) return usage_error(usage, "%s needs KEY=A:B:N", o);
      if (a->naxis == CF_SCAN_MAX_AXES) return usage_error(usage, "at most %d axes", CF_SCAN_MAX_AXES);
      if (strcmp(o, "--y") == 0 && a->naxis == 0)
        return usage_error(usage, "--y needs --x before it%s", "");
      a->axis[a->naxis++] = argv[++i];
    } else if ((strcmp(o, "--threads") == 0 || strcmp(o, "--chunk") == 0) && strcmp(a->cmd, "scan") == 0) {
      long v, hi = o[2] == 't' ? (long)CF_SCAN_MAX_THREADS : 100000000;
      if (!more || !parse_long(argv[++i], &v) || v < 1 || v > hi)
        return usage_error(usage, "%s needs an integer in 1..%ld, got \"%s\"%s", o, hi, more ? argv[i] : "",
                           o[2] == 't' ? " (a thread per core is fastest)" : "");
      if (o[2] == 't') a->threads = (int)v;
      else a->chunk = v;
    } else if (strcmp(o, "--resume") == 0 && strcmp(a->cmd, "scan") == 0) {
      a->resume = 1;
    } else if (strcmp(o, "--quiet") == 0 && strcmp(a->cmd, "scan") == 0) {
      a->quiet = 1;
    } else if ((strcmp(o, "--csv") == 0 || strcmp(o, "--no-csv") == 0) && strcmp(a->cmd, "scan") == 0) {
      a->csv = o[2] == 'c' ? 1 : -1;
    } else if (strcmp(o, "--no-plots") == 0 && strcmp(a->cmd, "scan") == 0) {
      a->no_plots = 1;
    } else if (strcmp(o, "--keep-chunks") == 0 && strcmp(a->cmd, "scan") == 0) {
      a->keep_chunks = 1;
    } else if (strcmp(a->cmd, "path") == 0 && (strcmp(o, "--images") == 0 || strcmp(o, "--modes-kappa") == 0 ||
                                                strcmp(o, "--modes-tau") == 0 || strcmp(o, "--samples") == 0 ||
                                                strcmp(o, "--maxeval") == 0 || strcmp(o, "--reference") == 0 ||
                                                strcmp(o, "--frames") == 0 || strcmp(o, "--seed") == 0)) {
      long v;
      long lo = strcmp(o, "--frames") == 0 || strcmp(o, "--reference") == 0 || strcmp(o, "--seed") == 0 ? 0 : 1;
      long hi = strcmp(o, "--modes-kappa") == 0 || strcmp(o, "--modes-tau") == 0 ? 16
                : strcmp(o, "--samples") == 0                                       ? 64
                : strcmp(o, "--reference") == 0                                     ? 4001
                : strcmp(o, "--images") == 0                                        ? (long)CF_PATH_MAX_IMAGES
                : strcmp(o, "--frames") == 0                                        ? (long)CF_PATH_MAX_FRAMES
                                                                                    : 100000000;
      if (!more || !parse_long(argv[++i], &v) || v < lo || v > hi)
        return usage_error(usage, "%s needs an integer in %ld..%ld, got \"%s\"", o, lo, hi, more ? argv[i] : "");
      /* a reference grid coarser than 21 x 21 cannot resolve a path: 0 (none) or 21..4001 */
      if (strcmp(o, "--reference") == 0 && v > 0 && v < 21)
        return usage_error(usage, "--reference needs 0 (no reference) or a grid of 21..4001 points per axis, got \"%s\"",
                           argv[i]);
      if (strcmp(o, "--images") == 0) a->po.images = (int)v;
      else if (strcmp(o, "--modes-kappa") == 0) a->po.modes_kappa = (int)v;
      else if (strcmp(o, "--modes-tau") == 0) a->po.modes_tau = (int)v;
      else if (strcmp(o, "--samples") == 0) a->po.samples = (int)v;
      else if (strcmp(o, "--maxeval") == 0) a->po.maxeval = (int)v;
      else if (strcmp(o, "--reference") == 0) a->po.reference_n = (int)v;
      else if (strcmp(o, "--frames") == 0) a->frames = (int)v;
      else a->po.seed = (unsigned long)v;
    } else if (strcmp(a->cmd, "path") == 0 && (strcmp(o, "--margin-rulings") == 0 || strcmp(o, "--margin-kappa") == 0 ||
                                                strcmp(o, "--t0") == 0 || strcmp(o, "--start-t") == 0 ||
                                                strcmp(o, "--gap-self") == 0 || strcmp(o, "--gap-tiles") == 0 ||
                                                strcmp(o, "--max-fold-angle") == 0)) {
      double v;
      if (!more || !parse_double(argv[++i], &v))
        return usage_error(usage, "%s needs a finite number, got \"%s\"", o, more ? argv[i] : "");
      if (strcmp(o, "--margin-rulings") == 0) a->po.margin_rulings = v;
      else if (strcmp(o, "--margin-kappa") == 0) a->po.margin_kappa = v;
      else if (strcmp(o, "--t0") == 0) a->t0 = v, a->has_t0 = 1;
      else if (strcmp(o, "--gap-self") == 0) a->po.self_gap = v;
      else if (strcmp(o, "--gap-tiles") == 0) a->po.tile_gap = v;
      else if (strcmp(o, "--max-fold-angle") == 0) {
        if (!(v > 0 && v <= 180)) return usage_error(usage, "--max-fold-angle needs degrees in (0, 180], got %g", v);
        a->po.max_fold_angle = v * 3.14159265358979323846 / 180;
      }
      else a->start_t = v, a->has_start_t = 1;
    } else if (strcmp(a->cmd, "path") == 0 && (strcmp(o, "--objective") == 0 || strcmp(o, "--algorithm") == 0 ||
                                                strcmp(o, "--local-algorithm") == 0)) {
      if (!more) return usage_error(usage, "%s needs a value", o);
      const char *v = argv[++i];
      if (strcmp(o, "--objective") == 0) {
        if (strcmp(v, "barrier") == 0) a->po.objective = CF_PATH_BARRIER;
        else if (strcmp(v, "integral") == 0) a->po.objective = CF_PATH_INTEGRAL;
        else return usage_error(usage, "--objective is barrier or integral, got \"%s\"", v);
      } else if (strcmp(o, "--algorithm") == 0) a->po.algorithm = v;
      else a->po.local_algorithm = v;
    } else if ((strcmp(o, "--kappa-range") == 0 || strcmp(o, "--tau-range") == 0) && strcmp(a->cmd, "path") == 0) {
      const char *v = more ? argv[++i] : "";
      char buf[128];
      snprintf(buf, sizeof buf, "%s", v);
      char *c = strchr(buf, ':');
      double lo, hi;
      if (!c || (*c = 0, !parse_double(buf, &lo)) || !parse_double(c + 1, &hi) || !(lo < hi))
        return usage_error(usage, "%s needs A:B with A < B, got \"%s\"", o, v);
      if (o[2] == 'k') a->po.kappa_lo = lo, a->po.kappa_hi = hi;
      else a->po.tau_lo = lo, a->po.tau_hi = hi;
    } else if (strcmp(o, "--key") == 0 && strcmp(a->cmd, "path") == 0) {
      if (!more || !strchr(argv[i + 1], '='))
        return usage_error(usage, "--key needs KEY=TO, KEY=FROM:TO or KEY=FROM:TO:LO:HI, got \"%s\"", more ? argv[i + 1] : "");
      if (a->nkey == CF_KPATH_MAX) return usage_error(usage, "at most %d --key options", CF_KPATH_MAX);
      a->key[a->nkey++] = argv[++i];
    } else if ((strcmp(o, "--grid") == 0 || strcmp(o, "--recheck") == 0) && strcmp(a->cmd, "path") == 0) {
      long v;
      if (!more || !parse_long(argv[++i], &v) || v < (o[2] == 'g' ? 5 : 1) || v > (o[2] == 'g' ? 2001 : 64))
        return usage_error(usage, "%s needs an integer in %s, got \"%s\"", o, o[2] == 'g' ? "5..2001" : "1..64",
                           more ? argv[i] : "");
      if (o[2] == 'g') a->grid = (int)v;
      else a->recheck = (int)v;
    } else if (strcmp(o, "--scale") == 0 && strcmp(a->cmd, "path") == 0) {
      const char *v = more ? argv[++i] : "";
      char b2[256];
      snprintf(b2, sizeof b2, "%s", v);
      int ns = 0, bad = 0;
      for (char *tok = b2, *nx; tok; tok = nx) {
        nx = strchr(tok, ',');
        if (nx) *nx++ = 0;
        if (ns == CF_KPATH_MAX || !parse_double(tok, &a->scale[ns]) || !(a->scale[ns] > 0)) bad = 1;
        else ns++;
      }
      if (bad) return usage_error(usage, "--scale needs S1[,S2,...] > 0 (at most one per key), got \"%s\"", v);
      for (int k = ns; k < CF_KPATH_MAX; k++) a->scale[k] = 1;
    } else if (strcmp(o, "--quasistatic") == 0 && strcmp(a->cmd, "path") == 0) {
      long v;
      if (!more || !parse_long(argv[++i], &v) || v < 2 || v > 100000)
        return usage_error(usage, "--quasistatic needs a number of steps in 2..100000, got \"%s\"", more ? argv[i] : "");
      a->quasistatic = (int)v;
    } else if (strcmp(o, "--progress") == 0 && strcmp(a->cmd, "path") == 0) {
      const char *v = more ? argv[++i] : "";
      if (strcmp(v, "end-distance") == 0) a->po.progress = CF_PROGRESS_END_DISTANCE;
      else if (strncmp(v, "fold-angle:", 11) == 0 && parse_double(v + 11, &a->po.progress_s))
        a->po.progress = CF_PROGRESS_FOLD_ANGLE;
      else return usage_error(usage, "--progress is end-distance or fold-angle:S, got \"%s\"", v);
    } else if (strcmp(o, "--fixed") == 0 && strcmp(a->cmd, "path") == 0) {
      a->fixed = 1;
    } else if (strcmp(o, "--set-file") == 0) {
      if (!more) return usage_error(usage, "--set-file needs a file%s", "");
      int rc = read_set_file(argv[++i], a, usage);
      if (rc >= 0) return rc;
    } else if (strcmp(a->cmd, "design") == 0 && strncmp(o, "--", 2) == 0 && strcmp(o, "--out") != 0) {
      int rc = parse_design_option(argc, argv, &i, a, usage);
      if (rc >= 0) return rc;
    } else if (strcmp(o, "--out") == 0 && (a->cmd[0] == 's' || strcmp(a->cmd, "path") == 0 || strcmp(a->cmd, "design") == 0)) {
      if (!more) return usage_error(usage, "--out needs a folder%s", "");
      a->out = argv[++i];
      /* an unset shell variable gives "": that would write into the root folder */
      if (a->out[0] == 0) return usage_error(usage, "--out is empty; expected a folder name%s", "");
      for (const char *c = a->out; *c; c++)
        if ((unsigned char)*c < 0x20 || *c == 0x7f)
          return usage_error(usage, "--out has a control character (byte 0x%02x at position %d); expected a folder name "
                             "without newlines or other control characters", (unsigned)(unsigned char)*c, (int)(c - a->out) + 1);
    } else if (strcmp(o, "--ascii") == 0 && strcmp(a->cmd, "shape") == 0) {
      a->ascii = 1;
    } else if (strcmp(o, "--svg-scale") == 0 && strcmp(a->cmd, "shape") == 0) {
      if (!more || !parse_double(argv[++i], &a->svg_mm) || !(a->svg_mm > 0) || a->svg_mm > 1e6)
        return usage_error(usage, "--svg-scale needs millimetres per unit length in (0, 1e6], got \"%s\"", more ? argv[i] : "");
    } else if ((strcmp(o, "--ns") == 0 || strcmp(o, "--nv") == 0) && strcmp(a->cmd, "shape") == 0) {
      long *dst = o[3] == 's' ? &a->ns : &a->nv;
      if (!more || !parse_long(argv[++i], dst) || *dst < 1 || *dst > 10000)
        return usage_error(usage, "--ns/--nv need an integer in 1..10000, got \"%s\"", more ? argv[i] : "");
      if (a->ns > 0 && a->nv > 0 && a->ns * a->nv > CF_MESH_MAX_CELLS)
        return usage_error(usage, "--ns %ld --nv %ld is a mesh of %ld cells per tile, more than %ld (about 200 bytes "
                           "each in every file); expected fewer divisions", a->ns, a->nv, a->ns * a->nv, CF_MESH_MAX_CELLS);
    } else if (o[0] == '-' && o[1] != 0) {
      return usage_error(usage, "unknown option \"%s\"", o);
    } else if (!a->file) {
      a->file = o;
    } else {
      return usage_error(usage, "unexpected argument \"%s\"", o);
    }
  }
  if (!a->file) return usage_error(usage, "missing the problem FILE%s", "");
  return -1;
}

/* --json (energy, check): failures are also one JSON object on stdout, for the scripts that read
 * it: {"schema_version": 1, "error": {"code", "exit", "message", "file", "line", "column", "key",
 * "side", "s"}} (line, column 0 where unknown; side and s where a fold fails) */
static void json_str(const char *s)
{
  char *q = cf_json_quote(s); /* the library's escaping: the same in every JSON */
  fputs(q ? q : "\"\"", stdout);
  free(q);
}

static void json_error(cf_status code, int exit_code, const char *message, const char *file, int line, int col,
                       const char *key, const char *side, double s)
{
  if (!json_errors) return;
  printf("{\"schema_version\":1,\"error\":{\"code\":");
  json_str(cf_status_name(code));
  printf(",\"exit\":%d,\"message\":", exit_code);
  json_str(message);
  printf(",\"file\":");
  json_str(file ? file : "");
  printf(",\"line\":%d,\"column\":%d,\"key\":", line, col);
  json_str(key ? key : "");
  if (side) {
    printf(",\"side\":");
    json_str(side);
    printf(",\"s\":%.17g", s);
  }
  printf("}}\n");
}

static int report_input(const cf_diag *d, cf_status st)
{
  if (st == CF_ENOMEM) {
    fprintf(stderr, "curvefold: out of memory\n");
    json_error(st, EXIT_INTERNAL, "out of memory", d->file, 0, 0, NULL, NULL, 0);
    return EXIT_INTERNAL;
  }
  json_error(st, EXIT_USAGE, d->msg, d->file, d->line, d->col, d->key, NULL, 0);
  if (d->line > 0)
    fprintf(stderr, "%s:%d:%d: %s", d->file, d->line, d->col, d->msg);
  else
    fprintf(stderr, "%s: %s", d->file, d->msg);
  if (d->key[0] && !strstr(d->msg, d->key)) fprintf(stderr, " (key %s)", d->key);
  fprintf(stderr, "\n");
  return EXIT_USAGE;
}

static int report_energy_failure_text(const char *file, const cf_energy *e);
static int report_energy_failure(const char *file, const cf_energy *e)
{
  int rc = report_energy_failure_text(file, e);
  char msg[256];
  snprintf(msg, sizeof msg, "%s", cf_strerror(e->status));
  json_error(e->status, rc, msg, file, 0, 0, NULL, cf_side_name(e->fail_side), e->fail_s);
  return rc;
}

static int report_energy_failure_text(const char *file, const cf_energy *e)
{
  cf_status st = e->status;
  if (cf_status_is_domain(st)) {
    fprintf(stderr, "%s: not an isometric fold: %s, in the %s tile at s=%.17g\n", file,
            cf_strerror(st), cf_side_name(e->fail_side), e->fail_s);
    return EXIT_DOMAIN;
  }
  if (st == CF_EINVAL) {
    fprintf(stderr, "%s: invalid value in the %s tile at s=%.17g: the thickness is <= 0 there (on the crease "
            "or, for a sheet field, somewhere along the ruling from it); expected h > 0\n", file,
            cf_side_name(e->fail_side), e->fail_s);
    return EXIT_USAGE;
  }
  if (st == CF_ENONFINITE) {
    fprintf(stderr, "%s: a value is not finite (NaN or inf) in the %s tile from s=%.17g: a field of the problem is not "
            "finite there, or the energy is beyond doubles (material.modulus x thickness^3 too large); expected "
            "expressions that are finite on the crease and values in range\n",
            file, cf_side_name(e->fail_side), e->fail_s);
    return EXIT_USAGE;
  }
  fprintf(stderr, "%s: numerical failure: %s, in the %s tile at s=%.17g\n", file, cf_strerror(st),
          cf_side_name(e->fail_side), e->fail_s);
  return EXIT_INTERNAL;
}

static int cmd_energy(const args *a, cf_problem *p, cf_plan *plan)
{
  double t = a->has_t ? a->t : p->t;
  cf_energy e;
  cf_plan_energy(plan, t, &e);
  if (e.status != CF_OK) return report_energy_failure(a->file, &e);
  if (a->json) {
    char json[4096];
    if (cf_energy_json(p, &e, t, json, sizeof json) != CF_OK) return EXIT_INTERNAL;
    printf("%s\n", json);
  } else {
    printf("problem: %s  t = %.17g  branch %s  method: %s\n", a->file, t, cf_branch_name(p->branch), e.method);
    for (int i = 0; i < 2; i++)
      printf("%-5s tile (surface %d): energy %.17g  +- %.2g\n", cf_side_name(e.tile[i].side),
             e.tile[i].surface, e.tile[i].energy, e.tile[i].abserr);
    printf("total: %.17g  +- %.2g\n", e.total, e.abserr);
    for (size_t k = 0; k < e.nstraight; k++)
      printf("straight segment: s in [%.17g, %.17g], planar tiles, energy 0\n", e.straight[k][0], e.straight[k][1]);
    if (p->tile[0].h || p->tile[0].hx || p->tile[1].h || p->tile[1].hx)
      printf("thickness: left %s; right %s\n", cf_tile_thickness_model(&p->tile[0]), cf_tile_thickness_model(&p->tile[1]));
  }
  return EXIT_OK;
}

/* mkdir -p: every missing parent of the output folder */
static int mkdir_p(const char *path)
{
  char buf[4096];
  size_t n = strlen(path);
  if (n == 0 || n >= sizeof buf) {
    errno = ENAMETOOLONG;
    return -1;
  }
  memcpy(buf, path, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] == '/' || buf[i] == 0) {
      char c = buf[i];
      buf[i] = 0;
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
      buf[i] = c;
    }
  }
  struct stat st;
  if (stat(path, &st) != 0) return -1;
  if (!S_ISDIR(st.st_mode)) {
    errno = ENOTDIR;
    return -1;
  }
  return 0;
}

static int cmd_shape(const args *a, cf_problem *p, cf_plan *plan)
{
  if (!a->out) return usage_error(usage_shape, "shape needs --out DIR%s", "");
  double t = a->has_t ? a->t : p->t;
  /* the energy first: it checks the whole fold (both ends, every node) before any file */
  cf_energy e;
  cf_plan_energy(plan, t, &e);
  if (e.status != CF_OK) return report_energy_failure(a->file, &e);
  if (mkdir_p(a->out) != 0) {
    fprintf(stderr, "curvefold: cannot create the folder %s: %s\n", a->out, strerror(errno));
    return EXIT_USAGE;
  }
  cf_mesh m;
  cf_side fs = CF_LEFT;
  double fsv = 0;
  cf_status st = cf_mesh_build(plan, p, t, (size_t)(a->ns ? a->ns : 64), (size_t)(a->nv ? a->nv : 16),
                               &m, &fs, &fsv);
  if (st != CF_OK) {
    if (cf_status_is_domain(st)) {
      fprintf(stderr, "%s: not an isometric fold: %s, in the %s tile at s=%.17g\n", a->file,
              cf_strerror(st), cf_side_name(fs), fsv);
      return EXIT_DOMAIN;
    }
    fprintf(stderr, "%s: cannot build the folded shape: %s\n", a->file, cf_strerror(st));
    return EXIT_INTERNAL;
  }
  /* two sheets: a crease pattern and a cutting file per sheet (FOLD holds one sheet), each tile's
   * mesh on its own sheet; the joined folded form is in folded.vtp and folded.obj */
  int two = cf_crease_two_sheets(&p->crease);
  const char *names[7] = {"flat.vtp", "folded.vtp", "folded.obj", "shape.fold", "pattern.svg", NULL, NULL};
  if (two) names[3] = "sheet-left.fold", names[4] = "pattern-left.svg", names[5] = "sheet-right.fold", names[6] = "pattern-right.svg";
  cf_mesh sheet[2];
  memset(sheet, 0, sizeof sheet);
  int rc = EXIT_OK;
  for (int k = 0; k < 2 && two && rc == EXIT_OK; k++)
    if (cf_mesh_tile(&m, k, &sheet[k]) != CF_OK) rc = EXIT_INTERNAL;
  for (int i = 0; i < 7 && names[i] && rc == EXIT_OK; i++) {
    size_t len = strlen(a->out) + strlen(names[i]) + 2;
    char *path = malloc(len);
    if (!path) {
      rc = EXIT_INTERNAL;
      break;
    }
    snprintf(path, len, "%s/%s", a->out, names[i]);
    const cf_mesh *mf = two ? &sheet[i >= 5] : &m; /* the crease pattern's mesh */
    st = i == 0   ? cf_write_vtp_format(&m, 0, a->ascii, path)
         : i == 1 ? cf_write_vtp_format(&m, 1, a->ascii, path)
         : i == 2 ? cf_write_obj(&m, path)
         : (i == 3 || i == 5) ? cf_write_fold(mf, path)
                  : cf_write_svg(mf, a->svg_mm > 0 ? a->svg_mm : 100, path);
    if (st != CF_OK) {
      fprintf(stderr, "curvefold: cannot write %s: %s\n", path, cf_strerror(st));
      rc = EXIT_INTERNAL;
    } else {
      printf("wrote %s\n", path);
    }
    free(path);
  }
  if (rc == EXIT_OK) {
    size_t len = strlen(a->out) + 16;
    char *path = malloc(len), title[160];
    if (path) {
      snprintf(path, len, "%s/shape.png", a->out);
      snprintf(title, sizeof title, "%s  t = %g  total energy %.6g", a->file, t, e.total);
      if (cf_write_shape_png(&m, title, path) == CF_OK)
        printf("wrote %s\n", path);
      else
        fprintf(stderr, "curvefold: warning: no picture %s (gnuplot missing or failed)\n", path);
      free(path);
    }
  }
  cf_mesh_clear(&m);
  cf_mesh_clear(&sheet[0]);
  cf_mesh_clear(&sheet[1]);
  if (rc == EXIT_OK)
    printf("energy: left %.17g  right %.17g  total %.17g  (%s crease)\n", e.tile[0].energy,
           e.tile[1].energy, e.total, m.valley ? "valley" : "mountain");
  return rc;
}

/* ---------------------------------------------------------------- scan */
typedef struct {
  double start, last;
  int tty;
} progress;

static double now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void show_progress(void *data, long done, long total)
{
  progress *pr = data;
  double t = now_s();
  if (!pr->tty || (t - pr->last < 0.1 && done < total)) return;
  pr->last = t;
  double el = t - pr->start, rate = el > 0 ? (double)done / el : 0;
  int w = 30, fill = total > 0 ? (int)((double)w * (double)done / (double)total) : w;
  char bar[32];
  for (int i = 0; i < w; i++) bar[i] = i < fill ? '#' : '.';
  bar[w] = 0;
  fprintf(stderr, "\rscan [%s] %3d%% %ld/%ld points, %.3g points/s, %.0f s left ", bar,
          total > 0 ? (int)(100.0 * (double)done / (double)total) : 100, done, total, rate,
          rate > 0 ? (double)(total - done) / rate : 0.0);
  if (done >= total) fprintf(stderr, "\n");
  fflush(stderr);
}

/* KEY=A:B:N */
static int parse_axis(const char *spec, const cf_problem *p, cf_axis *ax, char *msg, size_t len)
{
  const char *eq = strchr(spec, '=');
  if (!eq || eq == spec) {
    snprintf(msg, len, "axis \"%s\" is not KEY=A:B:N", spec);
    return 0;
  }
  char key[160];
  size_t kl = (size_t)(eq - spec);
  if (kl >= sizeof key) {
    snprintf(msg, len, "axis key too long in \"%s\"", spec);
    return 0;
  }
  memcpy(key, spec, kl);
  key[kl] = 0;
  char range[256];
  snprintf(range, sizeof range, "%s", eq + 1);
  char *c1 = strchr(range, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
  if (!c1 || !c2 || strchr(c2 + 1, ':')) {
    snprintf(msg, len, "axis \"%s\": the range \"%s\" is not A:B:N", spec, eq + 1);
    return 0;
  }
  *c1 = *c2 = 0;
  long n;
  if (!parse_double(range, &ax->a) || !parse_double(c1 + 1, &ax->b)) {
    snprintf(msg, len, "axis \"%s\": A and B must be finite numbers", spec);
    return 0;
  }
  if (!parse_long(c2 + 1, &n) || n < 1 || n > 100000000) {
    snprintf(msg, len, "axis \"%s\": N must be an integer >= 1", spec);
    return 0;
  }
  ax->n = n;
  if (n > 1 && ax->a > ax->b) {
    snprintf(msg, len, "axis \"%s\": A > B; expected A <= B (or N = 1)", spec);
    return 0;
  }
  cf_diag d;
  if (cf_param_resolve(p, key, &ax->param, &d) != CF_OK) {
    snprintf(msg, len, "axis \"%s\": %s", spec, d.msg);
    return 0;
  }
  for (long i = 0; i < n; i++) {
    char why[300];
    if (cf_param_check(&ax->param, cf_axis_value(ax, i), why, sizeof why) != CF_OK) {
      snprintf(msg, len, "axis \"%s\": %s", spec, why);
      return 0;
    }
  }
  return 1;
}

static unsigned long long bytes_hash(const char *b, size_t n)
{
  unsigned long long h = 1469598103934665603ULL;
  for (size_t i = 0; i < n; i++) {
    h ^= (unsigned char)b[i];
    h *= 1099511628211ULL;
  }
  return h;
}

static int scan_locked(const args *a, cf_problem *p, cf_axis *axes, const cf_scan_opts *o_in, int rank, int size,
                       progress *ppr);

static int cmd_scan(const args *a, cf_problem *p, int rank, int size)
{
  if (!a->out) return usage_error(usage_scan, "scan needs --out DIR%s", "");
  if (a->naxis == 0) return usage_error(usage_scan, "scan needs at least one axis (--x KEY=A:B:N)%s", "");
  if (a->has_t) p->t = a->t;
  cf_axis axes[CF_SCAN_MAX_AXES];
  double npts = 1;
  for (size_t k = 0; k < a->naxis; k++) {
    char msg[700];
    if (!parse_axis(a->axis[k], p, &axes[k], msg, sizeof msg)) {
      if (rank == 0) fprintf(stderr, "curvefold: %s\n", msg);
      return EXIT_USAGE;
    }
    for (size_t j = 0; j < k; j++)
      if (strcmp(axes[j].param.path, axes[k].param.path) == 0) {
        if (rank == 0) fprintf(stderr, "curvefold: axis key %s is given twice\n", axes[k].param.path);
        return EXIT_USAGE;
      }
    npts *= (double)axes[k].n;
  }
  if (npts > (double)CF_SCAN_MAX_POINTS) {
    if (rank == 0) fprintf(stderr, "curvefold: %.0f points is more than a scan holds (5e7)\n", npts);
    return EXIT_USAGE;
  }
  /* the scan's identity: the version, the problem file's bytes (those parsed, never a second read:
   * a pipe reads once), the overrides, the axes, t -- whole, however long (a cut identity once let
   * --resume take another scan's chunks) */
  size_t cap = strlen(a->file) + 128 + 64 * (a->naxis + 1);
  for (size_t i = 0; i < a->nsets; i++) cap += strlen(a->sets[i]) + 8;
  for (size_t k = 0; k < a->naxis; k++) cap += strnlen(axes[k].param.path, sizeof axes[k].param.path);
  char *sig = malloc(cap);
  if (!sig) return EXIT_INTERNAL;
  size_t n = (size_t)snprintf(sig, cap, "%s|%s|%016llx|t=%.17g", CF_VERSION, a->file, bytes_hash(a->text, a->textlen),
                              p->t);
  for (size_t i = 0; i < a->nsets && n < cap; i++) n += (size_t)snprintf(sig + n, cap - n, "|set %s", a->sets[i]);
  for (size_t k = 0; k < a->naxis && n < cap; k++)
    n += (size_t)snprintf(sig + n, cap - n, "|axis %s %.17g %.17g %ld", axes[k].param.path, axes[k].a, axes[k].b,
                          axes[k].n);
  if (n >= cap) { /* cannot happen: cap counts every part */
    free(sig);
    return EXIT_INTERNAL;
  }
  cf_scan_opts o;
  cf_scan_opts_default(&o);
  o.threads = a->threads;
  o.chunk = a->chunk;
  o.resume = a->resume;
  o.rank = rank;
  o.size = size;
  o.signature = sig;
  progress pr = {now_s(), 0, !a->quiet && isatty(2) && rank == 0};
  o.progress = show_progress;
  o.progress_data = &pr;
  cf_diag d;
  /* one scan per folder: rank 0 holds the folder's lock until the last file is written; every
   * process learns whether it got it before any writes a chunk */
  int lock = -1, lcode = EXIT_OK;
  if (rank == 0) {
    if (mkdir_p(a->out) != 0) {
      fprintf(stderr, "curvefold: cannot create the folder %s: %s\n", a->out, strerror(errno));
      lcode = EXIT_USAGE;
    } else {
      cf_status ls = cf_scan_lock(a->out, &lock, &d);
      if (ls != CF_OK) {
        fprintf(stderr, "curvefold: scan refused: %s: %s\n", d.file, d.msg);
        lcode = ls == CF_EINVAL ? EXIT_USAGE : EXIT_INTERNAL;
      }
    }
  }
  lcode = cf_mpi_worst(lcode);
  if (lcode != EXIT_OK) {
    cf_scan_unlock(lock);
    free(sig);
    return lcode;
  }
  int rc = scan_locked(a, p, axes, &o, rank, size, &pr);
  cf_scan_unlock(lock);
  free(sig);
  return rc;
}

/* After the points: the phase the scan is in, on the progress line (a terminal only) */
static void show_phase(const progress *pr, const char *what)
{
  if (!pr->tty) return;
  fprintf(stderr, "\rscan: %s (%.1f s)\033[K", what, now_s() - pr->start);
  fflush(stderr);
}

/* scan.csv by default up to this many points (about 15 MB): a file a spreadsheet or an editor
 * opens; beyond it, formatting the text costs more than the energies, and scan.nc holds the same
 * values (--csv writes it anyway) */
#define CSV_DEFAULT_MAX 100000L

/* One process's scan streams: its points go into r and scan.nc as each chunk is computed (or kept on
 * resume), so no merge follows and scan.nc's writeback runs while the points are computed. */
typedef struct {
  const args *a;
  cf_scan *r;
  double t;
  const char *text; /* the problem's text for scan.nc, or NULL */
  cf_scan_nc *nc;
  char why[300]; /* scan.nc's failure to begin */
  int put_failed; /* a write into it failed */
} scan_sink;

static int sink_begin(void *data)
{
  scan_sink *k = data;
  char path[4200];
  snprintf(path, sizeof path, "%s/scan.nc", k->a->out);
  return cf_scan_nc_begin(k->r, k->a->file, k->text, k->a->sets, k->a->nsets, k->t, path, &k->nc, k->why,
                          sizeof k->why) != CF_OK;
}

static int sink_put(void *data, long first, long count, const int *status, const double *E, const double *abserr,
                    const double *margin, const double *fail_s)
{
  scan_sink *k = data; /* (the points are in k->r already: o.into) */
  if (cf_scan_nc_put(k->nc, first, count, status, E, abserr, margin, fail_s) == CF_OK) return 0;
#ifdef _OPENMP
#pragma omp atomic write
#endif
  k->put_failed = 1;
  return 1;
}

/* the scan itself, its folder locked */
static int scan_locked(const args *a, cf_problem *p, cf_axis *axes, const cf_scan_opts *o_in, int rank, int size,
                       progress *ppr)
{
  cf_scan_opts o = *o_in;
  cf_diag d;
  memset(&d, 0, sizeof d);
  /* the problem's text as parsed, when it is text (no NUL byte) and at most 1 MB: an attribute */
  const char *text = a->text && a->textlen <= (1u << 20) && !memchr(a->text, 0, a->textlen) ? a->text : NULL;
  cf_scan r;
  memset(&r, 0, sizeof r);
  scan_sink sk = {a, &r, p->t, text, NULL, "", 0};
  int stream = size == 1;
  if (stream) {
    cf_status as = cf_scan_alloc(a->naxis, axes, &r);
    if (as != CF_OK) {
      fprintf(stderr, "curvefold: scan failed: %s: %s\n", a->out, cf_strerror(as));
      return EXIT_INTERNAL;
    }
    o.sink_begin = sink_begin, o.sink_put = sink_put, o.sink_data = &sk, o.into = &r;
  }
  char path[4200], why[300];
  cf_status st = cf_scan_run(p, a->naxis, axes, &o, a->out, &d);
  int code = st == CF_OK ? EXIT_OK : st == CF_EINVAL ? EXIT_USAGE : EXIT_INTERNAL;
  if (st != CF_OK && stream) {
    /* scan.nc's temporary goes; when it was scan.nc that could not be written, that is the error */
    int ncfail = sk.why[0] || sk.put_failed;
    why[0] = 0;
    cf_scan_nc_end(sk.nc, ncfail, why, sizeof why); /* (with ok = 1 after a failed write: its reason, nothing renamed) */
    if (ncfail) {
      if (ppr->tty) fprintf(stderr, "\n");
      fprintf(stderr, "curvefold: cannot write %s/scan.nc: %s\n", a->out, sk.why[0] ? sk.why : why[0] ? why : "(unknown)");
      cf_scan_clear(&r);
      return EXIT_INTERNAL;
    }
  }
  if (st != CF_OK) fprintf(stderr, "curvefold: scan failed: %s: %s\n", d.file[0] ? d.file : a->out, d.msg[0] ? d.msg : cf_strerror(st));
  code = cf_mpi_worst(code); /* every process has written its chunks */
  if (code != EXIT_OK || rank != 0) {
    cf_scan_clear(&r);
    return code;
  }
  if (!stream) {
    show_phase(ppr, "merging the chunks");
    st = cf_scan_collect(a->naxis, axes, &o, a->out, &r, &d);
    if (st != CF_OK) {
      if (ppr->tty) fprintf(stderr, "\n");
      fprintf(stderr, "curvefold: %s: %s\n", d.file, d.msg);
      return EXIT_INTERNAL;
    }
  }
  char files[200] = "scan.nc, scan.json";
  /* the pictures first: gnuplot draws them while scan.nc and scan.csv are written */
  /* the title says which motion: the file's own over t (with the overrides that change it), or the
   * state at the file's t with the axes' keys varied */
  char title[300];
  int t_axis = 0;
  for (size_t k = 0; k < a->naxis; k++) t_axis |= strcmp(axes[k].param.path, "t") == 0;
  int tl = t_axis ? snprintf(title, sizeof title, "%s: the motion it defines, over t", a->file)
                  : snprintf(title, sizeof title, "%s  (t = %g)", a->file, p->t);
  for (size_t i = 0; i < a->nsets && tl > 0 && (size_t)tl < sizeof title; i++)
    tl += snprintf(title + tl, sizeof title - (size_t)tl, "%s%s", i ? ", " : "; --set ", a->sets[i]);
  cf_plot_job *pj = NULL;
  cf_status ps = CF_OK;
  if (!a->no_plots && r.naxes <= 2) {
    show_phase(ppr, "drawing the pictures");
    ps = cf_plot_scan_start(&r, a->out, title, a->threads, &pj);
  }
  snprintf(path, sizeof path, "%s/scan.nc", a->out);
  show_phase(ppr, "writing scan.nc");
  st = stream ? cf_scan_nc_end(sk.nc, 1, why, sizeof why)
              : cf_write_scan_nc(&r, a->file, text, a->sets, a->nsets, p->t, path, why, sizeof why);
  int csv = a->csv > 0 || (a->csv == 0 && r.npoints <= CSV_DEFAULT_MAX);
  if (st == CF_OK && csv) {
    show_phase(ppr, "writing scan.csv");
    snprintf(path, sizeof path, "%s/scan.csv", a->out);
    why[0] = 0;
    st = cf_write_scan_csv(&r, path, o.threads);
    strcat(files, ", scan.csv");
  }
  int pictures = 0;
  if (pj || ps != CF_OK) {
    show_phase(ppr, "finishing the pictures");
    if (ps == CF_OK) ps = cf_plot_scan_finish(pj);
    if (ps != CF_OK) {
      if (ppr->tty) fprintf(stderr, "\n");
      fprintf(stderr, "curvefold: warning: no pictures (gnuplot missing, no usable font: DejaVu Sans or the file CURVEFOLD_FONT names, or a write failed)\n");
    } else {
      strcat(files, r.naxes == 1 ? ", scan.png" : ", total.png, left.png, right.png");
      pictures = 1;
    }
  }
  if (st == CF_OK) { /* scan.json last: its presence says the scan's files are complete */
    snprintf(path, sizeof path, "%s/scan.json", a->out);
    why[0] = 0;
    st = cf_write_scan_json(&r, a->file, a->sets, a->nsets, p->t, csv, pictures, path);
  }
  if (st != CF_OK) {
    if (ppr->tty) fprintf(stderr, "\n");
    fprintf(stderr, "curvefold: cannot write %s%s%s\n", path, why[0] ? ": " : "", why);
    /* the pictures of a scan that failed go too: no scan.json, so a later run would not know them
     * for this folder's old results and they would sit beside its files (found by review) */
    static const char *pics[] = {"scan.png", "total.png", "left.png", "right.png"};
    for (size_t k = 0; pictures && k < sizeof pics / sizeof pics[0]; k++) {
      char pp[4200];
      snprintf(pp, sizeof pp, "%s/%s", a->out, pics[k]);
      unlink(pp);
    }
    cf_scan_clear(&r);
    return EXIT_INTERNAL;
  }
  if (!a->keep_chunks) cf_scan_remove_chunks(a->naxis, axes, &o, a->out);
  if (ppr->tty) fprintf(stderr, "\rscan: done (%.1f s)\033[K\n", now_s() - ppr->start);
  long ok = 0, best = -1;
  for (long i = 0; i < r.npoints; i++)
    if (r.status[i] == CF_OK) {
      ok++;
      if (best < 0 || r.energy[3 * i + 2] < r.energy[3 * best + 2]) best = i;
    }
  printf("scanned %ld points (%ld feasible) in %.3g s on %d process(es) -> %s/ (%s)\n", r.npoints, ok,
         now_s() - ppr->start, size, a->out, files);
  if (best >= 0) {
    printf("lowest E_total %.17g at", r.energy[3 * best + 2]);
    for (size_t k = 0; k < r.naxes; k++) printf(" %s=%.17g", r.axes[k].param.path, r.x[(size_t)best * r.naxes + k]);
    printf("\n");
  }
  cf_scan_clear(&r);
  return EXIT_OK;
}

/* ---------------------------------------------------------------- path */
static int cmd_path(args *a, cf_problem *p)
{
  if (!a->out) return usage_error(usage_path, "path needs --out DIR%s", "");
  if (a->has_t) p->t = a->t;
  cf_path_opts *o = &a->po;
  if (a->has_start_t) o->start_t_given = 1, o->t_start = a->start_t;
  cf_path r;
  cf_diag d;
  cf_status st;
  memset(&d, 0, sizeof d);
  const char *x;
  /* (an option --fixed would not read: refused, never ignored) */
  if (a->fixed && (x = GIVEN_ANY(a, CREASE_PATH_OPTIONS, "--objective", "--key", "--grid", "--scale", "--recheck")))
    return usage_error(usage_path, "--fixed evaluates the file's own motion kappa(s,t), tau(s,t): %s shapes a searched "
                       "path and is not read there; expected --fixed with --t0, --t, --set, --frames only, or no "
                       "--fixed", x);
  if (!a->fixed && a->has_t0)
    return usage_error(usage_path, "--t0 is the start of --fixed's motion%s; expected --fixed, or --start-t for a "
                       "searched path's start", "");
  /* the options of a path over keys (structures and vertices) */
  if ((x = GIVEN_ANY(a, "--key", "--grid", "--scale")))
    return usage_error(usage_path, "%s is an option of a path over keys (structures and vertices); a crease's path runs "
                       "over its states (kappa, tau): expected --images, --modes-kappa, ... instead", x);
  if (!a->quasistatic && (x = GIVEN_ANY(a, "--progress")))
    return usage_error(usage_path, "%s is the coordinate of --quasistatic and is not read without it; expected "
                       "--quasistatic N with it", x);
  /* quasi-static actuation: steps of the progress coordinate, each an equality-constrained minimum */
  if (a->quasistatic && (x = GIVEN_ANY(a, "--objective", "--images", "--samples", "--reference", "--kappa-range",
                                       "--tau-range", "--gap-tiles", "--local-algorithm", "--seed", "--recheck")))
    return usage_error(usage_path, "%s shapes an optimised path and is not read by --quasistatic; expected --quasistatic "
                       "with --progress, --modes-*, --margin-*, --gap-self, --max-fold-angle, --start-t, --algorithm, "
                       "--maxeval", x);
  if (a->recheck) o->recheck = a->recheck; /* dense re-check samples per segment (default 32) */
  if (a->fixed) {
    double t0 = a->has_t0 ? a->t0 : 0.0;
    if (!(p->t > t0)) {
      fprintf(stderr, "curvefold: --fixed needs t0 < t (got %g and %g)\n", t0, p->t);
      return EXIT_USAGE;
    }
    int n = o->recheck > 1 ? 8 * o->recheck + 1 : 257;
    st = cf_path_fixed(p, t0, p->t, n, &r, &d);
  } else if (a->quasistatic) {
    if (o->progress == CF_PROGRESS_FOLD_ANGLE && !(o->progress_s >= p->crease.s1 && o->progress_s <= p->crease.s2)) {
      fprintf(stderr, "curvefold: --progress fold-angle:%g is outside the crease [%g, %g]\n", o->progress_s,
              p->crease.s1, p->crease.s2);
      return EXIT_USAGE;
    }
    st = cf_path_quasistatic(p, o, a->quasistatic, &r, &d);
  } else {
    char warn[600];
    st = cf_path_optimize_ref(p, o, &r, &d, warn, sizeof warn);
    if (warn[0]) fprintf(stderr, "curvefold: warning: no reference: %s\n", warn);
  }
  if (st != CF_OK) {
    cf_path_clear(&r);
    if (cf_status_is_domain(st)) {
      fprintf(stderr, "%s: %s\n", a->file, d.msg[0] ? d.msg : cf_strerror(st));
      return EXIT_DOMAIN;
    }
    fprintf(stderr, "%s: %s\n", a->file, d.msg[0] ? d.msg : cf_strerror(st));
    return st == CF_EINVAL ? EXIT_USAGE : EXIT_INTERNAL;
  }
  if (mkdir_p(a->out) != 0) {
    fprintf(stderr, "curvefold: cannot create the folder %s: %s\n", a->out, strerror(errno));
    cf_path_clear(&r);
    return EXIT_USAGE;
  }
  st = cf_write_path_files(p, &r, a->file, a->out, a->frames, &d);
  if (st != CF_OK) {
    fprintf(stderr, "curvefold: %s\n", d.msg[0] ? d.msg : cf_strerror(st));
    cf_path_clear(&r);
    return EXIT_INTERNAL;
  }
  if (d.msg[0]) fprintf(stderr, "curvefold: warning: %s\n", d.msg);
  if (a->fixed)
    printf("fixed path: peak energy %.17g over %ld samples; verified %s -> %s/path.csv\n", r.peak, r.nsamples,
           r.verified ? "true" : "false", a->out);
  else if (a->quasistatic)
    printf("quasi-static actuation: %ld steps of the %s from %.6g to %.6g, peak energy %.17g, %d NLopt "
           "evaluations, %.3g s; verified %s -> %s/path.csv, energy.png\n",
           r.nsamples - 1, o->progress == CF_PROGRESS_FOLD_ANGLE ? "fold angle" : "end distance", r.progress_start,
           r.progress_end, r.peak, r.nlopt_evals, r.seconds, r.verified ? "true" : "false", a->out);
  else {
    printf("%s path (%s, %s): objective %.17g, peak energy %.17g, integral %.17g\n",
           o->objective == CF_PATH_BARRIER ? "barrier" : "integral", r.algorithm, r.nlopt_message, r.objective_value,
           r.peak, r.integral);
    printf("  %d images, %d samples per segment, %d NLopt evaluations, %ld energies, %.3g s; verified %s\n", r.images,
           r.samples_used, r.nlopt_evals, r.energy_evals + r.check_evals, r.seconds, r.verified ? "true" : "false");
    if (r.ref_grid > 0)
      printf("  reference on a %d x %d grid: %.17g (grid error %.2g); the path is %+.3g%% from it\n", r.ref_grid,
             r.ref_grid, r.reference, r.reference_err,
             100 * ((o->objective == CF_PATH_BARRIER ? r.peak : r.integral) - r.reference) / r.reference);
    printf("  -> %s/path.csv, path.json, energy.png%s%s\n", a->out, r.D == 2 ? ", landscape.png" : "",
           a->frames > 0 ? ", motion.pvd" : "");
  }
  int rc = r.verified ? EXIT_OK : EXIT_INTERNAL;
  if (!r.verified)
    fprintf(stderr, "%s: the path does not pass the dense re-check: %s at u=%.6g (reported as failed)\n", a->file,
            cf_strerror((cf_status)r.fail_status), r.fail_u);
  cf_path_clear(&r);
  return rc;
}

/* a design's exit: 1 when the re-check fails, 3 when the goal is not reached, else 0 */
static int design_exit(const char *file, int verified, cf_status st, const char *why)
{
  if (!verified) {
    fprintf(stderr, "%s: the design does not pass the re-check: %s (reported as failed)\n", file, why);
    return EXIT_INTERNAL;
  }
  if (st == CF_EDESIGN) {
    fprintf(stderr, "%s: %s\n", file, why);
    return EXIT_DOMAIN;
  }
  return EXIT_OK;
}

static int cmd_design(args *a, cf_problem *p)
{
  if (!a->out) return usage_error(usage_design, "design needs --out DIR%s", "");
  if (a->has_t) p->t = a->t;
  cf_design r;
  cf_diag d;
  memset(&d, 0, sizeof d);
  cf_status st = cf_design_run(p, &a->dopt, &r, &d);
  if (st != CF_OK && st != CF_EDESIGN) {
    cf_design_clear(&r);
    fprintf(stderr, "%s: %s\n", a->file, d.msg[0] ? d.msg : cf_strerror(st));
    return cf_status_is_domain(st) ? EXIT_DOMAIN : st == CF_EINVAL ? EXIT_USAGE : EXIT_INTERNAL;
  }
  if (mkdir_p(a->out) != 0) {
    fprintf(stderr, "curvefold: cannot create the folder %s: %s\n", a->out, strerror(errno));
    cf_design_clear(&r);
    return EXIT_USAGE;
  }
  cf_status ws = cf_write_design_files(p, &r, &a->dopt, a->file, a->out, &d);
  if (ws != CF_OK) {
    fprintf(stderr, "curvefold: %s\n", d.msg[0] ? d.msg : cf_strerror(ws));
    cf_design_clear(&r);
    return EXIT_INTERNAL;
  }
  if (d.msg[0]) fprintf(stderr, "curvefold: warning: %s\n", d.msg);
  const cf_design_opts *o = &a->dopt;
  printf("%s design (%s model, %d coefficient%s per tile; %s, %s): ", r.goal_name, r.model_name, r.nb, r.nb == 1 ? "" : "s",
         r.algorithm, r.nlopt_message);
  if (o->goal == CF_GOAL_BRANCH)
    printf("margin %s %.9g -> %.9g along %d states of branch %s\n", o->difference ? "E_other - E_target" : "E_other/E_target",
           r.goal_before, r.goal_after, o->path_n, cf_branch_name(r.states[0].branch));
  else if (o->goal == CF_GOAL_STIFFNESS)
    printf("worst target miss %.3g (relative), rms %.3g -> %.3g\n", r.worst_residual, r.goal_before, r.goal_after);
  else
    printf("rms misfit to E*(t) %.6g -> %.6g (relative)\n", r.goal_before, r.goal_after);
  for (int k = 0; k < 2; k++)
    if (r.designed[k]) printf("  %s tile: thickness in [%.9g, %.9g]: %s\n", cf_side_name((cf_side)k), r.h_lo[k], r.h_hi[k], r.set[k]);
  printf("  volume %.9g -> %.9g%s; %d evaluations, %ld recorded nodes, %.3g s; model vs engine %.2g, gradient vs FD %.2g; "
         "verified %s\n",
         r.volume_before, r.volume_after, isnan(r.volume_target) ? "" : " (budget)", r.nlopt_evals, r.nodes, r.seconds,
         r.model_error, r.gradient_error, r.verified ? "true" : "false");
  printf("  -> %s/design.json, design.csv, overrides.txt, thickness.png, energy.png\n", a->out);
  int rc = design_exit(a->file, r.verified, st, r.why);
  cf_design_clear(&r);
  return rc;
}


/* design of a structure's tile thickness */
static int cmd_tdesign(args *a, cf_problem *p)
{
  if (!a->out) return usage_error(usage_design, "design needs --out DIR%s", "");
  if (a->has_t) p->t = a->t;
  cf_tdesign r;
  cf_diag d;
  cf_status st = cf_tdesign_run(p, &a->dopt, &r, &d);
  if (st != CF_OK && st != CF_EDESIGN) {
    cf_tdesign_clear(&r);
    fprintf(stderr, "%s: %s\n", a->file, d.msg[0] ? d.msg : cf_strerror(st));
    return st == CF_EINVAL ? EXIT_USAGE : EXIT_INTERNAL;
  }
  if (st == CF_EDESIGN && r.nrows > 0 && d.msg[0]) {
    fprintf(stderr, "%s: %s\n", a->file, d.msg);
    cf_tdesign_clear(&r);
    return EXIT_DOMAIN;
  }
  if (mkdir_p(a->out) != 0) {
    fprintf(stderr, "curvefold: cannot create the folder %s: %s\n", a->out, strerror(errno));
    cf_tdesign_clear(&r);
    return EXIT_USAGE;
  }
  cf_status ws = cf_write_tdesign_files(&r, &a->dopt, a->file, a->out, p->vertex != NULL);
  if (ws != CF_OK) {
    fprintf(stderr, "curvefold: cannot write the design files in %s: %s\n", a->out, cf_strerror(ws));
    cf_tdesign_clear(&r);
    return EXIT_INTERNAL;
  }
  printf("%s design of the %s (%s, %s): ", a->dopt.goal == CF_GOAL_STIFFNESS ? "stiffness" : "profile",
         p->vertex ? "vertex's sectors" : "structure's tiles", r.algorithm, r.nlopt_message);
  if (a->dopt.goal == CF_GOAL_STIFFNESS) printf("worst target miss %.3g (relative), rms %.3g -> %.3g\n", r.worst, r.goal_before, r.goal_after);
  else printf("rms misfit to E*(t) %.6g -> %.6g (relative)\n", r.goal_before, r.goal_after);
  char hl[600];
  cf_tdesign_list(&r, hl, sizeof hl);
  if (p->vertex) printf("  sectors' thickness: vertex.thickness=[%s]\n", hl);
  else printf("  tile 1 thickness %.12g, tile 2 thickness %.12g: structure.cell.thickness=[%s]\n", r.h[0], r.h[1], hl);
  printf("  volume %.9g -> %.9g%s; %d evaluations; model vs engine %.2g, gradient vs FD %.2g; verified %s\n", r.volume_before,
         r.volume_after, isnan(r.volume_target) ? "" : " (budget)", r.evals, r.model_error, r.gradient_error,
         r.verified ? "true" : "false");
  printf("  -> %s/design.json, design.csv, overrides.txt%s\n", a->out, a->dopt.goal == CF_GOAL_PROFILE ? ", energy.png" : "");
  int rc = design_exit(a->file, r.verified, st, r.why);
  cf_tdesign_clear(&r);
  return rc;
}

/* shape's meshes grow with the copies: refuse what would not fit comfortably (2e7 vertices, ~2 GB) */
static int mesh_too_large(const char *file, const char *cells, size_t ns, size_t nv, double nvert)
{
  if (nvert <= 2e7) return 0;
  fprintf(stderr, "%s: the mesh of %s at --ns %zu --nv %zu has %.3g vertices, more than 2e7; expected fewer copies or a "
          "coarser --ns/--nv\n", file, cells, ns, nv, nvert);
  return 1;
}

/* the five shape files of a mesh in dir: flat.vtp, folded.vtp, folded.obj, shape.fold, shape.png
 * (the picture only warns when gnuplot fails) */
static int write_shape_files(const char *dir, const cf_mesh *m, const char *title, int ascii, double svg_mm)
{
  const char *names[6] = {"flat.vtp", "folded.vtp", "folded.obj", "shape.fold", "pattern.svg", "shape.png"};
  int rc = EXIT_OK;
  for (int i = 0; i < 6 && rc == EXIT_OK; i++) {
    size_t len = strlen(dir) + strlen(names[i]) + 2;
    char *path = malloc(len);
    if (!path) return EXIT_INTERNAL;
    snprintf(path, len, "%s/%s", dir, names[i]);
    cf_status st = i == 0 ? cf_write_vtp_format(m, 0, ascii, path)
                   : i == 1 ? cf_write_vtp_format(m, 1, ascii, path)
                   : i == 2 ? cf_write_obj(m, path)
                   : i == 3 ? cf_write_fold(m, path)
                   : i == 4 ? cf_write_svg(m, svg_mm > 0 ? svg_mm : 100, path)
                            : cf_write_shape_png(m, title, path);
    if (st != CF_OK && i == 4) fprintf(stderr, "curvefold: warning: no picture %s (gnuplot missing or failed)\n", path);
    else if (st != CF_OK) {
      fprintf(stderr, "curvefold: cannot write %s: %s\n", path, cf_strerror(st));
      rc = EXIT_INTERNAL;
    } else printf("wrote %s\n", path);
    free(path);
  }
  return rc;
}

/* ---------------------------------------------------------------- structures */
/* energy, shape and check of a group-orbit structure (the file's `structure:`) */
static int cmd_structure(const args *a, cf_problem *p)
{
  cf_tcell *c = p->structure;
  char msg[400];
  cf_status st = cf_tcell_build(c, msg, sizeof msg);
  if (st != CF_OK) {
    fprintf(stderr, "%s: structure.cell: %s\n", a->file, st == CF_EINVAL ? msg : cf_strerror(st));
    int rc = st == CF_EINVAL ? EXIT_USAGE : EXIT_INTERNAL;
    json_error(st, rc, st == CF_EINVAL ? msg : cf_strerror(st), a->file, 0, 0, "structure.cell", NULL, 0);
    return rc;
  }
  int ncell = p->copies[0] * p->copies[1], circle = c->kind == CF_CELL_CIRCLE, helical = c->kind == CF_CELL_HELICAL;
  int conformal = c->kind == CF_CELL_CONFORMAL, rotation = c->kind == CF_CELL_ROTATION;
  const char *gname = circle ? "circle" : helical ? "helical" : conformal ? "conformal" : rotation ? "rotation" : "translation";
  const char *method = cf_scene_method(p); /* the library's words: the binding says the same */
  cf_tcheck r;
  st = cf_tstructure_validate(c, p->copies, &r, msg, sizeof msg);
  if (st != CF_OK) {
    fprintf(stderr, "%s: %s\n", a->file, msg);
    int rc = st == CF_EINVAL ? EXIT_USAGE : EXIT_DOMAIN;
    json_error(st, rc, msg, a->file, 0, 0, "structure", NULL, 0);
    return rc;
  }
  double etile[2];
  r.energy = cf_tstructure_energy(c, p->copies, etile);
  double cut_flat, cut_fold;
  cf_tstructure_cutout(c, p->copies, &cut_flat, &cut_fold);
  double e_uniform = 0, e_scaled = 0;
  if (conformal) {
    e_uniform = cf_tstructure_factor(c, p->copies, 0) * (c->energy[0] + c->energy[1]);
    e_scaled = cf_tstructure_factor(c, p->copies, 1) * (c->energy[0] + c->energy[1]);
  }
  cf_buckling bk;
  memset(&bk, 0, sizeof bk);
  if (circle) cf_tcell_buckling(c, p->copies[1], &bk);
  cf_buckling cone;
  int is_cone = (conformal || rotation) && cf_tcell_cone(c, p->copies, &cone) == CF_OK;
  double rise = 0, reach = 0;
  if (rotation) cf_tcell_rise_reach(c, &rise, &reach);
  if (a->cmd[0] == 'c') {
    if (a->json) {
      printf("{\"schema_version\":1,\"file\":");
      json_str(a->file);
      printf(",\"valid\":true,\"kind\":\"structure\",\"group\":");
      json_str(gname);
      printf(",\"copies\":[%d,%d],\"s\":[%.17g,%.17g]}\n", p->copies[0], p->copies[1], c->s1, c->s2);
      return EXIT_OK;
    }
    printf("%s: valid problem\n  %s structure: %d x %d cells, crease s in [%.17g, %.17g]\n", a->file, gname, p->copies[0],
           p->copies[1], c->s1, c->s2);
    return EXIT_OK;
  }
  if (a->cmd[0] == 'e') {
    if (a->json) {
      if (helical)
        printf("{\"helical\":{\"theta\":[%.17g,%.17g],\"tau\":[%.17g,%.17g],\"discrete\":[%d,%d],\"cut\":[%.17g,%.17g,%.17g]},",
               c->theta[0], c->theta[1], c->tau[0], c->tau[1], c->pq[0], c->pq[1], c->b0_used[0], c->b0_used[1], c->b0_used[2]);
      else if (rotation) {
        printf("{\"rotation\":{\"order\":%d,\"sheet_angle\":%.17g,\"turn\":%.17g,\"beta\":%.17g,\"alpha\":%.17g,"
               "\"branch\":\"%s\",\"rise\":%.17g,\"reach\":%.17g,\"rings\":%d,\"eta\":%.17g,\"copy_thickness\":\"%s\"},",
               c->order, c->rot[0], c->rot[1], c->beta, c->alpha, c->use_alpha ? "alpha" : c->branch_unfolded ? "unfolded" : "folded", rise, reach,
               p->copies[1], c->rings ? c->eta : 0, c->scaled ? "scaled" : "uniform");
        if (is_cone)
          printf("\"cone\":{\"radius_small\":%.17g,\"radius_large\":%.17g,\"half_angle\":%.17g,\"L\":%.17g,\"H\":%.17g,"
                 "\"shortening\":%.17g,\"energy\":%.17g},",
                 cone.radius, cone.radius2, cone.half_angle, cone.L, cone.H, cone.shortening, cone.energy);
      } else if (conformal) {
        printf("{\"conformal\":{\"eta\":%.17g,\"axis\":[%.17g,%.17g,%.17g],\"theta\":%.17g,\"fixed_point\":[%.17g,%.17g,%.17g],"
               "\"sector\":%.17g,\"cutout_flat\":%.17g,\"cutout_folded\":%.17g,\"copy_thickness\":\"%s\","
               "\"energy_scaled\":%.17g,\"energy_uniform\":%.17g},",
               c->eta, c->axis[0], c->axis[1], c->axis[2], c->theta[0], c->fixed[0], c->fixed[1], c->fixed[2], c->sector,
               cut_flat, cut_fold, c->scaled ? "scaled" : "uniform", e_scaled, e_uniform);
      if (is_cone)
        printf("\"cone\":{\"radius_small\":%.17g,\"radius_large\":%.17g,\"half_angle\":%.17g,\"L\":%.17g,\"H\":%.17g,"
               "\"shortening\":%.17g,\"energy\":%.17g},",
               cone.radius, cone.radius2, cone.half_angle, cone.L, cone.H, cone.shortening, cone.energy);
      } else
        printf("{");
      /* tiles as objects, as a crease's (schema 1: "tiles" was a list of numbers before the schema) */
      printf("\"schema_version\":1,\"structure\":\"%s\",\"copies\":[%d,%d],\"cell\":{\"tile1\":%.17g,\"tile2\":%.17g},"
             "\"tiles\":[{\"tile\":1,\"energy\":%.17g,\"cell_energy\":%.17g},{\"tile\":2,\"energy\":%.17g,\"cell_energy\":%.17g}],"
             "\"total\":%.17g,\"abserr\":%.3g,\"checks\":{\"crease_mismatch\":%.3g,\"flat_mismatch\":%.3g,"
             "\"isometry\":%.3g,\"developability\":%.3g,\"stack_mismatch\":%.3g,\"closure\":%.3g},"
             "\"method\":\"%s\"",
             gname, p->copies[0], p->copies[1], c->energy[0], c->energy[1], etile[0], c->energy[0], etile[1], c->energy[1],
             r.energy,
             cf_tstructure_energy_err(c, p->copies), r.position,
             r.flat_position, r.isometry, r.developability, r.stack_position, r.closure, method);
      if (circle && p->copies[0] == c->order)
        printf(",\"cylinder\":{\"radius\":%.17g,\"L\":%.17g,\"H\":%.17g,\"shortening\":%.17g,\"energy\":%.17g,"
               "\"midline_estimate\":%.17g,\"difference\":%.17g}",
               bk.radius, bk.L, bk.H, bk.shortening, bk.energy, bk.midline, (bk.midline - bk.energy) / bk.energy);
      printf("}\n");
    } else {
      printf("structure: %s  %s group, %d x %d cells  method: %s\n", a->file, gname, p->copies[0], p->copies[1], method);
      printf("cell: tile 1 energy %.17g, tile 2 energy %.17g\n", c->energy[0], c->energy[1]);
      printf("total: %.17g  (%d cells; error estimate %.2g)\n", r.energy, ncell, cf_tstructure_energy_err(c, p->copies));
      printf("checks: shared creases %.2g (folded), %.2g (flat); isometry %.2g; developability %.2g", r.position,
             r.flat_position, r.isometry, r.developability);
      if (circle || (rotation && !(c->turn > 0) && !c->use_alpha)) printf("; closure g^%d = I to %.2g", c->order, r.closure);
      if (p->copies[1] > 1) printf("; stacked end rulings %.2g", r.stack_position);
      printf("\n");
      if (helical) {
        printf("helical group: theta1 %.12g, tau1 %.12g, theta2 %.12g, tau2 %.12g; cut normal b0 [%.12g, %.12g, %.12g]\n",
               c->theta[0], c->tau[0], c->theta[1], c->tau[1], c->b0_used[0], c->b0_used[1], c->b0_used[2]);
        if (c->pq[0] || c->pq[1]) {
          cf_isometry gp, gq, id;
          cf_isometry_power(&c->gen, c->pq[0], &gp);
          cf_isometry_power(&c->gen2, c->pq[1], &gq);
          cf_isometry_compose(&gp, &gq, &gp);
          cf_isometry_identity(&id);
          printf("discrete: g1^%d g2^%d = I to %.2g (the rolled-up sheet closes without a seam)\n", c->pq[0], c->pq[1],
                 cf_isometry_distance(&gp, &id));
        } else {
          printf("not discrete for |p|, |q| <= 50: the copies form an open patch (structure.cell.close: [p*, q*] solves "
                 "for a cut normal that closes it)\n");
        }
      }
      if (rotation) {
        char ord[48];
        if (c->turn > 0 || c->use_alpha) snprintf(ord, sizeof ord, "an open fan");
        else snprintf(ord, sizeof ord, "order %d", c->order);
        printf("rotation groups: the cell spans %.12g rad on the sheet and turns by %.12g rad folded (%s); the "
               "rulings' angle %.12g rad on the sheet, %.12g rad folded (%s)\n", c->rot[0], c->rot[1], ord,
               c->beta, c->alpha, c->use_alpha ? "given" : c->branch_unfolded ? "unfolded root" : "folded root");
        printf("folded crease: rises %.9g along the axis, reaches %.9g from it\n", rise, reach);
        if (p->copies[1] > 1)
          printf("rings: %d, each eta = %.12g times the last (the homothety about the centre; folded about [0, 0, %.9g]), "
                 "meeting along loops of straight rulings; copies' thickness %s\n", p->copies[1], c->eta, c->fixed[2],
                 c->scaled ? "scaled (ring q eta^q h: eta^(3q) E)" : "uniform (one sheet: every ring stores E)");
        if (is_cone)
          printf("buckled cone: radius %.9g -> %.9g, half angle %.9g rad, height %.9g -> %.9g (Delta L/L = %.9g%s); energy %.12g\n",
                 cone.radius, cone.radius2, cone.half_angle, cone.L, cone.H, cone.shortening,
                 cone.shortening < 0 ? ": taller than the smooth cone its sheet rolls into, not a compression" : "", cone.energy);
      }
      if (conformal) {
        printf("conformal group: eta %.12g, rotation %.12g rad about [%.9g, %.9g, %.9g], accumulation point [%.9g, %.9g, %.9g]\n",
               c->eta, c->theta[0], c->axis[0], c->axis[1], c->axis[2], c->fixed[0], c->fixed[1], c->fixed[2]);
        printf("copies' thickness: %s; energy %.17g if scaled (eta^p h: copy p stores eta^(3p) E), %.17g if uniform "
               "(every copy stores E)\n", c->scaled ? "scaled" : "uniform", e_scaled, e_uniform);
        printf("cut-out around the accumulation point: radius %.9g (flat), %.9g (folded); flat cone angle %.9g rad\n",
               cut_flat, cut_fold, c->sector);
        if (p->copies[1] > 1) printf("around the axis: %d cells of %.12g rad%s\n", p->copies[1], c->theta[1],
                                     is_cone ? ", a full turn" : "");
        if (is_cone)
          printf("buckled cone: radius %.9g -> %.9g, half angle %.9g rad, height %.9g -> %.9g (Delta L/L = %.9g%s); energy %.12g\n",
                 cone.radius, cone.radius2, cone.half_angle, cone.L, cone.H, cone.shortening,
                 cone.shortening < 0 ? ": taller than the smooth cone its sheet rolls into, not a compression" : "", cone.energy);
      }
      if (circle && p->copies[0] == c->order)
        printf("buckled cylinder: radius %.9g, height %.9g -> %.9g (Delta L/L = %.9g); energy %.12g, mid-line estimate "
               "pi r Em h^3/12 int Lambda^2 dx = %.12g (%+.3g%%)\n",
               bk.radius, bk.L, bk.H, bk.shortening, bk.energy, bk.midline, 100 * (bk.midline - bk.energy) / bk.energy);
    }
    return EXIT_OK;
  }
  /* shape */
  if (!a->out) return usage_error(usage_shape, "shape needs --out DIR%s", "");
  size_t ns = (size_t)(a->ns ? a->ns : 64), nv = (size_t)(a->nv ? a->nv : 8);
  if ((c->n - 1) % ns != 0) {
    fprintf(stderr, "curvefold: --ns %zu must divide %zu for a structure\n", ns, c->n - 1);
    return EXIT_USAGE;
  }
  char cells[64];
  snprintf(cells, sizeof cells, "%d x %d cells", p->copies[0], p->copies[1]);
  if (mesh_too_large(a->file, cells, ns, nv, (double)(ns + 1) * (double)(1 + 2 * nv) * p->copies[0] * (double)p->copies[1]))
    return EXIT_USAGE;
  cf_mesh m;
  st = cf_tstructure_mesh(c, p->copies, ns, nv, &m);
  if (st != CF_OK) {
    fprintf(stderr, "%s: cannot build the structure: %s\n", a->file, cf_strerror(st));
    return EXIT_INTERNAL;
  }
  if (mkdir_p(a->out) != 0) {
    fprintf(stderr, "curvefold: cannot create the folder %s: %s\n", a->out, strerror(errno));
    cf_mesh_clear(&m);
    return EXIT_USAGE;
  }
  char title[200];
  snprintf(title, sizeof title, "%s  %s structure %d x %d  energy %.6g", a->file, gname, p->copies[0], p->copies[1], r.energy);
  int rc = write_shape_files(a->out, &m, title, a->ascii, a->svg_mm);
  cf_mesh_clear(&m);
  if (rc == EXIT_OK) printf("energy: total %.17g over %d cells\n", r.energy, ncell);
  return rc;
}


/* ---------------------------------------------------------------- paths over keys */
/* path on a structure or a vertex: one to six numeric keys (--key KEY=TO | FROM:TO | FROM:TO:LO:HI) */
static int cmd_kpath(const args *a, cf_problem *p)
{
  if (!a->out) return usage_error(usage_path, "path needs --out DIR%s", "");
  if (a->nkey == 0)
    return usage_error(usage_path, "a path of a %s runs over its numeric keys: give --key KEY=FROM:TO (one to six)%s",
                       p->vertex ? "vertex" : "structure", "");
  const char *x = GIVEN_ANY(a, CREASE_PATH_OPTIONS, "--fixed", "--t0");
  if (x)
    return usage_error(usage_path, "%s is an option of a crease's path and is not read by a path over keys (a %s); "
                       "expected --key, --grid, --recheck, --scale, --objective, --frames", x,
                       p->vertex ? "vertex" : "structure");
  if (a->has_t) p->t = a->t;
  const char *keys[CF_KPATH_MAX];
  char names[CF_KPATH_MAX][160];
  double from[CF_KPATH_MAX], to[CF_KPATH_MAX], lo[CF_KPATH_MAX], hi[CF_KPATH_MAX];
  for (int k = 0; k < a->nkey; k++) {
    const char *spec = a->key[k], *eq = strchr(spec, '=');
    size_t L = (size_t)(eq - spec);
    if (L == 0 || L >= sizeof names[k]) return usage_error(usage_path, "--key \"%s\": no key before '='", spec);
    memcpy(names[k], spec, L);
    names[k][L] = 0;
    keys[k] = names[k];
    double v[4];
    int nv = 0;
    char b2[256];
    snprintf(b2, sizeof b2, "%s", eq + 1);
    for (char *tok = b2, *nx; tok && nv < 5; tok = nx) {
      nx = strchr(tok, ':');
      if (nx) *nx++ = 0;
      if (nv == 4 || !parse_double(tok, &v[nv])) nv = 5;
      else nv++;
    }
    if (nv != 1 && nv != 2 && nv != 4)
      return usage_error(usage_path, "--key \"%s\": expected KEY=TO, KEY=FROM:TO or KEY=FROM:TO:LO:HI (numbers)", spec);
    cf_param prm;
    cf_diag d;
    if (cf_param_resolve(p, names[k], &prm, &d) != CF_OK) {
      fprintf(stderr, "%s: --key %s: %s\n", a->file, names[k], d.msg);
      return EXIT_USAGE;
    }
    if (nv == 1) {
      if (cf_param_get(p, &prm, &from[k]) != CF_OK) {
        fprintf(stderr, "%s: --key %s: the file's value is not a number; expected KEY=FROM:TO\n", a->file, names[k]);
        return EXIT_USAGE;
      }
      to[k] = v[0];
    } else from[k] = v[0], to[k] = v[1];
    /* the box: given, or the start and end with half their distance around them */
    double span = fabs(to[k] - from[k]);
    lo[k] = nv == 4 ? v[2] : fmin(from[k], to[k]) - 0.5 * span;
    hi[k] = nv == 4 ? v[3] : fmax(from[k], to[k]) + 0.5 * span;
    if (a->nkey >= 3 && nv != 4) lo[k] = -INFINITY, hi[k] = INFINITY; /* the string: no box unless given */
    if (a->nkey == 2 && nv != 4 && span == 0) {
      fprintf(stderr, "%s: --key %s: the start and the end are equal; expected the box to search, KEY=FROM:TO:LO:HI\n",
              a->file, names[k]);
      return EXIT_USAGE;
    }
  }
  cf_kpath_opts o;
  cf_kpath_opts_default(&o);
  o.objective = a->po.objective;
  if (a->grid) o.grid = a->grid;
  if (a->recheck) o.recheck = a->recheck;
  for (int k = 0; k < CF_KPATH_MAX; k++) o.scale[k] = a->scale[k];
  cf_path r;
  cf_diag d;
  cf_status st = cf_kpath_run(p, a->nkey, keys, lo, hi, from, to, &o, &r, &d);
  if (st != CF_OK) {
    fprintf(stderr, "%s: %s\n", a->file, d.msg[0] ? d.msg : cf_strerror(st));
    cf_path_clear(&r);
    return st == CF_EINVAL ? EXIT_USAGE : cf_status_is_domain(st) ? EXIT_DOMAIN : EXIT_INTERNAL;
  }
  if (mkdir_p(a->out) != 0) {
    fprintf(stderr, "curvefold: cannot create the folder %s: %s\n", a->out, strerror(errno));
    cf_path_clear(&r);
    return EXIT_USAGE;
  }
  memset(&d, 0, sizeof d);
  st = cf_write_path_files(p, &r, a->file, a->out, a->frames, &d);
  if (st != CF_OK) {
    fprintf(stderr, "curvefold: %s\n", d.msg[0] ? d.msg : cf_strerror(st));
    cf_path_clear(&r);
    return EXIT_INTERNAL;
  }
  if (d.msg[0]) fprintf(stderr, "curvefold: warning: %s\n", d.msg);
  int barrier = o.objective == CF_PATH_BARRIER;
  char over[1200] = "";
  for (int k = 0; k < a->nkey; k++)
    snprintf(over + strlen(over), sizeof over - strlen(over), "%s%s", k == 0 ? "" : k == a->nkey - 1 ? " and " : ", ", keys[k]);
  printf("%s path of the %s over %s (%s): %s %.17g, peak energy %.17g, length %.9g\n", barrier ? "barrier" : "integral",
         p->vertex ? "vertex" : "structure", over, r.method, barrier ? "peak" : "integral", r.value, r.peak, r.length);
  if (r.D == 2)
    printf("  grid %d x %d (%d valid states), reference %.17g (grid error %.2g); the path is %+.3g%% from it\n", r.nx, r.ny,
           r.feasible, r.reference, r.reference_err, 100 * (r.value - r.reference) / r.reference);
  else if (r.D >= 3)
    printf("  string of %d nodes; the nodes' own value %.17g (%+.2g from the re-check)\n", r.npts, r.reference,
           r.value - r.reference);
  else
    printf("  %ld states on the segment; extrapolated %.17g (error estimate %.2g)\n", r.nsamples, r.reference,
           r.reference_err);
  printf("  %ld states re-checked, %ld in all, %.3g s; verified %s\n  -> %s/path.csv, path.json, energy.png, "
         "landscape.png%s\n", r.nsamples, r.energy_evals, r.seconds, r.verified ? "true" : "false", a->out,
         a->frames > 0 && r.verified ? ", motion.pvd" : "");
  int rc = r.verified ? EXIT_OK : EXIT_INTERNAL;
  if (!r.verified)
    fprintf(stderr, "%s: the path does not pass the re-check: at u=%.6g %s (reported as failed)\n", a->file, r.fail_u,
            r.fail_why);
  cf_path_clear(&r);
  return rc;
}

/* ---------------------------------------------------------------- Miura vertices */
/* check and energy of a vertex whose rulings close into loops (vertex.loops) */
static int vertex_loops_report(const args *a, const cf_miura *m, const cf_tcheck *r, double thm)
{
  int nm = 0, nvl = 0;
  for (int j = 0; j < m->n; j++) nvl += m->valley[j], nm += !m->valley[j];
  const char *method = "ruling loops, exact log-form 1-D integral (CVODES quadrature)"; /* = cf_scene_method */
  if (a->cmd[0] == 'c' && a->json) {
    printf("{\"schema_version\":1,\"file\":");
    json_str(a->file);
    printf(",\"valid\":true,\"kind\":\"vertex\",\"loops\":true,\"creases\":%d,\"s\":[0,%.17g],\"cell\":%s}\n", m->n,
           m->length, m->lcell ? "true" : "false");
    return EXIT_OK;
  }
  if (a->cmd[0] == 'c') {
    printf("%s: valid problem\n  curved Miura vertex with ruling loops: %d creases, s in [0, %.17g]\n", a->file, m->n,
           m->length);
    if (m->lcell)
      printf("  the unit cell of a doubly periodic sheet: %d x %d cells, screws g_A (turn %.9g rad) and g_B (turn %.9g rad)\n",
             m->lcopies[0], m->lcopies[1], m->ltheta[0], m->ltheta[1]);
    return EXIT_OK;
  }
  if (a->json) {
    printf("{\"schema_version\":1,\"vertex\":{\"loops\":true,\"given\":\"%s\",\"creases\":[", m->lsheet ? "flat sheet" : "speeds and bending");
    for (int j = 0; j < m->n; j++)
      printf("%s{\"direction\":%.17g,\"fold_angle\":%.17g,\"assignment\":\"%c\",\"speed_end\":%.17g,"
             "\"flat_curvature\":[%.17g,%.17g],\"flat_length\":%.17g}", j ? "," : "", m->dir[j], m->fold[j],
             m->valley[j] ? 'V' : 'M', m->lc[(m->np - 1) * (size_t)m->n + (size_t)j], m->lkap[j],
             m->lkap[(m->np - 1) * (size_t)m->n + (size_t)j], m->lsig[(m->np - 1) * (size_t)m->n + (size_t)j]);
    printf("],\"tiles\":[");
    for (int k = 0; k < m->n; k++) printf("%s%.17g", k ? "," : "", m->energy[k]);
    printf("],\"mountains\":%d,\"valleys\":%d},\"tiles\":[", nm, nvl);
    /* each tile over every cell (the total's sum); the cell's own in vertex.tiles */
    for (int k = 0; k < m->n; k++)
      printf("%s{\"tile\":%d,\"energy\":%.17g,\"cell_energy\":%.17g}", k ? "," : "", k + 1, m->energy[k] * cf_miura_cells(m),
             m->energy[k]);
    printf("],");
    if (m->lcell) {
      printf("\"cell\":{\"copies\":[%d,%d],\"speed_factors\":[", m->lcopies[0], m->lcopies[1]);
      for (int k = 0; k < m->n; k++) printf("%s%.17g", k ? "," : "", m->lscale[k]);
      printf("],\"translations\":[[%.17g,%.17g],[%.17g,%.17g]],\"axis\":[%.17g,%.17g,%.17g],\"axis_point\":[%.17g,%.17g,%.17g],"
             "\"radius\":%.17g,\"theta\":[%.17g,%.17g],\"pitch\":[%.17g,%.17g],\"side_folds\":[%.17g,%.17g],"
             "\"closes\":%s,\"pq\":[%d,%d],\"parallelogram\":%.3g,\"generators\":%.3g,", m->ltrans[0][0], m->ltrans[0][1],
             m->ltrans[1][0], m->ltrans[1][1], m->laxe[0], m->laxe[1], m->laxe[2], m->lpoint[0], m->lpoint[1], m->lpoint[2],
             m->lradius, m->ltheta[0], m->ltheta[1], m->ltau[0], m->ltau[1], m->ledge[0], m->ledge[1],
             m->lpq[0] || m->lpq[1] ? "true" : "false", m->lpq[0], m->lpq[1], m->lpar, m->lgmap);
      if (m->lclose)
        printf("\"close\":{\"pq\":[%d,%d],\"vary\":[\"%s\",\"%s\"],\"from\":[%.17g,%.17g],\"to\":[%.17g,%.17g],"
               "\"misfit\":%.3g},", m->lcpq[0], m->lcpq[1], cf_lvary_name(m->lvary[0]), cf_lvary_name(m->lvary[1]),
               m->lvary_from[0], m->lvary_from[1], m->lvary_to[0], m->lvary_to[1], m->lclosure);
      printf("\"axis_angle\":%.17g,\"corner_theorem_5_1\":%.3g},", m->laxis, m->lcorner);
    }
    printf("\"total\":%.17g,\"abserr\":%.3g,\"checks\":{\"loop_condition\":%.3g,"
           "\"developability\":%.3g,\"isometry\":%.3g,\"theorem_5_1\":%.3g},\"method\":\"%s\"}\n", r->energy,
           m->energy_err * cf_miura_cells(m), r->closure, r->developability, r->isometry, thm,
           method);
    return EXIT_OK;
  }
  printf("vertex: %s  curved Miura vertex with ruling loops%s, %d creases  method: %s\n", a->file,
         m->lsheet ? " (a given flat sheet folding)" : "", m->n, method);
  for (int j = 0; j < m->n; j++)
    printf("crease %d: leaves the vertex at %.12g rad on the sheet, fold angle %.9g deg there, %s; speed %.9g at s = %.9g; "
           "on the sheet %.9g long, curvature %.9g to %.9g\n", j + 1, m->dir[j], m->fold[j] * 180 / M_PI_CF,
           m->valley[j] ? "valley" : "mountain", m->lc[(m->np - 1) * (size_t)m->n + (size_t)j], m->length,
           m->lsig[(m->np - 1) * (size_t)m->n + (size_t)j], m->lkap[j], m->lkap[(m->np - 1) * (size_t)m->n + (size_t)j]);
  for (int k = 0; k < m->n; k++)
    printf("tile %d (between creases %d and %d): energy %.17g\n", k + 1, k + 1, (k + 1) % m->n + 1, m->energy[k]);
  if (m->lcell) {
    int nc = (int)cf_miura_cells(m);
    printf("total: %.17g  (%d cells x %.17g; error estimate %.2g)\n", r->energy, nc, r->energy / nc, m->energy_err * nc);
    printf("cell: the outer loop is a parallelogram to %.2g on the sheet", m->lpar);
    if (m->lfit[2] >= 0)
      printf(", a rectangle (speeds %d, %d and %d scaled by %.12g, %.12g and %.12g)", m->lfit[0], m->lfit[1], m->lfit[2],
             m->lscale[m->lfit[0]], m->lscale[m->lfit[1]], m->lscale[m->lfit[2]]);
    else if (m->lfit[0] >= 0)
      printf(" (speeds %d and %d scaled by %.12g and %.12g)", m->lfit[0], m->lfit[1], m->lscale[m->lfit[0]], m->lscale[m->lfit[1]]);
    printf("; translations t_A = (%.9g, %.9g), t_B = (%.9g, %.9g)\n", m->ltrans[0][0], m->ltrans[0][1], m->ltrans[1][0],
           m->ltrans[1][1]);
    printf("cell: %d x %d copies g_A^p g_B^q; screws about the axis [%.9g, %.9g, %.9g] through (%.9g, %.9g, %.9g), the corners "
           "%.9g from it: g_A turns %.12g rad and advances %.12g, g_B turns %.12g rad and advances %.12g; they place the "
           "corners to %.2g\n", m->lcopies[0], m->lcopies[1], m->laxe[0], m->laxe[1], m->laxe[2], m->lpoint[0], m->lpoint[1],
           m->lpoint[2], m->lradius, m->ltheta[0], m->ltau[0], m->ltheta[1], m->ltau[1], m->lgmap);
    /* 1e-9 rad: the folds are computed from normals good to ~1e-11 (the loop condition's misfit) */
    int smooth = fabs(m->ledge[0]) < 1e-9 && fabs(m->ledge[1]) < 1e-9;
    printf("cell: the cells meet %s: fold %.9g deg across the side of creases 4 and 3 (g_A), %.9g deg across the side of "
           "creases 2 and 3 (g_B)%s\n", smooth ? "smoothly" : "along straight creases", m->ledge[0] * 180 / M_PI_CF,
           m->ledge[1] * 180 / M_PI_CF, m->lsmooth ? " (axis: smooth)" : "");
    printf("cell: the axis's angle about the loop's half-turn line %.15g rad\n", m->laxis);
    if (m->lcorner >= 0)
      printf("cell: at the corners four curved creases meet (one of each cell there): Theorem 5.1, P1 P2 P3 P4 = I to %.2g\n",
             m->lcorner);
    if (m->lclose)
      printf("cell: closed by varying %s %.12g -> %.12g and %s %.12g -> %.12g%s: g_A^%d g_B^%d = I to %.2g\n",
             cf_lvary_name(m->lvary[0]), m->lvary_from[0], m->lvary_to[0], cf_lvary_name(m->lvary[1]), m->lvary_from[1],
             m->lvary_to[1], m->lvary[0] == CF_LVARY_BENDING || m->lvary[1] == CF_LVARY_BENDING ? " (bending: its factor)" : "",
             m->lcpq[0], m->lcpq[1], m->lclosure);
    if (m->lpq[0] || m->lpq[1])
      printf("cell: the group closes: g_A^%d g_B^%d = I (the sheet rolls up without a seam)\n", m->lpq[0], m->lpq[1]);
    else
      printf("cell: the group does not close for |p*|, |q*| <= 50 (an open helical sheet)\n");
  } else
    printf("total: %.17g  (error estimate %.2g)\n", r->energy, m->energy_err);
  printf("checks: loop condition |G - 1| %.2g; developability at the creases (relative) %.2g; isometry %.2g; "
         "Theorem 5.1: P1...P%d = I to %.2g\n", r->closure, r->developability, r->isometry, m->n, thm);
  printf("mountains %d, valleys %d\n", nm, nvl);
  return EXIT_OK;
}

/* energy, shape and check of a curved Miura vertex (the file's `vertex:`) */
static int cmd_vertex(const args *a, cf_problem *p)
{
  cf_miura *m = p->vertex;
  char msg[500];
  cf_status st = cf_miura_build(m, msg, sizeof msg);
  if (st != CF_OK) {
    /* a vertex with loops fails along s (a crease unfolds, a tile's rulings meet): exit 3 */
    fprintf(stderr, "%s: vertex: %s\n", a->file, st == CF_EINVAL || (st > 0 && msg[0]) ? msg : cf_strerror(st));
    int rc = st == CF_EINVAL ? EXIT_USAGE : st > 0 ? EXIT_DOMAIN : EXIT_INTERNAL;
    json_error(st, rc, st == CF_EINVAL || (st > 0 && msg[0]) ? msg : cf_strerror(st), a->file, 0, 0, "vertex", NULL, 0);
    return rc;
  }
  cf_tcheck r;
  double thm = 0;
  st = cf_miura_validate(m, &r, &thm, msg, sizeof msg);
  if (st != CF_OK) {
    fprintf(stderr, "%s: %s\n", a->file, msg);
    json_error(st, EXIT_DOMAIN, msg, a->file, 0, 0, "vertex", NULL, 0);
    return EXIT_DOMAIN;
  }
  if (m->loops && a->cmd[0] != 's') return vertex_loops_report(a, m, &r, thm);
  cf_miura_screw col;
  cf_miura_column_screw(m, &col);
  int improper = col.improper;
  double *sc_e = col.axis, sc_th = col.theta, sc_ta = col.pitch, sc_r = col.radius;
  /* a fold of 180 degrees (folded flat): its sense is the layers' order, not told by the normals */
  int nm = 0, nvl = 0, nflat = 0;
  for (int j = 0; j < m->n; j++) {
    if (m->fold[j] > M_PI_CF - 1e-9) nflat++;
    else if (m->valley[j]) nvl++;
    else nm++;
  }
  if (a->cmd[0] == 'c' && a->json) {
    printf("{\"schema_version\":1,\"file\":");
    json_str(a->file);
    printf(",\"valid\":true,\"kind\":\"vertex\",\"loops\":false,\"creases\":%d,\"s\":[%.17g,%.17g],\"vertex_s\":%.17g,"
           "\"cells\":%d}\n", m->n, m->u1, m->u2, m->uv, m->copies);
    return EXIT_OK;
  }
  if (a->cmd[0] == 'c') {
    printf("%s: valid problem\n  curved Miura vertex: %d creases, sheet s in [%.17g, %.17g], vertex at s = %.17g, %d cell%s\n",
           a->file, m->n, m->u1, m->u2, m->uv, m->copies, m->copies == 1 ? "" : "s");
    return EXIT_OK;
  }
  if (a->cmd[0] == 'e') {
    if (a->json) {
      printf("{\"schema_version\":1,\"vertex\":{\"creases\":[");
      for (int j = 0; j < m->n; j++)
        printf("%s{\"direction\":%.17g,\"side\":\"%s\",\"fold_angle\":%.17g,\"assignment\":\"%c\"}", j ? "," : "", m->dir[j],
               m->side[j] > 0 ? "right" : "left", m->fold[j], m->fold[j] > M_PI_CF - 1e-9 ? 'U' : m->valley[j] ? 'V' : 'M');
      printf("],\"order\":[");
      for (int k = 0; k < m->n; k++) printf("%s%d", k ? "," : "", m->order[k] + 1);
      printf("],\"sectors\":[");
      for (int k = 0; k < m->n; k++) printf("%s%.17g", k ? "," : "", m->energy[k]);
      printf("],\"mountains\":%d,\"valleys\":%d,\"folded_flat\":%d},\"tiles\":[", nm, nvl, nflat);
      /* the sectors as tiles, objects as a crease's and a structure's */
      for (int k = 0; k < m->n; k++)
        printf("%s{\"tile\":%d,\"energy\":%.17g,\"creases\":[%d,%d]}", k ? "," : "", k + 1, m->energy[k] * cf_miura_cells(m),
               m->order[k] + 1, m->order[(k + 1) % m->n] + 1);
      printf("],");
      if (m->copies > 1)
        printf("\"column\":{\"copies\":%d,\"improper\":%s,\"theta\":%.17g,\"pitch\":%.17g,\"axis\":[%.17g,%.17g,%.17g],"
               "\"radius\":%.17g,\"edge_mismatch\":%.3g},", m->copies, improper ? "true" : "false", sc_th, sc_ta, sc_e[0], sc_e[1],
               sc_e[2], sc_r, r.stack_position);
      printf("\"total\":%.17g,\"abserr\":%.3g,\"checks\":{\"crease_mismatch\":%.3g,\"isometry\":%.3g,"
             "\"theorem_5_1\":%.3g},\"method\":\"cylindrical sectors, exact 1-D integral (Simpson on the grid)\"}\n",
             r.energy, m->energy_err, r.position, r.isometry, thm);
    } else {
      printf("vertex: %s  curved Miura vertex, %d creases  method: cylindrical sectors, exact 1-D integral (Simpson on the grid)\n",
             a->file, m->n);
      for (int j = 0; j < m->n; j++)
        printf("crease %d: direction %.12g rad (%s of the vertex)%s, fold angle %.9g deg, %s\n", j + 1, m->dir[j],
               m->side[j] > 0 ? "right" : "left", j == m->adjust ? " (adjusted to close the sheet)" : "",
               m->fold[j] * 180 / M_PI_CF,
               m->fold[j] > M_PI_CF - 1e-9 ? "folded flat (its sense is the layers' order)" : m->valley[j] ? "valley" : "mountain");
      for (int k = 0; k < m->n; k++)
        printf("sector %d (between creases %d and %d): energy %.17g\n", k + 1, m->order[k] + 1, m->order[(k + 1) % m->n] + 1,
               m->energy[k]);
      printf("total: %.17g  (%d cell%s; error estimate %.2g)\n", r.energy, m->copies, m->copies == 1 ? "" : "s",
             m->energy_err * m->copies);
      if (m->copies > 1)
        printf("column along the rulings: %d cells by gen = M_top (. + 2b e)%s; the screw %s turns %.12g rad and advances "
               "%.12g along [%.9g, %.9g, %.9g], the vertex %.9g from its axis; edges w = -b, b matched to %.2g\n", m->copies,
               improper ? ", improper (the cells alternate with their mirror images)" : "", improper ? "gen^2" : "gen", sc_th,
               sc_ta, sc_e[0], sc_e[1], sc_e[2], sc_r, r.stack_position);
      printf("checks: creases placed alike by both sectors %.2g; isometry %.2g; Theorem 5.1: P1...P%d = I to %.2g\n",
             r.position, r.isometry, m->n, thm);
      printf("mountains %d, valleys %d", nm, nvl);
      if (nflat) printf(", folded flat %d (the sheet lies on itself there; their sense is the layers' order)", nflat);
      printf("\n");
      if (!nflat && m->n == 4 && nm != 1 && nvl != 1)
        printf("  (a degree-4 vertex folds 3:1 when its tiles do not cross: these cross near it)\n");
    }
    return EXIT_OK;
  }
  if (!a->out) return usage_error(usage_shape, "shape needs --out DIR%s", "");
  size_t ns = (size_t)(a->ns ? a->ns : 64), nv = (size_t)(a->nv ? a->nv : 8);
  char cells[64];
  int ncell = (int)cf_miura_cells(m);
  snprintf(cells, sizeof cells, "%d cells", ncell);
  if (mesh_too_large(a->file, cells, ns, nv, (double)(ns / 2 + 1) * (double)(nv + 1) * (m->n + 2) * ncell))
    return EXIT_USAGE;
  cf_mesh me;
  st = cf_miura_mesh(m, ns, nv, m->copies, &me);
  if (st != CF_OK) {
    fprintf(stderr, "%s: cannot mesh the vertex (--ns %zu, --nv %zu): %s\n", a->file, ns, nv, cf_strerror(st));
    return st == CF_EINVAL ? EXIT_USAGE : EXIT_INTERNAL;
  }
  if (mkdir_p(a->out) != 0) {
    fprintf(stderr, "curvefold: cannot create the folder %s: %s\n", a->out, strerror(errno));
    cf_mesh_clear(&me);
    return EXIT_USAGE;
  }
  char title[200];
  snprintf(title, sizeof title, "%s  curved Miura vertex%s, %d creases%s%s  energy %.6g", a->file,
           m->loops ? " with ruling loops" : "", m->n, ncell > 1 ? ", " : "", ncell > 1 ? cells : "", r.energy);
  int rc = write_shape_files(a->out, &me, title, a->ascii, a->svg_mm);
  cf_mesh_clear(&me);
  if (rc == EXIT_OK) printf("energy: total %.17g over %d sectors x %d cells\n", r.energy, m->n, ncell);
  return rc;
}

static int cmd_check(const args *a, const cf_problem *p)
{
  const char *kind[5] = {"number", "expression", "table", "legendre series", "bernstein series"};
  if (a->json) {
    printf("{\"schema_version\":1,\"file\":");
    json_str(a->file);
    printf(",\"valid\":true,\"kind\":\"crease\",\"s\":[%.17g,%.17g],\"mode\":\"%s\",\"kappa\":\"%s\",\"tau\":\"%s\",\"tiles\":[",
           p->crease.s1, p->crease.s2, p->crease.gamma ? "design" : "folding", kind[cf_field_get_kind(p->crease.kappa)],
           kind[cf_field_get_kind(p->crease.tau)]);
    cf_crease rv;
    const cf_crease *r = cf_crease_side(&p->crease, 1, &rv); /* the right tile's sheet */
    for (int i = 0; i < 2; i++) {
      printf("%s{\"side\":\"%s\",\"boundary_pieces\":%zu,\"thickness\":\"%s\"", i ? "," : "", cf_side_name((cf_side)i),
             p->tile[i].boundary.n, p->tile[i].h ? "profile" : p->tile[i].hx ? "sheet field" : "constant");
      /* two sheets: the right tile's own sheet and its mode */
      if (i == 1 && cf_crease_two_sheets(&p->crease))
        printf(",\"sheet\":{\"mode\":\"%s\",\"start\":[%.17g,%.17g],\"heading\":%.17g}", r->gamma ? "design" : "folding",
               r->start[0], r->start[1], r->heading);
      printf("}");
    }
    printf("],\"branch\":\"%s\",\"modulus\":%.17g}\n", cf_branch_name(p->branch), p->modulus);
    return EXIT_OK;
  }
  printf("%s: valid problem\n", a->file);
  printf("  crease s in [%.17g, %.17g], %s mode\n", p->crease.s1, p->crease.s2,
         p->crease.gamma ? "design (gamma given)" : "folding (kappa0 given)");
  printf("  kappa: %s, tau: %s\n", kind[cf_field_get_kind(p->crease.kappa)],
         kind[cf_field_get_kind(p->crease.tau)]);
  for (int i = 0; i < 2; i++)
    printf("  %s tile: %zu boundary piece(s), thickness %s\n", cf_side_name((cf_side)i),
           p->tile[i].boundary.n, p->tile[i].h ? (cf_field_get_kind(p->tile[i].h) == CF_FIELD_BERNSTEIN ? "profile h(s) (Bernstein)" : "profile h(s)")
                                  : p->tile[i].hx ? "sheet field h(x, y)" : "constant");
  cf_crease rv;
  const cf_crease *r = cf_crease_side(&p->crease, 1, &rv);
  if (cf_crease_two_sheets(&p->crease))
    printf("  right tile from its own sheet: %s, x0(s1) = (%.17g, %.17g), heading %.17g rad\n",
           r->gamma ? "design (gamma given)" : "folding (kappa0 given)", r->start[0], r->start[1], r->heading);
  printf("  branch %s, modulus %.17g\n", cf_branch_name(p->branch), p->modulus);
  return EXIT_OK;
}

/* ---------------------------------------------------------------- dispatch */
/* Every command takes every kind of scene: a single crease, a group-orbit structure, a curved
 * Miura vertex.  One row per command: its usage and its handler for each kind. */
typedef struct {
  args *a;
  cf_problem *p;
  int *argc;
  char ***argv;
} run_ctx;
typedef int (*run_fn)(run_ctx *r);

/* a single crease's energy and shape need a plan */
static int run_with_plan(run_ctx *r, int (*cmd)(const args *, cf_problem *, cf_plan *))
{
  cf_plan *plan = NULL;
  cf_status st = cf_plan_alloc(r->p, &plan);
  if (st != CF_OK && cf_status_is_domain(st)) { /* e.g. gamma = pi/2: the state is no fold (exit 3) */
    /* two sheets: the sheet whose reference crease cannot be built (the plan does not say which) */
    int side = -1;
    for (int k = 0; k < 2 && side < 0 && cf_crease_two_sheets(&r->p->crease); k++) {
      cf_crease view;
      cf_refcrease *rc = NULL;
      if (cf_refcrease_alloc(cf_crease_side(&r->p->crease, k, &view), r->p->t, &rc) != CF_OK) side = k;
      cf_refcrease_free(rc);
    }
    char why[300];
    snprintf(why, sizeof why, "%s (found while planning %s)", cf_strerror(st),
             side < 0 ? "the crease" : side ? "the right tile's own sheet" : "the left tile's sheet");
    fprintf(stderr, "%s: not an isometric fold: %s\n", r->a->file, why);
    json_error(st, EXIT_DOMAIN, why, r->a->file, 0, 0, NULL, NULL, 0); /* no s to name: the sheet is in the message */
    return EXIT_DOMAIN;
  }
  if (st != CF_OK) {
    fprintf(stderr, "%s: cannot plan the problem: %s\n", r->a->file, cf_strerror(st));
    json_error(st, st == CF_EINVAL ? EXIT_USAGE : EXIT_INTERNAL, cf_strerror(st), r->a->file, 0, 0, NULL, NULL, 0);
    return st == CF_EINVAL ? EXIT_USAGE : EXIT_INTERNAL;
  }
  int rc = cmd(r->a, r->p, plan);
  cf_plan_free(plan);
  return rc;
}
static int run_energy(run_ctx *r) { return run_with_plan(r, cmd_energy); }
static int run_shape(run_ctx *r) { return run_with_plan(r, cmd_shape); }
static int run_check(run_ctx *r) { return cmd_check(r->a, r->p); }
static int run_design(run_ctx *r) { return cmd_design(r->a, r->p); }
static int run_path(run_ctx *r)
{
  if (r->a->nkey > 0) {
    fprintf(stderr, "%s: --key is for structures and vertices; a single crease's path optimises its kappa and tau "
            "(path without --key)\n", r->a->file);
    return EXIT_USAGE;
  }
  return cmd_path(r->a, r->p);
}
/* a structure or a vertex scans over t, the material and its cell's numeric keys (cf_param_resolve) */
static int run_scan(run_ctx *r)
{
  int rank, size;
  cf_mpi_start(r->argc, r->argv, &rank, &size);
  int rc = cmd_scan(r->a, r->p, rank, size);
  cf_mpi_stop();
  return rc;
}
static int run_kpath(run_ctx *r) { return cmd_kpath(r->a, r->p); }
static int run_tdesign(run_ctx *r) { return cmd_tdesign(r->a, r->p); }
/* energy, shape and check of a structure or a vertex, at --t or the file's t */
static int run_structure(run_ctx *r)
{
  r->p->structure->t = r->a->has_t ? r->a->t : r->p->t;
  return cmd_structure(r->a, r->p);
}
static int run_vertex(run_ctx *r)
{
  r->p->vertex->t = r->a->has_t ? r->a->t : r->p->t;
  return cmd_vertex(r->a, r->p);
}

static const struct {
  const char *name;
  const char **usage;
  run_fn crease, structure, vertex;
} commands[] = {
    {"energy", &usage_energy, run_energy, run_structure, run_vertex},
    {"shape", &usage_shape, run_shape, run_structure, run_vertex},
    {"check", &usage_check, run_check, run_structure, run_vertex},
    {"scan", &usage_scan, run_scan, run_scan, run_scan},
    {"path", &usage_path, run_path, run_kpath, run_kpath},
    {"design", &usage_design, run_design, run_tdesign, run_tdesign},
};

/* The command line read into a (its command's row in *cmd): -1 to go on, else the exit code (the
 * help, the version, a usage error).  Shared by main and the fuzz target's cf_cli_parse. */
static int read_command_line(int argc, char **argv, args *a, size_t *cmd)
{
  if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    fputs(usage_main, argc < 2 ? stderr : stdout);
    return argc < 2 ? EXIT_USAGE : EXIT_OK;
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("curvefold %s (scan across processes: %s)\n", CF_VERSION, cf_mpi_available() ? "mpi" : "no mpi");
    return EXIT_OK;
  }
  memset(a, 0, sizeof *a);
  a->cmd = argv[1];
  cf_path_opts_default(&a->po);
  cf_design_opts_default(&a->dopt);
  a->frames = 21;
  for (int k = 0; k < CF_KPATH_MAX; k++) a->scale[k] = 1;
  size_t c = 0, ncmd = sizeof commands / sizeof commands[0];
  while (c < ncmd && strcmp(a->cmd, commands[c].name) != 0) c++;
  if (c == ncmd) return usage_error(usage_main, "unknown command \"%s\"", a->cmd);
  *cmd = c;
  int rc = parse_args(argc, argv, a, *commands[c].usage);
  if (rc >= 0) free_set_files(a);
  return rc;
}

#ifdef CF_CLI_FUZZ
/* tests/fuzz/fuzz_cli.c: the command line alone (no problem is read, nothing is written) */
int cf_cli_parse(int argc, char **argv);
int cf_cli_parse(int argc, char **argv)
{
  args a;
  size_t c;
  int rc = read_command_line(argc, argv, &a, &c);
  if (rc < 0) free_set_files(&a);
  return rc < 0 ? EXIT_OK : rc;
}
#else
int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  /* a file-size limit (ulimit -f) fails the write that meets it (EFBIG), which each writer reports
   * and cleans up after, instead of killing the process with its temporaries left (found by review) */
  signal(SIGXFSZ, SIG_IGN);
  args a;
  size_t c = 0;
  int rc = read_command_line(argc, argv, &a, &c);
  if (rc >= 0) return rc;
  cf_problem p;
  cf_diag d;
  char *text = NULL;
  size_t len = 0;
  cf_status st = cf_problem_read(a.file, &text, &len, &d);
  if (st == CF_OK) {
    cf_problem_init(&p);
    st = cf_problem_parse(text, len, a.file, a.sets, a.nsets, &p, &d);
  }
  if (st != CF_OK) {
    free(text);
    free_set_files(&a);
    return report_input(&d, st);
  }
  a.text = text, a.textlen = len;
  run_ctx r = {&a, &p, &argc, &argv};
  rc = (p.vertex ? commands[c].vertex : p.structure ? commands[c].structure : commands[c].crease)(&r);
  cf_problem_clear(&p);
  free(text);
  free_set_files(&a); /* a.sets point into them until here: a scan's identity and scan.json name them */
  return rc;
}
#endif
