/* The files of folding paths (crease paths, and paths of structures and vertices over their keys):
 * path.csv, path.json, the pictures, and the folding motion as a VTK time series (motion.pvd). */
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

/* ---------------------------------------------------------------- paths */
static cf_status path_csv(const cf_path *r, const char *problem, const char *path)
{
  (void)problem;
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  fprintf(f, "u,%s", r->fixed ? "t," : r->quasistatic ? "progress,force," : "");
  for (int k = 0; k < r->modes_kappa; k++) fprintf(f, "kappa_c%d,", k);
  for (int k = 0; k < r->modes_tau; k++) fprintf(f, "tau_c%d,", k);
  fprintf(f, "image,status,E_left,E_right,E_total,margin_rulings,margin_kappa,margin_self,margin_tiles\n");
  char b[40];
  for (long i = 0; i < r->nsamples; i++) {
    const cf_path_sample *s = &r->samples[i];
    cf_fmt17(s->u, b);
    fprintf(f, "%s,", b);
    if (r->fixed || r->quasistatic) {
      cf_fmt17(s->t, b);
      fprintf(f, "%s,", b);
    }
    if (r->quasistatic) {
      cf_fmt17(s->force, b);
      fprintf(f, "%s,", b);
    }
    for (int k = 0; k < r->D; k++) {
      cf_fmt17(s->q[k], b);
      fprintf(f, "%s,", b);
    }
    fprintf(f, "%d,%s", s->image, cf_status_name((cf_status)s->status));
    for (int k = 0; k < 3; k++) {
      cf_fmt17(s->E[k], b);
      fprintf(f, ",%s", s->status == CF_OK ? b : "");
    }
    double m[4] = {s->margin_rulings, s->margin_kappa, s->margin_self, s->margin_tiles};
    for (int k = 0; k < 4; k++) {
      if (isfinite(m[k])) cf_fmt17(m[k], b);
      else b[0] = 0;
      fprintf(f, ",%s", b);
    }
    fprintf(f, "\n");
  }
  return cf_atomic_commit(f, tmp, path, 1);
}

static cf_status path_json(const cf_path *r, const char *problem, const char *path)
{
  const cf_path_opts *o = &r->opts;
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  fprintf(f, "{\n  \"schema_version\": 1,\n  \"curvefold\": \"%s\",\n  \"problem\": ", CF_VERSION);
  cf_json_str(f, problem ? problem : "");
  fprintf(f, ",\n  \"kind\": \"%s\",\n", r->fixed ? "fixed" : r->quasistatic ? "quasi-static" : "optimised");
  if (r->quasistatic) {
    fprintf(f, "  \"progress\": \"%s\",\n", o->progress == CF_PROGRESS_FOLD_ANGLE ? "fold-angle" : "end-distance");
    if (o->progress == CF_PROGRESS_FOLD_ANGLE) fprintf(f, "  \"progress_s\": %.17g,\n", o->progress_s);
    fprintf(f, "  \"progress_from\": %.17g,\n  \"progress_to\": %.17g,\n  \"steps\": %ld,\n", r->progress_start,
            r->progress_end, r->nsamples - 1);
    fprintf(f, "  \"algorithm\": ");
    cf_json_str(f, r->algorithm ? r->algorithm : "");
    fprintf(f, ",\n  \"evaluations\": {\"nlopt\": %d, \"energy\": %ld},\n  \"seconds\": %.6g,\n", r->nlopt_evals,
            r->energy_evals, r->seconds);
  } else if (!r->fixed) {
    fprintf(f, "  \"objective\": \"%s\",\n  \"objective_value\": %.17g,\n",
            o->objective == CF_PATH_BARRIER ? "barrier" : "integral", r->objective_value);
    fprintf(f, "  \"algorithm\": ");
    cf_json_str(f, r->algorithm ? r->algorithm : "");
    fprintf(f, ",\n  \"nlopt_result\": ");
    cf_json_str(f, r->nlopt_message ? r->nlopt_message : "");
    fprintf(f, ",\n  \"initial_path\": ");
    cf_json_str(f, r->initial ? r->initial : "");
    fprintf(f, ",\n  \"images\": %d,\n  \"modes_kappa\": %d,\n  \"modes_tau\": %d,\n  \"samples_per_segment\": %d,\n",
            r->images, r->modes_kappa, r->modes_tau, r->samples_used);
    fprintf(f, "  \"margin_rulings\": %.17g,\n  \"margin_kappa\": %.17g,\n", o->margin_rulings, o->margin_kappa);
    fprintf(f, "  \"projection_deviation\": {\"start\": %.3g, \"end\": %.3g},\n", r->start_deviation, r->end_deviation);
    fprintf(f, "  \"evaluations\": {\"nlopt\": %d, \"energy\": %ld, \"recheck\": %ld, \"segment_test\": %ld},\n",
            r->nlopt_evals, r->energy_evals, r->check_evals, r->check_refined);
    fprintf(f, "  \"seconds\": %.6g,\n", r->seconds);
  } else {
    fprintf(f, "  \"algorithm\": ");
    cf_json_str(f, r->algorithm ? r->algorithm : "");
    fprintf(f, ",\n");
  }
  fprintf(f, "  \"peak_energy\": %.17g,\n", r->peak);
  if (!r->fixed) fprintf(f, "  \"integral\": %.17g,\n", r->integral);
  if (r->reference > 0 || r->ref_n > 0)
    fprintf(f, "  \"reference\": {\"value\": %.17g, \"grid_error\": %.3g, \"grid\": %d},\n", r->reference,
            r->reference_err, r->ref_grid);
  fprintf(f, "  \"worst_margin_self\": %.17g,\n  \"worst_margin_tiles\": %.17g,\n",
          isfinite(r->worst_margin_self) ? r->worst_margin_self : 0.0, isfinite(r->worst_margin_tiles) ? r->worst_margin_tiles : 0.0);
  fprintf(f, "  \"worst_margin_rulings\": %.17g,\n  \"worst_margin_kappa\": %.17g,\n",
          isfinite(r->worst_margin_rulings) ? r->worst_margin_rulings : 0.0,
          isfinite(r->worst_margin_kappa) ? r->worst_margin_kappa : 0.0);
  fprintf(f, "  \"samples\": %ld,\n  \"verified\": %s", r->nsamples, r->verified ? "true" : "false");
  if (!r->verified)
    fprintf(f, ",\n  \"failure\": {\"u\": %.17g, \"status\": \"%s\"}", r->fail_u, cf_status_name((cf_status)r->fail_status));
  fprintf(f, "\n}\n");
  return cf_atomic_commit(f, tmp, path, 1);
}

static cf_status path_energy_png(const cf_path *r, const char *dir)
{
  cf_gpq gq = {0}; /* the script's quoted paths and names */
  size_t dl = strlen(dir) + 64;
  char *dat = malloc(dl), *png = malloc(dl), *fin = malloc(dl), *script = malloc(4096);
  cf_status st = CF_ENOMEM;
  if (dat && png && fin && script) {
    snprintf(dat, dl, "%s/.path-energy.tmp", dir);
    snprintf(png, dl, "%s/.energy.png.tmp", dir);
    snprintf(fin, dl, "%s/energy.png", dir);
    FILE *f = fopen(dat, "w");
    st = CF_EIO;
    if (f) {
      for (long i = 0; i < r->nsamples; i++) {
        const cf_path_sample *s = &r->samples[i];
        double x = r->quasistatic ? s->t : s->u;
        if (s->status == CF_OK) fprintf(f, "%.9g %.9g %.9g %.9g %d %.9g\n", x, s->E[0], s->E[1], s->E[2], s->image, s->force);
        else fprintf(f, "%.9g NaN NaN NaN %d NaN\n", x, s->image);
      }
      fclose(f);
      if (r->quasistatic)
        snprintf(script, 4096,
                 "set terminal pngcairo size 1000,600 font ',11'\nset output %s\n"
                 "set title 'quasi-static actuation' noenhanced\nset xlabel 'progress coordinate c'\n"
                 "set ylabel 'energy (units of Em length^3)'\nset y2label 'force dE/dc'\nset y2tics\nset ytics nomirror\n"
                 "set grid\nset key outside right\n"
                 "plot %s using 1:4 with linespoints lw 2 pt 7 ps 0.5 lc rgb 'black' title 'E_total' noenhanced, "
                 "'' using 1:6 axes x1y2 with lines lw 2 lc rgb 'red' title 'dE/dc' noenhanced\nset output\n",
                 cf_gpq_str(&gq, png), cf_gpq_str(&gq, dat));
      else
      snprintf(script, 4096,
               "set terminal pngcairo size 1000,600 font ',11'\nset output %s\n"
               "set title 'energy along the %s path' noenhanced\nset xlabel 'progress u'\n"
               "set ylabel 'energy (units of Em length^3)'\nset grid\nset key outside right\n"
               "plot %s using 1:2 with lines lw 2 title 'E_left' noenhanced, '' using 1:3 with lines lw 2 title 'E_right' noenhanced, "
               "'' using 1:4 with lines lw 3 lc rgb 'black' title 'E_total' noenhanced, "
               "'' using ($5 > 0.5 ? $1 : NaN):4 with points pt 7 ps 0.7 lc rgb 'red' title 'images'\nset output\n",
               cf_gpq_str(&gq, png), r->fixed ? "fixed" : "optimised", cf_gpq_str(&gq, dat));
      cf_gpq_free(&gq);
      st = cf_plot_commit(png, fin, cf_gnuplot(script));
      unlink(dat);
    }
  }
  free(dat);
  free(png);
  free(fin);
  free(script);
  return st;
}

static cf_status path_landscape_png(const cf_problem *p, const cf_path *r, const char *dir)
{
  const cf_path_opts *o = &r->opts;
  cf_gpq gq = {0}; /* the script's quoted paths and names */
  double box[4];
  if (r->ref_grid > 0) memcpy(box, r->ref_box, sizeof box);
  else {
    box[0] = box[2] = HUGE_VAL, box[1] = box[3] = -HUGE_VAL;
    for (int i = 0; i < r->npts; i++) {
      box[0] = fmin(box[0], r->pts[2 * i]), box[1] = fmax(box[1], r->pts[2 * i]);
      box[2] = fmin(box[2], r->pts[2 * i + 1]), box[3] = fmax(box[3], r->pts[2 * i + 1]);
    }
    double pk = fmax(box[1] - box[0], 0.5) * 0.3, pt = fmax(box[3] - box[2], 0.5) * 0.3;
    box[0] -= pk, box[1] += pk, box[2] -= pt, box[3] += pt;
  }
  enum { G = 151 };
  double *E = malloc(G * G * sizeof *E);
  int *ok = malloc(G * G * sizeof *ok);
  size_t dl = strlen(dir) + 64;
  char *dat = malloc(dl), *pth = malloc(dl), *png = malloc(dl), *fin = malloc(dl), *script = malloc(8192);
  cf_status st = CF_ENOMEM;
  if (E && ok && dat && pth && png && fin && script && cf_path_grid(p, o, box, G, E, ok) == CF_OK) {
    snprintf(dat, dl, "%s/.land-grid.tmp", dir);
    snprintf(pth, dl, "%s/.land-path.tmp", dir);
    snprintf(png, dl, "%s/.landscape.png.tmp", dir);
    snprintf(fin, dl, "%s/landscape.png", dir);
    FILE *f = fopen(dat, "w"), *g = fopen(pth, "w");
    st = CF_EIO;
    if (f && g) {
      double *v = malloc(G * G * sizeof *v), top = 0;
      long nv = 0;
      for (int j = 0; j < G; j++) {
        for (int i = 0; i < G; i++) {
          int k = i + G * j;
          fprintf(f, "%.9g %.9g ", box[0] + (box[1] - box[0]) * i / (G - 1.0), box[2] + (box[3] - box[2]) * j / (G - 1.0));
          if (ok[k] == 1) fprintf(f, "%.9g 0 0 0 0\n", E[k]);
          else if (ok[k] == 0) fprintf(f, "NaN 140 140 140 255\n");
          else if (ok[k] == 2) fprintf(f, "%.9g 190 190 190 160\n", E[k]);
          else if (ok[k] == 4) fprintf(f, "%.9g 200 90 40 200\n", E[k]);
          else fprintf(f, "%.9g 120 60 160 200\n", E[k]);
          if (ok[k] == 1 && v) v[nv++] = E[k];
        }
        fprintf(f, "\n");
      }
      if (v && nv) {
        qsort(v, (size_t)nv, sizeof *v, cf_cmp_double);
        top = v[(long)(0.98 * (double)(nv - 1))];
      }
      free(v);
      for (long i = 0; i < r->nsamples; i++) fprintf(g, "%.9g %.9g\n", r->samples[i].q[0], r->samples[i].q[1]);
      fprintf(g, "\n\n");
      for (int i = 1; i + 1 < r->npts; i++) fprintf(g, "%.9g %.9g\n", r->pts[2 * i], r->pts[2 * i + 1]);
      fprintf(g, "\n\n");
      for (int i = 0; i < r->ref_n; i++) fprintf(g, "%.9g %.9g\n", r->ref_path[2 * i], r->ref_path[2 * i + 1]);
      if (r->ref_n == 0) fprintf(g, "NaN NaN\n");
      fclose(f);
      fclose(g);
      f = g = NULL;
      char cbr[64] = "";
      if (top > 0) snprintf(cbr, sizeof cbr, "set cbrange [0:%.6g]\n", top);
      snprintf(script, 8192,
               "set terminal pngcairo size 1000,800 font ',11'\nset output %s\n"
               /* two lines: one did not fit the picture's width */
               "set title \"the path on the energy landscape\\ngrey: not a fold; light grey: outside the margins; "
               "purple: the crease meets itself; orange: the tiles meet\" noenhanced\n"
               "set xlabel 'kappa (1/length)' noenhanced\nset ylabel 'tau (1/length)' noenhanced\n"
               "set cblabel 'E_total (units of Em length^3)' noenhanced\n%s"
               "set palette defined (0 '#2c3e91', 0.35 '#3f9fb5', 0.65 '#f7f7b0', 1 '#b2182b')\n"
               "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\nset key outside bottom center horizontal\n"
               "plot %s using 1:2:3 with image notitle, '' using 1:2:4:5:6:7 with rgbalpha notitle, "
               /* green, not white: white vanished in the legend, on the white page */
               "%s index 2 with lines lw 2 dt 2 lc rgb '#00b000' title 'graph-search reference', "
               "'' index 0 with lines lw 3 lc rgb 'black' title 'path', "
               "'' index 1 with points pt 7 ps 1 lc rgb 'red' title 'images'\nset output\n",
               cf_gpq_str(&gq, png), cbr, box[0], box[1], box[2], box[3], cf_gpq_str(&gq, dat), cf_gpq_str(&gq, pth));
      cf_gpq_free(&gq);
      st = cf_plot_commit(png, fin, cf_gnuplot(script));
    }
    if (f) fclose(f);
    if (g) fclose(g);
    unlink(dat);
    unlink(pth);
  }
  free(E);
  free(ok);
  free(dat);
  free(pth);
  free(png);
  free(fin);
  free(script);
  return st;
}

/* motion.pvd and frames/frame-NNNN.vtp, .obj: `frames` states evenly spaced in progress u, each
 * folded mesh built by mesh(data, k, u, &m, d) (a failure stops the motion with its status) */
typedef cf_status (*frame_mesh_fn)(const void *data, int k, double u, cf_mesh *m, cf_diag *d);

static cf_status write_motion(const char *dir, int frames, frame_mesh_fn mesh, const void *data, cf_diag *d)
{
  size_t dl = strlen(dir) + 64;
  char *fdir = malloc(dl), *name = malloc(dl);
  cf_status st = CF_ENOMEM;
  if (!fdir || !name) goto done;
  snprintf(fdir, dl, "%s/frames", dir);
  if (mkdir(fdir, 0777) != 0 && errno != EEXIST) {
    if (d) snprintf(d->msg, sizeof d->msg, "cannot create the folder %s: %s", fdir, strerror(errno));
    st = CF_EIO;
    goto done;
  }
  cf_buf pvd = {0};
  cf_bp(&pvd, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
  st = CF_OK;
  for (int k = 0; k < frames && st == CF_OK; k++) {
    double u = frames > 1 ? (double)k / (frames - 1) : 1.0;
    cf_mesh m;
    st = mesh(data, k, u, &m, d);
    if (st != CF_OK) break;
    snprintf(name, dl, "%s/frame-%04d.vtp", fdir, k);
    st = cf_write_vtp(&m, 1, name);
    if (st == CF_OK) {
      snprintf(name, dl, "%s/frame-%04d.obj", fdir, k);
      st = cf_write_obj(&m, name);
    }
    if (st != CF_OK && d) snprintf(d->msg, sizeof d->msg, "cannot write %s (%s)", name, cf_strerror(st));
    cf_bp(&pvd, "    <DataSet timestep=\"%.9g\" group=\"\" part=\"0\" file=\"frames/frame-%04d.vtp\"/>\n", u, k);
    cf_mesh_clear(&m);
  }
  cf_bp(&pvd, "  </Collection>\n</VTKFile>\n");
  snprintf(name, dl, "%s/motion.pvd", dir);
  if (st == CF_OK) {
    st = cf_buf_finish(&pvd, name);
    if (st != CF_OK && d) snprintf(d->msg, sizeof d->msg, "cannot write %s (%s)", name, cf_strerror(st));
  } else {
    free(pvd.b);
  }
done:
  free(fdir);
  free(name);
  return st;
}

typedef struct {
  const cf_problem *p;
  const cf_path *r;
} path_frame_data;

/* a single crease's frame: the path's state at u, meshed 48 x 12 */
static cf_status path_frame(const void *data, int k, double u, cf_mesh *m, cf_diag *d)
{
  const path_frame_data *fd = data;
  /* the flat sheet has no rulings: its frame is drawn a hair after the start */
  double uu = fmin(fmax(u, 1e-4), 1.0), t;
  cf_problem q;
  cf_status st = cf_path_state_problem(fd->p, fd->r, uu, &q, &t);
  if (st != CF_OK) return st;
  cf_plan *plan = NULL;
  cf_side fs = CF_LEFT;
  double fsv = 0;
  st = cf_plan_alloc(&q, &plan);
  if (st == CF_OK) st = cf_mesh_build(plan, &q, t, 48, 12, m, &fs, &fsv);
  if (st != CF_OK && d)
    snprintf(d->msg, sizeof d->msg, "frame %d (u = %.3g): %s in the %s tile at s=%.17g", k, u, cf_strerror(st),
             cf_side_name(fs), fsv);
  cf_plan_free(plan);
  cf_problem_clear(&q);
  return st;
}

/* path.csv and path.json of a path (csv, json: the writers of its kind), the one that fails named
 * in d with why (a full disk: input/output error) */
typedef cf_status (*table_fn)(const cf_path *r, const char *problem_file, const char *file);
static cf_status write_tables(const char *dir, table_fn csv, table_fn json, const cf_path *r, const char *problem_file,
                              cf_diag *d)
{
  size_t dl = strlen(dir) + 32;
  char *path = malloc(dl);
  if (!path) return CF_ENOMEM;
  snprintf(path, dl, "%s/path.csv", dir);
  cf_status st = csv(r, problem_file, path);
  if (st == CF_OK) {
    snprintf(path, dl, "%s/path.json", dir);
    st = json(r, problem_file, path);
  }
  if (st != CF_OK && d) snprintf(d->msg, sizeof d->msg, "cannot write %s (%s)", path, cf_strerror(st));
  free(path);
  return st;
}

static cf_status crease_path_files(const cf_problem *p, const cf_path *r, const char *problem_file, const char *dir,
                                   int frames, cf_diag *d)
{
  cf_status st = write_tables(dir, path_csv, path_json, r, problem_file, d);
  if (st != CF_OK) return st;
  if (path_energy_png(r, dir) != CF_OK && d) snprintf(d->msg, sizeof d->msg, "no energy.png (gnuplot failed)");
  if (!r->fixed && !r->quasistatic && r->D == 2 && path_landscape_png(p, r, dir) != CF_OK && d)
    snprintf(d->msg, sizeof d->msg, "no landscape.png (gnuplot failed)");
  if (frames > 0) {
    path_frame_data fd = {p, r};
    st = write_motion(dir, frames, path_frame, &fd, d);
    if (st != CF_OK) return st;
  }
  return CF_OK;
}

/* ---------------------------------------------------------------- paths of structures and vertices */
static cf_status kpath_csv(const cf_path *r, const char *problem, const char *path)
{
  (void)problem;
  cf_buf o = {0};
  cf_bp(&o, "u");
  for (int k = 0; k < r->D; k++) cf_bp(&o, ",%s", r->prm[k].path);
  cf_bp(&o, ",status,E_left,E_right,E_total\n");
  char num[32];
  for (long i = 0; i < r->nsamples; i++) {
    const cf_path_sample *s = &r->samples[i];
    cf_fmt17(s->u, num);
    cf_bp(&o, "%s", num);
    for (int k = 0; k < r->D; k++) {
      cf_fmt17(s->q[k], num);
      cf_bp(&o, ",%s", num);
    }
    cf_bp(&o, ",%s", cf_status_name((cf_status)s->status));
    for (int k = 0; k < 3; k++) {
      if (s->status == CF_OK) {
        cf_fmt17(s->E[k], num);
        cf_bp(&o, ",%s", num);
      } else cf_bp(&o, ",");
    }
    cf_bp(&o, "\n");
  }
  return cf_buf_finish(&o, path);
}

static void json_num(cf_buf *o, double v)
{
  if (isfinite(v)) cf_bp(o, "%.17g", v);
  else cf_bp(o, "null");
}

static cf_status kpath_json(const cf_path *r, const char *problem_file, const char *path)
{
  const cf_kpath_opts *opt = &r->kopts;
  cf_buf o = {0};
  /* the names of a crease's path.json ("curvefold", "kind", "objective_value", "peak_energy"), and
   * "version", "value", "peak" as this file had them before (schema 1 keeps both) */
  char *qp = cf_json_quote(problem_file);
  cf_bp(&o, "{\n  \"schema_version\": 1,\n  \"curvefold\": \"%s\",\n  \"version\": \"%s\",\n  \"kind\": \"keys\",\n  \"problem\": %s",
        CF_VERSION, CF_VERSION, qp ? qp : "\"\"");
  if (!qp) o.bad = 1;
  free(qp);
  cf_bp(&o, ",\n  \"keys\": [");
  for (int k = 0; k < r->D; k++) cf_bp(&o, "%s\"%s\"", k ? ", " : "", r->prm[k].path);
  cf_bp(&o, "],\n  \"from\": [");
  for (int k = 0; k < r->D; k++) cf_bp(&o, "%s%.17g", k ? ", " : "", r->from[k]);
  cf_bp(&o, "],\n  \"to\": [");
  for (int k = 0; k < r->D; k++) cf_bp(&o, "%s%.17g", k ? ", " : "", r->to[k]);
  cf_bp(&o, "],\n  \"scale\": [");
  for (int k = 0; k < r->D; k++) cf_bp(&o, "%s%.17g", k ? ", " : "", opt->scale[k]);
  cf_bp(&o, "],\n  \"objective\": \"%s\",\n  \"method\": \"%s\",\n  \"value\": ",
     opt->objective == CF_PATH_BARRIER ? "barrier" : "integral", r->method ? r->method : "");
  json_num(&o, r->value);
  cf_bp(&o, ",\n  \"objective_value\": ");
  json_num(&o, r->value);
  cf_bp(&o, ",\n  \"peak_energy\": ");
  json_num(&o, r->peak);
  cf_bp(&o, ",\n  \"reference\": ");
  json_num(&o, r->reference);
  cf_bp(&o, ",\n  \"reference_err\": ");
  json_num(&o, r->reference_err);
  cf_bp(&o, ",\n  \"peak\": ");
  json_num(&o, r->peak);
  cf_bp(&o, ",\n  \"length\": ");
  json_num(&o, r->length);
  cf_bp(&o, ",\n  \"verified\": %s,\n  \"samples\": %ld,\n  \"states\": %ld", r->verified ? "true" : "false", r->nsamples,
     r->energy_evals);
  if (r->D == 2)
    cf_bp(&o, ",\n  \"grid\": {\"nodes\": [%d, %d], \"start\": [%.17g, %.17g], \"step\": [%.17g, %.17g], \"feasible\": %d}", r->nx,
       r->ny, r->a[0], r->a[1], r->h[0], r->h[1], r->feasible);
  if (!r->verified) {
    cf_bp(&o, ",\n  \"failure\": {\"u\": ");
    json_num(&o, r->fail_u);
    char *qw = cf_json_quote(r->fail_why);
    cf_bp(&o, ", \"status\": \"%s\", \"why\": %s}", cf_status_name((cf_status)r->fail_status), qw ? qw : "\"\"");
    if (!qw) o.bad = 1;
    free(qw);
  }
  cf_bp(&o, "\n}\n");
  return cf_buf_finish(&o, path);
}

static cf_status kpath_pictures(const cf_path *r, const char *dir)
{
  cf_gpq gq = {0}; /* the script's quoted paths and names */
  size_t dl = strlen(dir) + 64;
  char *dat = malloc(dl), *pth = malloc(dl), *png = malloc(dl), *fin = malloc(dl), *script = malloc(8192);
  cf_status st = CF_ENOMEM;
  if (!dat || !pth || !png || !fin || !script) goto out;
  snprintf(dat, dl, "%s/.kpath-energy.tmp", dir);
  FILE *f = fopen(dat, "w");
  st = CF_EIO;
  if (!f) goto out;
  for (long i = 0; i < r->nsamples; i++) {
    const cf_path_sample *s = &r->samples[i];
    fprintf(f, "%.9g %.9g", s->u, s->q[0]);
    if (s->status == CF_OK) fprintf(f, " %.9g %.9g %.9g\n", s->E[0], s->E[1], s->E[2]);
    else fprintf(f, " NaN NaN NaN\n");
  }
  fclose(f);
  snprintf(png, dl, "%s/.energy.png.tmp", dir);
  snprintf(fin, dl, "%s/energy.png", dir);
  snprintf(script, 8192,
           "set terminal pngcairo size 1000,600 font ',11'\nset output %s\n"
           "set title 'energy along the path (%s)' noenhanced\nset xlabel 'progress u (metric length)'\nset format y '%%.3g'\n"
           "set ylabel 'energy (units of Em length^3)'\nset grid\nset key outside right\n"
           "plot %s using 1:3 with lines lw 2 title 'E_left' noenhanced, '' using 1:4 with lines lw 2 title 'E_right' noenhanced, "
           "'' using 1:5 with lines lw 3 lc rgb 'black' title 'E_total' noenhanced\nset output\n",
           cf_gpq_str(&gq, png), r->method ? r->method : "", cf_gpq_str(&gq, dat));
  cf_gpq_free(&gq);
  st = cf_plot_commit(png, fin, cf_gnuplot(script));
  snprintf(png, dl, "%s/.landscape.png.tmp", dir);
  snprintf(fin, dl, "%s/landscape.png", dir);
  if (st == CF_OK && r->D == 1) {
    char ttl[200];
    snprintf(ttl, sizeof ttl, "energy over %s", r->prm[0].path);
    snprintf(script, 8192,
             "set terminal pngcairo size 1000,600 font ',11'\nset output %s\n"
             "set title %s noenhanced\nset xlabel %s noenhanced\n"
             "set ylabel 'E_total' noenhanced\nset format y '%%.3g'\nset grid\nset key outside right\n"
             "plot %s using 2:5 with linespoints lw 2 pt 7 ps 0.4 lc rgb 'black' title 'E_total' noenhanced\nset output\n",
             cf_gpq_str(&gq, png), cf_gpq_str(&gq, ttl), cf_gpq_str(&gq, r->prm[0].path), cf_gpq_str(&gq, dat));
    cf_gpq_free(&gq);
    st = cf_plot_commit(png, fin, cf_gnuplot(script));
  } else if (st == CF_OK && r->D >= 3) {
    /* three keys or more: each key (in the metric's units, from its start) against the progress */
    snprintf(pth, dl, "%s/.kpath-keys.tmp", dir);
    FILE *g = fopen(pth, "w");
    st = CF_EIO;
    if (g) {
      for (long i = 0; i < r->nsamples; i++) {
        fprintf(g, "%.9g", r->samples[i].u);
        for (int k = 0; k < r->D; k++) fprintf(g, " %.9g", r->samples[i].q[k]);
        fprintf(g, "\n");
      }
      fclose(g);
      int w = snprintf(script, 8192,
                       "set terminal pngcairo size 1000,600 font ',11'\nset output %s\n"
                       "set title 'the keys along the path' noenhanced\nset xlabel 'progress u (metric length)'\n"
                       "set ylabel 'key value' noenhanced\nset grid\nset key outside right\nplot ", cf_gpq_str(&gq, png));
      const char *qpth = cf_gpq_str(&gq, pth);
      for (int k = 0; k < r->D && w > 0 && w < 8000; k++)
        w += snprintf(script + w, 8192 - (size_t)w, "%s%s using 1:%d with lines lw 2 title %s noenhanced", k ? ", " : "",
                      qpth, k + 2, cf_gpq_str(&gq, r->prm[k].path));
      cf_gpq_free(&gq);
      if (w > 0 && w < 8100) {
        snprintf(script + w, 8192 - (size_t)w, "\nset output\n");
        st = cf_plot_commit(png, fin, cf_gnuplot(script));
      }
      remove(pth);
    }
  } else if (st == CF_OK && r->D == 2 && r->E) {
    char *grd = malloc(dl);
    snprintf(pth, dl, "%s/.kpath-path.tmp", dir);
    FILE *g = fopen(pth, "w");
    f = grd ? (snprintf(grd, dl, "%s/.kpath-grid.tmp", dir), fopen(grd, "w")) : NULL;
    st = CF_EIO;
    if (f && g) {
      for (int j = 0; j < r->ny; j++) {
        for (int i = 0; i < r->nx; i++) {
          long k = i + (long)r->nx * j;
          fprintf(f, "%.9g %.9g ", r->a[0] + r->h[0] * i, r->a[1] + r->h[1] * j);
          if (r->status[k] == CF_OK) fprintf(f, "%.9g 0 0 0 0\n", r->E[k]);
          else fprintf(f, "NaN 140 140 140 255\n");
        }
        fprintf(f, "\n");
      }
      for (long i = 0; i < r->nsamples; i++) fprintf(g, "%.9g %.9g\n", r->samples[i].q[0], r->samples[i].q[1]);
      fprintf(g, "\n\n");
      for (int i = 0; i < r->ngraph; i++)
        fprintf(g, "%.9g %.9g\n", r->a[0] + r->h[0] * (r->graph[i] % r->nx), r->a[1] + r->h[1] * (r->graph[i] / r->nx));
      if (r->ngraph == 0) fprintf(g, "NaN NaN\n");
      fprintf(g, "\n\n%.9g %.9g\n%.9g %.9g\n", r->from[0], r->from[1], r->to[0], r->to[1]);
      fclose(f);
      fclose(g);
      f = g = NULL;
      double x0 = r->a[0] - 0.5 * r->h[0], x1 = r->a[0] + r->h[0] * (r->nx - 0.5);
      double y0 = r->a[1] - 0.5 * r->h[1], y1 = r->a[1] + r->h[1] * (r->ny - 0.5);
      snprintf(script, 8192,
               "set terminal pngcairo size 1000,800 font ',11'\nset output %s\n"
               "set title 'the path on the energy map (grey: no valid state)' noenhanced\nset format cb '%%.3g'\n"
               "set xlabel %s noenhanced\nset ylabel %s noenhanced\nset cblabel 'E_total (units of Em length^3)' noenhanced\n"
               "set palette defined (0 '#2c3e91', 0.35 '#3f9fb5', 0.65 '#f7f7b0', 1 '#b2182b')\n"
               "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\nset key outside bottom center horizontal\n"
               "plot %s using 1:2:3 with image notitle, '' using 1:2:4:5:6:7 with rgbalpha notitle, "
               "%s index 1 with lines lw 2 dt 2 lc rgb '#00b000' title 'graph path', "
               "'' index 0 with lines lw 3 lc rgb 'black' title 'path', "
               "'' index 2 with points pt 7 ps 1.5 lc rgb 'red' title 'start, end'\nset output\n",
               cf_gpq_str(&gq, png), cf_gpq_str(&gq, r->prm[0].path), cf_gpq_str(&gq, r->prm[1].path), x0, x1, y0, y1,
               cf_gpq_str(&gq, grd), cf_gpq_str(&gq, pth));
      cf_gpq_free(&gq);
      st = cf_plot_commit(png, fin, cf_gnuplot(script));
    }
    if (f) fclose(f);
    if (g) fclose(g);
    if (grd) unlink(grd);
    unlink(pth);
    free(grd);
  }
  unlink(dat);
out:
  cf_gpq_free(&gq);
  free(dat);
  free(pth);
  free(png);
  free(fin);
  free(script);
  return st;
}

typedef struct {
  const cf_problem *p;
  const cf_path *r;
} kpath_frame_data;

/* a structure's or vertex's frame: the path's state at u, meshed coarser than shape's (32 steps
 * along the crease, 4 across each tile) */
static cf_status kpath_frame(const void *data, int k, double u, cf_mesh *m, cf_diag *d)
{
  const kpath_frame_data *fd = data;
  cf_problem q;
  cf_status st = cf_path_state_problem(fd->p, fd->r, u, &q, NULL);
  if (st != CF_OK) return st;
  cf_energy e;
  char why[300];
  st = cf_scene_energy(&q, &e, why, sizeof why);
  if (st == CF_OK && q.structure) st = cf_tstructure_mesh(q.structure, q.copies, 32, 4, m);
  else if (st == CF_OK) st = cf_miura_mesh(q.vertex, 32, 4, q.vertex->copies, m);
  else if (d) snprintf(d->msg, sizeof d->msg, "frame %d (u = %.3g) is not a valid state: %.200s", k, u, why);
  cf_problem_clear(&q);
  return st;
}

static cf_status key_path_files(const cf_problem *p, const cf_path *r, const char *problem_file, const char *dir,
                                int frames, cf_diag *d)
{
  cf_status st = write_tables(dir, kpath_csv, kpath_json, r, problem_file, d);
  if (st != CF_OK) return st;
  if (kpath_pictures(r, dir) != CF_OK && d) snprintf(d->msg, sizeof d->msg, "no energy.png or landscape.png (gnuplot failed)");
  kpath_frame_data fd = {p, r};
  if (frames > 0 && r->verified) return write_motion(dir, frames, kpath_frame, &fd, d);
  return CF_OK;
}

/* ---------------------------------------------------------------- either kind */
cf_status cf_write_path_files(const cf_problem *p, const cf_path *r, const char *problem_file, const char *dir, int frames,
                              cf_diag *d)
{
  return r->kind == CF_PATH_KEYS ? key_path_files(p, r, problem_file, dir, frames, d)
                                 : crease_path_files(p, r, problem_file, dir, frames, d);
}
