/* The curvefold command-line tool: argument parsing, messages and exit codes; no numerics.
 *
 * Exit codes: 0 success; 1 internal or numerical failure; 2 bad usage or invalid input;
 * 3 the requested state is not an isometric fold. */
#define _POSIX_C_SOURCE 200809L
#include "curvefold.h"

#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { EXIT_OK = 0, EXIT_INTERNAL = 1, EXIT_USAGE = 2, EXIT_DOMAIN = 3 };
#define MAX_SETS 256

static const char *usage_main =
    "usage: curvefold COMMAND FILE [options]\n"
    "\n"
    "Curved-tile origami: fold a flat sheet along a curved crease and compute the\n"
    "Kirchhoff bending energy of both tiles exactly.\n"
    "\n"
    "commands:\n"
    "  energy FILE   print the energy of each tile and the total\n"
    "  shape FILE    write the flat sheet and folded tiles (VTK .vtp, OBJ, FOLD)\n"
    "  check FILE    validate a problem file\n"
    "\n"
    "Run 'curvefold COMMAND --help' for a command's options.\n"
    "exit codes: 0 ok, 1 internal/numerical failure, 2 bad usage or input, 3 not an isometric fold\n";

static const char *usage_energy =
    "usage: curvefold energy FILE [--t T] [--set KEY.PATH=VALUE]... [--json]\n"
    "  --t T          folding time (default: the file's t, else 0)\n"
    "  --set K=V      override a value of the file, e.g. --set crease.folded.kappa=2\n"
    "  --json         print one JSON object instead of text\n";
static const char *usage_shape =
    "usage: curvefold shape FILE [--t T] [--set KEY.PATH=VALUE]... --out DIR [--ns N] [--nv N]\n"
    "  --out DIR      output folder (created if missing): flat.vtp folded.vtp folded.obj shape.fold\n"
    "  --ns N, --nv N mesh divisions along the crease (default 64) and along rulings (default 16)\n"
    "  --t T, --set   as for energy\n";
static const char *usage_check =
    "usage: curvefold check FILE [--set KEY.PATH=VALUE]...\n"
    "  validates FILE: keys, types, ranges, expressions; prints a summary\n";

typedef struct {
  const char *cmd, *file, *out;
  const char *sets[MAX_SETS];
  size_t nsets;
  int json, has_t;
  double t;
  long ns, nv;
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

static int parse_args(int argc, char **argv, args *a, const char *usage)
{
  for (int i = 2; i < argc; i++) {
    const char *o = argv[i];
    int more = i + 1 < argc;
    if (strcmp(o, "--help") == 0 || strcmp(o, "-h") == 0) {
      fputs(usage, stdout);
      exit(EXIT_OK);
    } else if (strcmp(o, "--json") == 0 && a->cmd[0] == 'e') {
      a->json = 1;
    } else if (strcmp(o, "--t") == 0 && strcmp(a->cmd, "check") != 0) {
      if (!more || !parse_double(argv[++i], &a->t))
        return usage_error(usage, "--t needs a finite number, got \"%s\"", more ? argv[i] : "");
      a->has_t = 1;
    } else if (strcmp(o, "--set") == 0) {
      if (!more || !strchr(argv[i + 1], '='))
        return usage_error(usage, "--set needs KEY.PATH=VALUE, got \"%s\"", more ? argv[i + 1] : "");
      if (a->nsets == MAX_SETS) return usage_error(usage, "too many --set options (at most %s)", "256");
      a->sets[a->nsets++] = argv[++i];
    } else if (strcmp(o, "--out") == 0 && a->cmd[0] == 's') {
      if (!more) return usage_error(usage, "--out needs a folder%s", "");
      a->out = argv[++i];
    } else if ((strcmp(o, "--ns") == 0 || strcmp(o, "--nv") == 0) && a->cmd[0] == 's') {
      long *dst = o[3] == 's' ? &a->ns : &a->nv;
      if (!more || !parse_long(argv[++i], dst) || *dst < 1 || *dst > 10000)
        return usage_error(usage, "--ns/--nv need an integer in 1..10000, got \"%s\"", more ? argv[i] : "");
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

static int report_input(const cf_diag *d, cf_status st)
{
  if (st == CF_ENOMEM) {
    fprintf(stderr, "curvefold: out of memory\n");
    return EXIT_INTERNAL;
  }
  if (d->line > 0)
    fprintf(stderr, "%s:%d:%d: %s", d->file, d->line, d->col, d->msg);
  else
    fprintf(stderr, "%s: %s", d->file, d->msg);
  if (d->key[0] && !strstr(d->msg, d->key)) fprintf(stderr, " (key %s)", d->key);
  fprintf(stderr, "\n");
  return EXIT_USAGE;
}

static int report_energy_failure(const char *file, const cf_energy *e)
{
  cf_status st = e->status;
  if (cf_status_is_domain(st)) {
    fprintf(stderr, "%s: not an isometric fold: %s, in the %s tile at s=%.17g\n", file,
            cf_strerror(st), cf_side_name(e->fail_side), e->fail_s);
    return EXIT_DOMAIN;
  }
  if (st == CF_EINVAL) {
    fprintf(stderr, "%s: invalid value in the %s tile at s=%.17g: the thickness profile is <= 0; "
            "expected h(s) > 0\n", file, cf_side_name(e->fail_side), e->fail_s);
    return EXIT_USAGE;
  }
  if (st == CF_ENONFINITE) {
    fprintf(stderr, "%s: a field of the problem is not finite (NaN or inf) in the %s tile at "
            "s=%.17g; expected expressions that are finite on the crease\n",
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
    printf("{\"tiles\":[");
    for (int i = 0; i < 2; i++)
      printf("%s{\"side\":\"%s\",\"surface\":%d,\"energy\":%.17g,\"abserr\":%.3g,\"panels\":%d,"
             "\"evals\":%d,\"kinks\":%zu}",
             i ? "," : "", cf_side_name(e.tile[i].side), e.tile[i].surface, e.tile[i].energy,
             e.tile[i].abserr, e.tile[i].panels, e.tile[i].evals, e.tile[i].nkinks);
    printf("],\"total\":%.17g,\"abserr\":%.3g,\"feasible\":true,\"t\":%.17g,\"branch\":\"%c\","
           "\"method\":\"%s\"}\n",
           e.total, e.abserr, t, p->branch == CF_BRANCH_A ? 'A' : 'B', e.method);
  } else {
    printf("problem: %s  t = %.17g  branch %c  method: %s\n", a->file, t,
           p->branch == CF_BRANCH_A ? 'A' : 'B', e.method);
    for (int i = 0; i < 2; i++)
      printf("%-5s tile (surface %d): energy %.17g  +- %.2g\n", cf_side_name(e.tile[i].side),
             e.tile[i].surface, e.tile[i].energy, e.tile[i].abserr);
    printf("total: %.17g  +- %.2g\n", e.total, e.abserr);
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
  const char *names[4] = {"flat.vtp", "folded.vtp", "folded.obj", "shape.fold"};
  int rc = EXIT_OK;
  for (int i = 0; i < 4 && rc == EXIT_OK; i++) {
    size_t len = strlen(a->out) + strlen(names[i]) + 2;
    char *path = malloc(len);
    if (!path) {
      rc = EXIT_INTERNAL;
      break;
    }
    snprintf(path, len, "%s/%s", a->out, names[i]);
    st = i == 0 ? cf_write_vtp(&m, 0, path)
                : i == 1 ? cf_write_vtp(&m, 1, path) : i == 2 ? cf_write_obj(&m, path) : cf_write_fold(&m, path);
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
  if (rc == EXIT_OK)
    printf("energy: left %.17g  right %.17g  total %.17g  (%s crease)\n", e.tile[0].energy,
           e.tile[1].energy, e.total, m.valley ? "valley" : "mountain");
  return rc;
}

static int cmd_check(const args *a, const cf_problem *p)
{
  const char *kind[3] = {"number", "expression", "table"};
  printf("%s: valid problem\n", a->file);
  printf("  crease s in [%.17g, %.17g], %s mode\n", p->crease.s1, p->crease.s2,
         p->crease.gamma ? "design (gamma given)" : "folding (kappa0 given)");
  printf("  kappa: %s, tau: %s\n", kind[cf_field_get_kind(p->crease.kappa)],
         kind[cf_field_get_kind(p->crease.tau)]);
  for (int i = 0; i < 2; i++)
    printf("  %s tile: %zu boundary piece(s), thickness %s\n", cf_side_name((cf_side)i),
           p->tile[i].boundary.n, p->tile[i].h ? "profile h(s)" : "constant");
  printf("  branch %c, modulus %.17g\n", p->branch == CF_BRANCH_A ? 'A' : 'B', p->modulus);
  return EXIT_OK;
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    fputs(usage_main, argc < 2 ? stderr : stdout);
    return argc < 2 ? EXIT_USAGE : EXIT_OK;
  }
  if (strcmp(argv[1], "--version") == 0) {
    printf("curvefold %s\n", CF_VERSION);
    return EXIT_OK;
  }
  args a;
  memset(&a, 0, sizeof a);
  a.cmd = argv[1];
  const char *usage = strcmp(a.cmd, "energy") == 0  ? usage_energy
                      : strcmp(a.cmd, "shape") == 0 ? usage_shape
                      : strcmp(a.cmd, "check") == 0 ? usage_check
                                                    : NULL;
  if (!usage) return usage_error(usage_main, "unknown command \"%s\"", a.cmd);
  int rc = parse_args(argc, argv, &a, usage);
  if (rc >= 0) return rc;

  cf_problem p;
  cf_diag d;
  cf_status st = cf_problem_load(a.file, a.sets, a.nsets, &p, &d);
  if (st != CF_OK) return report_input(&d, st);
  if (a.cmd[0] == 'c') {
    rc = cmd_check(&a, &p);
    cf_problem_clear(&p);
    return rc;
  }
  cf_plan *plan = NULL;
  st = cf_plan_alloc(&p, &plan);
  if (st != CF_OK) {
    fprintf(stderr, "%s: cannot plan the problem: %s\n", a.file, cf_strerror(st));
    cf_problem_clear(&p);
    return st == CF_EINVAL ? EXIT_USAGE : EXIT_INTERNAL;
  }
  rc = a.cmd[0] == 'e' ? cmd_energy(&a, &p, plan) : cmd_shape(&a, &p, plan);
  cf_plan_free(plan);
  cf_problem_clear(&p);
  return rc;
}
