/* scan.nc: a scan as NetCDF-4 (the one file that includes netcdf.h, and hdf5.h: NetCDF-4's
 * storage).  One dimension and one coordinate variable per axis, named by its key; the first axis
 * varies fastest in memory, so it is the last dimension (NetCDF is row-major): E_total(tau, kappa)
 * for --x kappa --y tau, and point i of cf_scan is element i of each variable.  The values are the
 * chunks' bits: xarray reads back what scan.csv prints.  No time stamps or host names: equal scans
 * give equal files.
 *
 * Written in two steps, so that the data can stream in while the points are computed: NetCDF writes
 * the file's definitions, the coordinates and one element of each variable (which makes HDF5 place
 * each variable's contiguous, uncompressed storage, not filled: NC_NOFILL), HDF5 says where each
 * variable's bytes are (H5Dget_offset), and the points are written there by pwrite, from any
 * thread, while a thread of the file's own syncs what has been written every 8 MB (fdatasync), so
 * that the fsync at the end finds little left.  (On this VM the fsync of a 65 MB scan.nc written
 * whole took 55-85 ms, the disk's flush, even when the kernel had written the pages back long
 * before: sync_file_range alone did not shorten it; the syncs on the way leave 5-10 ms.)  The bytes are those NetCDF writes through nc_put_var (HDF5 stores
 * a contiguous variable's elements in order, little-endian here: tests/test_scan_cli.sh compares
 * the file with one NetCDF wrote whole).  The same code writes a scan held in memory
 * (cf_write_scan_nc): a streamed and a collected scan give the same file. */
#define _GNU_SOURCE /* fallocate */
#include "io/io.h"

#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <math.h>
#include <netcdf.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

/* the units of an axis key, where the key says them (NULL: none known): its last name that is not
 * an index (center.0, s.1 and polyline.points.1.0 take the units of center, s and points) */
static const char *key_units(const char *key)
{
  char name[64] = "";
  const char *end = key + strlen(key);
  while (end > key) {
    const char *b = end;
    while (b > key && b[-1] != '.') b--;
    int index = b < end;
    for (const char *c = b; c < end; c++) index = index && *c >= '0' && *c <= '9';
    if (!index) {
      size_t n = (size_t)(end - b);
      if (n < sizeof name) memcpy(name, b, n), name[n] = 0;
      break;
    }
    end = b > key ? b - 1 : key;
  }
  static const struct {
    const char *name, *units;
  } table[] = {{"kappa", "1/length"},   {"kappa0", "1/length"}, {"tau", "1/length"},     {"t", "1"},
               {"thickness", "length"}, {"radius", "length"},   {"length", "length"},    {"s", "length"},
               {"center", "length"},    {"start", "length"},    {"point", "length"},     {"gap", "length"},
               {"points", "length"},    {"width", "length"},    {"fold", "radian"},
               {"modulus", "modulus"},  {"heading_deg", "degree"}, {"angle", "radian"}, {"angle_start", "radian"}};
  for (size_t k = 0; k < sizeof table / sizeof table[0]; k++)
    if (strcmp(name, table[k].name) == 0) return table[k].units;
  return NULL;
}

/* a NetCDF name for a key: as it is, but '/' (which NetCDF refuses) as '_' */
static void nc_name(const char *key, char *out, size_t cap)
{
  cf_copy_str(out, cap, key);
  for (char *c = out; *c; c++)
    if (*c == '/') *c = '_';
}

static int text_att(int nc, int var, const char *name, const char *v)
{
  return nc_put_att_text(nc, var, name, strlen(v), v);
}

/* the file's definitions, its coordinates and the last element of each variable (NC_NOERR or the
 * first error): the variables' storage placed, their data written later (cf_scan_nc_put) */
static int nc_define(int nc, const cf_scan *r, const char *problem, const char *problem_text,
                     const char *const *sets, size_t nsets, double t)
{
  int e = NC_NOERR, dim[CF_SCAN_MAX_AXES], coord[CF_SCAN_MAX_AXES];
  size_t nd = r->naxes;
  for (size_t k = 0; k < nd && e == NC_NOERR; k++) {
    char nm[NC_MAX_NAME + 1];
    nc_name(r->axes[k].param.path, nm, sizeof nm);
    /* dimension j of the variables is axis nd - 1 - j */
    e = nc_def_dim(nc, nm, (size_t)r->axes[k].n, &dim[nd - 1 - k]);
    if (e == NC_NOERR) e = nc_def_var(nc, nm, NC_DOUBLE, 1, &dim[nd - 1 - k], &coord[k]);
    if (e == NC_NOERR) e = text_att(nc, coord[k], "long_name", r->axes[k].param.path);
    const char *u = key_units(r->axes[k].param.path);
    if (e == NC_NOERR && u) e = text_att(nc, coord[k], "units", u);
  }
  static const struct {
    const char *name, *long_name, *units;
  } vars[8] = {{"E_left", "elastic energy of the left tile", "modulus * length^3"},
               {"E_right", "elastic energy of the right tile", "modulus * length^3"},
               {"E_total", "elastic energy of both tiles", "modulus * length^3"},
               {"abserr", "estimated absolute error of E_total", "modulus * length^3"},
               {"margin_rulings_left", "least 1 + q over the left tile (rulings cross at 0)", "1"},
               {"margin_rulings_right", "least 1 + q over the right tile (rulings cross at 0)", "1"},
               {"margin_kappa", "least (|kappa| - |kappa0|)/|kappa| along the crease", "1"},
               {"fail_s", "arc length s where the state fails to fold", "length"}};
  int var[8], vst = -1;
  const double nan = NAN;
  for (int v = 0; v < 8 && e == NC_NOERR; v++) {
    e = nc_def_var(nc, vars[v].name, NC_DOUBLE, (int)nd, dim, &var[v]);
    /* contiguous, uncompressed: written and read at memory speed */
    if (e == NC_NOERR) e = nc_def_var_chunking(nc, var[v], NC_CONTIGUOUS, NULL);
    /* _FillValue NaN (what is absent, as in cf_scan), and no filling: every element is written */
    if (e == NC_NOERR) e = nc_def_var_fill(nc, var[v], NC_NOFILL, NULL);
    if (e == NC_NOERR) e = nc_put_att_double(nc, var[v], "_FillValue", NC_DOUBLE, 1, &nan);
    if (e == NC_NOERR) e = text_att(nc, var[v], "long_name", vars[v].long_name);
    if (e == NC_NOERR) e = text_att(nc, var[v], "units", vars[v].units);
  }
  if (e == NC_NOERR) e = nc_def_var(nc, "status", NC_BYTE, (int)nd, dim, &vst);
  if (e == NC_NOERR) e = nc_def_var_chunking(nc, vst, NC_CONTIGUOUS, NULL);
  if (e == NC_NOERR) e = nc_def_var_fill(nc, vst, NC_NOFILL, NULL);
  if (e == NC_NOERR) { /* CF flags: every code of the one list, and its name */
    static const cf_status all[] = {
#define CF_X(name, code, msg) name,
        CF_STATUS_LIST(CF_X)
#undef CF_X
    };
    size_t n = sizeof all / sizeof all[0];
    signed char fv[64];
    char meanings[1024] = "";
    for (size_t k = 0; k < n && k < sizeof fv; k++) {
      fv[k] = (signed char)all[k];
      size_t l = strlen(meanings);
      snprintf(meanings + l, sizeof meanings - l, "%s%s", k ? " " : "", cf_status_name(all[k]));
    }
    e = nc_put_att_schar(nc, vst, "flag_values", NC_BYTE, n, fv);
    if (e == NC_NOERR) e = text_att(nc, vst, "flag_meanings", meanings);
    if (e == NC_NOERR) e = text_att(nc, vst, "long_name", "outcome of the state (ok: an isometric fold)");
  }
  /* the scan's identity */
  if (e == NC_NOERR) e = text_att(nc, NC_GLOBAL, "Conventions", "CF-1.8");
  if (e == NC_NOERR) e = text_att(nc, NC_GLOBAL, "title", "curvefold energy landscape scan");
  if (e == NC_NOERR) e = text_att(nc, NC_GLOBAL, "curvefold_version", CF_VERSION);
  if (e == NC_NOERR) e = nc_put_att_int(nc, NC_GLOBAL, "schema_version", NC_INT, 1, (int[]){1});
  if (e == NC_NOERR) e = text_att(nc, NC_GLOBAL, "problem", problem ? problem : "");
  if (e == NC_NOERR && problem_text) e = text_att(nc, NC_GLOBAL, "problem_yaml", problem_text);
  if (e == NC_NOERR) {
    size_t len = 1;
    for (size_t i = 0; i < nsets; i++) len += strlen(sets[i]) + 1;
    char *ov = malloc(len);
    if (!ov) return NC_ENOMEM;
    ov[0] = 0;
    for (size_t i = 0; i < nsets; i++) strcat(strcat(ov, i ? "\n" : ""), sets[i]);
    e = text_att(nc, NC_GLOBAL, "overrides", ov); /* one KEY=VALUE per line, as --set gave them */
    free(ov);
  }
  if (e == NC_NOERR) e = nc_put_att_double(nc, NC_GLOBAL, "t", NC_DOUBLE, 1, &t);
  if (e == NC_NOERR) e = nc_enddef(nc);
  /* the data */
  for (size_t k = 0; k < nd && e == NC_NOERR; k++) {
    double *c = malloc((size_t)r->axes[k].n * sizeof *c);
    if (!c) return NC_ENOMEM;
    for (long i = 0; i < r->axes[k].n; i++) c[i] = cf_axis_value(&r->axes[k], i);
    e = nc_put_var_double(nc, coord[k], c);
    free(c);
  }
  /* the last element of each variable: HDF5 places the variable's storage (unfilled) */
  size_t last[CF_SCAN_MAX_AXES];
  for (size_t j = 0; j < nd; j++) last[j] = (size_t)r->axes[nd - 1 - j].n - 1;
  for (int v = 0; v < 8 && e == NC_NOERR; v++) e = nc_put_var1_double(nc, var[v], last, &nan);
  signed char zero = 0;
  if (e == NC_NOERR) e = nc_put_var1_schar(nc, vst, last, &zero);
  return e;
}

/* the variables whose data cf_scan_nc_put writes, in this order (status last, as bytes) */
static const char *const data_vars[9] = {"E_left", "E_right", "E_total", "abserr", "margin_rulings_left",
                                         "margin_rulings_right", "margin_kappa", "fail_s", "status"};

struct cf_scan_nc {
  int fd;
  char *tmp, *path;
  long npoints;
  off_t off[9]; /* where each variable's elements start */
  int failed;   /* a write or a sync failed (set once, by any thread, under mu) */
  char why[200];
  /* the syncer: fdatasync whenever SYNC_STEP bytes more were written */
  pthread_t syncer;
  int syncing, stop;
  size_t unsynced;
  pthread_mutex_t mu;
  pthread_cond_t cv;
};
#define SYNC_STEP ((size_t)8 << 20)

/* the first failure, its reason kept */
static void nc_failed(cf_scan_nc *s, int err, const char *what)
{
  pthread_mutex_lock(&s->mu);
  if (!s->failed) snprintf(s->why, sizeof s->why, "%s%s", what, err == ENOSPC ? "no space left on the disk" : strerror(err));
  s->failed = 1;
  pthread_mutex_unlock(&s->mu);
}

static void *syncer_main(void *arg)
{
  cf_scan_nc *s = arg;
  pthread_mutex_lock(&s->mu);
  for (;;) {
    while (!s->stop && s->unsynced < SYNC_STEP) pthread_cond_wait(&s->cv, &s->mu);
    if (s->stop) break;
    s->unsynced = 0;
    pthread_mutex_unlock(&s->mu);
    int err = fdatasync(s->fd) == 0 ? 0 : errno;
    if (err) nc_failed(s, err, "cannot sync it: ");
    pthread_mutex_lock(&s->mu);
  }
  pthread_mutex_unlock(&s->mu);
  return NULL;
}

/* where HDF5 placed each variable of the closed file tmp: 0, or -1 with why */
static int data_offsets(const char *tmp, long npoints, off_t fsize, off_t *off, char *why, size_t wl)
{
  H5E_auto2_t fn;
  void *fd;
  H5Eget_auto2(H5E_DEFAULT, &fn, &fd);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* HDF5 prints nothing: a failure is reported here */
  hid_t f = H5Fopen(tmp, H5F_ACC_RDONLY, H5P_DEFAULT);
  int ok = f >= 0;
  for (int v = 0; v < 9 && ok; v++) {
    hid_t ds = H5Dopen2(f, data_vars[v], H5P_DEFAULT);
    haddr_t a = ds >= 0 ? H5Dget_offset(ds) : HADDR_UNDEF;
    hsize_t size = ds >= 0 ? H5Dget_storage_size(ds) : 0, want = (hsize_t)npoints * (v < 8 ? 8 : 1);
    if (ds >= 0) H5Dclose(ds);
    /* contiguous storage of every element, within the file */
    ok = a != HADDR_UNDEF && size == want && a <= (haddr_t)fsize && (haddr_t)fsize - a >= size;
    off[v] = (off_t)a;
    for (int u = 0; u < v && ok; u++) { /* and apart from the others' */
      off_t lu = (off_t)npoints * (u < 8 ? 8 : 1);
      ok = off[v] + (off_t)want <= off[u] || off[u] + lu <= off[v];
    }
  }
  if (f >= 0) H5Fclose(f);
  H5Eset_auto2(H5E_DEFAULT, fn, fd);
  if (!ok) snprintf(why, wl, "HDF5 did not place its variables as contiguous storage");
  return ok ? 0 : -1;
}

/* the names of a scan's axes, as NetCDF names: distinct (1) */
static int distinct_names(const cf_scan *r)
{
  for (size_t k = 0; k < r->naxes; k++)
    for (size_t j = 0; j < k; j++) {
      char a[NC_MAX_NAME + 1], b[NC_MAX_NAME + 1];
      nc_name(r->axes[k].param.path, a, sizeof a);
      nc_name(r->axes[j].param.path, b, sizeof b);
      if (strcmp(a, b) == 0) return 0;
    }
  return 1;
}

cf_status cf_scan_nc_begin(const cf_scan *r, const char *problem, const char *problem_text, const char *const *sets,
                           size_t nsets, double t, const char *path, cf_scan_nc **out, char *why, size_t wl)
{
  *out = NULL;
  char tmpwhy[200];
  if (!why || !wl) why = tmpwhy, wl = sizeof tmpwhy;
  why[0] = 0;
  if (r->naxes < 1 || r->naxes > CF_SCAN_MAX_AXES || r->npoints < 1 || !distinct_names(r)) {
    snprintf(why, wl, "two axes have one NetCDF name (a '/' in a key is '_' there), or no point");
    return CF_EINVAL;
  }
  cf_scan_nc *s = calloc(1, sizeof *s);
  size_t pl = strlen(path);
  if (!s || !(s->tmp = malloc(pl + 16)) || !(s->path = malloc(pl + 1))) {
    if (s) free(s->tmp);
    free(s);
    snprintf(why, wl, "out of memory");
    return CF_ENOMEM;
  }
  memcpy(s->path, path, pl + 1);
  s->npoints = r->npoints;
  s->fd = -1;
  pthread_mutex_init(&s->mu, NULL);
  pthread_cond_init(&s->cv, NULL);
  /* the atomic writer's temporary name (NAME.tmpXXXXXX: what a killed run leaves, a rerun removes) */
  snprintf(s->tmp, pl + 16, "%s.tmpXXXXXX", path);
  int fd = mkstemp(s->tmp);
  cf_status st = CF_OK;
  if (fd < 0) {
    snprintf(why, wl, "cannot create it: %s", strerror(errno));
    free(s->tmp), s->tmp = NULL, st = CF_EIO;
  } else {
    fchmod(fd, 0666 & ~cf_umask());
    close(fd);
  }
  /* the file's data (the points and the coordinates: what it holds at least) and its size with
   * the attributes and HDF5's metadata, about: a file-size limit the data cannot fit in is met
   * here, not by HDF5 halfway (which once crashed at exit after a failed write); the space is
   * taken below, before HDF5 writes (the excess given back at the end) */
  double data = (double)r->npoints * 65, est = data + 65536 + 2.0 * (double)(problem_text ? strlen(problem_text) : 0);
  for (size_t k = 0; k < r->naxes; k++) data += 8.0 * (double)r->axes[k].n, est += 8.0 * (double)r->axes[k].n + 1024;
  for (size_t i = 0; i < nsets; i++) est += 2.0 * (double)strlen(sets[i]) + 8;
  struct rlimit rl;
  if (st == CF_OK && getrlimit(RLIMIT_FSIZE, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY && data > (double)rl.rlim_cur) {
    snprintf(why, wl, "its data needs %.3g bytes, over the file-size limit of %.3g", data, (double)rl.rlim_cur);
    st = CF_EIO;
  }
  int nc = -1, e = NC_NOERR;
  if (st == CF_OK && (e = nc_create(s->tmp, NC_NETCDF4 | NC_CLOBBER, &nc)) != NC_NOERR) st = CF_EIO;
  if (st == CF_OK) {
    /* the space, before HDF5 writes into it (a full disk is met here; without fallocate, at the writes) */
    int fe = 0;
#if defined(__linux__) && defined(FALLOC_FL_KEEP_SIZE)
    fd = open(s->tmp, O_WRONLY | O_CLOEXEC); /* (the size stays HDF5's: the blocks are taken past it) */
    fe = fd < 0 ? errno : fallocate(fd, FALLOC_FL_KEEP_SIZE, 0, (off_t)est) == 0 ? 0 : errno;
    if (fd >= 0) close(fd);
#endif
    if (fe != 0 && fe != EOPNOTSUPP && fe != EINVAL && fe != ENOSYS) {
      snprintf(why, wl, "%s", fe == ENOSPC ? "no space left on the disk" : strerror(fe));
      nc_abort(nc);
      st = CF_EIO;
    }
  }
  if (st == CF_OK) {
    e = nc_define(nc, r, problem, problem_text, sets, nsets, t);
    e = e == NC_NOERR ? nc_close(nc) : (nc_abort(nc), e);
    if (e != NC_NOERR) st = e == NC_ENOMEM ? CF_ENOMEM : CF_EIO;
  }
  if (st == CF_OK) {
    struct stat sb;
    s->fd = open(s->tmp, O_WRONLY | O_CLOEXEC);
    if (s->fd < 0 || fstat(s->fd, &sb) != 0) snprintf(why, wl, "cannot reopen it: %s", strerror(errno)), st = CF_EIO;
    else if (data_offsets(s->tmp, r->npoints, sb.st_size, s->off, why, wl) != 0) st = CF_EIO;
  }
  if (e != NC_NOERR && !why[0]) snprintf(why, wl, "%s", nc_strerror(e));
  if (st != CF_OK) {
    cf_scan_nc_end(s, 0, NULL, 0);
    return st;
  }
  s->syncing = pthread_create(&s->syncer, NULL, syncer_main, s) == 0; /* (none: all at the end) */
  *out = s;
  return CF_OK;
}

/* all of b at offset off: 0, or errno */
static int pwrite_all(int fd, const void *b, size_t n, off_t off)
{
  const char *p = b;
  while (n > 0) {
    ssize_t w = pwrite(fd, p, n, off);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return w < 0 ? errno : EIO;
    p += w, n -= (size_t)w, off += w;
  }
  return 0;
}

cf_status cf_scan_nc_put(cf_scan_nc *s, long first, long count, const int *status, const double *E,
                         const double *abserr, const double *margin, const double *fail_s)
{
  if (first < 0 || count < 0 || count > s->npoints - first) return CF_EINVAL;
  if (count == 0) return CF_OK;
  double *b = malloc((size_t)count * sizeof *b);
  if (!b) return CF_ENOMEM;
  const double *cols[8] = {E, E + 1, E + 2, abserr, margin, margin + 1, margin + 2, fail_s};
  int err = 0;
  for (int v = 0; v < 9 && !err; v++) {
    size_t w = v < 8 ? 8 : 1, n = (size_t)count * w;
    off_t at = s->off[v] + (off_t)first * (off_t)w;
    if (v < 8) {
      int step = v < 3 || (v >= 4 && v < 7) ? 3 : 1;
      if (step == 1) memcpy(b, cols[v], n);
      else
        for (long i = 0; i < count; i++) b[i] = cols[v][3 * i];
    } else {
      signed char *c = (signed char *)b;
      for (long i = 0; i < count; i++) c[i] = (signed char)status[i];
    }
    err = pwrite_all(s->fd, b, n, at);
  }
  free(b);
  if (err) {
    nc_failed(s, err, "");
    return CF_EIO;
  }
  pthread_mutex_lock(&s->mu);
  s->unsynced += (size_t)count * 65;
  if (s->unsynced >= SYNC_STEP) pthread_cond_signal(&s->cv);
  pthread_mutex_unlock(&s->mu);
  return CF_OK;
}

cf_status cf_scan_nc_end(cf_scan_nc *s, int ok, char *why, size_t wl)
{
  if (!s) return CF_EINVAL;
  if (why && wl) why[0] = 0;
  if (s->syncing) {
    pthread_mutex_lock(&s->mu);
    s->stop = 1;
    pthread_cond_signal(&s->cv);
    pthread_mutex_unlock(&s->mu);
    pthread_join(s->syncer, NULL);
  }
  int good = ok && !s->failed && s->fd >= 0;
  if (s->failed && why && wl) snprintf(why, wl, "%s", s->why);
  struct stat sb; /* the blocks taken past the end for HDF5 go back (a truncation to its own size) */
  if (good && fstat(s->fd, &sb) == 0) (void)!ftruncate(s->fd, sb.st_size);
  if (good && fsync(s->fd) != 0) {
    if (why && wl) snprintf(why, wl, "%s", strerror(errno));
    good = 0;
  }
  if (s->fd >= 0 && close(s->fd) != 0 && good) {
    if (why && wl) snprintf(why, wl, "%s", strerror(errno));
    good = 0;
  }
  if (good && s->tmp && rename(s->tmp, s->path) != 0) {
    if (why && wl) snprintf(why, wl, "cannot rename it: %s", strerror(errno));
    good = 0;
  }
  if (!good && s->tmp) unlink(s->tmp);
  pthread_mutex_destroy(&s->mu);
  pthread_cond_destroy(&s->cv);
  free(s->tmp);
  free(s->path);
  free(s);
  return good || !ok ? CF_OK : CF_EIO;
}

cf_status cf_write_scan_nc(const cf_scan *r, const char *problem, const char *problem_text, const char *const *sets,
                           size_t nsets, double t, const char *path, char *why, size_t wl)
{
  cf_scan_nc *s;
  cf_status st = cf_scan_nc_begin(r, problem, problem_text, sets, nsets, t, path, &s, why, wl);
  if (st != CF_OK) return st;
  /* in pieces of 2^16 points: the de-interleaving buffer stays small */
  for (long i = 0; i < r->npoints && st == CF_OK; i += 65536) {
    long n = r->npoints - i < 65536 ? r->npoints - i : 65536;
    st = cf_scan_nc_put(s, i, n, r->status + i, r->energy + 3 * i, r->abserr + i, r->margin + 3 * i, r->fail_s + i);
  }
  cf_status es = cf_scan_nc_end(s, st == CF_OK, why, wl);
  return st != CF_OK ? st : es;
}
