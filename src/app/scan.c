/* Energy landscape scans over any numeric keys of a problem: the grid is cut into chunks,
 * each computed by one OpenMP thread with its own copy of the problem and its own plan, and
 * written atomically to DIR/chunks/ so that an interrupted scan can be resumed and a killed
 * scan never leaves a partial file that looks complete.  Processes (MPI ranks) share the
 * chunks by index.  Every point is computed alone, from the same inputs, by the same code:
 * the results are the same bits for any number of threads and processes. */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* madvise */
#include "app/app.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <stdint.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

void cf_scan_opts_default(cf_scan_opts *o)
{
  memset(o, 0, sizeof *o);
  o->size = 1;
  o->signature = "";
}

double cf_axis_value(const cf_axis *ax, long i)
{
  if (ax->n <= 1) return ax->a;
  if (i == ax->n - 1) return ax->b;
  return ax->a + (ax->b - ax->a) * ((double)i / (double)(ax->n - 1));
}

static unsigned long long fnv1a(const char *s)
{
  unsigned long long h = 1469598103934665603ULL;
  for (; *s; s++) {
    h ^= (unsigned char)*s;
    h *= 1099511628211ULL;
  }
  return h;
}

static long total_points(size_t naxes, const cf_axis *axes)
{
  long n = 1;
  for (size_t k = 0; k < naxes; k++) n *= axes[k].n;
  return n;
}

/* the grid within the cap (CF_SCAN_MAX_POINTS), checked in doubles: the product in longs can wrap */
static int points_ok(size_t naxes, const cf_axis *axes)
{
  double n = 1;
  for (size_t k = 0; k < naxes; k++) n *= (double)axes[k].n;
  return n <= (double)CF_SCAN_MAX_POINTS;
}

static long chunk_size(const cf_scan_opts *o, long n)
{
  if (o->chunk > 0) return o->chunk;
  long c = n / 64; /* enough chunks to balance threads and to make resuming worthwhile */
  if (c < 256) c = 256;
  if (c > 65536) c = 65536;
  return c;
}

static void chunk_path(const char *dir, long c, char *out, size_t len)
{
  snprintf(out, len, "%s/chunks/chunk-%07ld.bin", dir, c);
}

/* ---------------------------------------------------------------- binary chunks
 * A chunk (format 3) holds the points first .. first + count - 1 as the arrays of cf_scan hold
 * them, so that merging is a copy, never a parse:
 *   header  56 bytes: "CFCHUNK\0", u32 format 3, u32 columns 9, u64 the scan's signature hash,
 *                     i64 chunk index, i64 first point, i64 count (host byte order), 8 zero bytes
 *   status  count int32 (cf_status), zero-padded to a multiple of 8 bytes
 *   E       3 count doubles (left, right, total per point; NaN where no fold)
 *   abserr  count doubles, margin 3 count doubles, fail_s count doubles
 *   footer  24 bytes: "CFEND\0\0\0", i64 count, u32 CRC-32 (zlib) of every byte before it, 4 zero bytes
 * Its size is fixed by count, its identity by the header, its bytes by the CRC, and every status
 * must be a known code: a chunk of another scan, cut short, grown or changed is never taken.
 * (Format 2 was text: formatting and parsing it back cost 20x the energies of an annulus scan.) */
#define CHUNK_FORMAT 3
#define CHUNK_HEAD 56
#define CHUNK_FOOT 24
static const char chunk_magic[8] = {'C', 'F', 'C', 'H', 'U', 'N', 'K', 0};
static const char chunk_end[8] = {'C', 'F', 'E', 'N', 'D', 0, 0, 0};

static size_t status_bytes(long count) { return ((size_t)count * 4 + 7) / 8 * 8; }
static size_t chunk_bytes(long count) { return CHUNK_HEAD + status_bytes(count) + 64 * (size_t)count + CHUNK_FOOT; }

/* the arrays of a chunk's buffer (8-byte aligned: malloc'd, a header of 56 bytes, padded status) */
typedef struct {
  int32_t *status;
  double *E, *abserr, *margin, *fail_s;
} chunk_cols;

static chunk_cols chunk_columns(unsigned char *b, long count)
{
  chunk_cols c;
  c.status = (int32_t *)(void *)(b + CHUNK_HEAD);
  c.E = (double *)(void *)(b + CHUNK_HEAD + status_bytes(count));
  c.abserr = c.E + 3 * count;
  c.margin = c.abserr + count;
  c.fail_s = c.margin + 3 * count;
  return c;
}

/* the columns of the points from first on, in a cf_scan's arrays */
static chunk_cols scan_columns(cf_scan *r, long first)
{
  chunk_cols c = {r->status + first, r->energy + 3 * first, r->abserr + first, r->margin + 3 * first, r->fail_s + first};
  return c;
}

static void chunk_header(unsigned char *b, unsigned long long sig, long c, long first, long count)
{
  uint32_t fmt = CHUNK_FORMAT, cols = 9;
  int64_t v[3] = {c, first, count};
  uint64_t s = sig, zero = 0;
  memcpy(b, chunk_magic, 8);
  memcpy(b + 8, &fmt, 4);
  memcpy(b + 12, &cols, 4);
  memcpy(b + 16, &s, 8);
  memcpy(b + 24, v, 24);
  memcpy(b + 48, &zero, 8);
}

/* the footer of a chunk of count points whose bytes before it have the CRC crc */
static void footer_of(unsigned long crc, long count, unsigned char *foot)
{
  int64_t cn = count;
  uint32_t c32 = (uint32_t)crc, zero = 0;
  memcpy(foot, chunk_end, 8);
  memcpy(foot + 8, &cn, 8);
  memcpy(foot + 16, &c32, 4);
  memcpy(foot + 20, &zero, 4);
}

/* the footer after n bytes (the CRC over them) */
static void chunk_footer(unsigned char *b, size_t n, long count)
{
  footer_of(cf_crc32(cf_crc32_start(), b, n), count, b + n);
}

/* A chunk written from its columns where they lie (a cf_scan's arrays, or a thread's buffer): the
 * same bytes as chunk_header + the columns + chunk_footer of one buffer, the CRC continued over the
 * parts */
static cf_status write_chunk_parts(const char *path, unsigned long long sig, long c, long first, long count,
                                   const int32_t *status, const double *E, const double *abserr, const double *margin,
                                   const double *fail_s)
{
  unsigned char head[CHUNK_HEAD], pad[8] = {0}, foot[CHUNK_FOOT];
  chunk_header(head, sig, c, first, count);
  const void *part[7] = {head, status, pad, E, abserr, margin, fail_s};
  size_t len[7] = {CHUNK_HEAD, 4 * (size_t)count, status_bytes(count) - 4 * (size_t)count, 24 * (size_t)count,
                   8 * (size_t)count, 24 * (size_t)count, 8 * (size_t)count};
  unsigned long crc = cf_crc32_start();
  for (int k = 0; k < 7; k++) crc = cf_crc32(crc, part[k], len[k]);
  footer_of(crc, count, foot);
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  int ok = 1;
  for (int k = 0; k < 7 && ok; k++) ok = fwrite(part[k], 1, len[k], f) == len[k];
  ok = ok && fwrite(foot, 1, CHUNK_FOOT, f) == CHUNK_FOOT;
  return cf_atomic_commit_unsynced(f, tmp, path, ok);
}

static int known_status(int32_t s)
{
  switch (s) {
#define CF_X(name, code, msg) case code:
    CF_STATUS_LIST(CF_X)
#undef CF_X
    return 1;
  default: return 0;
  }
}

/* Read and verify a chunk: 1 complete and intact (its bytes in *data, malloc'd, when data is not
 * NULL); 0 absent; -1 present but of another scan or damaged, with why. */
static int chunk_read(const char *path, unsigned long long sig, long c, long first, long count, unsigned char **data,
                      char *why, size_t wl)
{
  if (data) *data = NULL;
  /* a regular file only: a FIFO would block the read forever, a device or a directory is no chunk
   * (O_NONBLOCK for the open itself; a symlink is followed to what it names) */
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return 0;
    snprintf(why, wl, "cannot open it: %s", strerror(errno));
    return -1;
  }
  struct stat sb;
  if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
    close(fd);
    snprintf(why, wl, "it is not a regular file");
    return -1;
  }
  FILE *f = fdopen(fd, "rb");
  if (!f) {
    close(fd);
    snprintf(why, wl, "cannot read it");
    return -1;
  }
  size_t want = chunk_bytes(count), n;
  unsigned char *b = malloc(want + 1);
  if (!b) {
    fclose(f);
    snprintf(why, wl, "out of memory reading it");
    return -1;
  }
  n = fread(b, 1, want + 1, f);
  int err = ferror(f);
  fclose(f);
  unsigned char head[CHUNK_HEAD];
  chunk_header(head, sig, c, first, count);
  int ok = -1;
  if (err) snprintf(why, wl, "cannot read it");
  else if (n < CHUNK_HEAD || memcmp(b, head, 8) != 0 || memcmp(b + 8, head + 8, 4) != 0)
    snprintf(why, wl, "it is not a curvefold chunk of format %d", CHUNK_FORMAT);
  else if (memcmp(b, head, CHUNK_HEAD) != 0)
    snprintf(why, wl, "its header is not this scan's (another problem, overrides, axes or chunk size, or damaged)");
  else if (n != want)
    snprintf(why, wl, "it has %zu bytes; expected %zu for %ld points (cut short or grown)", n, want, count);
  else {
    unsigned char foot[CHUNK_FOOT];
    memcpy(foot, b + want - CHUNK_FOOT, CHUNK_FOOT);
    chunk_footer(b, want - CHUNK_FOOT, count);
    if (memcmp(foot, b + want - CHUNK_FOOT, CHUNK_FOOT) != 0)
      snprintf(why, wl, "its footer is not the CRC-32 of its %ld points (a changed byte)", count);
    else {
      chunk_cols cc = chunk_columns(b, count);
      ok = 1;
      for (long i = 0; i < count && ok == 1; i++)
        if (!known_status(cc.status[i]))
          snprintf(why, wl, "point %ld has no known status (%ld)", first + i, (long)cc.status[i]), ok = -1;
    }
  }
  if (ok == 1 && data) *data = b;
  else free(b);
  return ok;
}

/* DIR/.curvefold.lock, held (flock) while a scan writes into DIR: a second scan into the same
 * folder fails at once.  The kernel drops the lock when the holder dies, so a killed scan never
 * leaves the folder locked. */
cf_status cf_scan_lock(const char *dir, int *fd, cf_diag *d)
{
  *fd = -1;
  size_t n = strlen(dir) + 32;
  char *path = malloc(n);
  if (!path) return CF_ENOMEM;
  snprintf(path, n, "%s/.curvefold.lock", dir);
  int f = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (f < 0) {
    if (d) {
      memset(d, 0, sizeof *d);
      cf_copy_str(d->file, sizeof d->file, path);
      snprintf(d->msg, sizeof d->msg, "cannot create the scan's lock file: %s", strerror(errno));
    }
    free(path);
    return CF_EIO;
  }
  if (flock(f, LOCK_EX | LOCK_NB) != 0) {
    if (d) {
      memset(d, 0, sizeof *d);
      cf_copy_str(d->file, sizeof d->file, dir);
      snprintf(d->msg, sizeof d->msg, "another scan is writing into this folder (its lock %s is held); expected one scan "
               "per folder: wait for it, or choose another --out", path);
    }
    close(f);
    free(path);
    return CF_EINVAL;
  }
  free(path);
  *fd = f;
  return CF_OK;
}

void cf_scan_unlock(int fd)
{
  if (fd >= 0) close(fd); /* closing drops the flock; the empty lock file stays, harmless */
}

/* what a killed run can leave, by exact name (never a user's file): the atomic writer's
 * NAME.tmpXXXXXX of scan.csv, scan.json, scan.nc, the maps and the chunks (in chunks/: chunk-NNNNNNN.bin.tmpXXXXXX), and
 * the pictures' .NAME.tmp */
static int is_temporary(const char *name, int in_chunks)
{
  static const char *atomic[] = {"scan.csv.tmp", "scan.json.tmp", "scan.nc.tmp", "total.png.tmp", "left.png.tmp", "right.png.tmp"};
  static const char *plot[] = {".scan.png.tmp",  ".total.png.tmp", ".left.png.tmp",     ".right.png.tmp",
                               ".plot-grid.tmp", ".plot-mask.tmp", ".plot-contours.tmp",
                               ".plot-contours-left.tmp", ".plot-contours-right.tmp", ".plot-contours-total.tmp",
                               ".plot-rgb-left.tmp", ".plot-rgb-right.tmp", ".plot-rgb-total.tmp"};
  size_t n = strlen(name);
  if (in_chunks) { /* chunk-%07ld.bin.tmpXXXXXX */
    const char *dot = strstr(name, ".bin.tmp");
    if (strncmp(name, "chunk-", 6) != 0 || !dot || strlen(dot) != 8 + 6) return 0;
    for (const char *c = name + 6; c < dot; c++)
      if (*c < '0' || *c > '9') return 0;
    return 1;
  }
  for (size_t k = 0; k < sizeof atomic / sizeof atomic[0]; k++)
    if (n == strlen(atomic[k]) + 6 && strncmp(name, atomic[k], strlen(atomic[k])) == 0) return 1;
  for (size_t k = 0; k < sizeof plot / sizeof plot[0]; k++)
    if (strcmp(name, plot[k]) == 0) return 1;
  return 0;
}

static void remove_temporaries(const char *dir, int in_chunks)
{
  DIR *dh = opendir(dir);
  if (!dh) return;
  size_t dl = strlen(dir);
  struct dirent *e;
  while ((e = readdir(dh)) != NULL) {
    if (!is_temporary(e->d_name, in_chunks)) continue;
    size_t n = dl + strlen(e->d_name) + 2;
    char *p = malloc(n);
    if (!p) break;
    snprintf(p, n, "%s/%s", dir, e->d_name);
    unlink(p);
    free(p);
  }
  closedir(dh);
}

/* Before a run: the results of an earlier scan in DIR go (a killed rerun must not leave them next to
 * the new chunks, looking complete), when DIR holds one (its scan.json: a folder of other files keeps
 * its left.png), and so do temporaries a killed run left.  The chunks' own temporaries only when this
 * is the only process: with several, another may be writing one. */
static void clear_stale(const char *dir, int only_process)
{
  static const char *old[] = {"scan.csv", "scan.nc", "scan.png", "total.png", "left.png", "right.png", "scan.json"};
  size_t n = strlen(dir) + 32;
  char *p = malloc(n);
  if (!p) return;
  snprintf(p, n, "%s/scan.json", dir);
  struct stat sb;
  if (stat(p, &sb) == 0)
    for (size_t k = 0; k < sizeof old / sizeof old[0]; k++) { /* scan.json last: a kill here repeats this */
      snprintf(p, n, "%s/%s", dir, old[k]);
      unlink(p);
    }
  remove_temporaries(dir, 0);
  if (only_process) {
    snprintf(p, n, "%s/chunks", dir);
    remove_temporaries(p, 1);
  }
  free(p);
}

static int mkdirs(const char *dir)
{
  char buf[4096];
  size_t n = strlen(dir);
  if (n + 8 >= sizeof buf) return -1;
  memcpy(buf, dir, n + 1);
  for (size_t i = 1; i <= n; i++)
    if (buf[i] == '/' || buf[i] == 0) {
      char ch = buf[i];
      buf[i] = 0;
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
      buf[i] = ch;
    }
  strcat(buf, "/chunks");
  if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
  return 0;
}

static cf_status set_point(cf_problem *p, size_t naxes, const cf_axis *axes, long i)
{
  for (size_t k = 0; k < naxes; k++) {
    long ik = i % axes[k].n;
    i /= axes[k].n;
    cf_status st = cf_param_set(p, &axes[k].param, cf_axis_value(&axes[k], ik));
    if (st != CF_OK) return st;
  }
  return CF_OK;
}

/* A thread's own copy of the problem, and a single crease's plan on it */
static cf_status thread_copy(const cf_problem *p, cf_problem *q, cf_plan **plan)
{
  *plan = NULL;
  cf_status st = cf_problem_clone(p, q);
  if (st != CF_OK) return st; /* the clone cleans up after itself */
  if (!q->structure && !q->vertex && (st = cf_plan_alloc(q, plan)) != CF_OK) {
    cf_problem_clear(q);
    *plan = NULL;
  }
  return st;
}

/* what thread_copy made (copied: its status) */
static void thread_release(cf_problem *q, cf_plan *plan, cf_status copied)
{
  if (copied != CF_OK) return;
  cf_plan_free(plan);
  cf_problem_clear(q);
}

/* the first failure of any thread */
static void keep_first(cf_status *result, cf_status st)
{
  if (st == CF_OK) return;
#ifdef _OPENMP
#pragma omp critical(cf_scan_result)
#endif
  if (*result == CF_OK) *result = st;
}

/* Point i of the grid in q (a thread's own copy of the problem, with its plan for a single
 * crease): the energy as `energy` computes it, a failure's status in e->status */
static void point_energy(cf_problem *q, cf_plan *plan, size_t naxes, const cf_axis *axes, long i, cf_energy *e)
{
  memset(e, 0, sizeof *e);
  cf_status ps = set_point(q, naxes, axes, i);
  if (ps == CF_OK && (q->vertex || q->structure)) {
    cf_scene_energy(q, e, NULL, 0); /* fills e, a failure included */
  } else if (ps == CF_OK) {
    ps = cf_plan_update(plan);
    if (ps == CF_OK) cf_plan_energy(plan, q->t, e);
  }
  if (ps != CF_OK) {
    cf_energy_no_margins(e);
    e->status = ps;
  }
}

static void diag(cf_diag *d, const char *file, const char *msg)
{
  if (!d) return;
  memset(d, 0, sizeof *d);
  cf_copy_str(d->file, sizeof d->file, file);
  cf_copy_str(d->msg, sizeof d->msg, msg);
}

static void put_x(cf_scan *r, long first, long count);

/* A point's values as cf_scan and the chunks hold them (j: its index in the arrays) */
static void store_point(const cf_energy *e, long j, int32_t *status, double *E, double *abserr, double *margin,
                        double *fail_s)
{
  int ok = e->status == CF_OK;
  status[j] = e->status;
  E[3 * j] = ok ? e->tile[0].energy : (double)NAN;
  E[3 * j + 1] = ok ? e->tile[1].energy : (double)NAN;
  E[3 * j + 2] = ok ? e->total : (double)NAN;
  abserr[j] = ok ? e->abserr : (double)NAN;
  margin[3 * j] = e->tile[0].margin_rulings;
  margin[3 * j + 1] = e->tile[1].margin_rulings;
  margin[3 * j + 2] = e->margin_kappa;
  fail_s[j] = ok ? (double)NAN : e->fail_s;
}

cf_status cf_scan_run(const cf_problem *p, size_t naxes, const cf_axis *axes, const cf_scan_opts *o,
                      const char *dir, cf_diag *d)
{
  if (naxes < 1 || naxes > CF_SCAN_MAX_AXES || o->size < 1 || o->rank < 0 || o->rank >= o->size)
    return CF_EINVAL;
  for (size_t k = 0; k < naxes; k++)
    if (axes[k].n < 1) return CF_EINVAL;
  if (!points_ok(naxes, axes)) {
    diag(d, dir, "more points than a scan holds (5e7)");
    return CF_EINVAL;
  }
  if (mkdirs(dir) != 0) {
    diag(d, dir, "cannot create the output folder and its chunks/ folder");
    return CF_EIO;
  }
  long N = total_points(naxes, axes), K = chunk_size(o, N), nchunks = (N + K - 1) / K;
  unsigned long long sig = fnv1a(o->signature ? o->signature : "");
  /* this process's chunks that still need computing */
  long *todo = malloc((size_t)(nchunks / o->size + 1) * sizeof *todo), ntodo = 0, done0 = 0;
  cf_scan *into = o->into;
  if (into && (into->npoints != N || into->naxes != naxes)) {
    free(todo);
    return CF_EINVAL;
  }
  long *kept = o->sink_put || into ? malloc((size_t)(nchunks / o->size + 1) * sizeof *kept) : NULL, nkept = 0;
  if (!todo || ((o->sink_put || into) && !kept)) {
    free(todo);
    free(kept);
    return CF_ENOMEM;
  }
  char path[4200];
  for (long c = o->rank; c < nchunks; c += o->size) {
    long first = c * K, count = first + K <= N ? K : N - first;
    chunk_path(dir, c, path, sizeof path);
    char why[1024] = "";
    int ok = o->resume ? chunk_read(path, sig, c, first, count, NULL, why, sizeof why) : 0;
    if (ok == 0 && o->resume) { /* no binary chunk: a text chunk of an older curvefold is named, not ignored */
      char old[4200];
      struct stat sb;
      snprintf(old, sizeof old, "%s/chunks/chunk-%07ld.csv", dir, c);
      if (stat(old, &sb) == 0) {
        snprintf(why, sizeof why, "it is a text chunk of an older curvefold (format 2), which this one does not read");
        snprintf(path, sizeof path, "%s", old);
        ok = -1;
      }
    }
    if (ok < 0) {
      free(todo);
      free(kept);
      char msg[5600];
      snprintf(msg, sizeof msg, "chunk %s of another scan or damaged: %s; expected the chunks of the interrupted scan "
               "(the same problem, overrides and axes): remove the chunk to recompute it, or run without --resume",
               path, why);
      diag(d, dir, msg);
      return CF_EINVAL;
    }
    if (ok == 1) {
      done0 += count;
      if (kept) kept[nkept++] = c;
      continue;
    }
    if (!o->resume) unlink(path); /* a new scan: an old chunk must never be mixed in */
    todo[ntodo++] = c;
  }
  /* the chunks passed (nothing was written yet): now the earlier results go */
  if (o->rank == 0) clear_stale(dir, o->size == 1);
  /* the host's sink: begun, then given the chunks kept (read again: verified again) */
  int sink_failed = o->sink_begin && o->sink_begin(o->sink_data) != 0;
  for (long j = 0; j < nkept && !sink_failed; j++) {
    long c = kept[j], first = c * K, count = first + K <= N ? K : N - first;
    unsigned char *b;
    char why[1024] = "";
    chunk_path(dir, c, path, sizeof path);
    if (chunk_read(path, sig, c, first, count, &b, why, sizeof why) != 1) {
      free(todo);
      free(kept);
      char msg[5600];
      snprintf(msg, sizeof msg, "chunk %s changed while the scan resumed: %s", path, why);
      diag(d, dir, msg);
      return CF_EIO;
    }
    chunk_cols cc = chunk_columns(b, count);
    if (into) {
      cf_scan_put(into, first, count, cc.status, cc.E, cc.abserr, cc.margin, cc.fail_s);
      cc = scan_columns(into, first);
    }
    sink_failed = o->sink_put && o->sink_put(o->sink_data, first, count, cc.status, cc.E, cc.abserr, cc.margin, cc.fail_s) != 0;
    free(b);
  }
  free(kept);
  if (sink_failed) {
    free(todo);
    diag(d, dir, "the scan's outputs cannot be written (the sink failed)");
    return CF_EIO;
  }
  long done = done0, mine = 0;
  for (long c = o->rank; c < nchunks; c += o->size) mine += (c * K + K <= N) ? K : N - c * K;
  cf_status result = CF_OK;
  char failed[4200] = ""; /* the first chunk that could not be written */
#ifdef _OPENMP
  int nth = o->threads > 0 ? o->threads : omp_get_max_threads();
#pragma omp parallel num_threads(nth)
#endif
  {
    cf_problem q;
    cf_plan *plan;
    unsigned char *buf = NULL;
    cf_status copied = thread_copy(p, &q, &plan), st = copied;
    /* a chunk's columns (never more than the grid's points, whatever --chunk says); none into the
     * host's arrays */
    if (st == CF_OK && !into && !(buf = malloc(chunk_bytes(K < N ? K : N)))) st = CF_ENOMEM;
    keep_first(&result, st);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (long j = 0; j < ntodo; j++) {
      if (st != CF_OK) continue;
      long c = todo[j], first = c * K, count = first + K <= N ? K : N - first;
      char cpath[4200];
      chunk_path(dir, c, cpath, sizeof cpath);
      /* the points into the host's arrays or this thread's buffer, the chunk written from there */
      chunk_cols cc = into ? scan_columns(into, first) : chunk_columns(buf, count);
      for (long i = 0; i < count; i++) {
        cf_energy e;
        point_energy(&q, plan, naxes, axes, first + i, &e);
        store_point(&e, i, cc.status, cc.E, cc.abserr, cc.margin, cc.fail_s);
      }
      if (into) put_x(into, first, count);
      cf_status ws = write_chunk_parts(cpath, sig, c, first, count, cc.status, cc.E, cc.abserr, cc.margin, cc.fail_s);
      if (ws == CF_OK && o->sink_put &&
          o->sink_put(o->sink_data, first, count, cc.status, cc.E, cc.abserr, cc.margin, cc.fail_s) != 0) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
        sink_failed = 1;
        ws = CF_EIO;
      } else if (ws != CF_OK) {
#ifdef _OPENMP
#pragma omp critical(cf_scan_failed_chunk)
#endif
        if (!failed[0]) cf_copy_str(failed, sizeof failed, cpath);
      }
      long now;
#ifdef _OPENMP
#pragma omp atomic capture
#endif
      now = done += count;
      keep_first(&result, ws);
#ifdef _OPENMP
      if (omp_get_thread_num() == 0 && o->progress) o->progress(o->progress_data, now, mine);
#else
      if (o->progress) o->progress(o->progress_data, now, mine);
#endif
    }
    free(buf);
    thread_release(&q, plan, copied);
  }
  if (o->progress) o->progress(o->progress_data, done, mine);
  free(todo);
  if (result == CF_EIO && sink_failed && !failed[0])
    diag(d, dir, "the scan's outputs cannot be written (the sink failed)");
  else if (result == CF_EIO) {
    char msg[4400];
    snprintf(msg, sizeof msg, "cannot write the chunk file %s (a full disk, or the name taken by a folder)",
             failed[0] ? failed : "(unknown)");
    diag(d, failed[0] ? failed : dir, msg);
  }
  return result;
}

void cf_scan_clear(cf_scan *r)
{
  free(r->x);
  free(r->status);
  free(r->energy);
  free(r->abserr);
  free(r->margin);
  free(r->fail_s);
  memset(r, 0, sizeof *r);
}

/* An array of a scan (free()d as any): from 4 MB on, in 2 MB pages where the kernel gives them
 * (transparent huge pages on request): the first touch of a 10^6-point scan's 84 MB took 20000
 * page faults, 8% of its CPU (docs/SPEED.md) */
static void *scan_array(size_t bytes)
{
  size_t huge = (size_t)2 << 20;
  void *p = NULL;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= 2 * huge && posix_memalign(&p, huge, bytes) == 0) {
    madvise(p, bytes / huge * huge, MADV_HUGEPAGE); /* (a request: refused, small pages as before) */
    return p;
  }
#endif
  return malloc(bytes ? bytes : 1);
}

cf_status cf_scan_alloc(size_t naxes, const cf_axis *axes, cf_scan *r)
{
  memset(r, 0, sizeof *r);
  if (naxes < 1 || naxes > CF_SCAN_MAX_AXES || !points_ok(naxes, axes)) return CF_EINVAL;
  long N = total_points(naxes, axes);
  r->naxes = naxes;
  memcpy(r->axes, axes, naxes * sizeof *axes);
  r->npoints = N;
  r->x = scan_array((size_t)N * naxes * sizeof *r->x);
  r->status = scan_array((size_t)N * sizeof *r->status);
  r->energy = scan_array((size_t)N * 3 * sizeof *r->energy);
  r->abserr = scan_array((size_t)N * sizeof *r->abserr);
  r->margin = scan_array((size_t)N * 3 * sizeof *r->margin);
  r->fail_s = scan_array((size_t)N * sizeof *r->fail_s);
  if (!r->x || !r->status || !r->energy || !r->abserr || !r->margin || !r->fail_s) {
    cf_scan_clear(r);
    return CF_ENOMEM;
  }
  return CF_OK;
}

void cf_scan_put(cf_scan *r, long first, long count, const int *status, const double *E, const double *abserr,
                 const double *margin, const double *fail_s)
{
  memcpy(r->status + first, status, (size_t)count * sizeof *status);
  memcpy(r->energy + 3 * first, E, 3 * (size_t)count * sizeof(double));
  memcpy(r->abserr + first, abserr, (size_t)count * sizeof(double));
  memcpy(r->margin + 3 * first, margin, 3 * (size_t)count * sizeof(double));
  memcpy(r->fail_s + first, fail_s, (size_t)count * sizeof(double));
  put_x(r, first, count);
}

static void put_x(cf_scan *r, long first, long count)
{
  /* the axis values by counting the indices along (no division a point; cf_axis_value's values) */
  size_t naxes = r->naxes;
  long idx[CF_SCAN_MAX_AXES], rest = first;
  double val[CF_SCAN_MAX_AXES];
  for (size_t k = 0; k < naxes; k++) {
    idx[k] = rest % r->axes[k].n, rest /= r->axes[k].n;
    val[k] = cf_axis_value(&r->axes[k], idx[k]);
  }
  for (long i = first; i < first + count; i++) {
    double *x = &r->x[(size_t)i * naxes];
    for (size_t k = 0; k < naxes; k++) x[k] = val[k];
    for (size_t k = 0; k < naxes; k++) { /* the next point: the first axis on, carried over */
      if (++idx[k] < r->axes[k].n) {
        val[k] = cf_axis_value(&r->axes[k], idx[k]);
        break;
      }
      idx[k] = 0, val[k] = cf_axis_value(&r->axes[k], 0);
    }
  }
}

cf_status cf_scan_collect(size_t naxes, const cf_axis *axes, const cf_scan_opts *o, const char *dir,
                          cf_scan *r, cf_diag *d)
{
  cf_status as = cf_scan_alloc(naxes, axes, r);
  if (as != CF_OK) return as;
  long N = r->npoints, K = chunk_size(o, N), nchunks = (N + K - 1) / K;
  unsigned long long sig = fnv1a(o->signature ? o->signature : "");
  /* every chunk read, verified and copied in place (chunks are independent: in parallel); the
   * first bad chunk by index is the one reported, whatever the threads' order */
  long bad = nchunks;
  char why_bad[1024] = "";
  int threads = o->threads > 0 ? o->threads : 0;
#ifdef _OPENMP
  if (threads == 0) threads = omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
#else
  (void)threads;
#endif
  for (long c = 0; c < nchunks; c++) {
    long first = c * K, count = first + K <= N ? K : N - first;
    char path[4200], why[1024] = "missing";
    unsigned char *b = NULL;
    chunk_path(dir, c, path, sizeof path);
    if (chunk_read(path, sig, c, first, count, &b, why, sizeof why) != 1) {
#ifdef _OPENMP
#pragma omp critical(cf_scan_collect_bad)
#endif
      if (c < bad) {
        bad = c;
        cf_copy_str(why_bad, sizeof why_bad, why);
      }
      continue;
    }
    chunk_cols cc = chunk_columns(b, count);
    cf_scan_put(r, first, count, cc.status, cc.E, cc.abserr, cc.margin, cc.fail_s);
    free(b);
  }
  if (bad < nchunks) {
    char path[4200], msg[5600];
    chunk_path(dir, bad, path, sizeof path);
    snprintf(msg, sizeof msg, "chunk %s is incomplete or damaged (%s); expected every chunk of the scan "
             "(rerun with --resume to finish it)", path, why_bad);
    diag(d, dir, msg);
    cf_scan_clear(r);
    return CF_EIO;
  }
  /* every process is done: what a killed run left among the chunks goes */
  char path[4200];
  snprintf(path, sizeof path, "%s/chunks", dir);
  remove_temporaries(path, 1);
  return CF_OK;
}

void cf_scan_remove_chunks(size_t naxes, const cf_axis *axes, const cf_scan_opts *o, const char *dir)
{
  if (naxes < 1 || naxes > CF_SCAN_MAX_AXES) return;
  long N = total_points(naxes, axes), K = chunk_size(o, N), nchunks = (N + K - 1) / K;
  char path[4200];
  for (long c = 0; c < nchunks; c++) {
    chunk_path(dir, c, path, sizeof path);
    unlink(path);
    /* and a text chunk of the same index that an older curvefold (format 2) left: never read now */
    snprintf(path, sizeof path, "%s/chunks/chunk-%07ld.csv", dir, c);
    unlink(path);
  }
  snprintf(path, sizeof path, "%s/chunks", dir);
  remove_temporaries(path, 1);
  rmdir(path); /* only when empty: a user's file there stays, and so does the folder */
}

/* The grid in memory (for a host program: no chunks, no files), every point computed as
 * cf_scan_run computes it, so that the values are the bits the chunks, scan.nc and scan.csv hold. */
cf_status cf_scan_grid(const cf_problem *p, size_t naxes, const cf_axis *axes, int threads, double *E, double *abserr,
                       double *margin, double *fail_s, int *status)
{
  if (naxes < 1 || naxes > CF_SCAN_MAX_AXES || !points_ok(naxes, axes)) return CF_EINVAL;
  for (size_t k = 0; k < naxes; k++)
    if (axes[k].n < 1) return CF_EINVAL;
  long N = total_points(naxes, axes);
  cf_status result = CF_OK;
#ifdef _OPENMP
  int nth = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel num_threads(nth)
#else
  (void)threads;
#endif
  {
    cf_problem q;
    cf_plan *plan;
    cf_status st = thread_copy(p, &q, &plan);
    keep_first(&result, st);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 256)
#endif
    for (long i = 0; i < N; i++) {
      if (st != CF_OK) continue;
      cf_energy e;
      point_energy(&q, plan, naxes, axes, i, &e);
      store_point(&e, i, (int32_t *)status, E, abserr, margin, fail_s);
    }
    thread_release(&q, plan, st);
  }
  return result;
}
