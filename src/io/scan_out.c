/* A scan's files: scan.json and the pictures (1-D curves through gnuplot, 2-D heat maps drawn in
 * process: io/raster.c). */
#define _POSIX_C_SOURCE 200809L
#include "io/io.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <pthread.h>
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
  /* the counts in one pass (a status's cause by its code's place in the list) */
  long ok = 0, best = -1, count[NCAUSES] = {0};
  for (long i = 0; i < r->npoints; i++)
    if (r->status[i] == CF_OK) {
      ok++;
      if (best < 0 || r->energy[3 * i + 2] < r->energy[3 * best + 2]) best = i;
    } else
      for (size_t c = 0; c < NCAUSES; c++)
        if (r->status[i] == (int)scan_causes[c]) {
          count[c]++;
          break;
        }
  fprintf(f, "  \"status_counts\": {\"ok\": %ld", ok);
  for (size_t c = 0; c < NCAUSES; c++)
    if (count[c]) fprintf(f, ", \"%s\": %ld", cf_status_name(scan_causes[c]), count[c]);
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

/* a double's bits as an unsigned key in the doubles' order (a monotone map: negatives reversed) */
static inline uint64_t order_key(double x)
{
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return (u >> 63) ? ~u : u | ((uint64_t)1 << 63);
}

/* the k-th smallest of v[0..n) (Hoare's quickselect, expected linear time) */
static double select_kth(double *v, long n, long want)
{
  long lo = 0, hi = n - 1;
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
  return v[want];
}

/* The 98th percentiles of the feasible energies of the three columns (0 when none): the k-th
 * smallest of each, k = floor(0.98 (n - 1)), exactly.  By the keys' top 16 bits first (one pass
 * over the points counts them, the three columns at once, on the threads given), then among the
 * values of the one bucket that holds the k-th (a second pass gathers them): no copy of all of
 * them, no sort.  (Three copies and quickselects of 10^6 took two thirds of the maps' time; the
 * passes are bound by memory, so the columns share them.) */
#define PCT_BITS 16
#define PCT_N ((size_t)1 << PCT_BITS)
static void percentiles98(const cf_scan *r, int threads, double top[3], long *nfeasible)
{
  top[0] = top[1] = top[2] = 0;
  *nfeasible = 0;
  uint32_t *count = calloc(3 * PCT_N, sizeof *count);
  if (!count) return;
  long n = 0;
#ifdef _OPENMP
#pragma omp parallel num_threads(threads)
#endif
  {
    uint32_t *mine = calloc(3 * PCT_N, sizeof *mine); /* (NULL: this thread counts into the shared one, locked) */
    long nn = 0;
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
    for (long k = 0; k < r->npoints; k++) {
      int ok = r->status[k] == CF_OK;
      nn += ok;
      for (int e = 0; e < 3; e++) {
        double x = r->energy[3 * k + e];
        uint32_t in = (uint32_t)(ok & (fabs(x) <= DBL_MAX)); /* feasible and finite */
        if (mine) mine[e * PCT_N + (order_key(x) >> (64 - PCT_BITS))] += in;
        else if (in) {
#ifdef _OPENMP
#pragma omp atomic
#endif
          count[e * PCT_N + (order_key(x) >> (64 - PCT_BITS))]++;
        }
      }
    }
#ifdef _OPENMP
#pragma omp critical(cf_pct_merge)
#endif
    {
      for (size_t q = 0; mine && q < 3 * PCT_N; q++) count[q] += mine[q];
      n += nn;
    }
    free(mine);
  }
  *nfeasible = n;
  /* each column's bucket of its k-th, and the values in it, the three gathered in one pass */
  long want[3], got[3] = {0, 0, 0};
  uint64_t bucket[3];
  double *v[3] = {NULL, NULL, NULL};
  int any = 0, bad = 0;
  for (int e = 0; e < 3; e++) {
    long m = 0, below = 0;
    for (size_t q = 0; q < PCT_N; q++) m += count[e * PCT_N + q];
    bucket[e] = PCT_N; /* none */
    if (m == 0) continue;
    want[e] = (long)(0.98 * (double)(m - 1));
    size_t b = 0;
    while (below + (long)count[e * PCT_N + b] <= want[e]) below += count[e * PCT_N + b++];
    bucket[e] = b, want[e] -= below, any = 1;
    bad |= !(v[e] = malloc((size_t)count[e * PCT_N + b] * sizeof *v[e]));
  }
  if (any && !bad) {
#ifdef _OPENMP
#pragma omp parallel num_threads(threads)
#endif
    { /* each thread's values of its points, then appended (their order does not matter) */
      double *mv[3] = {NULL, NULL, NULL};
      long mg[3] = {0, 0, 0};
      int ok = 1;
      for (int e = 0; e < 3; e++)
        if (bucket[e] < PCT_N) ok &= (mv[e] = malloc((size_t)count[e * PCT_N + bucket[e]] * sizeof *mv[e])) != NULL;
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
      for (long k = 0; k < r->npoints; k++) {
        if (!ok || r->status[k] != CF_OK) continue;
        for (int e = 0; e < 3; e++) {
          double x = r->energy[3 * k + e];
          if (fabs(x) <= DBL_MAX && order_key(x) >> (64 - PCT_BITS) == bucket[e]) mv[e][mg[e]++] = x;
        }
      }
#ifdef _OPENMP
#pragma omp critical(cf_pct_gather)
#endif
      for (int e = 0; e < 3; e++) {
        if (mv[e]) memcpy(v[e] + got[e], mv[e], (size_t)mg[e] * sizeof *mv[e]);
        got[e] += mg[e];
        bad |= !ok;
        free(mv[e]);
      }
    }
  }
  for (int e = 0; e < 3; e++) {
    if (!bad && v[e]) top[e] = select_kth(v[e], got[e], want[e]);
    free(v[e]);
  }
  free(count);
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

/* a cause's colour from a table of the causes' colours (made once per map), *which its place in
 * the list (NCAUSES and magenta for a status of none) */
static inline unsigned cause_rgb_of(const unsigned *cause_colors, int status, size_t *which)
{
  for (size_t c = 0; c < NCAUSES; c++)
    if (status == (int)scan_causes[c]) {
      *which = c;
      return cause_colors[c];
    }
  *which = NCAUSES;
  return 0xff00ff;
}

/* 2 axes: the three maps, drawn by a thread of their own while the caller writes the other files */
typedef struct {
  const cf_scan *r;
  char *dir, *title;
  int threads; /* the caller's (0: all cores) */
  pthread_t th;
  int started;
  cf_status st;
  unsigned char *png[3]; /* the three encoded, written by finish */
  size_t pngn[3];
} map_job;

/* a scan's pictures while they are drawn (cf_plot_scan_start .. cf_plot_scan_finish): 1 axis by
 * gnuplot (its files), 2 by map_job */
typedef struct {
  char *dat, *msk, *png, *fin, *script;
  size_t dl;
  int naxes;
  map_job *maps;
  cf_status st; /* of the drawing started */
} plot_bufs;
struct cf_plot_job {
  plot_bufs b;
};

static cf_status plot_1d(const cf_scan *r, const char *dir, const char *safe, plot_bufs *b);
static cf_status plot_2d_start(const cf_scan *r, const char *dir, const char *title, int threads, plot_bufs *b);
static cf_status plot_2d_finish(plot_bufs *b);

static void plot_bufs_free(plot_bufs *b)
{
  free(b->dat);
  free(b->msk);
  free(b->png);
  free(b->fin);
  free(b->script);
}

cf_status cf_plot_scan_start(const cf_scan *r, const char *dir, const char *title, int threads, cf_plot_job **job)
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
  b->dat = calloc(1, b->dl);
  b->msk = calloc(1, b->dl);
  b->png = calloc(1, b->dl);
  b->fin = calloc(1, b->dl);
  b->script = malloc(65536);
  if (!(b->dat && b->msk && b->png && b->fin && b->script)) {
    plot_bufs_free(b);
    free(j);
    return CF_ENOMEM;
  }
  snprintf(b->dat, b->dl, "%s/.plot-grid.tmp", dir);
  snprintf(b->msk, b->dl, "%s/.plot-mask.tmp", dir);
  char safe[200];
  size_t q = 0;
  for (const char *c = title ? title : ""; *c && q + 1 < sizeof safe; c++)
    if (*c != '"' && *c != '\\' && *c != '\n' && *c != '\'') safe[q++] = *c;
  safe[q] = 0;
  /* (the maps take the title as it is: no gnuplot reads it) */
  b->st = r->naxes == 1 ? plot_1d(r, dir, safe, b) : plot_2d_start(r, dir, title ? title : "", threads, b);
  *job = j;
  return CF_OK;
}

cf_status cf_plot_scan_finish(cf_plot_job *j)
{
  if (!j) return CF_OK;
  plot_bufs *b = &j->b;
  cf_status st = b->st;
  if (b->naxes == 2) st = plot_2d_finish(b);
  unlink(b->dat);
  unlink(b->msk);
  plot_bufs_free(b);
  free(j);
  return st;
}

cf_status cf_plot_scan(const cf_scan *r, const char *dir, const char *title)
{
  cf_plot_job *j;
  cf_status st = cf_plot_scan_start(r, dir, title, 0, &j);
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

/* ---------------------------------------------------------------- 2 axes: the maps, in process */
/* The canvas of a map (pixels; gnuplot's pngcairo layout of 1000 x 800 that these replace): the plot
 * area [PL, PR) x [PT, PB), the colour bar [CL, CR) beside it */
enum { MAP_W = 1000, MAP_H = 800, PL = 80, PR = 856, PT = 50, PB = 728, CL = 876, CR = 914, FONT_PX = 15 };

/* gnuplot's automatic tic step for the range [lo, hi] (its quantize_normal_tics: about 5 to 10 tics,
 * a step of 1, 2 or 5 times a power of ten) */
static double tic_step(double lo, double hi)
{
  double r = fabs(hi - lo);
  if (!(r > 0) || !isfinite(r)) return 0;
  double power = pow(10, floor(log10(r))), xnorm = r / power, posns = 20 / xnorm, tics;
  if (posns > 40) tics = 0.05;
  else if (posns > 20) tics = 0.1;
  else if (posns > 10) tics = 0.2;
  else if (posns > 4) tics = 0.5;
  else if (posns > 2) tics = 1;
  else if (posns > 0.5) tics = 2;
  else tics = ceil(xnorm);
  return tics * power;
}

/* the tics of [lo, hi] on an axis from pixel p0 (at lo) to p1 (at hi): a mark inward from both
 * borders (at q0 and q1, the other axis' ends) and a label by the first; axis 0 horizontal */
static void draw_tics(cf_img *im, cf_font *f, int horizontal, double lo, double hi, int p0, int p1, int q0, int q1,
                      int label_at, int align)
{
  double step = tic_step(lo, hi);
  if (!(step > 0)) return;
  long k0 = (long)ceil(lo / step - 1e-9), k1 = (long)floor(hi / step + 1e-9);
  for (long k = k0; k <= k1 && k - k0 < 100; k++) {
    double v = (double)k * step;
    if (fabs(v) < 1e-9 * step) v = 0; /* "0", not "-1.1e-16" */
    int p = (int)lround(p0 + (v - lo) / (hi - lo) * (p1 - p0));
    char lab[32];
    snprintf(lab, sizeof lab, "%g", v);
    if (horizontal) {
      cf_img_rect(im, p, q1 - 9, p + 1, q1, 0x000000), cf_img_rect(im, p, q0, p + 1, q0 + 9, 0x000000);
      cf_img_text(im, f, p, label_at, lab, 0x000000, 0, 0);
    } else {
      cf_img_rect(im, q0, p, q0 + 9, p + 1, 0x000000), cf_img_rect(im, q1 - 9, p, q1, p + 1, 0x000000);
      cf_img_text(im, f, label_at, p, lab, 0x000000, align, 0);
    }
  }
}

/* a 1-pixel black frame around [x0, x1) x [y0, y1) */
static void frame(cf_img *im, int x0, int y0, int x1, int y1)
{
  cf_img_rect(im, x0, y0, x1, y0 + 1, 0), cf_img_rect(im, x0, y1 - 1, x1, y1, 0);
  cf_img_rect(im, x0, y0, x0 + 1, y1, 0), cf_img_rect(im, x1 - 1, y0, x1, y1, 0);
}

/* Contour lines of the sampled grid v (nx x ny, first index fastest, NaN where no fold) at the
 * given levels, by marching squares, drawn on the plot area (X, Y: a value's pixel).  A cell with a
 * NaN corner has no piece; a saddle is split by the cell's mean.  (gnuplot's own contouring cost
 * 0.25 s a picture; this costs a few ms.) */
typedef struct {
  double ax, bx, ay, by; /* pixel = a + b value */
} pixmap;
static void draw_contours(cf_img *im, const pixmap *pm, const double *v, const double *xs, const double *ys, long nx,
                          long ny, const double *levels, int nl)
{
#define SEG(x0_, y0_, x1_, y1_)                                                                                         \
  cf_img_line(im, pm->ax + pm->bx * (x0_), pm->ay + pm->by * (y0_), pm->ax + pm->bx * (x1_), pm->ay + pm->by * (y1_), \
              0x000000, 0.85)
  /* cell by cell, the levels between its least and greatest corner (levels ascending) */
  for (long j = 0; j + 1 < ny; j++)
    for (long i = 0; i + 1 < nx; i++) {
      double c[4] = {v[i + nx * j], v[i + 1 + nx * j], v[i + 1 + nx * (j + 1)], v[i + nx * (j + 1)]};
      if (!isfinite(c[0]) || !isfinite(c[1]) || !isfinite(c[2]) || !isfinite(c[3])) continue;
      double cmin = fmin(fmin(c[0], c[1]), fmin(c[2], c[3])), cmax = fmax(fmax(c[0], c[1]), fmax(c[2], c[3]));
      for (int l = 0; l < nl && levels[l] < cmax; l++) {
        double z = levels[l];
        if (z < cmin) continue; /* every corner above z: no line */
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
          SEG(ex[cut[p0]], ey[cut[p0]], ex[cut[p0 + 1]], ey[cut[p0 + 1]]);
          SEG(ex[cut[(p0 + 2) & 3]], ey[cut[(p0 + 2) & 3]], ex[cut[(p0 + 3) & 3]], ey[cut[(p0 + 3) & 3]]);
        } else if (nc == 2)
          SEG(ex[cut[0]], ey[cut[0]], ex[cut[1]], ey[cut[1]]);
      }
  }
#undef SEG
}

/* "TITLE: LABEL" in at most `width` pixels: the title cut at a character (UTF-8) and ended by an
 * ellipsis when the whole is wider (malloc'd; NULL out of memory) */
static char *fit_title(cf_font *f, const char *title, const char *label, int width)
{
  size_t tl = strlen(title), ll = strlen(label);
  char *t = malloc(tl + ll + 8);
  if (!t) return NULL;
  size_t keep = tl;
  for (;;) {
    memcpy(t, title, keep);
    size_t n = keep;
    if (keep < tl) memcpy(t + n, "\xe2\x80\xa6", 3), n += 3; /* U+2026 */
    memcpy(t + n, ": ", 2), memcpy(t + n + 2, label, ll + 1);
    if (keep == 0 || cf_img_text(NULL, f, 0, 0, t, 0, 0, 0) <= width) return t;
    do keep--; /* back to the start of a character */
    while (keep > 0 && ((unsigned char)title[keep] & 0xc0) == 0x80);
  }
}

/* 2 axes: three heat maps (left, right, total), each with contour lines and a colour bar that ends
 * at the 98th percentile (the energy grows without bound where the rulings are about to cross, and
 * would wash out the rest of the map), the infeasible region in the colour of its cause.  A picture
 * needs no more than 250 x 250 cells: larger grids are sampled, so that the pictures cost the same
 * whatever the grid.  Map e of the scan into path. */
#define MAP_CELLS 250
static cf_status draw_map(const cf_scan *r, int e, double top, long nfeas, const char *title, unsigned char **png,
                          size_t *pngn)
{
  const cf_axis *ax = &r->axes[0], *ay = &r->axes[1];
  long nx = ax->n, ny = ay->n, sx = (nx + MAP_CELLS - 1) / MAP_CELLS, sy = (ny + MAP_CELLS - 1) / MAP_CELLS;
  long mx = (nx + sx - 1) / sx, my = (ny + sy - 1) / sy; /* the sampled cells */
  int contours = nfeas > 0 && top > 0; /* else no contour line, no colour scale: nothing folds */
  unsigned *col = malloc((size_t)(mx * my) * sizeof *col);
  double *v = malloc((size_t)(mx * my) * sizeof *v), *xs = malloc((size_t)mx * sizeof *xs),
         *ys = malloc((size_t)my * sizeof *ys);
  int *ci = malloc((PR - PL) * sizeof *ci), *cj = malloc((PB - PT) * sizeof *cj), pb = PB;
  size_t present[NCAUSES] = {0};
  cf_img im = {0, 0, NULL};
  cf_font *f = NULL;
  cf_status st = col && v && xs && ys && ci && cj ? cf_img_new(&im, MAP_W, MAP_H, 0xffffff) : CF_ENOMEM;
  if (st == CF_OK && !(f = cf_font_open(FONT_PX))) st = CF_EIO; /* no DejaVu Sans: no pictures */
  if (st == CF_OK) {
    for (long i = 0; i < mx; i++) xs[i] = r->x[2 * (i * sx)];
    for (long j = 0; j < my; j++) ys[j] = r->x[2 * (nx * j * sy) + 1];
    /* the cells' colours and the contoured values */
    unsigned cause_colors[NCAUSES];
    for (size_t c = 0; c < NCAUSES; c++) cause_colors[c] = (unsigned)strtoul(cause_color(c) + 1, NULL, 16);
    for (long j = 0; j < my; j++)
      for (long i = 0; i < mx; i++) {
        long k = i * sx + nx * j * sy, c = i + mx * j;
        size_t which = NCAUSES;
        int ok = r->status[k] == CF_OK;
        double E = r->energy[3 * k + e];
        col[c] = ok ? palette_rgb(top > 0 ? E / top : 0) : cause_rgb_of(cause_colors, r->status[k], &which);
        if (which < NCAUSES) present[which]++;
        v[c] = ok ? E : (double)NAN;
      }
    /* the key: each cause present, its name and a box of its colour, in rows as wide as the
     * canvas allows (the plot area shortened by a row for each row past the first) */
    enum { KEY_ROWS = 4 };
    int wdt[NCAUSES], row_of[NCAUSES], roww[KEY_ROWS] = {0}, rows = 0;
    for (size_t c = 0; c < NCAUSES; c++) {
      row_of[c] = -1;
      if (!present[c]) continue;
      wdt[c] = cf_img_text(NULL, f, 0, 0, cause_label(scan_causes[c]), 0, -1, 0) + 80;
      if (rows == 0 || (roww[rows - 1] + wdt[c] > MAP_W - 40 && rows < KEY_ROWS)) rows++;
      row_of[c] = rows - 1, roww[rows - 1] += wdt[c];
    }
    pb = PB - 18 * (rows > 1 ? rows - 1 : 0);
    /* the plot area: cell i spans a + dx (i -+ 1/2) (gnuplot's image), each pixel the cell at its centre */
    double dx = nx > 1 ? (double)sx * (ax->b - ax->a) / (double)(nx - 1) : 1.0;
    double dy = ny > 1 ? (double)sy * (ay->b - ay->a) / (double)(ny - 1) : 1.0;
    double xlo = ax->a - dx / 2, xhi = ax->a + dx * ((double)mx - 0.5), ylo = ay->a - dy / 2, yhi = ay->a + dy * ((double)my - 0.5);
    for (int px = 0; px < PR - PL; px++) {
      long i = (long)((px + 0.5) * (double)mx / (PR - PL));
      ci[px] = (int)(i < mx ? i : mx - 1);
    }
    for (int py = 0; py < pb - PT; py++) { /* from the bottom up */
      long j = (long)((py + 0.5) * (double)my / (pb - PT));
      cj[py] = (int)(j < my ? j : my - 1);
    }
    for (int py = 0; py < pb - PT; py++) {
      unsigned char *row = &im.px[3 * ((size_t)(pb - 1 - py) * MAP_W + PL)];
      if (py > 0 && cj[py] == cj[py - 1]) { /* the row of cells below: the same pixels */
        memcpy(row, row + 3 * MAP_W, 3 * (size_t)(PR - PL));
        continue;
      }
      const unsigned *cr = &col[(size_t)cj[py] * (size_t)mx];
      for (int px = 0; px < PR - PL; px++) {
        unsigned c = cr[ci[px]];
        row[3 * px] = (unsigned char)(c >> 16), row[3 * px + 1] = (unsigned char)(c >> 8), row[3 * px + 2] = (unsigned char)c;
      }
    }
    pixmap pm = {PL - xlo * (PR - PL) / (xhi - xlo), (PR - PL) / (xhi - xlo), pb + ylo * (pb - PT) / (yhi - ylo),
                 -(pb - PT) / (yhi - ylo)};
    double levels[10];
    for (int l = 0; l < 10; l++) levels[l] = top * (l + 1) / 10.0;
    if (contours) draw_contours(&im, &pm, v, xs, ys, mx, my, levels, 10);
    frame(&im, PL - 1, PT - 1, PR + 1, pb + 1);
    draw_tics(&im, f, 1, xlo, xhi, PL, PR, PT - 1, pb + 1, pb + 18, 0);
    draw_tics(&im, f, 0, ylo, yhi, pb, PT, PL - 1, PR + 1, PL - 10, 1);
    static const char *labels[3] = {"E_left", "E_right", "E_total"};
    char cbl[80];
    char *ttl = fit_title(f, title, labels[e], MAP_W - 40);
    cf_img_text(&im, f, MAP_W / 2, 24, ttl ? ttl : labels[e], 0, 0, 0);
    free(ttl);
    cf_img_text(&im, f, (PL + PR) / 2, pb + 44, ax->param.path, 0, 0, 0);
    cf_img_text(&im, f, 20, (PT + pb) / 2, ay->param.path, 0, 0, 1);
    if (contours) { /* the colour bar, 0 at the bottom to the 98th percentile at the top */
      for (int py = PT; py < pb; py++) {
        unsigned c = palette_rgb((pb - py - 0.5) / (pb - PT));
        cf_img_rect(&im, CL, py, CR, py + 1, c);
      }
      frame(&im, CL - 1, PT - 1, CR + 1, pb + 1);
      draw_tics(&im, f, 0, 0, top, pb, PT, CL - 1, CR + 1, CR + 8, -1);
      snprintf(cbl, sizeof cbl, "%s (units of Em length^3)", labels[e]);
      cf_img_text(&im, f, 968, (PT + pb) / 2, cbl, 0, 0, 1);
    }
    int kx[KEY_ROWS];
    for (int q = 0; q < rows; q++) kx[q] = MAP_W / 2 - roww[q] / 2;
    for (size_t c = 0; c < NCAUSES; c++)
      if (row_of[c] >= 0) {
        int q = row_of[c], y = MAP_H - 14 - 18 * (rows - 1 - q), w = wdt[c] - 80;
        cf_img_text(&im, f, kx[q], y, cause_label(scan_causes[c]), 0, -1, 0);
        cf_img_rect(&im, kx[q] + w + 10, y - 5, kx[q] + w + 55, y + 5, cause_colors[c]);
        kx[q] += wdt[c];
      }
    st = cf_img_encode_png(&im, png, pngn);
  }
  cf_font_close(f);
  cf_img_free(&im);
  free(col), free(v), free(xs), free(ys), free(ci), free(cj);
  return st;
}

static void *maps_thread(void *arg)
{
  map_job *m = arg;
  static const char *names[3] = {"left", "right", "total"};
  cf_status st = CF_OK;
  int cores = 1;
#ifdef _OPENMP
  cores = omp_get_num_procs();
#endif
  int cap = m->threads > 0 ? m->threads : cores;
  double top[3];
  long nfeas;
  percentiles98(m->r, cap < 3 ? cap : 3, top, &nfeas);
  /* the three at once, a thread each however many cores (on two, two rounds of maps would leave a
   * core idle in the second: 8 ms more for 10^6 points); one after the other on one thread when
   * the caller asks for one.  Each thread its own font: FreeType's objects are per thread. */
  int team = m->threads == 1 ? 1 : 3;
  (void)names;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(team)
#else
  (void)team;
#endif
  for (int e = 0; e < 3; e++) {
    cf_status se = draw_map(m->r, e, top[e], nfeas, m->title, &m->png[e], &m->pngn[e]);
    if (se != CF_OK) {
#ifdef _OPENMP
#pragma omp critical(cf_maps_status)
#endif
      if (st == CF_OK) st = se;
    }
  }
  m->st = st;
  return NULL;
}

static cf_status plot_2d_start(const cf_scan *r, const char *dir, const char *title, int threads, plot_bufs *b)
{
  map_job *m = calloc(1, sizeof *m);
  if (!m || !(m->dir = malloc(strlen(dir) + 1)) || !(m->title = malloc(strlen(title) + 1))) {
    if (m) free(m->dir);
    free(m);
    return CF_ENOMEM;
  }
  strcpy(m->dir, dir);
  strcpy(m->title, title);
  m->r = r, m->threads = threads;
  b->maps = m;
  if (pthread_create(&m->th, NULL, maps_thread, m) == 0) m->started = 1;
  else maps_thread(m); /* no thread: drawn now */
  return CF_OK;
}

/* wait for the maps and write them (here, next to scan.json: a killed scan leaves no maps of its
 * own beside an earlier scan's files); when one failed, none is kept (the three go together) */
static cf_status plot_2d_finish(plot_bufs *b)
{
  map_job *m = b->maps;
  if (!m) return CF_ENOMEM;
  if (m->started) pthread_join(m->th, NULL);
  cf_status st = m->st;
  static const char *names[3] = {"left", "right", "total"};
  int written = 0;
  for (int e = 0; e < 3 && st == CF_OK; e++, written++) {
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.png", m->dir, names[e]);
    /* unsynced, as gnuplot's pictures always were: a PNG's reader checks its CRCs */
    st = cf_write_atomic_unsynced(path, (const char *)m->png[e], m->pngn[e]);
  }
  for (int e = 0; e < written && st != CF_OK; e++) {
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.png", m->dir, names[e]);
    unlink(path);
  }
  for (int e = 0; e < 3; e++) free(m->png[e]);
  free(m->dir);
  free(m->title);
  free(m);
  b->maps = NULL;
  return st;
}
