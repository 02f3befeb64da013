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
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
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

/* The header line of a chunk: what scan it belongs to and which points it holds. */
static void chunk_header(char *buf, size_t len, unsigned long long sig, long c, long first, long count)
{
  snprintf(buf, len, "# curvefold-chunk 1 %016llx %ld %ld %ld\n", sig, c, first, count);
}

/* 1: a complete chunk of this scan; 0: absent; -1: present but of another scan or damaged */
static int chunk_ok(const char *path, unsigned long long sig, long c, long first, long count)
{
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  char line[ROW_MAX_LEN], want[ROW_MAX_LEN];
  chunk_header(want, sizeof want, sig, c, first, count);
  int ok = fgets(line, sizeof line, f) && strcmp(line, want) == 0;
  long rows = 0;
  char last[ROW_MAX_LEN] = "";
  while (ok && fgets(line, sizeof line, f)) {
    if (line[0] == '#') strcpy(last, line);
    else rows++;
  }
  char end[64];
  snprintf(end, sizeof end, "# end %ld\n", count);
  ok = ok && rows == count && strcmp(last, end) == 0;
  fclose(f);
  return ok ? 1 : -1;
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
    int ok = o->resume ? chunk_ok(path, sig, c, first, count) : 0;
    if (ok < 0) {
      free(todo);
      char msg[4400];
      snprintf(msg, sizeof msg, "%s belongs to another scan or is damaged; expected the same "
               "problem and axes as the interrupted scan (or run without --resume)", path);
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
  long done = done0, mine = 0;
  for (long c = o->rank; c < nchunks; c += o->size) mine += (c * K + K <= N) ? K : N - c * K;
  cf_status result = CF_OK;
#ifdef _OPENMP
  int nth = o->threads > 0 ? o->threads : omp_get_max_threads();
#pragma omp parallel num_threads(nth)
#endif
  {
    cf_problem q;
    cf_plan *plan = NULL;
    char *buf = NULL;
    cf_status st = cf_problem_clone(p, &q);
    if (st == CF_OK && !q.structure && !q.vertex) st = cf_plan_alloc(&q, &plan);
    if (st == CF_OK && !(buf = malloc((size_t)K * (LINE_MAX_LEN + 26 * naxes) + 2 * LINE_MAX_LEN))) st = CF_ENOMEM;
    if (st != CF_OK) {
#ifdef _OPENMP
#pragma omp critical
#endif
      if (result == CF_OK) result = st;
    }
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
        memset(&e, 0, sizeof e);
        cf_status ps = set_point(&q, naxes, axes, i);
        if (ps == CF_OK && (q.vertex || q.structure)) {
          cf_scene_energy(&q, &e, NULL, 0); /* fills e, a failure included */
        } else if (ps == CF_OK) {
          ps = cf_plan_update(plan);
          if (ps == CF_OK) cf_plan_energy(plan, q.t, &e);
        }
        if (ps != CF_OK) {
          cf_energy_no_margins(&e);
          e.status = ps;
        }
        long rest = i;
        for (size_t k = 0; k < naxes; k++) {
          w += cf_fmt17(cf_axis_value(&axes[k], rest % axes[k].n), w);
          *w++ = ',';
          rest /= axes[k].n;
        }
        format_row(w, &e);
        w += strlen(w);
      }
      w += sprintf(w, "# end %ld\n", count);
      char cpath[4200];
      chunk_path(dir, c, cpath, sizeof cpath);
      cf_status ws = cf_write_atomic(cpath, buf, (size_t)(w - buf));
      long now;
#ifdef _OPENMP
#pragma omp atomic capture
#endif
      now = done += count;
      if (ws != CF_OK) {
#ifdef _OPENMP
#pragma omp critical
#endif
        if (result == CF_OK) result = ws;
      }
#ifdef _OPENMP
      if (omp_get_thread_num() == 0 && o->progress) o->progress(o->progress_data, now, mine);
#else
      if (o->progress) o->progress(o->progress_data, now, mine);
#endif
    }
    free(buf);
    cf_plan_free(plan);
    if (st == CF_OK || plan) cf_problem_clear(&q);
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

static int status_from_name(const char *s, size_t n)
{
  static const cf_status all[] = {CF_OK, CF_EKAPPA, CF_EFLAT, CF_ECROSS, CF_EMISS, CF_ETANGENT,
                                  CF_EINFLECT, CF_EINVAL, CF_ENOMEM, CF_EEXPR, CF_ESOLVER,
                                  CF_EQUAD, CF_ENONFINITE, CF_EIO};
  for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
    const char *nm = cf_status_name(all[i]);
    if (strlen(nm) == n && strncmp(nm, s, n) == 0) return all[i];
  }
  return CF_EIO;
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
  char path[4200], line[ROW_MAX_LEN], *tmp = NULL;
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
    if (chunk_ok(path, sig, c, first, count) != 1) {
      char msg[4400];
      snprintf(msg, sizeof msg, "chunk %s is missing or incomplete; expected every chunk of the scan "
               "(rerun with --resume to finish it)", path);
      diag(d, dir, msg);
      st = CF_EIO;
      break;
    }
    FILE *f = fopen(path, "r");
    if (!f) {
      st = CF_EIO;
      break;
    }
    long i = first;
    while (fgets(line, sizeof line, f)) {
      if (line[0] == '#') continue;
      size_t ll = strlen(line);
      fwrite(line, 1, ll, csv); /* the row as the thread wrote it: the same bits, no reformatting */
      long rest = i;
      const char *q = line;
      for (size_t k = 0; k < naxes; k++) {
        r->x[(size_t)i * naxes + k] = cf_axis_value(&axes[k], rest % axes[k].n);
        rest /= axes[k].n;
        q = strchr(q, ',');
        q = q ? q + 1 : line + ll;
      }
      const char *comma = strchr(q, ',');
      r->status[i] = comma ? status_from_name(q, (size_t)(comma - q)) : CF_EIO;
      q = comma ? comma + 1 : line + ll;
      double v[8];
      for (int k = 0; k < 8; k++) {
        v[k] = field_value(&q);
        if (*q == ',') q++;
      }
      for (int k = 0; k < 3; k++) r->energy[3 * i + k] = isfinite(v[k]) ? v[k] : 0.0;
      r->abserr[i] = isfinite(v[3]) ? v[3] : 0.0;
      for (int k = 0; k < 3; k++) r->margin[3 * i + k] = isfinite(v[4 + k]) ? v[4 + k] : HUGE_VAL;
      r->fail_s[i] = v[7];
      i++;
    }
    fclose(f);
  }
  snprintf(path, sizeof path, "%s/scan.csv", dir);
  cf_status cs = cf_atomic_commit(csv, tmp, path, st == CF_OK);
  if (st == CF_OK && cs != CF_OK) {
    diag(d, path, "cannot write the scan's CSV");
    st = cs;
  }
  if (st != CF_OK) cf_scan_clear(r);
  return st;
}
