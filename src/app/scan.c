/* Energy landscape scans over any numeric keys of a problem: the grid is cut into chunks,
 * each computed by one OpenMP thread with its own copy of the problem and its own plan, and
 * written atomically to DIR/chunks/ so that an interrupted scan can be resumed and a killed
 * scan never leaves a partial file that looks complete.  Processes (MPI ranks) share the
 * chunks by index.  Every point is computed alone, from the same inputs, by the same code:
 * the results are the same bits for any number of threads and processes. */
#define _POSIX_C_SOURCE 200809L
#include "app/app.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/file.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define LINE_MAX_LEN 256 /* a row without its axis values */
#define ROW_MAX_LEN (LINE_MAX_LEN + 26 * CF_SCAN_MAX_AXES)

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
  snprintf(out, len, "%s/chunks/chunk-%07ld.csv", dir, c);
}

static void put_num(char **p, double v)
{
  if (isfinite(v)) *p += cf_fmt17(v, *p);
}

/* One point as a CSV row (without the axis values). */
static void format_row(char *buf, const cf_energy *e)
{
  char *p = buf;
  const char *nm = cf_status_name(e->status);
  size_t nl = strlen(nm);
  memcpy(p, nm, nl);
  p += nl;
  *p++ = ',';
  if (e->status == CF_OK) {
    put_num(&p, e->tile[0].energy);
    *p++ = ',';
    put_num(&p, e->tile[1].energy);
    *p++ = ',';
    put_num(&p, e->total);
    *p++ = ',';
    put_num(&p, e->abserr);
  } else {
    memcpy(p, ",,,", 3);
    p += 3;
  }
  *p++ = ',';
  put_num(&p, e->tile[0].margin_rulings);
  *p++ = ',';
  put_num(&p, e->tile[1].margin_rulings);
  *p++ = ',';
  put_num(&p, e->margin_kappa);
  *p++ = ',';
  if (e->status != CF_OK) put_num(&p, e->fail_s);
  *p++ = '\n';
  *p = 0;
}

/* The header line of a chunk: what scan it belongs to (the signature of its problem, overrides,
 * axes and t) and which points it holds.  Version 2 chunks end with "# end COUNT CRC": the CRC-32
 * (zlib) of every byte before that line, so that a changed digit, row or byte is found. */
static void chunk_header(char *buf, size_t len, unsigned long long sig, long c, long first, long count)
{
  snprintf(buf, len, "# curvefold-chunk 2 %016llx %ld %ld %ld\n", sig, c, first, count);
}

static unsigned long chunk_crc(const char *b, size_t n)
{
  return cf_crc32(cf_crc32_start(), b, n);
}

/* the axis values of point i as its row begins: "v0,v1,...," (the writer's own formatting) */
static size_t axis_prefix(size_t naxes, const cf_axis *axes, long i, char *out)
{
  char *w = out;
  for (size_t k = 0; k < naxes; k++) {
    w += cf_fmt17(cf_axis_value(&axes[k], i % axes[k].n), w);
    *w++ = ',';
    i /= axes[k].n;
  }
  *w = 0;
  return (size_t)(w - out);
}

static int status_from_name(const char *s, size_t n, cf_status *out);

/* Read and verify a chunk: 1 complete and intact (its text in *text, malloc'd, when text is not
 * NULL); 0 absent; -1 present but of another scan or damaged, with why ("row R: ...").  Checked:
 * the header (scan, chunk, points), no NUL byte, every row ends in a newline, begins with its
 * point's axis values (rows in order, values unchanged) and has a known status, COUNT rows, and the
 * footer's CRC-32 over everything before it. */
static int chunk_read(const char *path, unsigned long long sig, long c, long first, long count, size_t naxes,
                      const cf_axis *axes, char **text, char *why, size_t wl)
{
  if (text) *text = NULL;
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  size_t cap = (size_t)count * ROW_MAX_LEN + 2 * ROW_MAX_LEN, n = 0;
  char *b = malloc(cap + 1);
  if (!b) {
    fclose(f);
    snprintf(why, wl, "out of memory reading it");
    return -1;
  }
  n = fread(b, 1, cap + 1, f);
  int err = ferror(f);
  fclose(f);
  int ok = -1;
  char want[ROW_MAX_LEN];
  chunk_header(want, sizeof want, sig, c, first, count);
  size_t hl = strlen(want);
  if (err) snprintf(why, wl, "cannot read it");
  else if (n > cap) snprintf(why, wl, "it is larger than %ld rows can be", count);
  else if (memchr(b, 0, n)) snprintf(why, wl, "it has a NUL byte at byte %zu", (size_t)((char *)memchr(b, 0, n) - b) + 1);
  else if (n < hl || memcmp(b, want, hl) != 0)
    snprintf(why, wl, "its header is not this scan's (another problem, overrides, axes or chunk size, or damaged)");
  else {
    b[n] = 0;
    const char *q = b + hl;
    long rows = 0;
    char pre[ROW_MAX_LEN];
    ok = 1;
    while (ok == 1 && *q && *q != '#') {
      const char *e = strchr(q, '\n');
      size_t pl = axis_prefix(naxes, axes, first + rows, pre);
      if (!e) snprintf(why, wl, "row %ld (point %ld) is cut short (no newline)", rows + 1, first + rows), ok = -1;
      else if (rows == count) snprintf(why, wl, "it has more than its %ld rows", count), ok = -1;
      else if ((size_t)(e - q) + 1 >= ROW_MAX_LEN) /* the merge reads rows of at most this */
        snprintf(why, wl, "row %ld (point %ld) is longer than a row can be", rows + 1, first + rows), ok = -1;
      else if ((size_t)(e - q) < pl || memcmp(q, pre, pl) != 0)
        snprintf(why, wl, "row %ld (point %ld) does not begin with the point's axis values %s (rows changed or out of "
                 "order)", rows + 1, first + rows, pre), ok = -1;
      else {
        const char *st = q + pl, *comma = memchr(st, ',', (size_t)(e - st)); /* st <= e: the row holds the prefix */
        if (!comma || !status_from_name(st, (size_t)(comma - st), NULL))
          snprintf(why, wl, "row %ld (point %ld) has no known status", rows + 1, first + rows), ok = -1;
        else q = e + 1, rows++;
      }
    }
    char end[96];
    if (ok == 1) {
      snprintf(end, sizeof end, "# end %ld %08lx\n", count, chunk_crc(b, (size_t)(q - b)));
      if (rows != count) snprintf(why, wl, "it has %ld rows; expected %ld", rows, count), ok = -1;
      else if (strcmp(q, end) != 0)
        snprintf(why, wl, "its footer is not \"# end %ld\" with the CRC-32 of its rows (a changed byte, or cut short)",
                 count), ok = -1;
    }
  }
  if (ok == 1 && text) *text = b;
  else free(b);
  return ok;
}

/* the status of a row's name (1), or 0 for no known name */
static int status_from_name(const char *s, size_t n, cf_status *out)
{
  /* every code of the one list (a partial list here once read "tiles" rows as io) */
  static const cf_status all[] = {
#define CF_X(name, code, msg) name,
      CF_STATUS_LIST(CF_X)
#undef CF_X
  };
  for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
    const char *nm = cf_status_name(all[i]);
    if (strlen(nm) == n && strncmp(nm, s, n) == 0) {
      if (out) *out = all[i];
      return 1;
    }
  }
  return 0;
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
 * NAME.tmpXXXXXX of scan.csv, scan.json and the chunks (in chunks/: chunk-NNNNNNN.csv.tmpXXXXXX), and
 * the pictures' .NAME.tmp */
static int is_temporary(const char *name, int in_chunks)
{
  static const char *atomic[] = {"scan.csv.tmp", "scan.json.tmp"};
  static const char *plot[] = {".scan.png.tmp",  ".total.png.tmp", ".left.png.tmp",     ".right.png.tmp",
                               ".plot-grid.tmp", ".plot-mask.tmp", ".plot-contours.tmp"};
  size_t n = strlen(name);
  if (in_chunks) { /* chunk-%07ld.csv.tmpXXXXXX */
    const char *dot = strstr(name, ".csv.tmp");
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
  static const char *old[] = {"scan.csv", "scan.png", "total.png", "left.png", "right.png", "scan.json"};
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

cf_status cf_scan_run(const cf_problem *p, size_t naxes, const cf_axis *axes, const cf_scan_opts *o,
                      const char *dir, cf_diag *d)
{
  if (naxes < 1 || naxes > CF_SCAN_MAX_AXES || o->size < 1 || o->rank < 0 || o->rank >= o->size)
    return CF_EINVAL;
  for (size_t k = 0; k < naxes; k++)
    if (axes[k].n < 1) return CF_EINVAL;
  if (mkdirs(dir) != 0) {
    diag(d, dir, "cannot create the output folder and its chunks/ folder");
    return CF_EIO;
  }
  long N = total_points(naxes, axes), K = chunk_size(o, N), nchunks = (N + K - 1) / K;
  unsigned long long sig = fnv1a(o->signature ? o->signature : "");
  /* this process's chunks that still need computing */
  long *todo = malloc((size_t)(nchunks / o->size + 1) * sizeof *todo), ntodo = 0, done0 = 0;
  if (!todo) return CF_ENOMEM;
  char path[4200];
  for (long c = o->rank; c < nchunks; c += o->size) {
    long first = c * K, count = first + K <= N ? K : N - first;
    chunk_path(dir, c, path, sizeof path);
    char why[1024] = "";
    int ok = o->resume ? chunk_read(path, sig, c, first, count, naxes, axes, NULL, why, sizeof why) : 0;
    if (ok < 0) {
      free(todo);
      char msg[5600];
      snprintf(msg, sizeof msg, "chunk %s of another scan or damaged: %s; expected the chunks of the interrupted scan "
               "(the same problem, overrides and axes): remove the chunk to recompute it, or run without --resume",
               path, why);
      diag(d, dir, msg);
      return CF_EINVAL;
    }
    if (ok == 1) {
      done0 += count;
      continue;
    }
    if (!o->resume) unlink(path); /* a new scan: an old chunk must never be mixed in */
    todo[ntodo++] = c;
  }
  /* the chunks passed (nothing was written yet): now the earlier results go */
  if (o->rank == 0) clear_stale(dir, o->size == 1);
  long done = done0, mine = 0;
  for (long c = o->rank; c < nchunks; c += o->size) mine += (c * K + K <= N) ? K : N - c * K;
  cf_status result = CF_OK;
#ifdef _OPENMP
  int nth = o->threads > 0 ? o->threads : omp_get_max_threads();
#pragma omp parallel num_threads(nth)
#endif
  {
    cf_problem q;
    cf_plan *plan;
    char *buf = NULL;
    cf_status copied = thread_copy(p, &q, &plan), st = copied;
    /* a chunk's rows (never more than the grid's points, whatever --chunk says) */
    if (st == CF_OK && !(buf = malloc((size_t)(K < N ? K : N) * (LINE_MAX_LEN + 26 * naxes) + 2 * LINE_MAX_LEN)))
      st = CF_ENOMEM;
    keep_first(&result, st);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (long j = 0; j < ntodo; j++) {
      if (st != CF_OK) continue;
      long c = todo[j], first = c * K, count = first + K <= N ? K : N - first;
      chunk_header(buf, LINE_MAX_LEN, sig, c, first, count);
      char *w = buf + strlen(buf);
      for (long i = first; i < first + count; i++) {
        cf_energy e;
        point_energy(&q, plan, naxes, axes, i, &e);
        long rest = i;
        for (size_t k = 0; k < naxes; k++) {
          w += cf_fmt17(cf_axis_value(&axes[k], rest % axes[k].n), w);
          *w++ = ',';
          rest /= axes[k].n;
        }
        format_row(w, &e);
        w += strlen(w);
      }
      w += sprintf(w, "# end %ld %08lx\n", count, chunk_crc(buf, (size_t)(w - buf)));
      char cpath[4200];
      chunk_path(dir, c, cpath, sizeof cpath);
      cf_status ws = cf_write_atomic(cpath, buf, (size_t)(w - buf));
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
  if (result == CF_EIO) diag(d, dir, "cannot write a chunk file");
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

static double field_value(const char **p)
{
  if (**p == ',' || **p == '\n' || **p == 0) return NAN;
  char *end;
  double v = strtod(*p, &end);
  *p = end;
  return v;
}

cf_status cf_scan_collect(size_t naxes, const cf_axis *axes, const cf_scan_opts *o, const char *dir,
                          cf_scan *r, cf_diag *d)
{
  memset(r, 0, sizeof *r);
  long N = total_points(naxes, axes), K = chunk_size(o, N), nchunks = (N + K - 1) / K;
  unsigned long long sig = fnv1a(o->signature ? o->signature : "");
  r->naxes = naxes;
  memcpy(r->axes, axes, naxes * sizeof *axes);
  r->npoints = N;
  r->x = malloc((size_t)N * naxes * sizeof *r->x);
  r->status = malloc((size_t)N * sizeof *r->status);
  r->energy = calloc((size_t)N * 3, sizeof *r->energy);
  r->abserr = calloc((size_t)N, sizeof *r->abserr);
  r->margin = malloc((size_t)N * 3 * sizeof *r->margin);
  r->fail_s = malloc((size_t)N * sizeof *r->fail_s);
  if (!r->x || !r->status || !r->energy || !r->abserr || !r->margin || !r->fail_s) {
    cf_scan_clear(r);
    return CF_ENOMEM;
  }
  /* the CSV, streamed to a temporary file: a header, then every row with its axis values */
  char path[4200], *tmp = NULL;
  snprintf(path, sizeof path, "%s/scan.csv", dir);
  FILE *csv = cf_atomic_open(path, &tmp);
  if (!csv) {
    diag(d, path, "cannot create the scan's CSV");
    cf_scan_clear(r);
    return CF_EIO;
  }
  setvbuf(csv, NULL, _IOFBF, 1 << 20);
  for (size_t k = 0; k < naxes; k++) fprintf(csv, "%s,", axes[k].param.path);
  fprintf(csv, "status,E_left,E_right,E_total,abserr,margin_rulings_left,"
               "margin_rulings_right,margin_kappa,fail_s\n");
  cf_status st = CF_OK;
  for (long c = 0; c < nchunks && st == CF_OK; c++) {
    long first = c * K, count = first + K <= N ? K : N - first;
    chunk_path(dir, c, path, sizeof path);
    char why[1024] = "missing", *text = NULL;
    if (chunk_read(path, sig, c, first, count, naxes, axes, &text, why, sizeof why) != 1) {
      char msg[5600];
      snprintf(msg, sizeof msg, "chunk %s is incomplete or damaged (%s); expected every chunk of the scan "
               "(rerun with --resume to finish it)", path, why);
      diag(d, dir, msg);
      st = CF_EIO;
      break;
    }
    /* the rows chunk_read verified, from its own copy (no second read of the file that could differ):
     * exactly count rows, each shorter than ROW_MAX_LEN */
    long i = first;
    for (char *line = strchr(text, '\n') + 1; i < first + count && *line && *line != '#'; i++) {
      char *eol = strchr(line, '\n');
      size_t ll = (size_t)(eol - line) + 1;
      fwrite(line, 1, ll, csv); /* the row as the thread wrote it: the same bits, no reformatting */
      *eol = 0;
      long rest = i;
      const char *q = line;
      for (size_t k = 0; k < naxes; k++) {
        r->x[(size_t)i * naxes + k] = cf_axis_value(&axes[k], rest % axes[k].n);
        rest /= axes[k].n;
        q = strchr(q, ',');
        q = q ? q + 1 : eol;
      }
      const char *comma = strchr(q, ',');
      cf_status rs = CF_EIO;
      r->status[i] = comma && status_from_name(q, (size_t)(comma - q), &rs) ? rs : CF_EIO;
      q = comma ? comma + 1 : eol;
      double v[8];
      for (int k = 0; k < 8; k++) {
        v[k] = field_value(&q);
        if (*q == ',') q++;
      }
      for (int k = 0; k < 3; k++) r->energy[3 * i + k] = isfinite(v[k]) ? v[k] : 0.0;
      r->abserr[i] = isfinite(v[3]) ? v[3] : 0.0;
      for (int k = 0; k < 3; k++) r->margin[3 * i + k] = isfinite(v[4 + k]) ? v[4 + k] : HUGE_VAL;
      r->fail_s[i] = v[7];
      line = eol + 1;
    }
    free(text);
  }
  snprintf(path, sizeof path, "%s/scan.csv", dir);
  cf_status cs = cf_atomic_commit(csv, tmp, path, st == CF_OK);
  if (st == CF_OK && cs != CF_OK) {
    diag(d, path, "cannot write the scan's CSV");
    st = cs;
  }
  if (st == CF_OK) { /* every process is done: what a killed run left among the chunks goes */
    snprintf(path, sizeof path, "%s/chunks", dir);
    remove_temporaries(path, 1);
  }
  if (st != CF_OK) cf_scan_clear(r);
  return st;
}

/* The grid in memory (for a host program: no chunks, no files), every point computed as
 * cf_scan_run computes it, so that the values are the bits scan.csv holds. */
cf_status cf_scan_grid(const cf_problem *p, size_t naxes, const cf_axis *axes, int threads, double *E, double *abserr,
                       double *margin, double *fail_s, int *status)
{
  if (naxes < 1 || naxes > CF_SCAN_MAX_AXES) return CF_EINVAL;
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
      status[i] = e.status;
      int ok = e.status == CF_OK;
      E[3 * i] = ok ? e.tile[0].energy : (double)NAN;
      E[3 * i + 1] = ok ? e.tile[1].energy : (double)NAN;
      E[3 * i + 2] = ok ? e.total : (double)NAN;
      abserr[i] = ok ? e.abserr : (double)NAN;
      margin[3 * i] = e.tile[0].margin_rulings;
      margin[3 * i + 1] = e.tile[1].margin_rulings;
      margin[3 * i + 2] = e.margin_kappa;
      fail_s[i] = ok ? (double)NAN : e.fail_s;
    }
    thread_release(&q, plan, st);
  }
  return result;
}
