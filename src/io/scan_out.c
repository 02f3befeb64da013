/* A scan's files: scan.json and the pictures (1-D curves, 2-D heat maps) through gnuplot. */
#define _POSIX_C_SOURCE 200809L
#include "io/io.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif


static const cf_status scan_causes[] = {CF_EKAPPA, CF_EFLAT, CF_ECROSS, CF_EMISS, CF_ETANGENT,
                                        CF_EINFLECT, CF_ESTRAIGHT, CF_EINVAL, CF_EQUAD, CF_ENONFINITE, CF_ESOLVER};
#define NCAUSES (sizeof scan_causes / sizeof scan_causes[0])

cf_status cf_write_scan_json(const cf_scan *r, const char *problem, const char *const *sets,
                             size_t nsets, double t, int csv, int pictures, const char *path)
{
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  fprintf(f, "{\n  \"schema_version\": 1,\n  \"curvefold\": \"%s\",\n  \"problem\": ", CF_VERSION);
  cf_json_str(f, problem ? problem : "");
  fprintf(f, ",\n  \"overrides\": [");
  for (size_t i = 0; i < nsets; i++) {
    fprintf(f, "%s", i ? ", " : "");
    cf_json_str(f, sets[i]);
  }
  fprintf(f, "],\n  \"t\": %.17g,\n  \"axes\": [", t);
  for (size_t k = 0; k < r->naxes; k++) {
    fprintf(f, "%s{\"key\": ", k ? ", " : "");
    cf_json_str(f, r->axes[k].param.path);
    fprintf(f, ", \"from\": %.17g, \"to\": %.17g, \"n\": %ld}", r->axes[k].a, r->axes[k].b, r->axes[k].n);
  }
  fprintf(f, "],\n  \"order\": \"first axis fastest\",\n  \"points\": %ld,\n", r->npoints);
  fprintf(f, "  \"columns\": [");
  for (size_t k = 0; k < r->naxes; k++) {
    cf_json_str(f, r->axes[k].param.path);
    fprintf(f, ", ");
  }
  fprintf(f, "\"status\", \"E_left\", \"E_right\", \"E_total\", \"abserr\", \"margin_rulings_left\", "
             "\"margin_rulings_right\", \"margin_kappa\", \"fail_s\"],\n");
  long ok = 0, best = -1;
  for (long i = 0; i < r->npoints; i++)
    if (r->status[i] == CF_OK) {
      ok++;
      if (best < 0 || r->energy[3 * i + 2] < r->energy[3 * best + 2]) best = i;
    }
  fprintf(f, "  \"status_counts\": {\"ok\": %ld", ok);
  for (size_t c = 0; c < NCAUSES; c++) {
    long n = 0;
    for (long i = 0; i < r->npoints; i++) n += r->status[i] == (int)scan_causes[c];
    if (n) fprintf(f, ", \"%s\": %ld", cf_status_name(scan_causes[c]), n);
  }
  fprintf(f, "},\n  \"min_total\": ");
  if (best < 0) fprintf(f, "null");
  else {
    fprintf(f, "{\"E_total\": %.17g, \"at\": [", r->energy[3 * best + 2]);
    for (size_t k = 0; k < r->naxes; k++) fprintf(f, "%s%.17g", k ? ", " : "", r->x[(size_t)best * r->naxes + k]);
    fprintf(f, "]}");
  }
  fprintf(f, ",\n  \"files\": [\"scan.nc\"%s", csv ? ", \"scan.csv\"" : "");
  if (pictures && r->naxes == 1) fprintf(f, ", \"scan.png\"");
  if (pictures && r->naxes == 2) fprintf(f, ", \"total.png\", \"left.png\", \"right.png\"");
  fprintf(f, "]\n}\n");
  return cf_atomic_commit(f, tmp, path, 1);
}

/* ---------------------------------------------------------------- scan.csv
 * One row per point, written from the arrays (the chunks' bits): the axis values, the status name,
 * then E_left, E_right, E_total, abserr, the three margins and fail_s, each as %.17g (cf_fmt17) and
 * empty where not finite.  Blocks of rows are formatted in parallel and written in order. */
#define CSV_BLOCK 4096
#define CSV_ROW_MAX (32 + 26 * (8 + CF_SCAN_MAX_AXES))

static size_t csv_row(const cf_scan *r, long i, char *out)
{
  char *w = out;
  for (size_t k = 0; k < r->naxes; k++) {
    w += cf_fmt17(r->x[(size_t)i * r->naxes + k], w);
    *w++ = ',';
  }
  const char *nm = cf_status_name((cf_status)r->status[i]);
  size_t nl = strlen(nm);
  memcpy(w, nm, nl);
  w += nl;
  const double v[8] = {r->energy[3 * i], r->energy[3 * i + 1], r->energy[3 * i + 2], r->abserr[i],
                       r->margin[3 * i], r->margin[3 * i + 1], r->margin[3 * i + 2], r->fail_s[i]};
  for (int k = 0; k < 8; k++) {
    *w++ = ',';
    if (isfinite(v[k])) w += cf_fmt17(v[k], w);
  }
  *w++ = '\n';
  return (size_t)(w - out);
}

cf_status cf_write_scan_csv(const cf_scan *r, const char *path, int threads)
{
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  int ok = 1;
  for (size_t k = 0; k < r->naxes; k++) ok = ok && fprintf(f, "%s,", r->axes[k].param.path) > 0;
  ok = ok && fputs("status,E_left,E_right,E_total,abserr,margin_rulings_left,margin_rulings_right,margin_kappa,"
                   "fail_s\n", f) >= 0;
  long nblocks = (r->npoints + CSV_BLOCK - 1) / CSV_BLOCK;
#ifdef _OPENMP
  int nth = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel num_threads(nth)
#else
  (void)threads;
#endif
  {
    char *buf = malloc((size_t)CSV_BLOCK * CSV_ROW_MAX);
    if (!buf) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
      ok = 0;
    }
#ifdef _OPENMP
#pragma omp for ordered schedule(static, 1)
#endif
    for (long b = 0; b < nblocks; b++) {
      size_t n = 0;
      if (buf)
        for (long i = b * CSV_BLOCK; i < r->npoints && i < (b + 1) * CSV_BLOCK; i++) n += csv_row(r, i, buf + n);
#ifdef _OPENMP
#pragma omp ordered
#endif
      {
        if (buf && fwrite(buf, 1, n, f) != n) ok = 0;
      }
    }
    free(buf);
  }
  return cf_atomic_commit(f, tmp, path, ok);
}

static const char *cause_label(cf_status st)
{
  switch (st) {
  case CF_EKAPPA: return "|kappa0| >= |kappa|";
  case CF_EFLAT: return "flat state";
  case CF_ECROSS: return "rulings cross";
  case CF_EMISS: return "ruling misses boundary";
  case CF_ETANGENT: return "tangent surface";
  case CF_EINFLECT: return "kappa = 0";
  case CF_ESTRAIGHT: return "straight segment does not close";
  default: return "invalid or failed";
  }
}
static const char *cause_color(size_t c)
{
  static const char *colors[] = {"#3b3b3b", "#bdbdbd", "#8c8c8c", "#a6761d", "#7570b3", "#e7298a",
                                 "#1b9e77", "#ff00ff", "#ff00ff", "#ff00ff", "#ff00ff"};
  return colors[c];
}

/* the 98th percentile of the feasible energies of column e (0 when none): the k-th smallest by
 * selection (Hoare's quickselect, expected linear time), not a sort of all of them */
static double percentile98(const cf_scan *r, int e, long *nfeasible)
{
  double *v = malloc((size_t)(r->npoints > 0 ? r->npoints : 1) * sizeof *v);
  long n = 0;
  for (long k = 0; v && k < r->npoints; k++)
    if (r->status[k] == CF_OK && isfinite(r->energy[3 * k + e])) v[n++] = r->energy[3 * k + e];
  *nfeasible = n;
  double top = 0;
  if (v && n > 0) {
    long want = (long)(0.98 * (double)(n - 1)), lo = 0, hi = n - 1;
    while (lo < hi) {
      double pivot = v[lo + (hi - lo) / 2];
      long i = lo, j = hi;
      while (i <= j) {
        while (v[i] < pivot) i++;
        while (v[j] > pivot) j--;
        if (i <= j) {
          double t = v[i];
          v[i++] = v[j];
          v[j--] = t;
        }
      }
      if (want <= j) hi = j;
      else if (want >= i) lo = i;
      else break; /* v[want] == pivot */
    }
    top = v[want];
  }
  free(v);
  return top;
}

/* the heat maps' palette, as gnuplot's "set palette defined" interpolates it: value/top in [0, 1] */
static unsigned palette_rgb(double f)
{
  static const double at[4] = {0, 0.35, 0.65, 1};
  static const unsigned rgb[4] = {0x2c3e91, 0x3f9fb5, 0xf7f7b0, 0xb2182b};
  if (!(f > 0)) f = 0; /* NaN too */
  if (f > 1) f = 1;
  int k = f <= at[1] ? 0 : f <= at[2] ? 1 : 2;
  double w = (f - at[k]) / (at[k + 1] - at[k]);
  unsigned out = 0;
  for (int c = 16; c >= 0; c -= 8) {
    double a = (double)((rgb[k] >> c) & 255), b = (double)((rgb[k + 1] >> c) & 255);
    out |= (unsigned)lround(a + w * (b - a)) << c;
  }
  return out;
}

static unsigned cause_rgb(int status, size_t *which)
{
  for (size_t c = 0; c < NCAUSES; c++)
    if (status == (int)scan_causes[c]) {
      *which = c;
      return (unsigned)strtoul(cause_color(c) + 1, NULL, 16);
    }
  *which = NCAUSES;
  return 0xff00ff;
}

/* a scan's pictures while gnuplot draws them (cf_plot_scan_start .. cf_plot_scan_finish) */
typedef struct {
  char *dat, *msk, *cnt[3], *png, *fin, *script;
  size_t dl;
  int naxes;
  FILE *g[3];   /* the gnuplots drawing the 2-D maps */
  cf_status st; /* before waiting for them */
} plot_bufs;
struct cf_plot_job {
  plot_bufs b;
};

static cf_status plot_1d(const cf_scan *r, const char *dir, const char *safe, plot_bufs *b);
static cf_status plot_2d(const cf_scan *r, const char *dir, const char *safe, plot_bufs *b);

static void plot_bufs_free(plot_bufs *b)
{
  free(b->dat);
  free(b->msk);
  for (int e = 0; e < 3; e++) free(b->cnt[e]);
  free(b->png);
  free(b->fin);
  free(b->script);
}

cf_status cf_plot_scan_start(const cf_scan *r, const char *dir, const char *title, cf_plot_job **job)
{
  *job = NULL;
  if (r->naxes > 2) return CF_OK;
  cf_plot_job *j = calloc(1, sizeof *j);
  if (!j) return CF_ENOMEM;
  plot_bufs *b = &j->b;
  b->dl = strlen(dir) + 64;
  b->naxes = (int)r->naxes;
  /* zeroed: a name not yet set is "", never garbage, when a drawing stops early and finish removes
   * what it made (unlink of "" fails harmlessly) */
  b->dat = calloc(3, b->dl);
  b->msk = calloc(1, b->dl);
  for (int e = 0; e < 3; e++) b->cnt[e] = calloc(1, b->dl);
  b->png = calloc(3, b->dl);
  b->fin = calloc(3, b->dl);
  b->script = malloc(3 * 65536);
  if (!(b->dat && b->msk && b->cnt[0] && b->cnt[1] && b->cnt[2] && b->png && b->fin && b->script)) {
    plot_bufs_free(b);
    free(j);
    return CF_ENOMEM;
  }
  static const char *names[3] = {"left", "right", "total"};
  snprintf(b->dat, b->dl, "%s/.plot-grid.tmp", dir);
  snprintf(b->msk, b->dl, "%s/.plot-mask.tmp", dir);
  for (int e = 0; e < 3; e++) snprintf(b->cnt[e], b->dl, "%s/.plot-contours-%s.tmp", dir, names[e]);
  char safe[200];
  size_t q = 0;
  for (const char *c = title ? title : ""; *c && q + 1 < sizeof safe; c++)
    if (*c != '"' && *c != '\\' && *c != '\n' && *c != '\'') safe[q++] = *c;
  safe[q] = 0;
  b->st = r->naxes == 1 ? plot_1d(r, dir, safe, b) : plot_2d(r, dir, safe, b);
  *job = j;
  return CF_OK;
}

cf_status cf_plot_scan_finish(cf_plot_job *j)
{
  if (!j) return CF_OK;
  plot_bufs *b = &j->b;
  cf_status st = b->st;
  if (b->naxes == 2) { /* wait for the gnuplots, keep the whole pictures */
    for (int e = 0; e < 3; e++) {
      char *png = b->png + (size_t)e * b->dl, *fin = b->fin + (size_t)e * b->dl;
      cf_status ge = b->g[e] ? cf_gnuplot_wait(b->g[e]) : CF_EIO;
      if (b->g[e] || st == CF_OK) {
        cf_status pe = cf_plot_commit(png, fin, st == CF_OK ? ge : CF_EIO);
        if (st == CF_OK) st = pe;
      }
    }
    for (int e = 0; e < 3; e++) unlink(b->dat + (size_t)e * b->dl);
  } else unlink(b->dat);
  unlink(b->msk);
  for (int e = 0; e < 3; e++) unlink(b->cnt[e]);
  plot_bufs_free(b);
  free(j);
  return st;
}

cf_status cf_plot_scan(const cf_scan *r, const char *dir, const char *title)
{
  cf_plot_job *j;
  cf_status st = cf_plot_scan_start(r, dir, title, &j);
  return st == CF_OK ? cf_plot_scan_finish(j) : st;
}

/* 1 axis: the energies against the axis (at most 4000 points drawn: larger scans are sampled), the
 * infeasible points marked on the axis by cause */
static cf_status plot_1d(const cf_scan *r, const char *dir, const char *safe, plot_bufs *b)
{
  const cf_axis *ax = &r->axes[0];
  FILE *f = fopen(b->dat, "w"), *m = fopen(b->msk, "w");
  if (!f || !m) {
    if (f) fclose(f);
    if (m) fclose(m);
    return CF_EIO;
  }
  long nx = ax->n, sx = (nx + 3999) / 4000;
  size_t present[NCAUSES] = {0};
  for (long k = 0; k < nx; k += sx) {
    fprintf(f, "%.9g 0", r->x[k]);
    for (int e = 0; e < 3; e++)
      if (r->status[k] == CF_OK) fprintf(f, " %.9g", r->energy[3 * k + e]);
      else fprintf(f, " NaN");
    fprintf(f, "\n");
  }
  for (size_t c = 0; c < NCAUSES; c++) {
    fprintf(m, "# %s\n", cause_label(scan_causes[c]));
    for (long k = 0; k < nx; k += sx)
      if (r->status[k] == (int)scan_causes[c]) fprintf(m, "%.9g 0\n", r->x[k]), present[c]++;
    if (!present[c]) fprintf(m, "NaN NaN\n"); /* keep the block index */
    fprintf(m, "\n\n");
  }
  int bad = ferror(f) || ferror(m);
  bad |= fclose(f) != 0;
  bad |= fclose(m) != 0;
  if (bad) return CF_EIO;
  snprintf(b->png, b->dl, "%s/.scan.png.tmp", dir);
  snprintf(b->fin, b->dl, "%s/scan.png", dir);
  char *script = b->script;
  cf_gpq gq = {0};
  int n = snprintf(script, 65536,
                   "set terminal pngcairo size 1000,640 font ',11'\nset output %s\n"
                   "set title %s noenhanced\nset xlabel %s noenhanced\n"
                   "set ylabel 'energy (units of Em length^3)'\nset key outside right\nset grid\n"
                   "plot %s using 1:3 with lines lw 2 title 'E_left' noenhanced, '' using 1:4 with lines lw 2 title 'E_right' noenhanced, "
                   "'' using 1:5 with lines lw 3 lc rgb 'black' title 'E_total' noenhanced",
                   cf_gpq_str(&gq, b->png), cf_gpq_str(&gq, safe), cf_gpq_str(&gq, ax->param.path), cf_gpq_str(&gq, b->dat));
  const char *qmsk = cf_gpq_str(&gq, b->msk);
  for (size_t c = 0; c < NCAUSES && n < 65000; c++)
    if (present[c])
      n += snprintf(script + n, (size_t)(65536 - n), ", %s index %zu using 1:(0) with points pt 5 ps 0.8 lc rgb '%s' title '%s'",
                    qmsk, c, cause_color(c), cause_label(scan_causes[c]));
  cf_gpq_free(&gq);
  if (n >= 65000) return CF_EIO; /* a cut script is never run */
  snprintf(script + n, (size_t)(65536 - n), "\nset output\n");
  return cf_plot_commit(b->png, b->fin, cf_gnuplot(script));
}

/* Contour lines of the sampled grid v (nx x ny, first index fastest, NaN where no fold) at the
 * given levels, by marching squares: each line piece as two points and a blank line, the file
 * gnuplot draws "with lines".  A cell with a NaN corner has no piece; a saddle is split by the
 * cell's mean.  (gnuplot's own contouring cost 0.25 s a picture; this costs a few ms.) */
static int write_contours(FILE *f, const double *v, const double *xs, const double *ys, long nx, long ny,
                          const double *levels, int nl)
{
  for (int l = 0; l < nl; l++) {
    double z = levels[l];
    for (long j = 0; j + 1 < ny; j++)
      for (long i = 0; i + 1 < nx; i++) {
        double c[4] = {v[i + nx * j], v[i + 1 + nx * j], v[i + 1 + nx * (j + 1)], v[i + nx * (j + 1)]};
        if (!isfinite(c[0]) || !isfinite(c[1]) || !isfinite(c[2]) || !isfinite(c[3])) continue;
        int m = (c[0] > z) | (c[1] > z) << 1 | (c[2] > z) << 2 | (c[3] > z) << 3;
        if (m == 0 || m == 15) continue;
        /* the corners (x, y) and the crossing on each edge e (corner e to corner e + 1) */
        double px[4] = {xs[i], xs[i + 1], xs[i + 1], xs[i]}, py[4] = {ys[j], ys[j], ys[j + 1], ys[j + 1]};
        double ex[4], ey[4];
        for (int e = 0; e < 4; e++) {
          int a = e, b = (e + 1) & 3;
          double w = (c[b] != c[a]) ? (z - c[a]) / (c[b] - c[a]) : 0.5;
          ex[e] = px[a] + w * (px[b] - px[a]);
          ey[e] = py[a] + w * (py[b] - py[a]);
        }
        /* the edges whose ends are on opposite sides, paired in order around the cell */
        int cut[4], nc = 0;
        for (int e = 0; e < 4; e++)
          if (((m >> e) & 1) != ((m >> ((e + 1) & 3)) & 1)) cut[nc++] = e;
        if (nc == 4) { /* a saddle: the mean decides which corners join */
          double mean = 0.25 * (c[0] + c[1] + c[2] + c[3]);
          int joined = (mean > z) == ((m & 1) != 0); /* corner 0's side holds the centre */
          int p0 = joined ? 1 : 0;
          fprintf(f, "%.7g %.7g\n%.7g %.7g\n\n", ex[cut[p0]], ey[cut[p0]], ex[cut[p0 + 1]], ey[cut[p0 + 1]]);
          fprintf(f, "%.7g %.7g\n%.7g %.7g\n\n", ex[cut[(p0 + 2) & 3]], ey[cut[(p0 + 2) & 3]], ex[cut[(p0 + 3) & 3]],
                  ey[cut[(p0 + 3) & 3]]);
        } else if (nc == 2)
          fprintf(f, "%.7g %.7g\n%.7g %.7g\n\n", ex[cut[0]], ey[cut[0]], ex[cut[1]], ey[cut[1]]);
      }
  }
  return ferror(f) ? -1 : 0;
}

/* 2 axes: three heat maps (left, right, total), each with contour lines and a colour bar that ends
 * at the 98th percentile (the energy grows without bound where the rulings are about to cross, and
 * would wash out the rest of the map), the infeasible region in the colour of its cause.  A picture
 * needs no more than 250 x 250 cells: larger grids are sampled, so that the pictures cost the same
 * whatever the grid (about 0.25 s for the three on 2 cores).  The cells' colours are computed here
 * and handed to gnuplot as one binary RGB array, the contour lines too; the three gnuplots run at
 * once. */
#define MAP_CELLS 250
static cf_status plot_2d(const cf_scan *r, const char *dir, const char *safe, plot_bufs *b)
{
  const cf_axis *ax = &r->axes[0], *ay = &r->axes[1];
  long nx = ax->n, ny = ay->n, sx = (nx + MAP_CELLS - 1) / MAP_CELLS, sy = (ny + MAP_CELLS - 1) / MAP_CELLS;
  long mx = (nx + sx - 1) / sx, my = (ny + sy - 1) / sy; /* the sampled cells */
  double top[3];
  long nfeas = 0;
  for (int e = 0; e < 3; e++) top[e] = percentile98(r, e, &nfeas);
  unsigned char *rgb = malloc((size_t)(mx * my) * 3);
  double *v = malloc((size_t)(mx * my) * sizeof *v), *xs = malloc((size_t)mx * sizeof *xs),
         *ys = malloc((size_t)my * sizeof *ys);
  size_t present[NCAUSES] = {0};
  cf_status st = rgb && v && xs && ys ? CF_OK : CF_ENOMEM;
  for (long i = 0; st == CF_OK && i < mx; i++) xs[i] = r->x[2 * (i * sx)];
  for (long j = 0; st == CF_OK && j < my; j++) ys[j] = r->x[2 * (nx * j * sy) + 1];
  for (long j = 0; st == CF_OK && j < my; j++)
    for (long i = 0; i < mx; i++) {
      size_t which = NCAUSES;
      int s = r->status[i * sx + nx * j * sy];
      if (s != CF_OK) cause_rgb(s, &which);
      if (which < NCAUSES) present[which]++;
    }
  const char *names[3] = {"left", "right", "total"}, *labels[3] = {"E_left", "E_right", "E_total"};
  double dx = nx > 1 ? (double)sx * (ax->b - ax->a) / (double)(nx - 1) : 1.0;
  double dy = ny > 1 ? (double)sy * (ay->b - ay->a) / (double)(ny - 1) : 1.0;
  for (int e = 0; e < 3 && st == CF_OK; e++) {
    /* this map's colours (binary, row by row from the first y) and contour lines */
    for (long j = 0; j < my; j++)
      for (long i = 0; i < mx; i++) {
        long k = i * sx + nx * j * sy, c = i + mx * j;
        size_t which;
        int ok = r->status[k] == CF_OK;
        double E = r->energy[3 * k + e];
        unsigned col = ok ? palette_rgb(top[e] > 0 ? E / top[e] : 0) : cause_rgb(r->status[k], &which);
        rgb[3 * c] = (unsigned char)(col >> 16), rgb[3 * c + 1] = (unsigned char)(col >> 8), rgb[3 * c + 2] = (unsigned char)col;
        v[c] = ok ? E : (double)NAN;
      }
    char *dat = b->dat + (size_t)e * b->dl;
    snprintf(dat, b->dl, "%s/.plot-rgb-%s.tmp", dir, names[e]);
    FILE *f = fopen(dat, "wb"), *fc = fopen(b->cnt[e], "w");
    int bad = !f || !fc;
    if (!bad) bad = fwrite(rgb, 3, (size_t)(mx * my), f) != (size_t)(mx * my);
    double levels[10];
    for (int l = 0; l < 10; l++) levels[l] = top[e] * (l + 1) / 10.0;
    if (!bad) bad = write_contours(fc, v, xs, ys, mx, my, levels, nfeas > 0 && top[e] > 0 ? 10 : 0) != 0;
    if (!bad) fprintf(fc, "NaN NaN\n"); /* never an empty file: gnuplot refuses to plot one */
    if (f) bad |= fclose(f) != 0;
    if (fc) bad |= fclose(fc) != 0;
    if (bad) {
      st = CF_EIO;
      break;
    }
    char *png = b->png + (size_t)e * b->dl, *fin = b->fin + (size_t)e * b->dl, *script = b->script + e * 65536;
    snprintf(png, b->dl, "%s/.%s.png.tmp", dir, names[e]);
    snprintf(fin, b->dl, "%s/%s.png", dir, names[e]);
    char ttl[260];
    snprintf(ttl, sizeof ttl, "%s: %s", safe, labels[e]);
    cf_gpq gq = {0};
    int contours = nfeas > 0 && top[e] > 0; /* else no contour line, no colour scale: nothing folds */
    int n = snprintf(script, 65536,
                     "set terminal pngcairo size 1000,800 font ',11'\n"
                     "set output %s\nset title %s noenhanced\n"
                     "set xlabel %s noenhanced\nset ylabel %s noenhanced\n"
                     "set cblabel '%s (units of Em length^3)' noenhanced\nset cbrange [0:%.6g]\n%s"
                     "set palette defined (0 '#2c3e91', 0.35 '#3f9fb5', 0.65 '#f7f7b0', 1 '#b2182b')\n"
                     "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\nset key outside bottom center horizontal\n"
                     "plot %s binary array=(%ld,%ld) format='%%uchar%%uchar%%uchar' dx=%.9g dy=%.9g origin=(%.9g,%.9g) "
                     "with rgbimage notitle",
                     cf_gpq_str(&gq, png), cf_gpq_str(&gq, ttl), cf_gpq_str(&gq, ax->param.path),
                     cf_gpq_str(&gq, ay->param.path), labels[e], top[e] > 0 ? top[e] : 1.0,
                     contours ? "" : "unset colorbox\n", ax->a - dx / 2, ax->a + dx * ((double)mx - 0.5),
                     ay->a - dy / 2, ay->a + dy * ((double)my - 0.5), cf_gpq_str(&gq, dat), mx, my, dx, dy, ax->a, ay->a);
    if (contours) /* the contour lines, and one invisible point in the palette: the colour bar */
      n += snprintf(script + n, (size_t)(65536 - n),
                    ", %s with lines lc rgb 'black' lw 0.8 notitle, '+' every ::0::0 using (-1e30):(-1e30):(0) with "
                    "points pt -1 lc palette notitle",
                    cf_gpq_str(&gq, b->cnt[e]));
    cf_gpq_free(&gq);
    for (size_t c = 0; c < NCAUSES && n < 65000; c++)
      if (present[c])
        n += snprintf(script + n, (size_t)(65536 - n), ", NaN with boxes fs solid 1.0 lc rgb '%s' title '%s'",
                      cause_color(c), cause_label(scan_causes[c]));
    if (n >= 65000) { /* a cut script is never run */
      st = CF_EIO;
      break;
    }
    snprintf(script + n, (size_t)(65536 - n), "\nset output\n");
    if (!(b->g[e] = cf_gnuplot_start(script))) st = CF_EIO;
  }
  free(rgb);
  free(v);
  free(xs);
  free(ys);
  return st;
}
