/* A design's options by name, as `curvefold design --NAME VALUE` takes them: one parser for the
 * CLI and for a host program or a binding (cf_embed_design, the Python package's design()), so
 * that both accept the same names and values and refuse the same mistakes with the same words. */
#define _POSIX_C_SOURCE 200809L
#include "app/app.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int num(const char *s, double *v)
{
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return *s && !*end && !errno && isfinite(*v);
}

static int integer(const char *s, long *v)
{
  char *end;
  errno = 0;
  *v = strtol(s, &end, 10);
  return *s && !*end && !errno;
}

static int range(const char *v, double *lo, double *hi)
{
  char buf[128];
  if (strlen(v) >= sizeof buf) return 0;
  memcpy(buf, v, strlen(v) + 1);
  char *c = strchr(buf, ':');
  return c && (*c = 0, num(buf, lo)) && num(c + 1, hi);
}

static cf_status bad(char *msg, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static cf_status bad(char *msg, size_t len, const char *fmt, ...)
{
  if (msg && len) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, len, fmt, ap);
    va_end(ap);
  }
  return CF_EINVAL;
}

static const char *const names[] = {"model", "tiles", "h-range", "volume", "volume-max", "no-budget", "goal",
                                    "target-branch", "margin", "path", "target", "profile", "algorithm", "maxeval",
                                    "nodes", "goal-tol", NULL};

int cf_design_opt_known(const char *name)
{
  for (int k = 0; names[k]; k++)
    if (strcmp(names[k], name) == 0) return strcmp(name, "no-budget") == 0 ? 1 : 2;
  return 0;
}

cf_status cf_design_opts_set(cf_design_opts *d, const char *name, const char *v, char *msg, size_t len)
{
  if (msg && len) msg[0] = 0;
  if (strcmp(name, "no-budget") == 0) {
    d->budget = CF_BUDGET_NONE;
    return CF_OK;
  }
  if (!v) return bad(msg, len, "--%s needs a value", name);
  double x, y;
  long n;
  if (strcmp(name, "model") == 0) {
    const char *c = strchr(v, ':');
    size_t L = c ? (size_t)(c - v) : strlen(v);
    d->coefs = -1;
    if (c && (!integer(c + 1, &n) || n < 0 || n > 64))
      return bad(msg, len, "--model %s: the number after ':' must be an integer (profile 1..64, sheet 0..6)", v);
    if (L == 4 && strncmp(v, "tile", 4) == 0 && !c) d->model = CF_HMODEL_TILE;
    else if (L == 7 && strncmp(v, "profile", 7) == 0) d->model = CF_HMODEL_PROFILE, d->coefs = c ? (int)n : -1;
    else if (L == 5 && strncmp(v, "sheet", 5) == 0) d->model = CF_HMODEL_SHEET, d->coefs = c ? (int)n : -1;
    else return bad(msg, len, "--model is tile, profile[:N] or sheet[:P], got \"%s\"", v);
  } else if (strcmp(name, "tiles") == 0) {
    if (strcmp(v, "left") == 0) d->tiles = 1;
    else if (strcmp(v, "right") == 0) d->tiles = 2;
    else if (strcmp(v, "both") == 0) d->tiles = 3;
    else return bad(msg, len, "--tiles is left, right or both, got \"%s\"", v);
  } else if (strcmp(name, "h-range") == 0) {
    if (!range(v, &x, &y)) return bad(msg, len, "--h-range needs A:B, got \"%s\"", v);
    d->h_min = x, d->h_max = y;
  } else if (strcmp(name, "volume") == 0 || strcmp(name, "volume-max") == 0) {
    if (!num(v, &x)) return bad(msg, len, "--%s needs a number, got \"%s\"", name, v);
    d->volume = x;
    d->budget = name[6] == '-' ? CF_BUDGET_MAX : CF_BUDGET_FIXED;
  } else if (strcmp(name, "goal") == 0) {
    if (strcmp(v, "branch") == 0) d->goal = CF_GOAL_BRANCH;
    else if (strcmp(v, "stiffness") == 0) d->goal = CF_GOAL_STIFFNESS;
    else if (strcmp(v, "profile") == 0) d->goal = CF_GOAL_PROFILE;
    else return bad(msg, len, "--goal is branch, stiffness or profile, got \"%s\"", v);
  } else if (strcmp(name, "target-branch") == 0) {
    d->target = -1;
    for (int b = 0; b < 4; b++)
      if (strcmp(v, cf_branch_name((cf_branch)b)) == 0) d->target = b;
    /* AB and BA: a two-sheet crease's (the design checks that the problem has two sheets) */
    if (d->target < 0) return bad(msg, len, "--target-branch is A or B (AB or BA with two sheets), got \"%s\"", v);
  } else if (strcmp(name, "margin") == 0) {
    if (strcmp(v, "ratio") == 0) d->difference = 0;
    else if (strcmp(v, "difference") == 0) d->difference = 1;
    else return bad(msg, len, "--margin is ratio or difference, got \"%s\"", v);
  } else if (strcmp(name, "path") == 0) {
    char buf[128];
    snprintf(buf, sizeof buf, "%s", v);
    char *c1 = strchr(buf, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (strlen(v) >= sizeof buf || !c2 || (*c1 = 0, *c2 = 0, !num(buf, &x)) || !num(c1 + 1, &y) ||
        !integer(c2 + 1, &n) || n < 1 || n > 4096 || !(y != x))
      return bad(msg, len, "--path needs T0:T1:N with T0 != T1 and N in 1..4096, got \"%s\"", v);
    d->t0 = x, d->t1 = y, d->path_n = (int)n;
  } else if (strcmp(name, "target") == 0) {
    if (d->ntargets == CF_DESIGN_MAX_TARGETS) return bad(msg, len, "at most %d targets", CF_DESIGN_MAX_TARGETS);
    cf_design_target *T = &d->targets[d->ntargets];
    char buf[160];
    snprintf(buf, sizeof buf, "%s", v);
    char *at = strchr(buf, '@'), *eq = at ? strchr(at, '=') : NULL;
    if (strlen(v) >= sizeof buf || !at || !eq) return bad(msg, len, "--target needs KIND[:TILE]@T=VALUE, got \"%s\"", v);
    *at = 0;
    *eq = 0;
    char *col = strchr(buf, ':');
    if (col) *col = 0;
    T->tile = 2;
    if (strcmp(buf, "energy") == 0) T->slope = 0;
    else if (strcmp(buf, "slope") == 0) T->slope = 1;
    else return bad(msg, len, "--target kind is energy or slope, got \"%s\"", buf);
    if (col) {
      if (strcmp(col + 1, "left") == 0) T->tile = 0;
      else if (strcmp(col + 1, "right") == 0) T->tile = 1;
      else if (strcmp(col + 1, "total") == 0) T->tile = 2;
      else return bad(msg, len, "--target tile is left, right or total, got \"%s\"", col + 1);
    }
    if (!num(at + 1, &T->t) || !num(eq + 1, &T->value))
      return bad(msg, len, "--target needs numbers in KIND[:TILE]@T=VALUE, got \"%s\"", v);
    d->ntargets++;
  } else if (strcmp(name, "profile") == 0) {
    d->profile = v; /* kept, not copied: v outlives the options (the CLI's argv, the binding's copy) */
  } else if (strcmp(name, "algorithm") == 0) {
    d->algorithm = v;
  } else if (strcmp(name, "maxeval") == 0 || strcmp(name, "nodes") == 0) {
    long lo = name[0] == 'n' ? 2 : 1, hi = name[0] == 'n' ? 64 : 100000000;
    if (!integer(v, &n) || n < lo || n > hi)
      return bad(msg, len, "--%s needs an integer in %ld..%ld, got \"%s\"", name, lo, hi, v);
    if (name[0] == 'n') d->nodes = (int)n;
    else d->maxeval = (int)n;
  } else if (strcmp(name, "goal-tol") == 0) {
    if (!num(v, &x) || !(x > 0)) return bad(msg, len, "--goal-tol needs a number > 0, got \"%s\"", v);
    d->goal_tol = x;
  } else
    return bad(msg, len, "unknown design option \"%s\" (model, tiles, h-range, volume, volume-max, no-budget, goal, "
               "target-branch, margin, path, target, profile, algorithm, maxeval, nodes, goal-tol)", name);
  return CF_OK;
}
