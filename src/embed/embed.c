/* The embedding API (include/curvefold/embed.h): what a host program or a binding needs without
 * struct layouts.  Messages are the CLI's, so that a binding reports what the command would. */
#include "embed/embed.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>

struct cf_embed {
  cf_problem p;
  cf_plan *plan; /* a single crease's, made when first needed */
  cf_mesh mesh;
  int has_mesh;
  char name[256];
};

int cf_embed_exit_code(cf_status st)
{
  if (st == CF_OK) return 0;
  if (cf_status_is_domain(st)) return 3;
  return st == CF_EINVAL || st == CF_EEXPR ? 2 : 1;
}

static void say(char *msg, size_t len, const char *fmt, const char *a, const char *b) __attribute__((format(printf, 3, 0)));
/* the two strings a and b in fmt ("%s: %s" and the like) */
static void say(char *msg, size_t len, const char *fmt, const char *a, const char *b)
{
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
  if (msg && len) snprintf(msg, len, fmt, a, b);
#pragma GCC diagnostic pop
}

cf_status cf_embed_open(const char *file, const char *text, size_t len, const char *const *sets, size_t nsets,
                        cf_embed **out, char *msg, size_t msglen)
{
  *out = NULL;
  if (msg && msglen) msg[0] = 0;
  cf_embed *h = calloc(1, sizeof *h);
  if (!h) return CF_ENOMEM;
  cf_copy_str(h->name, sizeof h->name, file ? file : "<text>");
  cf_diag d;
  cf_status st = text ? cf_problem_parse(text, len, h->name, sets, nsets, &h->p, &d)
                      : cf_problem_load(file, sets, nsets, &h->p, &d);
  if (st != CF_OK) {
    /* as the CLI reports an input error */
    if (msg && msglen) {
      if (d.line > 0) snprintf(msg, msglen, "%s:%d:%d: %s", d.file, d.line, d.col, d.msg);
      else snprintf(msg, msglen, "%s: %s", d.file[0] ? d.file : h->name, d.msg[0] ? d.msg : cf_strerror(st));
    }
    free(h);
    /* the CLI's exit code of a problem that does not load: 2, whatever the cause (a missing or
     * unreadable file, CF_EIO, was 1 here), but for memory */
    return st == CF_EIO ? CF_EINVAL : st;
  }
  *out = h;
  return CF_OK;
}

void cf_embed_close(cf_embed *h)
{
  if (!h) return;
  if (h->has_mesh) cf_mesh_clear(&h->mesh);
  cf_plan_free(h->plan);
  cf_problem_clear(&h->p);
  free(h);
}

int cf_embed_kind(const cf_embed *h) { return h->p.vertex ? 2 : h->p.structure ? 1 : 0; }

/* a single crease's plan (made once); structures and vertices have none */
static cf_status need_plan(cf_embed *h, char *msg, size_t msglen)
{
  if (h->p.structure || h->p.vertex) {
    say(msg, msglen, "%s: %s", h->name, "this binding computes a single crease's energy and shape (structures and "
                                         "vertices: use scan, or the curvefold command)");
    return CF_EINVAL;
  }
  if (h->plan) return CF_OK;
  cf_status st = cf_plan_alloc(&h->p, &h->plan);
  if (st != CF_OK && msg && msglen)
    snprintf(msg, msglen, "%s: %s: %s", h->name, cf_status_is_domain(st) ? "not an isometric fold" : "cannot plan the problem",
             cf_strerror(st));
  return st;
}

/* the message of a failed energy, as the CLI's report_energy_failure */
static void energy_failure(const cf_embed *h, const cf_energy *e, char *msg, size_t msglen)
{
  if (!msg || !msglen) return;
  cf_status st = e->status;
  if (cf_status_is_domain(st))
    snprintf(msg, msglen, "%s: not an isometric fold: %s, in the %s tile at s=%.17g", h->name, cf_strerror(st),
             cf_side_name(e->fail_side), e->fail_s);
  else
    snprintf(msg, msglen, "%s: %s, in the %s tile at s=%.17g", h->name, cf_strerror(st), cf_side_name(e->fail_side),
             e->fail_s);
}

/* a single crease's energy at t (has_t = 0: the file's t, into *t), with the CLI's message when the
 * plan or the state fails */
static cf_status folded_energy(cf_embed *h, int has_t, double *t, cf_energy *e, char *msg, size_t msglen)
{
  cf_status st = need_plan(h, msg, msglen);
  if (st != CF_OK) return st;
  if (!has_t) *t = h->p.t;
  if (!isfinite(*t)) {
    say(msg, msglen, "%s: %s", h->name, "t is not finite; expected a finite folding time");
    return CF_EINVAL;
  }
  cf_plan_energy(h->plan, *t, e);
  if (e->status != CF_OK) energy_failure(h, e, msg, msglen);
  return e->status;
}

/* A structure's or a vertex's energy --json: its common part (the CLI's numbers, bit for bit: the
 * same build, validation and sums; tests/test_python.sh compares them), without the kinds' own
 * objects (rotation, cone, cylinder, column, cell), which stay the CLI's */
static cf_status scene_energy_json(cf_embed *h, int has_t, double t, char *json, size_t cap, char *msg, size_t msglen)
{
  if (has_t && !isfinite(t)) { /* (as the CLI's --t and a crease's energy) */
    say(msg, msglen, "%s: %s", h->name, "t is not finite; expected a finite time");
    return CF_EINVAL;
  }
  cf_problem q;
  cf_status st = cf_problem_clone(&h->p, &q);
  if (st != CF_OK) return st;
  char why[500] = "";
  cf_tcheck r;
  double thm = 0;
  int n = -1;
  if (q.structure) {
    cf_tcell *c = q.structure;
    c->t = has_t ? t : q.t;
    st = cf_tcell_build(c, why, sizeof why);
    if (st == CF_OK) st = cf_tstructure_validate(c, q.copies, &r, why, sizeof why);
    if (st == CF_OK) {
      double et[2], E = cf_tstructure_energy(c, q.copies, et);
      static const char *groups[] = {"translation", "circle", "helical", "conformal", "rotation"};
      int kind = c->kind == CF_CELL_CIRCLE ? 1 : c->kind == CF_CELL_HELICAL ? 2 : c->kind == CF_CELL_CONFORMAL ? 3
                 : c->kind == CF_CELL_ROTATION ? 4 : 0;
      n = snprintf(json, cap,
                   "{\"schema_version\":1,\"structure\":\"%s\",\"copies\":[%d,%d],\"cell\":{\"tile1\":%.17g,\"tile2\":%.17g},"
                   "\"tiles\":[{\"tile\":1,\"energy\":%.17g,\"cell_energy\":%.17g},{\"tile\":2,\"energy\":%.17g,\"cell_energy\":%.17g}],"
                   "\"total\":%.17g,\"abserr\":%.3g,\"checks\":{\"crease_mismatch\":%.3g,\"flat_mismatch\":%.3g,"
                   "\"isometry\":%.3g,\"developability\":%.3g,\"stack_mismatch\":%.3g,\"closure\":%.3g},\"method\":\"%s\"}",
                   groups[kind], q.copies[0], q.copies[1], c->energy[0], c->energy[1], et[0], c->energy[0], et[1],
                   c->energy[1], E, cf_tstructure_energy_err(c, q.copies), r.position, r.flat_position, r.isometry,
                   r.developability, r.stack_position, r.closure, cf_scene_method(&q));
    }
  } else {
    cf_miura *m = q.vertex;
    m->t = has_t ? t : q.t;
    st = cf_miura_build(m, why, sizeof why);
    if (st == CF_OK) st = cf_miura_validate(m, &r, &thm, why, sizeof why);
    if (st == CF_OK) {
      double cells = cf_miura_cells(m);
      size_t w = (size_t)snprintf(json, cap, "{\"schema_version\":1,\"vertex\":{\"loops\":%s,\"creases\":[",
                                  m->loops ? "true" : "false");
      int nm = 0, nvl = 0;
      for (int j = 0; j < m->n && w < cap; j++) {
        char as = m->fold[j] > 3.14159265358979323846 - 1e-9 && !m->loops ? 'U' : m->valley[j] ? 'V' : 'M';
        nvl += as == 'V', nm += as == 'M';
        w += (size_t)snprintf(json + w, cap - w, "%s{\"direction\":%.17g,\"fold_angle\":%.17g,\"assignment\":\"%c\"}",
                              j ? "," : "", m->dir[j], m->fold[j], as);
      }
      if (w < cap) w += (size_t)snprintf(json + w, cap - w, "],\"mountains\":%d,\"valleys\":%d},\"tiles\":[", nm, nvl);
      for (int k = 0; k < m->n && w < cap; k++)
        w += (size_t)snprintf(json + w, cap - w, "%s{\"tile\":%d,\"energy\":%.17g}", k ? "," : "", k + 1,
                              m->energy[k] * cells);
      if (w < cap)
        w += (size_t)snprintf(json + w, cap - w,
                              "],\"total\":%.17g,\"abserr\":%.3g,\"checks\":{\"isometry\":%.3g,\"theorem_5_1\":%.3g},"
                              "\"method\":\"%s\"}",
                              cf_miura_energy(m), m->loops ? m->energy_err * cells : m->energy_err, r.isometry, thm,
                              cf_scene_method(&q));
      n = (int)w;
    }
  }
  if (st != CF_OK) say(msg, msglen, "%s: %s", h->name, why[0] ? why : cf_strerror(st));
  else if (n < 0 || (size_t)n >= cap) st = CF_ENOMEM;
  cf_problem_clear(&q);
  return st;
}

cf_status cf_embed_energy_json(cf_embed *h, int has_t, double t, char *json, size_t cap, char *msg, size_t msglen)
{
  if (h->p.structure || h->p.vertex) return scene_energy_json(h, has_t, t, json, cap, msg, msglen);
  cf_energy e;
  cf_status st = folded_energy(h, has_t, &t, &e, msg, msglen);
  return st != CF_OK ? st : cf_energy_json(&h->p, &e, t, json, cap);
}

cf_status cf_embed_scan(cf_embed *h, size_t naxes, const char *const *keys, const double *a, const double *b,
                        const long *n, int threads, double *E, double *abserr, double *margin, double *fail_s,
                        int *status, char *msg, size_t msglen)
{
  if (naxes < 1 || naxes > CF_SCAN_MAX_AXES) {
    say(msg, msglen, "%s: %s", h->name, "a scan needs 1 to 6 axes");
    return CF_EINVAL;
  }
  if (threads > CF_SCAN_MAX_THREADS) {
    say(msg, msglen, "%s: %s", h->name, "threads must be at most 1024 (0: all cores)");
    return CF_EINVAL;
  }
  double total = 1;
  for (size_t k = 0; k < naxes; k++) total *= n[k] >= 1 ? (double)n[k] : 1.0;
  if (total > (double)CF_SCAN_MAX_POINTS) { /* before any point is checked */
    say(msg, msglen, "%s: %s", h->name, "more points than a scan holds (5e7)");
    return CF_EINVAL;
  }
  cf_axis ax[CF_SCAN_MAX_AXES];
  for (size_t k = 0; k < naxes; k++) {
    cf_diag d;
    if (!(isfinite(a[k]) && isfinite(b[k]) && n[k] >= 1 && n[k] <= 100000000 && (n[k] == 1 || a[k] <= b[k]))) {
      say(msg, msglen, "axis %s: %s", keys[k], "expected finite A <= B and N in 1..10^8");
      return CF_EINVAL;
    }
    ax[k].a = a[k], ax[k].b = b[k], ax[k].n = n[k];
    if (cf_param_resolve(&h->p, keys[k], &ax[k].param, &d) != CF_OK) {
      say(msg, msglen, "axis %s: %s", keys[k], d.msg);
      return CF_EINVAL;
    }
    for (long i = 0; i < n[k]; i++) {
      char why[300];
      if (cf_param_check(&ax[k].param, cf_axis_value(&ax[k], i), why, sizeof why) != CF_OK) {
        say(msg, msglen, "axis %s: %s", keys[k], why);
        return CF_EINVAL;
      }
    }
  }
  cf_status st = cf_scan_grid(&h->p, naxes, ax, threads, E, abserr, margin, fail_s, status);
  if (st != CF_OK) say(msg, msglen, "%s: the scan failed: %s", h->name, cf_strerror(st));
  return st;
}

cf_status cf_embed_shape(cf_embed *h, int has_t, double t, long ns, long nv, long *np, long *nt, char *msg,
                         size_t msglen)
{
  *np = *nt = 0;
  if (!(ns >= 1 && ns <= 10000 && nv >= 1 && nv <= 10000 && ns * nv <= CF_MESH_MAX_CELLS)) {
    say(msg, msglen, "%s: %s", h->name, "ns and nv must be in 1..10000 with ns x nv <= 10^6");
    return CF_EINVAL;
  }
  if (h->has_mesh) cf_mesh_clear(&h->mesh), h->has_mesh = 0;
  /* as `shape` does: the state must fold (its energy first), else no mesh */
  cf_energy e;
  cf_status st = folded_energy(h, has_t, &t, &e, msg, msglen);
  if (st != CF_OK) return st;
  cf_side fs = CF_LEFT;
  double fail_s = NAN;
  cf_mesh built;
  st = cf_mesh_build(h->plan, &h->p, t, (size_t)ns, (size_t)nv, &built, &fs, &fail_s);
  if (st == CF_OK) { /* the mesh of the VTK files: each tile its own copies of the crease vertices */
    st = cf_mesh_split_tiles(&built, &h->mesh, NULL);
    cf_mesh_clear(&built);
  }
  if (st != CF_OK) {
    if (msg && msglen)
      snprintf(msg, msglen, "%s: %s%s, in the %s tile at s=%.17g", h->name, cf_status_is_domain(st) ? "not an isometric fold: " : "",
               cf_strerror(st), cf_side_name(fs), fail_s);
    return st;
  }
  h->has_mesh = 1;
  *np = (long)h->mesh.np;
  *nt = (long)h->mesh.nt;
  return CF_OK;
}

void cf_embed_shape_copy(const cf_embed *h, double *flat, double *folded, double *normal, int *faces, int *tile)
{
  if (!h->has_mesh) return;
  const cf_mesh *m = &h->mesh;
  if (flat) memcpy(flat, m->x, 2 * m->np * sizeof *flat);
  if (folded) memcpy(folded, m->y, 3 * m->np * sizeof *folded);
  if (normal) memcpy(normal, m->n, 3 * m->np * sizeof *normal);
  if (faces) memcpy(faces, m->tri, 3 * m->nt * sizeof *faces);
  if (tile) memcpy(tile, m->tri_tile, m->nt * sizeof *tile);
}

cf_status cf_embed_path(cf_embed *h, int has_t, double t, double start_t, int objective, int images, int modes_kappa,
                        int modes_tau, int reference, int frames, const char *dir, char *msg, size_t msglen)
{
  if (h->p.structure || h->p.vertex) {
    say(msg, msglen, "%s: %s", h->name, "this binding computes a single crease's path (structures and vertices: "
                                         "curvefold path --key)");
    return CF_EINVAL;
  }
  if (!(images >= 1 && images <= CF_PATH_MAX_IMAGES && modes_kappa >= 1 && modes_kappa <= 16 && modes_tau >= 1 &&
        modes_tau <= 16 && (reference == 0 || (reference >= 21 && reference <= 4001)) && frames >= 0 &&
        frames <= CF_PATH_MAX_FRAMES && dir && dir[0])) {
    say(msg, msglen, "%s: %s", h->name, "images 1..1000, modes 1..16 each, reference 0 or 21..4001, frames 0..2000 "
                                         "and an output folder are expected");
    return CF_EINVAL;
  }
  /* start_t NaN: not given (the flat start); any other value must be finite (a negative time is
   * a time: -1 once meant "not given", and the flat start was taken in its place) */
  if ((has_t && !isfinite(t)) || (!isnan(start_t) && !isfinite(start_t))) {
    say(msg, msglen, "%s: %s", h->name, "t and start_t must be finite");
    return CF_EINVAL;
  }
  cf_problem q;
  cf_status st = cf_problem_clone(&h->p, &q);
  if (st != CF_OK) return st;
  if (has_t) q.t = t;
  cf_path_opts o;
  cf_path_opts_default(&o);
  o.objective = objective ? CF_PATH_INTEGRAL : CF_PATH_BARRIER;
  o.images = images, o.modes_kappa = modes_kappa, o.modes_tau = modes_tau, o.reference_n = reference;
  if (!isnan(start_t)) o.start_t_given = 1, o.t_start = start_t;
  cf_path r;
  cf_diag d;
  memset(&d, 0, sizeof d);
  char warn[600];
  st = cf_path_optimize_ref(&q, &o, &r, &d, warn, sizeof warn);
  if (st == CF_OK) {
    st = cf_write_path_files(&q, &r, h->name, dir, frames, &d);
    if (st != CF_OK && msg && msglen) snprintf(msg, msglen, "%s", d.msg[0] ? d.msg : cf_strerror(st));
  } else if (msg && msglen) {
    snprintf(msg, msglen, "%s: %s", h->name, d.msg[0] ? d.msg : cf_strerror(st));
  }
  if (st == CF_OK && !r.verified) { /* as the CLI: exit 1, its files written */
    if (msg && msglen)
      snprintf(msg, msglen, "%s: the path does not pass the dense re-check: %s at u=%.6g (reported as failed)", h->name,
               cf_strerror((cf_status)r.fail_status), r.fail_u);
    st = CF_ESOLVER;
  }
  cf_path_clear(&r);
  cf_problem_clear(&q);
  return st;
}

/* the design's end as the CLI's (design_exit): not verified is a failure with its files written,
 * a goal not reached is "no fold" (exit 3) with its files written */
static cf_status design_end(const cf_embed *h, int verified, cf_status st, const char *why, char *msg, size_t msglen)
{
  if (!verified) {
    if (msg && msglen) snprintf(msg, msglen, "%s: the design does not pass the re-check: %s (reported as failed)", h->name, why);
    return CF_ESOLVER;
  }
  if (st == CF_EDESIGN && msg && msglen) snprintf(msg, msglen, "%s: %s", h->name, why);
  return st;
}

cf_status cf_embed_design(cf_embed *h, size_t nopt, const char *const *names, const char *const *values, int has_t,
                          double t, const char *dir, char *msg, size_t msglen)
{
  if (msg && msglen) msg[0] = 0;
  if (!dir || !dir[0]) {
    say(msg, msglen, "%s: %s", h->name, "design needs an output folder");
    return CF_EINVAL;
  }
  if (has_t && !isfinite(t)) {
    say(msg, msglen, "%s: %s", h->name, "t is not finite; expected a finite time");
    return CF_EINVAL;
  }
  cf_design_opts o;
  cf_design_opts_default(&o);
  for (size_t k = 0; k < nopt; k++) { /* the values live as long as this call: the options' strings with them */
    char why[400];
    if (cf_design_opts_set(&o, names[k], values[k], why, sizeof why) != CF_OK) {
      say(msg, msglen, "%s: %s", h->name, why);
      return CF_EINVAL;
    }
  }
  if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
    say(msg, msglen, "%s: cannot create the folder %s", h->name, dir);
    return CF_EIO;
  }
  cf_problem q;
  cf_status st = cf_problem_clone(&h->p, &q);
  if (st != CF_OK) return st;
  if (has_t) q.t = t;
  cf_diag d;
  memset(&d, 0, sizeof d);
  if (q.structure || q.vertex) { /* a structure's or a vertex's tiles, as `design` does */
    cf_tdesign r;
    st = cf_tdesign_run(&q, &o, &r, &d);
    if ((st != CF_OK && st != CF_EDESIGN) || (st == CF_EDESIGN && r.nrows > 0 && d.msg[0])) {
      say(msg, msglen, "%s: %s", h->name, d.msg[0] ? d.msg : cf_strerror(st));
    } else if (cf_write_tdesign_files(&r, &o, h->name, dir, q.vertex != NULL) != CF_OK) {
      say(msg, msglen, "%s: cannot write the design files in %s", h->name, dir);
      st = CF_EIO;
    } else
      st = design_end(h, r.verified, st, r.why, msg, msglen);
    cf_tdesign_clear(&r);
  } else {
    cf_design r;
    st = cf_design_run(&q, &o, &r, &d);
    if (st != CF_OK && st != CF_EDESIGN) {
      say(msg, msglen, "%s: %s", h->name, d.msg[0] ? d.msg : cf_strerror(st));
    } else {
      cf_status ws = cf_write_design_files(&q, &r, &o, h->name, dir, &d);
      if (ws != CF_OK) {
        say(msg, msglen, "%s: %s", h->name, d.msg[0] ? d.msg : cf_strerror(ws));
        st = ws;
      } else
        st = design_end(h, r.verified, st, r.why, msg, msglen);
    }
    cf_design_clear(&r);
  }
  cf_problem_clear(&q);
  return st;
}
