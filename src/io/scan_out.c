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


static const cf_status scan_causes[] = {CF_EKAPPA, CF_EFLAT, CF_ECROSS, CF_EMISS, CF_ETANGENT,
                                        CF_EINFLECT, CF_EINVAL, CF_EQUAD, CF_ENONFINITE, CF_ESOLVER};
#define NCAUSES (sizeof scan_causes / sizeof scan_causes[0])

cf_status cf_write_scan_json(const cf_scan *r, const char *problem, const char *const *sets,
                             size_t nsets, double t, const char *path)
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
  fprintf(f, ",\n  \"files\": [\"scan.csv\"");
  if (r->naxes == 1) fprintf(f, ", \"scan.png\"");
  if (r->naxes == 2) fprintf(f, ", \"total.png\", \"left.png\", \"right.png\"");
  fprintf(f, "]\n}\n");
  return cf_atomic_commit(f, tmp, path, 1);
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
  default: return "invalid or failed";
  }
}
static const char *cause_color(size_t c)
{
  static const char *colors[] = {"#3b3b3b", "#bdbdbd", "#8c8c8c", "#a6761d", "#7570b3", "#e7298a",
                                 "#ff00ff", "#ff00ff", "#ff00ff", "#ff00ff"};
  return colors[c];
}

typedef struct {
  char *dat, *msk, *cnt, *png, *fin, *script;
  size_t dl;
} plot_bufs;

static cf_status plot_scan_files(const cf_scan *r, const char *dir, const char *title, plot_bufs *b);

cf_status cf_plot_scan(const cf_scan *r, const char *dir, const char *title)
{
  if (r->naxes > 2) return CF_OK;
  plot_bufs b;
  b.dl = strlen(dir) + 64;
  b.dat = malloc(b.dl);
  b.msk = malloc(b.dl);
  b.cnt = malloc(b.dl);
  b.png = malloc(b.dl);
  b.fin = malloc(b.dl);
  b.script = malloc(65536);
  cf_status st = CF_ENOMEM;
  if (b.dat && b.msk && b.cnt && b.png && b.fin && b.script) {
    snprintf(b.dat, b.dl, "%s/.plot-grid.tmp", dir);
    snprintf(b.msk, b.dl, "%s/.plot-mask.tmp", dir);
    snprintf(b.cnt, b.dl, "%s/.plot-contours.tmp", dir);
    st = plot_scan_files(r, dir, title, &b);
    unlink(b.dat);
    unlink(b.msk);
    unlink(b.cnt);
  }
  free(b.dat);
  free(b.msk);
  free(b.cnt);
  free(b.png);
  free(b.fin);
  free(b.script);
  return st;
}

static cf_status plot_scan_files(const cf_scan *r, const char *dir, const char *title, plot_bufs *b)
{
  char *dat = b->dat, *msk = b->msk, *cnt = b->cnt, *png = b->png, *fin = b->fin, *script = b->script;
  size_t dl = b->dl;
  cf_status st;
  char safe[200];
  size_t q = 0;
  for (const char *c = title ? title : ""; *c && q + 1 < sizeof safe; c++)
    if (*c != '"' && *c != '\\' && *c != '\n' && *c != '\'') safe[q++] = *c;
  safe[q] = 0;
  const cf_axis *ax = &r->axes[0], *ay = r->naxes > 1 ? &r->axes[1] : NULL;
  FILE *f = fopen(dat, "w"), *m = fopen(msk, "w");
  if (!f || !m) {
    if (f) fclose(f);
    if (m) fclose(m);
    return CF_EIO;
  }
  /* grid: one block per y, NaN where the fold does not exist, and the mask's colour (alpha 0
   * where it folds); mask: one block per cause for the 1-D plot */
  long nx = ax->n, ny = ay ? ay->n : 1;
  /* a picture needs no more than about 300 x 300 cells (gnuplot contours a 10^6 grid for a
   * minute): larger grids are sampled; 1-D: 4000 points */
  long sx = ay ? (nx + 299) / 300 : (nx + 3999) / 4000, sy = (ny + 299) / 300;
  size_t present[NCAUSES] = {0};
  for (long j = 0; j < ny; j += sy) {
    for (long i = 0; i < nx; i += sx) {
      long k = i + nx * j;
      fprintf(f, "%.9g %.9g", r->x[(size_t)k * r->naxes], ay ? r->x[(size_t)k * r->naxes + 1] : 0.0);
      for (int e = 0; e < 3; e++)
        if (r->status[k] == CF_OK) fprintf(f, " %.9g", r->energy[3 * k + e]);
        else fprintf(f, " NaN");
      unsigned rgb = 0, alpha = 0;
      for (size_t c = 0; c < NCAUSES; c++)
        if (r->status[k] == (int)scan_causes[c]) {
          rgb = (unsigned)strtoul(cause_color(c) + 1, NULL, 16);
          alpha = 255;
          present[c]++;
        }
      fprintf(f, " %u %u %u %u\n", (rgb >> 16) & 255, (rgb >> 8) & 255, rgb & 255, alpha);
    }
    fprintf(f, "\n");
  }
  for (size_t c = 0; c < NCAUSES; c++) {
    fprintf(m, "# %s\n", cause_label(scan_causes[c]));
    for (long k = 0; k < r->npoints; k++)
      if (r->status[k] == (int)scan_causes[c])
        fprintf(m, "%.9g %.9g\n", r->x[(size_t)k * r->naxes], ay ? r->x[(size_t)k * r->naxes + 1] : 0.0);
    if (!present[c]) fprintf(m, "NaN NaN\n"); /* keep the block index */
    fprintf(m, "\n\n");
  }
  fclose(f);
  fclose(m);
  double dx = nx > 1 ? (double)sx * fabs(ax->b - ax->a) / (double)(nx - 1) : 1.0;
  double dy = ay && ny > 1 ? (double)sy * fabs(ay->b - ay->a) / (double)(ny - 1) : 1.0;
  const char *names[3] = {"left", "right", "total"}, *labels[3] = {"E_left", "E_right", "E_total"};
  st = CF_OK;
  if (!ay) {
    snprintf(png, dl, "%s/.scan.png.tmp", dir);
    snprintf(fin, dl, "%s/scan.png", dir);
    cf_gpq gq = {0};
    int n = snprintf(script, 65536,
                     "set terminal pngcairo size 1000,640 font ',11'\nset output %s\n"
                     "set title %s noenhanced\nset xlabel %s noenhanced\n"
                     "set ylabel 'energy (units of Em length^3)'\nset key outside right\nset grid\n"
                     "plot %s using 1:3 with lines lw 2 title 'E_left' noenhanced, '' using 1:4 with lines lw 2 title 'E_right' noenhanced, "
                     "'' using 1:5 with lines lw 3 lc rgb 'black' title 'E_total' noenhanced",
                     cf_gpq_str(&gq, png), cf_gpq_str(&gq, safe), cf_gpq_str(&gq, ax->param.path), cf_gpq_str(&gq, dat));
    const char *qmsk = cf_gpq_str(&gq, msk);
    for (size_t c = 0; c < NCAUSES && n < 65000; c++)
      if (present[c])
        n += snprintf(script + n, (size_t)(65536 - n), ", %s index %zu using 1:(0) with points pt 5 ps 0.8 lc rgb '%s' title '%s'",
                      qmsk, c, cause_color(c), cause_label(scan_causes[c]));
    cf_gpq_free(&gq);
    if (n >= 65000) return CF_EIO; /* a cut script is never run */
    snprintf(script + n, (size_t)(65536 - n), "\nset output\n");
    return cf_plot_commit(png, fin, cf_gnuplot(script));
  }
  for (int e = 0; e < 3 && st == CF_OK; e++) {
    snprintf(png, dl, "%s/.%s.png.tmp", dir, names[e]);
    snprintf(fin, dl, "%s/%s.png", dir, names[e]);
    /* the colour range ends at the 98th percentile: the energy grows without bound where
     * the rulings are about to cross, and would wash out the rest of the map */
    double *v = malloc((size_t)r->npoints * sizeof *v);
    long nv = 0;
    for (long k = 0; v && k < r->npoints; k++)
      if (r->status[k] == CF_OK) v[nv++] = r->energy[3 * k + e];
    double top = 0;
    if (nv > 0) {
      qsort(v, (size_t)nv, sizeof *v, cf_cmp_double);
      top = v[(long)(0.98 * (double)(nv - 1))];
    }
    free(v);
    char cbr[80] = "", lev[120] = "set cntrparam levels 12";
    if (top > 0) {
      snprintf(cbr, sizeof cbr, "set cbrange [0:%.6g]\n", top);
      snprintf(lev, sizeof lev, "set cntrparam levels incremental %.6g, %.6g, %.6g", top / 10, top / 10, top);
    }
    char ttl[260];
    snprintf(ttl, sizeof ttl, "%s: %s", safe, labels[e]);
    cf_gpq gq = {0};
    const char *qcnt = cf_gpq_str(&gq, cnt), *qdat = cf_gpq_str(&gq, dat);
    int n = snprintf(script, 65536,
                     "set terminal pngcairo size 1000,800 font ',11'\n"
                     "set contour base\n%s\nunset surface\nset table %s\n"
                     "splot %s using 1:2:%d with lines\nunset table\nunset contour\nset surface\n"
                     "set output %s\nset title %s noenhanced\n"
                     "set xlabel %s noenhanced\nset ylabel %s noenhanced\n"
                     "set cblabel '%s (units of Em length^3)' noenhanced\n%s"
                     "set palette defined (0 '#2c3e91', 0.35 '#3f9fb5', 0.65 '#f7f7b0', 1 '#b2182b')\n"
                     "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\nset key outside bottom center horizontal\n"
                     "plot %s using 1:2:%d with image notitle, '' using 1:2:6:7:8:9 with rgbalpha notitle, "
                     "%s with lines lc rgb 'black' lw 0.8 notitle",
                     lev, qcnt, qdat, 3 + e, cf_gpq_str(&gq, png), cf_gpq_str(&gq, ttl), cf_gpq_str(&gq, ax->param.path),
                     cf_gpq_str(&gq, ay->param.path), labels[e], cbr, fmin(ax->a, ax->b) - dx / 2,
                     fmax(ax->a, ax->b) + dx / 2, fmin(ay->a, ay->b) - dy / 2, fmax(ay->a, ay->b) + dy / 2, qdat, 3 + e,
                     qcnt);
    cf_gpq_free(&gq);
    for (size_t c = 0; c < NCAUSES && n < 65000; c++)
      if (present[c])
        n += snprintf(script + n, (size_t)(65536 - n), ", NaN with boxes fs solid 1.0 lc rgb '%s' title '%s'",
                      cause_color(c), cause_label(scan_causes[c]));
    if (n >= 65000) return CF_EIO; /* a cut script is never run */
    snprintf(script + n, (size_t)(65536 - n), "\nset output\n");
    st = cf_plot_commit(png, fin, cf_gnuplot(script));
  }
  return st;
}
