/* The files of a thickness design: design.json, design.csv, the overrides to re-run it, and the
 * pictures (thickness.vtp, thickness.png, energy.png).  All written atomically. */
#define _POSIX_C_SOURCE 200809L
#include "io/io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>


/* ---------------------------------------------------------------- outputs */
/* a number into b as JSON has it: %.17g (cf_fmt17), or null when it is not finite */
static void jn(char b[32], double v)
{
  if (isfinite(v)) cf_fmt17(v, b);
  else strcpy(b, "null");
}

static void jnum(FILE *f, double v)
{
  char b[32];
  jn(b, v);
  fputs(b, f);
}

/* ,\n  "key": number */
static void jfield(FILE *f, const char *key, double v)
{
  fprintf(f, ",\n  \"%s\": ", key);
  jnum(f, v);
}

static const char *role_name(int role)
{
  return role == 0 ? "target" : role == 1 ? "competitor" : role == 2 ? "slope" : "energy target";
}

static cf_status design_json(const cf_problem *p, const cf_design *r, const cf_design_opts *o, const char *problem_file,
                             const char *path)
{
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  fprintf(f, "{\n  \"schema_version\": 1,\n  \"curvefold\": \"%s\",\n  \"problem\": ", CF_VERSION);
  cf_json_str(f, problem_file);
  fprintf(f, ",\n  \"version\": \"%s\",\n  \"model\": ", CF_VERSION);
  cf_json_str(f, r->model_name);
  fprintf(f, ",\n  \"model_description\": ");
  cf_json_str(f, strcmp(r->model_name, "tile") == 0      ? "one thickness per tile (the log form exact)"
          : strcmp(r->model_name, "profile") == 0 ? "h(s): a Bernstein polynomial on the crease, constant along each ruling (the log form exact)"
                                                  : "h(x, y): a polynomial over the flat sheet (the ruling integral numerical)");
  fprintf(f, ",\n  \"coefficients_per_tile\": %d,\n  \"goal\": ", r->nb);
  cf_json_str(f, r->goal_name);
  if (o->goal == CF_GOAL_BRANCH) {
    fprintf(f, ",\n  \"target_branch\": \"%s\",\n  \"margin\": \"%s\"", cf_branch_name(r->states[0].branch),
            o->difference ? "E_other - E_target" : "E_other / E_target");
  }
  jfield(f, "goal_before", r->goal_before);
  jfield(f, "goal_after", r->goal_after);
  if (o->goal == CF_GOAL_STIFFNESS) {
    fprintf(f, ",\n  \"worst_residual\": ");
    jnum(f, r->worst_residual);
    fprintf(f, ",\n  \"targets\": [");
    for (int i = 0; i < o->ntargets; i++) {
      const cf_design_target *T = &o->targets[i];
      fprintf(f, "%s\n    {\"kind\": \"%s\", \"tile\": \"%s\", \"t\": ", i ? "," : "", T->slope ? "slope" : "energy",
              T->tile == 2 ? "total" : T->tile ? "right" : "left");
      jnum(f, T->t);
      fprintf(f, ", \"value\": ");
      jnum(f, T->value);
      fprintf(f, ", \"before\": ");
      jnum(f, r->target_before[i]);
      fprintf(f, ", \"after\": ");
      jnum(f, r->target_after[i]);
      fprintf(f, ", \"model\": ");
      jnum(f, r->target_model[i]);
      fprintf(f, "}");
    }
    fprintf(f, "\n  ]");
  }
  if (o->goal == CF_GOAL_PROFILE) {
    fprintf(f, ",\n  \"profile\": ");
    cf_json_str(f, o->profile);
  }
  fprintf(f, ",\n  \"tiles\": [");
  int first = 1;
  for (int k = 0; k < 2; k++) {
    if (!r->designed[k]) continue;
    fprintf(f, "%s\n    {\"side\": \"%s\", \"coefficients\": [", first ? "" : ",", cf_side_name((cf_side)k));
    first = 0;
    for (int b = 0; b < r->nb; b++) {
      if (b) fprintf(f, ", ");
      jnum(f, r->coef[k][b]);
    }
    fprintf(f, "], \"h_min\": ");
    jnum(f, r->h_lo[k]);
    fprintf(f, ", \"h_max\": ");
    jnum(f, r->h_hi[k]);
    if (strcmp(r->model_name, "sheet") == 0) {
      fprintf(f, ", \"box\": [");
      for (int b = 0; b < 4; b++) {
        if (b) fprintf(f, ", ");
        jnum(f, r->box[k][b]);
      }
      fprintf(f, "]");
    }
    fprintf(f, ", \"set\": ");
    cf_json_str(f, r->set[k]);
    fprintf(f, "}");
  }
  fprintf(f, "\n  ],\n  \"bounds\": [");
  jnum(f, isnan(o->h_min) ? 0.2 * p->thickness : o->h_min);
  fprintf(f, ", ");
  jnum(f, isnan(o->h_max) ? 5 * p->thickness : o->h_max);
  fprintf(f, "],\n  \"volume_before\": ");
  jnum(f, r->volume_before);
  jfield(f, "volume_after", r->volume_after);
  jfield(f, "volume_budget", r->volume_target);
  fprintf(f, ",\n  \"algorithm\": ");
  cf_json_str(f, r->algorithm);
  fprintf(f, ",\n  \"nlopt_result\": %d,\n  \"nlopt_message\": ", r->nlopt_result);
  cf_json_str(f, r->nlopt_message);
  fprintf(f, ",\n  \"evaluations\": %d,\n  \"recorded_nodes\": %ld,\n  \"states\": %d,\n  \"model_error\": ", r->nlopt_evals,
          r->nodes, r->nstates);
  jnum(f, r->model_error);
  jfield(f, "gradient_check", r->gradient_error);
  jfield(f, "seconds", r->seconds);
  jfield(f, "seconds_record", r->seconds_record);
  jfield(f, "seconds_optimize", r->seconds_optimize);
  fprintf(f, ",\n  \"verified\": %s,\n  \"message\": ", r->verified ? "true" : "false");
  cf_json_str(f, r->why);
  fprintf(f, "\n}\n");
  return cf_atomic_commit(f, tmp, path, !ferror(f));
}

static cf_status design_csv(const cf_design *r, const char *path)
{
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  fprintf(f, "t,branch,role,E_left_before,E_right_before,E_total_before,E_left_after,E_right_after,E_total_after,"
             "E_total_model\n");
  for (int j = 0; j < r->nstates; j++) {
    const cf_design_state *s = &r->states[j];
    char b[32];
    cf_fmt17(s->t, b);
    fprintf(f, "%s,%s,%s", b, cf_branch_name(s->branch), role_name(s->role));
    const double *v[3] = {s->before, s->after, s->model};
    for (int q = 0; q < 3; q++)
      for (int k = q == 2 ? 2 : 0; k < 3; k++) {
        cf_fmt17(v[q][k], b);
        fprintf(f, ",%s", b);
      }
    fprintf(f, "\n");
  }
  return cf_atomic_commit(f, tmp, path, !ferror(f));
}

static cf_status design_overrides(const cf_design *r, const char *path)
{
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  fprintf(f, "# the designed thickness: curvefold COMMAND FILE --set-file %s\n", "overrides.txt");
  for (int k = 0; k < 2; k++)
    if (r->designed[k]) fprintf(f, "tiles.%s.thickness=%s\n", cf_side_name((cf_side)k), r->set[k]);
  return cf_atomic_commit(f, tmp, path, !ferror(f));
}

/* the flat sheet coloured by the thickness, before and after; and the energies */
static cf_status design_pictures(const cf_problem *p, const cf_problem *des, const cf_design *r, const cf_design_opts *o,
                                 const char *dir)
{
  cf_gpq gq = {0}; /* the scripts' quoted paths and texts */
  size_t dl = strlen(dir) + 64;
  char *dat = malloc(dl), *png = malloc(dl), *fin = malloc(dl), *csv = malloc(dl), *vtp = malloc(dl);
  char *script = malloc(8192);
  cf_status st = CF_ENOMEM;
  if (!dat || !png || !fin || !csv || !script || !vtp) goto out;
  snprintf(dat, dl, "%s/.thickness.tmp", dir);
  snprintf(png, dl, "%s/.thickness.png.tmp", dir);
  snprintf(fin, dl, "%s/thickness.png", dir);
  snprintf(csv, dl, "%s/design.csv", dir);
  snprintf(vtp, dl, "%s/thickness.vtp", dir);
  FILE *f = fopen(dat, "w");
  st = CF_EIO;
  if (!f) goto out;
  double hlo = INFINITY, hhi = -INFINITY;
  for (int which = 0; which < 2; which++) {
    const cf_problem *q = which ? des : p;
    cf_problem c;
    if (cf_problem_clone(q, &c) != CF_OK) break;
    c.branch = r->states[0].branch;
    cf_plan *pl = NULL;
    cf_mesh m;
    memset(&m, 0, sizeof m);
    cf_status ms = cf_plan_alloc(&c, &pl);
    if (ms == CF_OK) ms = cf_mesh_build(pl, &c, r->states[0].t, 64, 16, &m, NULL, NULL);
    if (ms == CF_OK) {
      for (int side = 0; side < 2; side++) {
        for (size_t i = 0; i <= m.ns; i++) {
          for (size_t j = 0; j <= m.nv; j++) {
            size_t k = j == 0 ? i : (m.ns + 1) + (size_t)side * (m.ns + 1) * m.nv + i * m.nv + (j - 1);
            fprintf(f, "%.9g %.9g %.9g\n", m.x[2 * k], m.x[2 * k + 1], m.h[k]);
            hlo = fmin(hlo, m.h[k]);
            hhi = fmax(hhi, m.h[k]);
          }
          fprintf(f, "\n");
        }
        fprintf(f, "\n");
      }
      if (which == 1) st = cf_write_vtp(&m, 0, vtp);
    } else {
      fprintf(f, "0 0 NaN\n\n\n0 0 NaN\n\n\n");
    }
    cf_mesh_clear(&m);
    cf_plan_free(pl);
    cf_problem_clear(&c);
  }
  fclose(f);
  if (st != CF_OK) {
    unlink(dat);
    goto out;
  }
  if (!(hhi - hlo > 1e-6 * fabs(hhi))) { /* a uniform thickness: a colour bar of +-5 % around it */
    hlo = 0.95 * hlo;
    hhi = 1.05 * hhi + 1e-300;
  }
  snprintf(script, 8192,
           "set terminal pngcairo size 1400,640 font ',11'\nset output %s\n"
           "set multiplot layout 1,2 title 'thickness over the flat sheet (%s model)' noenhanced\n"
           "set palette defined (0 '#f7fbff', 0.5 '#6baed6', 1 '#08306b')\nset cbrange [%.9g:%.9g]\nset cblabel 'h'\n"
           "set view map\nset size ratio -1\nunset key\nset xlabel 'x'\nset ylabel 'y'\n"
           "set title 'before (the file)'\nsplot %s index 0 using 1:2:(0):3 with pm3d, '' index 1 using 1:2:(0):3 with pm3d\n"
           "set title 'after (designed)'\nsplot %s index 2 using 1:2:(0):3 with pm3d, '' index 3 using 1:2:(0):3 with pm3d\n"
           "unset multiplot\nset output\n",
           cf_gpq_str(&gq, png), r->model_name, hlo, hhi, cf_gpq_str(&gq, dat), cf_gpq_str(&gq, dat));
  cf_gpq_free(&gq);
  st = cf_plot_commit(png, fin, cf_gnuplot(script));
  unlink(dat);
  if (st != CF_OK) goto out;
  /* energies: design.csv columns t(1) branch(2) role(3) before(4-6) after(7-9) model(10) */
  snprintf(png, dl, "%s/.energy.png.tmp", dir);
  snprintf(fin, dl, "%s/energy.png", dir);
  char *h2 = malloc(2 * dl + 512);
  if (!h2) {
    st = CF_ENOMEM;
    goto out;
  }
  snprintf(h2, 2 * dl + 512, "set terminal pngcairo size 1000,600 font ',11'\nset output %s\nset datafile separator ','\n"
           "set key outside right\nset grid\nset xlabel 't'\nset ylabel 'energy (units of Em length^3)'\n",
           cf_gpq_str(&gq, png));
  /* one row per state of the path (state 0, the design state, is also the path's last): t, the
   * target's total before and after, the competitor's (branch goal) */
  snprintf(dat, dl, "%s/.energy.tmp", dir);
  FILE *g = fopen(dat, "w");
  if (!g) {
    st = CF_EIO;
    free(h2);
    goto out;
  }
  for (int j = 1; j < r->nstates; j++) {
    const cf_design_state *a = &r->states[j];
    if (a->role != 0 && a->role != 3) continue;
    /* its competitors follow it (one on one sheet, three on two): the cheapest, before and after */
    double ob = (double)NAN, oa = (double)NAN;
    for (int c = j + 1; c < r->nstates && r->states[c].role == 1; c++) {
      double vb = r->states[c].before[2], va = r->states[c].after[2];
      if (!isnan(vb) && (isnan(ob) || vb < ob)) ob = vb;
      if (!isnan(va) && (isnan(oa) || va < oa)) oa = va;
    }
    fprintf(g, "%.12g %.12g %.12g %.12g %.12g\n", a->t, a->before[2], a->after[2], ob, oa);
  }
  fclose(g);
  if (o->goal == CF_GOAL_BRANCH)
    snprintf(script, 8192,
             "%sset datafile separator whitespace\nset title 'branch selection: the target branch and its cheapest competitor along the path' noenhanced\n"
             "plot %s using 1:2 with lines dt 2 lw 2 lc rgb '#1f77b4' title 'target, before' noenhanced, "
             "'' using 1:4 with lines dt 2 lw 2 lc rgb '#d62728' title 'cheapest competitor, before' noenhanced, "
             "'' using 1:3 with linespoints pt 7 ps 0.6 lw 2 lc rgb '#1f77b4' title 'target, after' noenhanced, "
             "'' using 1:5 with linespoints pt 7 ps 0.6 lw 2 lc rgb '#d62728' title 'cheapest competitor, after' noenhanced\n"
             "set output\n",
             h2, cf_gpq_str(&gq, dat));
  else if (o->goal == CF_GOAL_PROFILE) {
    /* the profile is the user's expression: quoted as data */
    char *ttl = malloc(strlen(o->profile ? o->profile : "") + 64);
    if (ttl) sprintf(ttl, "landscape shaping: E(t) against the target E*(t) = %s", o->profile ? o->profile : "");
    snprintf(script, 8192,
             "%sset datafile separator whitespace\nset title %s noenhanced\n"
             "plot %s using 1:2 with lines dt 2 lw 2 title 'before' noenhanced, "
             "'' using 1:3 with linespoints pt 7 ps 0.6 lw 2 title 'after' noenhanced\n"
             "set output\n",
             h2, cf_gpq_str(&gq, ttl ? ttl : ""), cf_gpq_str(&gq, dat));
    free(ttl);
  } else
    snprintf(script, 8192,
             "%sset title 'prescribed stiffness: the states of the targets' noenhanced\n"
             "plot %s every ::1 using 1:6 with points pt 6 ps 1.2 title 'E_total before' noenhanced, "
             "'' every ::1 using 1:9 with points pt 7 ps 1 title 'E_total after' noenhanced\nset output\n",
             h2, cf_gpq_str(&gq, csv));
  free(h2);
  cf_gpq_free(&gq);
  st = cf_plot_commit(png, fin, cf_gnuplot(script));
  unlink(dat);
out:
  cf_gpq_free(&gq);
  free(dat);
  free(png);
  free(fin);
  free(csv);
  free(vtp);
  free(script);
  return st;
}

cf_status cf_write_design_files(const cf_problem *p, const cf_design *r, const cf_design_opts *o,
                                const char *problem_file, const char *dir, cf_diag *d)
{
  size_t dl = strlen(dir) + 32;
  char *path = malloc(dl);
  if (!path) return CF_ENOMEM;
  snprintf(path, dl, "%s/design.json", dir);
  cf_status st = design_json(p, r, o, problem_file, path);
  snprintf(path, dl, "%s/design.csv", dir);
  if (st == CF_OK) st = design_csv(r, path);
  snprintf(path, dl, "%s/overrides.txt", dir);
  if (st == CF_OK) st = design_overrides(r, path);
  free(path);
  if (st != CF_OK) {
    if (d) snprintf(d->msg, sizeof d->msg, "cannot write design.json, design.csv or overrides.txt in %s", dir);
    return st;
  }
  cf_problem des;
  if ((st = cf_design_apply(p, r, &des)) != CF_OK) return st;
  if (design_pictures(p, &des, r, o, dir) != CF_OK && d)
    snprintf(d->msg, sizeof d->msg, "no thickness.png, thickness.vtp or energy.png (gnuplot or the mesh failed)");
  cf_problem_clear(&des);
  return CF_OK;
}


cf_status cf_write_tdesign_files(const cf_tdesign *r, const cf_design_opts *o, const char *problem_file, const char *dir,
                                 int vertex)
{
  cf_gpq gq = {0}; /* the script's quoted paths */
  char *qproblem = cf_json_quote(problem_file); /* a file name is any bytes: escaped, as JSON wants */
  size_t cap = 4096 + (qproblem ? strlen(qproblem) : 0) + 256 * (size_t)r->nrows;
  char *b = malloc(cap), path[4200], hl[600];
  if (!b || !qproblem) {
    free(b), free(qproblem);
    return CF_ENOMEM;
  }
  cf_tdesign_list(r, hl, sizeof hl);
  const char *goal = o->goal == CF_GOAL_STIFFNESS ? "stiffness" : "profile";
  /* numbers as JSON has them: a value that is not finite (a state the engine could not fold) is null */
  char n[8][32];
  jn(n[0], r->goal_before), jn(n[1], r->goal_after), jn(n[2], r->worst), jn(n[3], r->volume_before), jn(n[4], r->volume_after);
  for (int k = 0; k < 2; k++) {
    double e = k ? r->gradient_error : r->model_error;
    if (isfinite(e)) snprintf(n[5 + k], sizeof n[5 + k], "%.3g", e);
    else strcpy(n[5 + k], "null");
  }
  size_t L = (size_t)snprintf(b, cap,
                              "{\"schema_version\":1,\"curvefold\":\"" CF_VERSION "\",\"problem\":%s,\"goal\":\"%s\",\"model\":\"tile\",\"thickness\":[%s],"
                              "\"goal_before\":%s,\"goal_after\":%s,\"worst_after\":%s,\"volume_before\":%s,"
                              "\"volume_after\":%s,\"model_vs_engine\":%s,\"gradient_vs_fd\":%s,\"verified\":%s,"
                              "\"algorithm\":\"%s\",\"evaluations\":%d,\"rows\":[",
                              qproblem, goal, hl, n[0], n[1], n[2], n[3], n[4], n[5], n[6], r->verified ? "true" : "false", r->algorithm,
                              r->evals);
  for (int i = 0; i < r->nrows && L < cap; i++) {
    const cf_tdesign_row *w = &r->rows[i];
    jn(n[0], w->t), jn(n[1], w->target), jn(n[2], w->before), jn(n[3], w->model), jn(n[4], w->after);
    L += (size_t)snprintf(b + L, cap - L, "%s{\"t\":%s,\"kind\":\"%s\",\"tile\":\"%s\",\"target\":%s,\"before\":%s,"
                          "\"model\":%s,\"after\":%s}", i ? "," : "", n[0], w->slope ? "slope" : "energy",
                          w->tile == 2 ? "total" : w->tile ? (vertex ? "right" : "tile2") : (vertex ? "left" : "tile1"), n[1],
                          n[2], n[3], n[4]);
  }
  if (L < cap) L += (size_t)snprintf(b + L, cap - L, "]}\n");
  snprintf(path, sizeof path, "%s/design.json", dir);
  cf_status st = L < cap ? cf_write_atomic(path, b, L) : CF_ENOMEM;
  if (st == CF_OK) {
    L = (size_t)snprintf(b, cap, "t,kind,tile,target,before,model,after\n");
    for (int i = 0; i < r->nrows && L < cap; i++) {
      const cf_tdesign_row *w = &r->rows[i];
      L += (size_t)snprintf(b + L, cap - L, "%.17g,%s,%s,%.17g,%.17g,%.17g,%.17g\n", w->t, w->slope ? "slope" : "energy",
                            w->tile == 2 ? "total" : w->tile ? (vertex ? "right" : "tile2") : (vertex ? "left" : "tile1"),
                            w->target, w->before, w->model, w->after);
    }
    snprintf(path, sizeof path, "%s/design.csv", dir);
    st = L < cap ? cf_write_atomic(path, b, L) : CF_ENOMEM;
  }
  if (st == CF_OK) {
    L = (size_t)snprintf(b, cap, "%s=[%s]\n", vertex ? "vertex.thickness" : "structure.cell.thickness", hl);
    snprintf(path, sizeof path, "%s/overrides.txt", dir);
    st = cf_write_atomic(path, b, L);
  }
  if (st == CF_OK && o->goal == CF_GOAL_PROFILE) {
    char csv[4200], png[4300], fin[4200], *script = malloc(8192 + 2 * sizeof csv);
    snprintf(csv, sizeof csv, "%s/design.csv", dir);
    snprintf(fin, sizeof fin, "%s/energy.png", dir);
    snprintf(png, sizeof png, "%s/energy.png.tmp.png", dir);
    if (script) {
      snprintf(script, 8192 + 2 * sizeof csv,
               "set terminal pngcairo size 900,560 font ',11'\nset output %s\nset datafile separator ','\n"
               "set title '%s thickness design: E(t) against the target profile'\nset xlabel 't'\n"
               "set ylabel 'energy'\nset grid\nset key left top\n"
               "plot %s every ::1 using 1:4 with points pt 6 ps 1.5 title 'target E*(t)', "
               "'' every ::1 using 1:5 with linespoints pt 7 title 'before', "
               "'' every ::1 using 1:7 with linespoints pt 5 title 'after (engine)'\nset output\n",
               cf_gpq_str(&gq, png), vertex ? "vertex" : "structure", cf_gpq_str(&gq, csv));
      cf_gpq_free(&gq);
      (void)cf_plot_commit(png, fin, cf_gnuplot(script)); /* a picture that fails is only missing */
      free(script);
    }
  }
  free(b);
  free(qproblem);
  return st;
}
