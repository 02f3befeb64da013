/* The fast validation of structures and vertices against the validation as it was (issue #21):
 * cf_tstructure_validate and cf_miura_validate against cf_tstructure_validate_reference and
 * cf_miura_validate_reference (the old check, flat-overlap and crossing code, kept in the library
 * under those names), on every structure and vertex of problems/, on their copies varied, and on
 * 10^4 random states of their numeric keys (a fixed seed), with the AVX versions of the fast tests
 * and again with their plain versions (cf_avx_set(0)).  The tolerance is zero throughout: the
 * same status, the same message byte for byte and the same checks (cf_tcheck, Theorem 5.1's
 * residual) bit for bit; the public overlap and crossing tests report the same cells and points.
 * The random states are spread over the files so that the whole runs in well under a minute on two
 * threads; the counts per verdict show that valid states and every kind of failure occur. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "curvefold.h"
#include "orbit/orbit.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* problems/ beside this file's directory (tests/), or CF_PROBLEMS_DIR */
static char problems_dir[1024];
static void find_problems(void)
{
  const char *env = getenv("CF_PROBLEMS_DIR");
  if (env) {
    snprintf(problems_dir, sizeof problems_dir, "%s", env);
    return;
  }
  snprintf(problems_dir, sizeof problems_dir, "%s", __FILE__);
  char *slash = strrchr(problems_dir, '/');
  if (slash) *slash = 0, slash = strrchr(problems_dir, '/');
  if (slash) snprintf(slash + 1, sizeof problems_dir - (size_t)(slash + 1 - problems_dir), "problems");
  else snprintf(problems_dir, sizeof problems_dir, "../problems");
}

/* the verdicts counted */
enum { V_OK, V_CLOSE, V_STACK, V_COPIES, V_OVERLAP, V_CROSS, V_OTHER, V_NOBUILD, V_N };
static const char *vname[V_N] = {"valid", "does not close", "stacking or cell checks", "copies refused",
                                 "flat overlap", "crossing in space", "other", "(does not build)"};

static int verdict(cf_status st, const char *msg)
{
  if (st == CF_OK) return V_OK;
  if (strstr(msg, "does not close")) return V_CLOSE;
  if (strstr(msg, "overlap at")) return V_OVERLAP;
  if (strstr(msg, "cross each other")) return V_CROSS;
  if (st == CF_ECLOSE) return V_STACK;
  if (st == CF_EINVAL) return V_COPIES;
  return V_OTHER;
}

/* one state of p (built): the fast validation against the reference, everything the caller sees.
 * `parts` also compares the public overlap and crossing tests of a structure with theirs. */
typedef struct {
  long states, mismatch, count[V_N], parts, part_overlaps, part_crossings;
  char first[1200]; /* the first mismatch, described */
} tally;

static void compare_state(const cf_problem *p, const char *what, int parts, tally *t)
{
  char m1[1024] = "", m2[1024] = "";
  cf_tcheck r1, r2;
  memset(&r1, 0, sizeof r1), memset(&r2, 0, sizeof r2);
  cf_status s1, s2;
  double th1 = 0, th2 = 0;
  int same = 1;
  if (p->structure) {
    s1 = cf_tstructure_validate(p->structure, p->copies, &r1, m1, sizeof m1);
    s2 = cf_tstructure_validate_reference(p->structure, p->copies, &r2, m2, sizeof m2);
  } else {
    s1 = cf_miura_validate(p->vertex, &r1, &th1, m1, sizeof m1);
    s2 = cf_miura_validate_reference(p->vertex, &r2, &th2, m2, sizeof m2);
    same &= memcmp(&th1, &th2, sizeof th1) == 0;
  }
  same &= s1 == s2 && strcmp(m1, m2) == 0 && memcmp(&r1, &r2, sizeof r1) == 0;
  if (parts && p->structure) {
    int o1 = 0, o2 = 0, c1[2] = {0, 0}, c2[2] = {0, 0};
    double w1[3] = {0, 0, 0}, w2[3] = {0, 0, 0};
    cf_status a = cf_tstructure_overlap(p->structure, p->copies, &o1, c1, w1);
    cf_status b = cf_tstructure_overlap_reference(p->structure, p->copies, &o2, c2, w2);
    same &= a == b && o1 == o2 && (!o1 || (c1[0] == c2[0] && c1[1] == c2[1] && memcmp(w1, w2, 2 * sizeof *w1) == 0));
    t->parts++, t->part_overlaps += o2;
    a = cf_tstructure_cross(p->structure, p->copies, &o1, c1, w1);
    b = cf_tstructure_cross_reference(p->structure, p->copies, &o2, c2, w2);
    same &= a == b && o1 == o2 && (!o1 || (c1[0] == c2[0] && c1[1] == c2[1] && memcmp(w1, w2, sizeof w1) == 0));
    t->part_crossings += o2;
  }
  t->states++;
  t->count[verdict(s2, m2)]++;
  if (!same) {
    if (!t->mismatch)
      snprintf(t->first, sizeof t->first, "%s: fast %d \"%.400s\" (isometry %.17g), reference %d \"%.400s\" (isometry %.17g)",
               what, s1, m1, r1.isometry, s2, m2, r2.isometry);
    t->mismatch++;
  }
}

static int load(const char *file, cf_problem *p)
{
  char path[1200];
  snprintf(path, sizeof path, "%s/%s", problems_dir, file);
  cf_diag d;
  if (cf_problem_load(path, NULL, 0, p, &d) != CF_OK) {
    printf("%s: %s\n", path, d.msg);
    return 0;
  }
  return 1;
}

static cf_status build(cf_problem *p)
{
  return p->structure ? cf_tcell_build(p->structure, NULL, 0) : cf_miura_build(p->vertex, NULL, 0);
}

static const char *files[] = {"translation.yaml", "buckled-cylinder.yaml", "helical.yaml", "conformal.yaml",
                              "buckled-cone.yaml", "rotation.yaml", "rotation-cone.yaml", "rotation-fan.yaml",
                              "rotation-rings.yaml", "miura-vertex.yaml", "miura-loops.yaml", "miura-sheet.yaml",
                              "miura-cell.yaml", "miura-tube.yaml"};
#define NFILES (sizeof files / sizeof *files)

/* every structure and vertex of problems/ as the file gives it, then with its copies varied (more
 * cells than the overlap's 16, where the two tests' meshes differ; a single cell) */
static void problem_files(void)
{
  for (size_t f = 0; f < NFILES; f++) {
    cf_problem p;
    if (!check_true(load(files[f], &p), "a problem file loads")) continue;
    if (!check_true(build(&p) == CF_OK, "its structure or vertex builds")) {
      cf_problem_clear(&p);
      continue;
    }
    tally t;
    memset(&t, 0, sizeof t);
    compare_state(&p, files[f], 1, &t);
    if (p.structure) {
      cf_tcheck a, b;
      cf_tstructure_check(p.structure, p.copies[0], &a);
      cf_tstructure_check_reference(p.structure, p.copies[0], &b);
      check_true(memcmp(&a, &b, sizeof a) == 0, "a structure's check gives the reference's values bit for bit");
      int keep[2] = {p.copies[0], p.copies[1]};
      int vary[][2] = {{1, 1}, {2, 1}, {keep[0] * 2, keep[1]}, {keep[0], keep[1] * 2 + 1}, {17, 1}};
      for (size_t v = 0; v < sizeof vary / sizeof *vary; v++) {
        p.copies[0] = vary[v][0], p.copies[1] = vary[v][1];
        char what[300];
        snprintf(what, sizeof what, "%s with copies [%d, %d]", files[f], p.copies[0], p.copies[1]);
        compare_state(&p, what, 1, &t);
      }
      p.copies[0] = keep[0], p.copies[1] = keep[1];
    } else if (!p.vertex->loops) {
      cf_tcheck a, b;
      cf_planar_check(p.vertex, &a);
      cf_planar_check_reference(p.vertex, &b);
      check_true(memcmp(&a, &b, sizeof a) == 0, "a planar vertex's check gives the reference's values bit for bit");
      int keep = p.vertex->copies;
      for (int c = 2; c <= 5; c += 3) {
        p.vertex->copies = c;
        char what[300];
        snprintf(what, sizeof what, "%s with %d copies", files[f], c);
        compare_state(&p, what, 0, &t);
      }
      p.vertex->copies = keep;
    }
    printf("%-22s %ld states: %ld valid, %ld refused; %ld differ from the reference\n", files[f], t.states, t.count[V_OK],
           t.states - t.count[V_OK], t.mismatch);
    if (t.mismatch) printf("  first: %s\n", t.first);
    char what[200];
    snprintf(what, sizeof what, "%s (the file's state and its copies varied): the same verdicts, messages and checks", files[f]);
    check_int(t.mismatch, 0, what);
    cf_problem_clear(&p);
  }
}

/* ---------------------------------------------------------------- random states */
typedef struct {
  const char *key;
  double lo, hi;
} krange;

typedef struct {
  const char *file;
  int states;
  int copies_lo[2], copies_hi[2]; /* structures: copies drawn in these ranges (vertices: copies[0] for planar ones) */
  int distort; /* a structure: one state in four with its cell distorted after the build (below) */
  krange keys[6];
} family;

/* ranges wide enough that both valid states and each kind of failure occur */
static const family fams[] = {
  {"translation.yaml", 1200, {1, 1}, {6, 3}, 1,
   {{"structure.cell.tile1.length", 0.2, 1.0}, {"structure.cell.tile2.length", 0.2, 0.9},
    {"structure.cell.tile2.angle_start", 0.4, 1.2}, {"structure.cell.tile1.ruling.0", -0.3, 0.3}}},
  {"buckled-cylinder.yaml", 900, {1, 1}, {8, 3}, 1,
   {{"structure.cell.offsets.0", 0.1, 0.6}, {"structure.cell.offsets.1", 0.1, 0.6}, {"structure.cell.ruling.0", 0.25, 0.45},
    {"structure.cell.s.1", 0.95, 1.05}}},
  {"helical.yaml", 80, {1, 1}, {3, 4}, 0, {{"parameters.amp", 0.05, 0.3}, {"structure.cell.cut.0", 0.0, 0.5}}},
  {"conformal.yaml", 900, {1, 1}, {8, 2}, 1,
   {{"structure.eta", 1.45, 2.1}, {"structure.cell.apex.1", -0.7, -0.3}, {"structure.cell.cut.at", 0.64, 0.76},
    {"structure.cell.cut.normal.0", 0.0, 0.22}}},
  {"buckled-cone.yaml", 700, {1, 1}, {4, 6}, 1,
   {{"structure.eta", 1.27, 1.5}, {"structure.cell.cut.at", 0.79, 0.9}, {"structure.cell.apex.2", 0.45, 0.8}}},
  {"rotation.yaml", 1000, {1, 1}, {7, 1}, 1,
   {{"parameters.amp", 0.0, 0.08}, {"structure.cell.rulings.0", -1.4, -1.25}, {"structure.cell.rulings.1", 1.25, 1.4},
    {"structure.cell.s.0", 0.15, 0.3}}},
  {"rotation-cone.yaml", 800, {1, 1}, {9, 1}, 1,
   {{"parameters.amp", 0.0, 0.08}, {"structure.cell.sheet_angle", 0.55, 0.8}, {"structure.cell.rulings.0", -1.45, -1.38}}},
  {"rotation-fan.yaml", 700, {1, 1}, {7, 1}, 1, {{"parameters.amp", 0.0, 0.11}, {"structure.cell.s.0", 0.15, 0.3}}},
  {"rotation-rings.yaml", 700, {1, 1}, {8, 3}, 1,
   {{"parameters.amp", 0.0, 0.1}, {"structure.cell.s.0", 0.7, 0.85}, {"structure.cell.sheet_angle", 0.55, 0.8}}},
  {"miura-vertex.yaml", 1410, {1, 0}, {4, 0}, 0,
   {{"vertex.creases.0.direction", -0.7, -0.45}, {"vertex.creases.1.direction", -0.1, 0.3},
    {"vertex.creases.2.direction", 0.4, 0.8}, {"vertex.sheet.width", 1.2, 1.8}, {"vertex.axis.1", -0.6, -0.28}}},
  {"miura-loops.yaml", 800, {1, 0}, {1, 0}, 0,
   {{"vertex.loops.fold", 0.3, 1.3}, {"vertex.loops.sectors.1", 1.5, 1.9}, {"vertex.loops.sectors.0", 0.9, 1.1}}},
  {"miura-sheet.yaml", 750, {1, 0}, {1, 0}, 0, {{"vertex.loops.fold", 0.2, 0.75}, {"vertex.loops.sectors.1", 1.5, 1.9}}},
  {"miura-cell.yaml", 60, {1, 0}, {1, 0}, 0, {{"vertex.loops.fold", 0.1, 0.6}}},
};
#define NFAMS (sizeof fams / sizeof *fams)

/* splitmix64: state i of family f from the seed alone (the same states whatever the threads) */
static uint64_t mix(uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
static double uniform(uint64_t *s)
{
  *s = mix(*s);
  return (double)(*s >> 11) * 0x1.0p-53;
}

typedef struct {
  int first, step, limit; /* this worker's states: first, first + step, ... */
  tally t[NFAMS];
  int resolved; /* every key resolved */
} worker;

static int nstates_total;

static void *run_worker(void *arg)
{
  worker *w = arg;
  w->resolved = 1;
  for (size_t f = 0; f < NFAMS; f++) {
    const family *fm = &fams[f];
    cf_problem base;
    if (!load(fm->file, &base)) {
      w->resolved = 0;
      continue;
    }
    cf_param prm[6];
    int nk = 0;
    for (; nk < 6 && fm->keys[nk].key; nk++)
      if (cf_param_resolve(&base, fm->keys[nk].key, &prm[nk], NULL) != CF_OK) {
        printf("%s: %s does not resolve\n", fm->file, fm->keys[nk].key);
        w->resolved = 0;
      }
    int n = (int)((long)fm->states * w->limit / 10000);
    for (int i = w->first; i < n; i += w->step) {
      uint64_t s = mix(((uint64_t)f << 32) ^ (uint64_t)i ^ 0x21u);
      cf_problem q;
      if (cf_problem_clone(&base, &q) != CF_OK) continue;
      int allowed = 1;
      for (int k = 0; k < nk; k++) {
        double v = fm->keys[k].lo + (fm->keys[k].hi - fm->keys[k].lo) * uniform(&s);
        if (cf_param_check(&prm[k], v, NULL, 0) != CF_OK || cf_param_set(&q, &prm[k], v) != CF_OK) allowed = 0;
      }
      if (q.structure)
        for (int a = 0; a < 2; a++)
          q.copies[a] = fm->copies_lo[a] + (int)((fm->copies_hi[a] - fm->copies_lo[a] + 1) * uniform(&s));
      else if (!q.vertex->loops)
        q.vertex->copies = fm->copies_lo[0] + (int)((fm->copies_hi[0] - fm->copies_lo[0] + 1) * uniform(&s));
      if (!allowed || build(&q) != CF_OK) {
        w->t[f].count[V_NOBUILD]++;
        cf_problem_clear(&q);
        continue;
      }
      if (fm->distort && q.structure && uniform(&s) < 0.25) {
        /* a cell the builders would not make: its flat generator shortened (the flat cells then lie
         * on each other, as in test_structure), or its folded generator moved near the 1e-9 of
         * the crease check (a mismatch of 1e-10..1e-8) */
        cf_tcell *c = q.structure;
        double shrink = 0.5 + 0.55 * uniform(&s);
        if (uniform(&s) < 0.6) {
          if (c->kind == CF_CELL_CONFORMAL) c->eta = pow(c->eta, shrink);
          else if (c->kind == CF_CELL_ROTATION) c->rot[0] *= shrink;
          else c->gflat[0] *= shrink, c->gflat[1] *= shrink;
        } else
          c->gen.c[0] += pow(10, -10 + 2 * uniform(&s));
      }
      char what[300];
      snprintf(what, sizeof what, "%s random state %d", fm->file, i);
      compare_state(&q, what, i % 8 == 0, &w->t[f]);
      cf_problem_clear(&q);
    }
    cf_problem_clear(&base);
  }
  return NULL;
}

static void random_states(void)
{
  enum { NW = 2 };
  worker w[NW];
  memset(w, 0, sizeof w);
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  pthread_t th[NW];
  int started[NW] = {0};
  for (int k = 0; k < NW; k++) {
    w[k].first = k, w[k].step = NW, w[k].limit = nstates_total;
    started[k] = pthread_create(&th[k], NULL, run_worker, &w[k]) == 0;
    if (!started[k]) run_worker(&w[k]);
  }
  for (int k = 0; k < NW; k++)
    if (started[k]) pthread_join(th[k], NULL);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  long all = 0, bad = 0, tot[V_N] = {0}, parts = 0, povl = 0, pcr = 0;
  printf("random states (fixed seed; %d drawn over %zu files):\n", nstates_total, NFAMS);
  printf("  %-22s %7s", "file", "states");
  for (int v = 0; v < V_N; v++) printf(" | %s", vname[v]);
  printf(" | differ\n");
  for (size_t f = 0; f < NFAMS; f++) {
    tally sum;
    memset(&sum, 0, sizeof sum);
    for (int k = 0; k < NW; k++) {
      sum.states += w[k].t[f].states, sum.mismatch += w[k].t[f].mismatch, sum.parts += w[k].t[f].parts;
      sum.part_overlaps += w[k].t[f].part_overlaps, sum.part_crossings += w[k].t[f].part_crossings;
      for (int v = 0; v < V_N; v++) sum.count[v] += w[k].t[f].count[v];
      if (w[k].t[f].mismatch && !sum.first[0]) memcpy(sum.first, w[k].t[f].first, sizeof sum.first);
    }
    printf("  %-22s %7ld", fams[f].file, sum.states);
    for (int v = 0; v < V_N; v++) printf(" %ld", sum.count[v]), tot[v] += sum.count[v];
    printf("  %ld\n", sum.mismatch);
    if (sum.mismatch) printf("    first: %s\n", sum.first);
    all += sum.states, bad += sum.mismatch, parts += sum.parts, povl += sum.part_overlaps, pcr += sum.part_crossings;
  }
  printf("  total: %ld states validated (%ld more did not build or were not allowed) in %.1f s on %d threads:", all,
         tot[V_NOBUILD], (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec), NW);
  for (int v = 0; v < V_NOBUILD; v++) printf(" %s %ld;", vname[v], tot[v]);
  printf(" differing %ld\n", bad);
  printf("  the public overlap and crossing tests on every 8th structure state (whatever the validation stops at): %ld "
         "states, %ld with flat overlaps, %ld with crossings, the same cells and points as the reference's\n",
         parts, povl, pcr);
  check_true(w[0].resolved && w[1].resolved, "every key of the random states resolves");
  check_int(bad, 0, "random states: the fast validation gives the reference's status, message and checks on every one");
  long drawn = 0;
  for (size_t f = 0; f < NFAMS; f++) drawn += (long)fams[f].states * nstates_total / 10000;
  check_int(all + tot[V_NOBUILD], drawn, "random states: every state drawn is validated or counted as not built");
  if (nstates_total >= 1000) { /* (a few dozen states under valgrind need not show every kind) */
    check_true(tot[V_OK] > 0 && tot[V_CLOSE] > 0 && tot[V_OVERLAP] > 0 && tot[V_CROSS] > 0 && tot[V_COPIES] > 0,
               "random states: valid ones, cells that do not close, flat overlaps, crossings and refused copies all occur");
    check_true(pcr > 0 && povl > 0, "random states: the public tests' overlaps and crossings occur and agree");
  }
}

/* the crossing test's pair verdict (cf_triangles_intersect_fast, each plane once) against
 * cf_triangles_intersect on random pairs of triangles: apart, crossing, sharing corners, nearly in
 * one plane, near the 2% margin off the plane, degenerate */
static void triangle_pairs(void)
{
  uint64_t s = 0x5eed;
  long n = 0, hits = 0, bad = 0, pairs = getenv("CF_VALGRIND") ? 20000 : 200000; /* (~0.1 s; valgrind runs 50x slower) */
  for (long i = 0; i < pairs; i++) {
    double A[3][3], B[3][3];
    for (int k = 0; k < 3; k++)
      for (int c = 0; c < 3; c++) A[k][c] = uniform(&s), B[k][c] = uniform(&s);
    int kind = i % 6;
    double e = pow(10, -1 - 12 * uniform(&s)); /* a scale of the moves, 1e-13 .. 1e-1 */
    if (kind == 1) memcpy(B[0], A[1], sizeof B[0]); /* a shared corner */
    if (kind == 2) memcpy(B[0], A[0], sizeof B[0]), memcpy(B[1], A[2], sizeof B[1]); /* a shared edge */
    if (kind == 3 || kind == 4) { /* near A's plane: A's corners moved within it and off it */
      double nv[3] = {(A[1][1] - A[0][1]) * (A[2][2] - A[0][2]) - (A[1][2] - A[0][2]) * (A[2][1] - A[0][1]),
                     (A[1][2] - A[0][2]) * (A[2][0] - A[0][0]) - (A[1][0] - A[0][0]) * (A[2][2] - A[0][2]),
                     (A[1][0] - A[0][0]) * (A[2][1] - A[0][1]) - (A[1][1] - A[0][1]) * (A[2][0] - A[0][0])};
      double len = sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]), L = sqrt((A[1][0] - A[0][0]) * (A[1][0] - A[0][0]) +
                                                                          (A[1][1] - A[0][1]) * (A[1][1] - A[0][1]) +
                                                                          (A[1][2] - A[0][2]) * (A[1][2] - A[0][2]));
      for (int k = 0; k < 3; k++) {
        double w0 = uniform(&s), w1 = uniform(&s) * (1 - w0), off = (kind == 3 ? e : 0.02 * L * (1 + e)) * (uniform(&s) < 0.5 ? -1 : 1);
        for (int c = 0; c < 3; c++)
          B[k][c] = A[0][c] + w0 * (A[1][c] - A[0][c]) + w1 * (A[2][c] - A[0][c]) + (len > 0 ? off * nv[c] / len : 0) +
                    (k == 0 ? 0.5 * (uniform(&s) - 0.5) : 0);
      }
    }
    if (kind == 5) memcpy(B[2], B[1], sizeof B[2]); /* degenerate */
    int a = cf_triangles_intersect(A[0], A[1], A[2], B[0], B[1], B[2]);
    int b = cf_triangles_intersect_fast(A[0], A[1], A[2], B[0], B[1], B[2]);
    n++, hits += a, bad += a != b;
  }
  printf("triangle pairs: %ld, %ld crossing, %ld verdicts differ\n", n, hits, bad);
  check_true(hits > 1000 && hits < n - 1000, "triangle pairs: both verdicts occur");
  check_int(bad, 0, "triangle pairs: cf_triangles_intersect_fast gives cf_triangles_intersect's verdict on every one");
}

int main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  /* 800 of the 10^4 states (the first of each file's share; ~7 s on two idle threads: the
   * reference costs ~10 ms a structure state; 28 s for 1600 on a busy machine made make check
   * wait), then the first quarter of them again with the plain (not AVX) versions of the fast
   * tests; all 10^4 with the argument 10000 (~1.5 minutes, run by hand: docs/SPEED.md); fewer
   * under valgrind and the sanitizers (their runs are of memory, not of verdicts) */
  int total = 800;
#if defined(__SANITIZE_ADDRESS__)
  total = 300;
#endif
  if (getenv("CF_VALGRIND")) total = 60;
  if (argc > 1) total = atoi(argv[1]);
  find_problems();
  triangle_pairs();
  nstates_total = total;
  printf("== with AVX where the processor has it (%s)\n", cf_avx() ? "it has" : "it has not");
  problem_files();
  random_states();
  cf_avx_set(0);
  nstates_total = total / 4 > 20 ? total / 4 : total;
  printf("== the plain versions\n");
  problem_files();
  random_states();
  cf_avx_set(1);
  return check_summary();
}
