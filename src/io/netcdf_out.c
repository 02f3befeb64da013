/* scan.nc: a scan as NetCDF-4 (the one file that includes netcdf.h).  One dimension and one
 * coordinate variable per axis, named by its key; the first axis varies fastest in memory, so it is
 * the last dimension (NetCDF is row-major): E_total(tau, kappa) for --x kappa --y tau, and the
 * arrays are written as cf_scan holds them, without a copy.  The values are the chunks' bits: xarray
 * reads back what scan.csv prints.  No time stamps or host names: equal scans give equal files. */
#define _POSIX_C_SOURCE 200809L
#include "io/io.h"

#include <fcntl.h>
#include <math.h>
#include <netcdf.h>
#include <netcdf_mem.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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

/* the file's definitions and data (NC_NOERR or the first error) */
static int nc_fill(int nc, const cf_scan *r, const char *problem, const char *problem_text,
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
    if (e == NC_NOERR) e = nc_def_var_fill(nc, var[v], 0, &nan); /* NaN: what is absent, as in cf_scan */
    if (e == NC_NOERR) e = text_att(nc, var[v], "long_name", vars[v].long_name);
    if (e == NC_NOERR) e = text_att(nc, var[v], "units", vars[v].units);
  }
  if (e == NC_NOERR) e = nc_def_var(nc, "status", NC_BYTE, (int)nd, dim, &vst);
  if (e == NC_NOERR) e = nc_def_var_chunking(nc, vst, NC_CONTIGUOUS, NULL);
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
  /* E and margin are interleaved (3 per point): one strided write each of the three */
  size_t start[CF_SCAN_MAX_AXES] = {0}, count[CF_SCAN_MAX_AXES];
  for (size_t j = 0; j < nd; j++) count[j] = (size_t)r->axes[nd - 1 - j].n;
  const double *cols[8] = {r->energy, r->energy + 1, r->energy + 2, r->abserr,
                           r->margin, r->margin + 1, r->margin + 2, r->fail_s};
  for (int v = 0; v < 8 && e == NC_NOERR; v++) {
    int step = (v < 3 || (v >= 4 && v < 7)) ? 3 : 1;
    if (step == 1) {
      e = nc_put_var_double(nc, var[v], cols[v]);
      continue;
    }
    double *c = malloc((size_t)r->npoints * sizeof *c);
    if (!c) return NC_ENOMEM;
    for (long i = 0; i < r->npoints; i++) c[i] = cols[v][3 * i];
    e = nc_put_vara_double(nc, var[v], start, count, c);
    free(c);
  }
  if (e == NC_NOERR) {
    signed char *s = malloc((size_t)r->npoints);
    if (!s) return NC_ENOMEM;
    for (long i = 0; i < r->npoints; i++) s[i] = (signed char)r->status[i];
    e = nc_put_var_schar(nc, vst, s);
    free(s);
  }
  return e;
}

cf_status cf_write_scan_nc(const cf_scan *r, const char *problem, const char *problem_text, const char *const *sets,
                           size_t nsets, double t, const char *path, char *why, size_t wl)
{
  if (why && wl) why[0] = 0;
  if (r->naxes < 1 || r->naxes > CF_SCAN_MAX_AXES) return CF_EINVAL;
  for (size_t k = 0; k < r->naxes; k++)
    for (size_t j = 0; j < k; j++) {
      char a[NC_MAX_NAME + 1], b[NC_MAX_NAME + 1];
      nc_name(r->axes[k].param.path, a, sizeof a);
      nc_name(r->axes[j].param.path, b, sizeof b);
      if (strcmp(a, b) == 0) return CF_EINVAL;
    }
  /* built in memory (netCDF's in-memory file, HDF5's core driver), then written by the project's
   * atomic writer (temporary file, fsync, rename): a failed write (a full disk, a file-size limit)
   * is the writer's plain error, never an HDF5 file half-written on disk (HDF5 crashed at exit after
   * one: found by review) */
  int nc, e = nc_create_mem("scan.nc", NC_NETCDF4 | NC_CLOBBER, (size_t)(r->npoints > 0 ? r->npoints : 1) * 72 + 65536,
                            &nc);
  NC_memio mem = {0, NULL, 0};
  if (e == NC_NOERR) {
    e = nc_fill(nc, r, problem, problem_text, sets, nsets, t);
    if (e == NC_NOERR) e = nc_close_memio(nc, &mem);
    else nc_abort(nc);
  }
  const char *fail = e != NC_NOERR ? nc_strerror(e) : NULL;
  cf_status ws = CF_OK;
  if (!fail && (ws = cf_write_atomic(path, mem.memory, mem.size)) != CF_OK) fail = "cannot write it (a full disk?)";
  free(mem.memory);
  if (fail && why) snprintf(why, wl, "%s", fail);
  return !fail ? CF_OK : e == NC_ENOMEM ? CF_ENOMEM : CF_EIO;
}
