/* The problem as a value: defaults, deep copies (one per thread), and numeric keys resolved
 * once and set many times (the axes of scans). */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <stdarg.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cf_problem_init(cf_problem *p)
{
  memset(p, 0, sizeof *p);
  p->modulus = 1.0;
  p->thickness = 1.0;
  p->tile[0].thickness = p->tile[1].thickness = 1.0;
  p->crease.frame_T[0] = 1.0;
  p->crease.frame_p[1] = 1.0;
  cf_quad_opts_default(&p->quad);
  cf_frame_opts_default(&p->frame);
}

void cf_problem_clear(cf_problem *p)
{
  cf_crease_clear(&p->crease);
  for (int i = 0; i < 2; i++) {
    cf_boundary_clear(&p->tile[i].boundary);
    cf_field_free(p->tile[i].h);
    cf_field_free(p->tile[i].hx);
    p->tile[i].h = p->tile[i].hx = NULL;
  }
  if (p->structure) {
    cf_field_free(p->structure->phi1);
    cf_field_free(p->structure->X);
    cf_field_free(p->structure->Y);
    cf_tcell_clear(p->structure);
    free(p->structure);
    p->structure = NULL;
  }
  if (p->vertex) {
    cf_field_free(p->vertex->X);
    cf_field_free(p->vertex->Y);
    cf_miura_clear(p->vertex);
    free(p->vertex);
    p->vertex = NULL;
  }
}

static int clone_field(const cf_field *f, cf_field **out)
{
  *out = NULL;
  if (!f) return 1;
  *out = cf_field_clone(f);
  return *out != NULL;
}

cf_status cf_problem_clone(const cf_problem *src, cf_problem *dst)
{
  *dst = *src;
  cf_crease *c = &dst->crease;
  c->kappa = c->tau = c->kappa0 = c->gamma = NULL;
  for (int i = 0; i < 2; i++) {
    dst->tile[i].h = dst->tile[i].hx = NULL;
    dst->tile[i].boundary.pieces = NULL;
    dst->structure = NULL;
    dst->vertex = NULL;
    dst->tile[i].boundary.n = 0;
  }
  int ok = clone_field(src->crease.kappa, &c->kappa) && clone_field(src->crease.tau, &c->tau) &&
           clone_field(src->crease.kappa0, &c->kappa0) && clone_field(src->crease.gamma, &c->gamma);
  for (int i = 0; i < 2 && ok; i++) {
    const cf_boundary *sb = &src->tile[i].boundary;
    ok = clone_field(src->tile[i].h, &dst->tile[i].h) && clone_field(src->tile[i].hx, &dst->tile[i].hx);
    if (!ok || sb->n == 0) continue;
    cf_piece *pc = calloc(sb->n, sizeof *pc);
    if (!pc) {
      ok = 0;
      break;
    }
    dst->tile[i].boundary.pieces = pc;
    for (size_t k = 0; k < sb->n; k++) {
      pc[k] = sb->pieces[k];
      pc[k].x = pc[k].y = NULL;
    }
    dst->tile[i].boundary.n = sb->n;
    for (size_t k = 0; k < sb->n && ok; k++)
      ok = clone_field(sb->pieces[k].x, &pc[k].x) && clone_field(sb->pieces[k].y, &pc[k].y);
  }
  if (ok && src->structure) {
    /* the cell's input (its grid is rebuilt by cf_tcell_build) */
    dst->structure = malloc(sizeof *dst->structure);
    ok = dst->structure != NULL;
    if (ok) {
      *dst->structure = *src->structure;
      dst->structure->n = 0;
      dst->structure->s = dst->structure->y1 = dst->structure->x1 = dst->structure->T = NULL;
      dst->structure->phi2 = dst->structure->dphi = NULL;
      dst->structure->vlen = dst->structure->lam = NULL;
      dst->structure->tdir = dst->structure->edir = dst->structure->rcone = NULL;
      dst->structure->phi1 = dst->structure->X = dst->structure->Y = NULL;
      ok = clone_field(src->structure->phi1, &dst->structure->phi1) && clone_field(src->structure->X, &dst->structure->X) &&
           clone_field(src->structure->Y, &dst->structure->Y);
    }
  }
  if (ok && src->vertex) {
    /* the vertex's input (its grid is rebuilt by cf_miura_build) */
    dst->vertex = malloc(sizeof *dst->vertex);
    ok = dst->vertex != NULL;
    if (ok) {
      *dst->vertex = *src->vertex;
      dst->vertex->np = 0;
      dst->vertex->u = dst->vertex->sig = dst->vertex->c = dst->vertex->kap = dst->vertex->speed = dst->vertex->w = NULL;
      dst->vertex->X = dst->vertex->Y = NULL;
      ok = clone_field(src->vertex->X, &dst->vertex->X) && clone_field(src->vertex->Y, &dst->vertex->Y);
    }
  }
  if (!ok) {
    cf_problem_clear(dst);
    return CF_ENOMEM;
  }
  return CF_OK;
}

/* ---------------------------------------------------------------- numeric keys */
enum {
  P_T, P_MODULUS, P_YOUNG, P_POISSON, P_THICKNESS, P_TILE_THICKNESS, P_KAPPA, P_TAU, P_KAPPA0,
  P_GAMMA, P_S, P_START, P_HEADING, P_HEADING_DEG, P_YSTART, P_PIECE
};
enum { M_CENTER, M_RADIUS, M_POINT, M_DIRECTION, M_LENGTH, M_POINTS, M_U, M_SAMPLES };

static cf_status bad(cf_diag *d, const char *path, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static cf_status bad(cf_diag *d, const char *path, const char *fmt, ...)
{
  if (d) {
    memset(d, 0, sizeof *d);
    snprintf(d->file, sizeof d->file, "axis");
    size_t n = strlen(path) < sizeof d->key - 1 ? strlen(path) : sizeof d->key - 1;
    memcpy(d->key, path, n);
    d->key[n] = 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(d->msg, sizeof d->msg, fmt, ap);
    va_end(ap);
  }
  return CF_EINVAL;
}

static int index_of(const char *tok, int n)
{
  if (!tok || !*tok) return -1;
  char *end;
  long v = strtol(tok, &end, 10);
  if (*end || v < 0 || v >= n) return -1;
  return (int)v;
}

cf_status cf_param_resolve(const cf_problem *p, const char *path, cf_param *out, cf_diag *d)
{
  memset(out, 0, sizeof *out);
  if (strlen(path) >= sizeof out->path) return bad(d, path, "key path \"%s\" is too long%s", path, "");
  strcpy(out->path, path);
  char buf[160], *tok[8] = {0}, *save = NULL;
  strcpy(buf, path);
  int nt = 0;
  for (char *t = strtok_r(buf, ".", &save); t && nt < 8; t = strtok_r(NULL, ".", &save)) tok[nt++] = t;
#define NONNUM "\"%s\" is not a numeric key%s; expected a key whose value is a number"
#define UNKNOWN "unknown key \"%s\"%s; expected t or a numeric key of the problem file " \
                "(e.g. crease.folded.kappa, tiles.left.boundary.circle.radius)"
#define IS(i, w) (nt > (i) && strcmp(tok[i], (w)) == 0)
  if (nt == 1 && IS(0, "t")) {
    out->kind = P_T;
    return CF_OK;
  }
  if (IS(0, "branch") && nt == 1) return bad(d, path, NONNUM, path, " (it is A or B)");
  if (IS(0, "material") && nt == 2) {
    if (IS(1, "modulus")) out->kind = P_MODULUS;
    else if (IS(1, "young")) out->kind = P_YOUNG;
    else if (IS(1, "poisson")) out->kind = P_POISSON;
    else if (IS(1, "thickness")) out->kind = P_THICKNESS;
    else return bad(d, path, UNKNOWN, path, "");
    if ((out->kind == P_YOUNG || out->kind == P_POISSON) && !(p->young > 0))
      return bad(d, path, "\"%s\" can only be scanned when the file gives young and poisson%s", path, "");
    return CF_OK;
  }
  if (IS(0, "crease")) {
    if (IS(1, "s") && nt == 3 && (out->index = index_of(tok[2], 2)) >= 0) {
      out->kind = P_S;
      return CF_OK;
    }
    if (IS(1, "s") && nt == 2) return bad(d, path, NONNUM, path, " (it is a list: use crease.s.0 or crease.s.1)");
    if (IS(1, "folded") && nt == 3 && (IS(2, "kappa") || IS(2, "tau"))) {
      out->kind = IS(2, "kappa") ? P_KAPPA : P_TAU;
      return CF_OK;
    }
    if (IS(1, "folded") && nt == 4 && IS(2, "start") && (out->index = index_of(tok[3], 3)) >= 0) {
      out->kind = P_YSTART;
      return CF_OK;
    }
    if (IS(1, "folded") && (IS(2, "tangent") || IS(2, "normal")))
      return bad(d, path, "\"%s\" cannot be an axis%s: the initial frame is normalised as a whole "
                 "and the energy does not depend on it", path, "");
    if (IS(1, "reference") && nt == 3 && (IS(2, "kappa0") || IS(2, "gamma"))) {
      out->kind = IS(2, "kappa0") ? P_KAPPA0 : P_GAMMA;
      if ((out->kind == P_KAPPA0) != (p->crease.kappa0 != NULL))
        return bad(d, path, "\"%s\" is not in this problem%s (kappa0 and gamma exclude each other)", path, "");
      return CF_OK;
    }
    if (IS(1, "reference") && nt == 3 && (IS(2, "heading") || IS(2, "heading_deg"))) {
      out->kind = IS(2, "heading") ? P_HEADING : P_HEADING_DEG;
      return CF_OK;
    }
    if (IS(1, "reference") && nt == 4 && IS(2, "start") && (out->index = index_of(tok[3], 2)) >= 0) {
      out->kind = P_START;
      return CF_OK;
    }
    return bad(d, path, UNKNOWN, path, "");
  }
  if (IS(0, "tiles") && nt >= 3 && (IS(1, "left") || IS(1, "right"))) {
    out->side = IS(1, "left") ? CF_LEFT : CF_RIGHT;
    if (IS(2, "thickness") && nt == 3) {
      out->kind = P_TILE_THICKNESS;
      return CF_OK;
    }
    if (!IS(2, "boundary")) return bad(d, path, UNKNOWN, path, "");
    const cf_boundary *b = &p->tile[out->side].boundary;
    int k = 3, item = -1;
    if (nt > 3 && index_of(tok[3], 1 << 20) >= 0) {
      item = index_of(tok[3], 1 << 20);
      k = 4;
    }
    const cf_piece *pc = NULL;
    for (size_t i = 0; i < b->n; i++)
      if (b->pieces[i].item == item) {
        pc = &b->pieces[i];
        break;
      }
    if (!pc) return bad(d, path, "\"%s\": no such boundary piece in this problem%s", path, "");
    if (nt <= k + 1) return bad(d, path, NONNUM, path, " (it is a mapping)");
    const char *kind = tok[k], *mem = tok[k + 1];
    const char *names[] = {"circle", "line", "constant", "polyline", "curve"};
    const cf_piece_kind kinds[] = {CF_PIECE_CIRCLE, CF_PIECE_LINE, CF_PIECE_CONSTANT, CF_PIECE_SEGMENT,
                                   CF_PIECE_CURVE};
    int found = -1;
    for (int i = 0; i < 5; i++)
      if (strcmp(kind, names[i]) == 0) found = i;
    if (found < 0 || kinds[found] != pc->kind)
      return bad(d, path, "\"%s\": the boundary piece there is not of this kind%s", path, "");
    out->kind = P_PIECE;
    out->item = item;
    int rest = nt - (k + 2);
    const char *ix = rest >= 1 ? tok[k + 2] : NULL;
    if (pc->kind == CF_PIECE_CIRCLE && strcmp(mem, "radius") == 0 && rest == 0) out->member = M_RADIUS;
    else if (pc->kind == CF_PIECE_CIRCLE && strcmp(mem, "center") == 0 && rest == 1 && (out->index = index_of(ix, 2)) >= 0)
      out->member = M_CENTER;
    else if (pc->kind == CF_PIECE_LINE && strcmp(mem, "point") == 0 && rest == 1 && (out->index = index_of(ix, 2)) >= 0)
      out->member = M_POINT;
    else if (pc->kind == CF_PIECE_LINE && strcmp(mem, "direction") == 0 && rest == 1 && (out->index = index_of(ix, 2)) >= 0)
      out->member = M_DIRECTION;
    else if (pc->kind == CF_PIECE_CONSTANT && strcmp(mem, "length") == 0 && rest == 0) out->member = M_LENGTH;
    else if (pc->kind == CF_PIECE_SEGMENT && strcmp(mem, "points") == 0 && rest == 2) {
      int npts = 0;
      for (size_t i = 0; i < b->n; i++)
        if (b->pieces[i].item == item) npts++;
      int kp = index_of(ix, npts + 1), c = index_of(tok[k + 3], 2);
      if (kp < 0 || c < 0) return bad(d, path, "\"%s\": no such polyline point or coordinate%s", path, "");
      out->member = M_POINTS;
      out->index = 2 * kp + c;
    } else if (pc->kind == CF_PIECE_CURVE && strcmp(mem, "u") == 0 && rest == 1 && (out->index = index_of(ix, 2)) >= 0)
      out->member = M_U;
    else if (pc->kind == CF_PIECE_CURVE && strcmp(mem, "samples") == 0 && rest == 0) out->member = M_SAMPLES;
    else if (pc->kind == CF_PIECE_CURVE && (strcmp(mem, "x") == 0 || strcmp(mem, "y") == 0))
      return bad(d, path, NONNUM, path, " (it is an expression in u)");
    else
      return bad(d, path, UNKNOWN, path, "");
    return CF_OK;
  }
  if (IS(0, "t") || IS(0, "quadrature") || IS(0, "frame"))
    return bad(d, path, "\"%s\" cannot be an axis%s; expected t, material.*, crease.* or tiles.*", path, "");
  return bad(d, path, UNKNOWN, path, "");
#undef IS
}

cf_status cf_param_check(const cf_param *prm, double v, char *msg, size_t len)
{
  const char *why = NULL;
  if (!isfinite(v)) why = "is not finite";
  else if ((prm->kind == P_MODULUS || prm->kind == P_YOUNG || prm->kind == P_THICKNESS ||
            prm->kind == P_TILE_THICKNESS) && !(v > 0))
    why = "must be > 0";
  else if (prm->kind == P_POISSON && !(v > -1 && v <= 0.5)) why = "must be in (-1, 0.5]";
  else if (prm->kind == P_GAMMA && !(fabs(v) < 1.5707963267948966)) why = "must be in (-pi/2, pi/2)";
  else if (prm->kind == P_PIECE && (prm->member == M_RADIUS || prm->member == M_LENGTH) && !(v > 0))
    why = "must be > 0";
  else if (prm->kind == P_PIECE && prm->member == M_SAMPLES && !(v >= 2 && v <= 100000 && v == floor(v)))
    why = "must be an integer in 2..100000";
  if (!why) return CF_OK;
  if (msg) snprintf(msg, len, "%s = %.17g %s", prm->path, v, why);
  return CF_EINVAL;
}

static cf_status set_field(cf_field **f, double v)
{
  if (*f && cf_field_set_const(*f, v)) return CF_OK; /* no allocation in a scan's inner loop */
  cf_field *n = cf_field_const(v);
  if (!n) return CF_ENOMEM;
  cf_field_free(*f);
  *f = n;
  return CF_OK;
}

cf_status cf_param_set(cf_problem *p, const cf_param *prm, double v)
{
  if (cf_param_check(prm, v, NULL, 0) != CF_OK) return CF_EINVAL;
  cf_crease *c = &p->crease;
  switch (prm->kind) {
  case P_T: p->t = v; return CF_OK;
  case P_MODULUS: p->modulus = v; return CF_OK;
  case P_YOUNG: p->young = v; p->modulus = v / (1 - p->poisson * p->poisson); return CF_OK;
  case P_POISSON: p->poisson = v; p->modulus = p->young / (1 - v * v); return CF_OK;
  case P_THICKNESS:
    p->thickness = v;
    for (int i = 0; i < 2; i++)
      if (!p->tile[i].h_given) p->tile[i].thickness = v;
    return CF_OK;
  case P_TILE_THICKNESS:
    cf_field_free(p->tile[prm->side].h);
    cf_field_free(p->tile[prm->side].hx);
    p->tile[prm->side].h = p->tile[prm->side].hx = NULL;
    p->tile[prm->side].thickness = v;
    p->tile[prm->side].h_given = 1;
    return CF_OK;
  case P_KAPPA: return set_field(&c->kappa, v);
  case P_TAU: return set_field(&c->tau, v);
  case P_KAPPA0: return set_field(&c->kappa0, v);
  case P_GAMMA: return set_field(&c->gamma, v);
  case P_S:
    if (prm->index == 0) c->s1 = v;
    else c->s2 = v;
    return c->s1 < c->s2 ? CF_OK : CF_EINVAL;
  case P_START: c->start[prm->index] = v; return CF_OK;
  case P_HEADING: c->heading = v; return CF_OK;
  case P_HEADING_DEG: c->heading = v * CF_PI / 180.0; return CF_OK;
  case P_YSTART: c->y_start[prm->index] = v; return CF_OK;
  case P_PIECE: {
    cf_boundary *b = &p->tile[prm->side].boundary;
    for (size_t i = 0; i < b->n; i++) {
      cf_piece *pc = &b->pieces[i];
      if (pc->item != prm->item) continue;
      switch (prm->member) {
      case M_RADIUS: pc->r = v; return CF_OK;
      case M_CENTER: pc->c[prm->index] = v; return CF_OK;
      case M_POINT: pc->p[prm->index] = v; return CF_OK;
      case M_DIRECTION: pc->q[prm->index] = v; return CF_OK;
      case M_LENGTH: pc->length = v; return CF_OK;
      case M_U:
        if (prm->index == 0) pc->u1 = v;
        else pc->u2 = v;
        return pc->u1 < pc->u2 ? CF_OK : CF_EINVAL;
      case M_SAMPLES: pc->samples = (int)v; return CF_OK;
      case M_POINTS: {
        /* point k is the end of segment k-1 and the start of segment k */
        int k = prm->index / 2, coord = prm->index % 2;
        for (size_t j = i; j < b->n && b->pieces[j].item == prm->item; j++) {
          if (b->pieces[j].sub == k) b->pieces[j].p[coord] = v;
          if (b->pieces[j].sub == k - 1) b->pieces[j].q[coord] = v;
        }
        return CF_OK;
      }
      }
    }
    return CF_EINVAL;
  }
  }
  return CF_EINVAL;
}
