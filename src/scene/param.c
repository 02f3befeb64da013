/* The problem as a value: defaults, deep copies (one per thread), and numeric keys resolved
 * once and set many times (the axes of scans). */
#define _POSIX_C_SOURCE 200809L
#include "scene/scene.h"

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
    cf_tcell_destroy(p->structure);
    free(p->structure);
    p->structure = NULL;
  }
  if (p->vertex) {
    cf_miura_destroy(p->vertex);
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
  c->kappa = c->tau = c->kappa0 = c->gamma = c->right.kappa0 = c->right.gamma = NULL;
  for (int i = 0; i < 2; i++) {
    dst->tile[i].h = dst->tile[i].hx = NULL;
    dst->tile[i].boundary.pieces = NULL;
    dst->structure = NULL;
    dst->vertex = NULL;
    dst->tile[i].boundary.n = 0;
  }
  int ok = clone_field(src->crease.kappa, &c->kappa) && clone_field(src->crease.tau, &c->tau) &&
           clone_field(src->crease.kappa0, &c->kappa0) && clone_field(src->crease.gamma, &c->gamma) &&
           clone_field(src->crease.right.kappa0, &c->right.kappa0) && clone_field(src->crease.right.gamma, &c->right.gamma);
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
      dst->vertex->ly = dst->vertex->lN = dst->vertex->lx = dst->vertex->lth = dst->vertex->lc = NULL;
      dst->vertex->lbeta = dst->vertex->lG = dst->vertex->lsig = dst->vertex->lkap = NULL;
      dst->vertex->X = dst->vertex->Y = dst->vertex->bend = dst->vertex->foldf = NULL;
      for (int k = 0; k < CF_MIURA_MAX; k++) dst->vertex->speedf[k] = dst->vertex->flatk[k] = NULL;
      ok = clone_field(src->vertex->X, &dst->vertex->X) && clone_field(src->vertex->Y, &dst->vertex->Y) &&
           clone_field(src->vertex->bend, &dst->vertex->bend) && clone_field(src->vertex->foldf, &dst->vertex->foldf);
      for (int k = 0; ok && k < CF_MIURA_MAX; k++)
        ok = clone_field(src->vertex->speedf[k], &dst->vertex->speedf[k]) &&
             clone_field(src->vertex->flatk[k], &dst->vertex->flatk[k]);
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
  P_GAMMA, P_S, P_START, P_HEADING, P_HEADING_DEG, P_YSTART, P_PIECE, P_CELL, P_VERTEX, P_NAMED
};
/* the numeric keys of a structure's cell (P_CELL) and of a Miura vertex (P_VERTEX): member, with
 * index the vector component (or the list entry) */
enum {
  C_S, C_THICKNESS, C_ETA, C_CUT_AT, C_CUT_NORMAL, C_CUT, C_APEX, C_RULING, C_OFFSETS, C_ORIGIN, C_AXIS1, C_AXIS2,
  C_START, C_T1, C_T2, C_U1, C_U2, C_V1, C_V2, C_PHI2, C_PHI1, C_RULINGS, C_SHEET_ANGLE, C_TURN, C_ALPHA
};
enum { V_S, V_AT, V_WIDTH, V_ORIGIN, V_AXIS1, V_AXIS2, V_AXIS, V_DIRECTION, V_THICKNESS, V_LSECTOR, V_LFOLD, V_LLENGTH, V_LBEND,
       V_LSPEED, V_LFLAT, V_LAXIS };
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

/* tok[k..] names a vector of n components: its component index (tok[k + 1]) */
static int component(char **tok, int nt, int k, int n)
{
  return nt == k + 2 ? index_of(tok[k + 1], n) : -1;
}

#define CELL_KEYS "structure.cell.s.0/1, structure.cell.thickness.0/1, and per group: translation " \
  "structure.cell.start.i, tile1/tile2.ruling.i, .reference.i, .length, tile1.angle, tile2.angle_start; " \
  "circle, helical and conformal structure.cell.plane.origin.i, plane.axes.j.i; circle structure.cell.ruling.i, " \
  "offsets.0/1; helical structure.cell.ruling.i, cut.i; conformal structure.eta, structure.cell.apex.i, " \
  "cut.normal.i, cut.at; rotation structure.cell.rulings.0/1, sheet_angle, structure.turn or structure.alpha (an open fan)"

/* structure.* keys: the cell's numbers as the file spells them (vectors component by component,
 * raw: cf_tcell_build normalises them) */
static cf_status cell_key(const cf_tcell *c, const char *path, char **tok, int nt, cf_param *out, cf_diag *d)
{
#define IS(i, w) (nt > (i) && strcmp(tok[i], (w)) == 0)
  int tr = c->kind == CF_CELL_TRANSLATION, ci = c->kind == CF_CELL_CIRCLE, he = c->kind == CF_CELL_HELICAL;
  int co = c->kind == CF_CELL_CONFORMAL, ro = c->kind == CF_CELL_ROTATION, m = -1, ix = 0;
  out->kind = P_CELL;
  if (IS(1, "eta") && nt == 2 && co) m = C_ETA;
  else if (IS(1, "turn") && nt == 2 && ro && c->turn > 0) m = C_TURN;
  else if (IS(1, "alpha") && nt == 2 && ro && c->use_alpha) m = C_ALPHA;
  else if (IS(1, "cell") && nt >= 3) {
    if (IS(2, "s") && (ix = component(tok, nt, 2, 2)) >= 0) m = C_S;
    else if (IS(2, "thickness") && (ix = component(tok, nt, 2, 2)) >= 0) m = C_THICKNESS;
    else if (tr && IS(2, "start") && (ix = component(tok, nt, 2, 3)) >= 0) m = C_START;
    else if (tr && (IS(2, "tile1") || IS(2, "tile2")) && nt >= 4) {
      int two = IS(2, "tile2");
      if (IS(3, "ruling") && (ix = component(tok, nt, 3, 3)) >= 0) m = two ? C_T2 : C_T1;
      else if (IS(3, "reference") && (ix = component(tok, nt, 3, 3)) >= 0) m = two ? C_U2 : C_U1;
      else if (IS(3, "length") && nt == 4) m = two ? C_V2 : C_V1;
      else if (two && IS(3, "angle_start") && nt == 4) m = C_PHI2;
      else if (!two && IS(3, "angle") && nt == 4) m = C_PHI1;
    } else if (ro && IS(2, "rulings") && (ix = component(tok, nt, 2, 2)) >= 0) m = C_RULINGS;
    else if (ro && IS(2, "sheet_angle") && nt == 3) m = C_SHEET_ANGLE;
    else if (!tr && !ro && IS(2, "plane") && IS(3, "origin") && (ix = component(tok, nt, 3, 3)) >= 0) m = C_ORIGIN;
    else if (!tr && !ro && IS(2, "plane") && IS(3, "axes") && nt == 6 && index_of(tok[4], 2) >= 0 && (ix = index_of(tok[5], 3)) >= 0)
      m = index_of(tok[4], 2) ? C_AXIS2 : C_AXIS1;
    else if ((ci || he) && IS(2, "ruling") && (ix = component(tok, nt, 2, 3)) >= 0) m = C_RULING;
    else if (ci && IS(2, "offsets") && (ix = component(tok, nt, 2, 2)) >= 0) m = C_OFFSETS;
    else if (he && IS(2, "cut") && (ix = component(tok, nt, 2, 3)) >= 0) m = C_CUT;
    else if (co && IS(2, "apex") && (ix = component(tok, nt, 2, 3)) >= 0) m = C_APEX;
    else if (co && IS(2, "cut") && IS(3, "normal") && (ix = component(tok, nt, 3, 3)) >= 0) m = C_CUT_NORMAL;
    else if (co && IS(2, "cut") && IS(3, "at") && nt == 4) m = C_CUT_AT;
  }
  if (m < 0)
    return bad(d, path, "\"%s\" is not a numeric key of this structure%s; expected t, material.* or one of " CELL_KEYS,
               path, "");
  out->member = m;
  out->index = ix;
  return CF_OK;
#undef IS
}

/* vertex.* keys */
static cf_status vertex_key(const cf_miura *mv, const char *path, char **tok, int nt, cf_param *out, cf_diag *d)
{
#define IS(i, w) (nt > (i) && strcmp(tok[i], (w)) == 0)
  int m = -1, ix = 0;
  out->kind = P_VERTEX;
  if (mv->loops) {
    /* a vertex with ruling loops */
    if (IS(1, "loops") && IS(2, "sectors") && (ix = component(tok, nt, 2, 3)) >= 0) m = V_LSECTOR;
    else if (IS(1, "loops") && IS(2, "fold") && nt == 3) m = V_LFOLD;
    else if (IS(1, "loops") && IS(2, "length") && nt == 3) m = V_LLENGTH;
    else if (IS(1, "loops") && IS(2, "bending") && nt == 3 && !mv->lsheet) m = V_LBEND;
    else if (IS(1, "loops") && IS(2, "speeds") && !mv->lsheet && (ix = component(tok, nt, 2, 4)) >= 0) m = V_LSPEED;
    else if (IS(1, "loops") && IS(2, "flat") && mv->lsheet && (ix = component(tok, nt, 2, 4)) >= 0) m = V_LFLAT;
    else if (IS(1, "loops") && IS(2, "cell") && IS(3, "axis") && nt == 4 && mv->lcell) m = V_LAXIS;
    else if (IS(1, "thickness") && (ix = component(tok, nt, 1, mv->n)) >= 0) m = V_THICKNESS;
    /* a closing cell solves its varied quantities: they are no keys to set */
    if (mv->lcell && mv->lclose)
      for (int c = 0; c < 2; c++) {
        int v = mv->lvary[c];
        if ((v == CF_LVARY_FOLD && m == V_LFOLD) || (v == CF_LVARY_BENDING && m == V_LBEND) ||
            (v == CF_LVARY_LENGTH && m == V_LLENGTH) || (v == CF_LVARY_AXIS && m == V_LAXIS) ||
            (v >= CF_LVARY_SECTOR0 && m == V_LSECTOR && ix == v - CF_LVARY_SECTOR0))
          return bad(d, path, "\"%s\" is solved by vertex.loops.cell.close (vary: %s); expected another key, or a cell "
                     "that varies other quantities", path, cf_lvary_name(v));
      }
    if (m < 0)
      return bad(d, path, "\"%s\" is not a numeric key of this vertex%s; expected t, material.*, vertex.loops.sectors.i "
                 "(i = 0..2), vertex.loops.fold, vertex.loops.length, %s%s, vertex.thickness.k or parameters.NAME", path, "",
                 mv->lsheet ? "vertex.loops.flat.k (k = 0..3)" : "vertex.loops.bending, vertex.loops.speeds.k (k = 0..3)",
                 mv->lcell ? ", vertex.loops.cell.axis" : "");
    out->member = m;
    out->index = ix;
    return CF_OK;
  }
  if (IS(1, "sheet") && IS(2, "s") && (ix = component(tok, nt, 2, 2)) >= 0) m = V_S;
  else if (IS(1, "sheet") && IS(2, "at") && nt == 3) m = V_AT;
  else if (IS(1, "sheet") && IS(2, "width") && nt == 3) m = V_WIDTH;
  else if (IS(1, "sheet") && IS(2, "plane") && IS(3, "origin") && (ix = component(tok, nt, 3, 3)) >= 0) m = V_ORIGIN;
  else if (IS(1, "sheet") && IS(2, "plane") && IS(3, "axes") && nt == 6 && index_of(tok[4], 2) >= 0 &&
           (ix = index_of(tok[5], 3)) >= 0)
    m = index_of(tok[4], 2) ? V_AXIS2 : V_AXIS1;
  else if (IS(1, "axis") && (ix = component(tok, nt, 1, 3)) >= 0) m = V_AXIS;
  else if (IS(1, "creases") && nt == 4 && (ix = index_of(tok[2], mv->n)) >= 0 && IS(3, "direction")) m = V_DIRECTION;
  else if (IS(1, "thickness") && (ix = component(tok, nt, 1, mv->n)) >= 0) m = V_THICKNESS;
  if (m < 0)
    return bad(d, path, "\"%s\" is not a numeric key of this vertex%s; expected t, material.*, vertex.sheet.s.0/1, "
               "vertex.sheet.at, vertex.sheet.width, vertex.sheet.plane.origin.i, vertex.sheet.plane.axes.j.i, "
               "vertex.axis.i, vertex.creases.k.direction or vertex.thickness.k", path, "");
  out->member = m;
  out->index = ix;
  return CF_OK;
#undef IS
}

/* A sheet's reference keys (after crease.reference. or tiles.right.reference.): kappa0 or gamma,
 * heading, heading_deg, start.i; side: the sheet (left: crease.reference) */
static cf_status reference_key(const cf_problem *p, const char *path, char **tok, int nt, cf_side side, cf_param *out,
                               cf_diag *d)
{
#define IS(i, w) (nt > (i) && strcmp(tok[i], (w)) == 0)
  cf_crease view;
  const cf_crease *c = cf_crease_side(&p->crease, side, &view);
  out->side = side;
  if (nt == 1 && (IS(0, "kappa0") || IS(0, "gamma"))) {
    out->kind = IS(0, "kappa0") ? P_KAPPA0 : P_GAMMA;
    if ((out->kind == P_KAPPA0) != (c->kappa0 != NULL))
      return bad(d, path, "\"%s\" is not in this problem%s (kappa0 and gamma exclude each other)", path, "");
    return CF_OK;
  }
  if (nt == 1 && (IS(0, "heading") || IS(0, "heading_deg"))) {
    out->kind = IS(0, "heading") ? P_HEADING : P_HEADING_DEG;
    return CF_OK;
  }
  if (nt == 2 && IS(0, "start") && (out->index = index_of(tok[1], 2)) >= 0) {
    out->kind = P_START;
    return CF_OK;
  }
  /* the message of any unknown key (cf_param_resolve's), as before there were two sheets */
  return bad(d, path, "unknown key \"%s\"%s; expected t or a numeric key of the problem file "
             "(e.g. crease.folded.kappa, tiles.left.boundary.circle.radius)", path, "");
#undef IS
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
  /* a structure or a vertex has no crease or tiles of this kind: such a key would set fields that
   * nothing reads (a scan over it gave the same energy at every point) */
  if ((IS(0, "crease") || IS(0, "tiles") || IS(0, "branch")) && (p->structure || p->vertex))
    return bad(d, path, "\"%s\" is not a key of this problem%s; expected t, material.*, parameters.* or %s keys", path,
               p->structure ? " (a structure: its crease is structure.cell.crease)" : " (a vertex: its creases are vertex.creases.*)",
               p->structure ? "structure.*" : "vertex.*");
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
    if (IS(1, "reference")) return reference_key(p, path, tok + 2, nt - 2, CF_LEFT, out, d);
    return bad(d, path, UNKNOWN, path, "");
  }
  if (IS(0, "tiles") && nt >= 3 && (IS(1, "left") || IS(1, "right"))) {
    out->side = IS(1, "left") ? CF_LEFT : CF_RIGHT;
    if (IS(2, "thickness") && nt == 3) {
      out->kind = P_TILE_THICKNESS;
      return CF_OK;
    }
    if (IS(2, "reference") && out->side == CF_RIGHT) {
      if (!cf_crease_two_sheets(&p->crease))
        return bad(d, path, "\"%s\" is not in this problem%s (its right tile has no sheet of its own)", path, "");
      return reference_key(p, path, tok + 3, nt - 3, CF_RIGHT, out, d);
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
  if (IS(0, "parameters") && nt == 2) {
    for (int k = 0; k < p->params.n; k++)
      if (strcmp(p->params.name[k], tok[1]) == 0) {
        out->kind = P_NAMED;
        out->index = k;
        return CF_OK;
      }
    return bad(d, path, "\"%s\": the file has no parameter \"%s\"; expected one of its parameters: section", path, tok[1]);
  }
  if (IS(0, "structure") && p->structure) return cell_key(p->structure, path, tok, nt, out, d);
  if (IS(0, "vertex") && p->vertex) return vertex_key(p->vertex, path, tok, nt, out, d);
  if (IS(0, "t") || IS(0, "quadrature") || IS(0, "frame"))
    return bad(d, path, "\"%s\" cannot be an axis%s; expected t, material.*, parameters.*, crease.* or tiles.* (a structure: "
               "structure.*; a vertex: vertex.*)", path, "");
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
  else if (prm->kind == P_CELL && (prm->member == C_THICKNESS || prm->member == C_V1 || prm->member == C_V2) && !(v > 0))
    why = "must be > 0";
  else if (prm->kind == P_CELL && (prm->member == C_ETA || prm->member == C_CUT_AT) && !(v > 0 && fabs(v - 1) > 1e-9))
    why = "must be > 0 and != 1";
  else if (prm->kind == P_CELL && (prm->member == C_SHEET_ANGLE || prm->member == C_TURN) && !(v > 0 && v < 2 * CF_PI))
    why = "must be in (0, 2 pi)";
  else if (prm->kind == P_VERTEX && (prm->member == V_WIDTH || prm->member == V_THICKNESS || prm->member == V_LLENGTH ||
                                      prm->member == V_LSPEED) && !(v > 0))
    why = "must be > 0";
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

static cf_status set_cell(cf_tcell *c, const cf_param *prm, double v)
{
  int i = prm->index;
  switch (prm->member) {
  case C_S:
    if (i == 0) c->s1 = v;
    else c->s2 = v;
    return c->s1 < c->s2 ? CF_OK : CF_EINVAL;
  case C_THICKNESS:
    /* a cell without its own thickness gets the sheet's in the other tile */
    if (!(c->htile[1 - i] > 0)) c->htile[1 - i] = c->thickness;
    c->htile[i] = v;
    return CF_OK;
  case C_ETA: c->eta = v; return CF_OK;
  case C_CUT_AT: c->a = v; return CF_OK;
  case C_CUT_NORMAL: case C_CUT: c->b0[i] = v; return CF_OK;
  case C_APEX: c->apex[i] = v; return CF_OK;
  case C_RULING: case C_T1: c->t1[i] = v; return CF_OK;
  case C_T2: c->t2[i] = v; return CF_OK;
  case C_U1: c->u1[i] = v; return CF_OK;
  case C_U2: c->u2[i] = v; return CF_OK;
  case C_OFFSETS:
    if (i == 0) c->a = v;
    else c->b = v;
    return CF_OK;
  case C_ORIGIN: c->origin[i] = v; return CF_OK;
  case C_AXIS1: c->p1[i] = v; return CF_OK;
  case C_AXIS2: c->p2[i] = v; return CF_OK;
  case C_START: c->y_start[i] = v; return CF_OK;
  case C_V1: c->v1 = v; return CF_OK;
  case C_V2: c->v2 = v; return CF_OK;
  case C_PHI2: c->phi2_start = v; return CF_OK;
  case C_PHI1: return set_field(&c->phi1, v);
  case C_RULINGS: c->rulings[i] = v; return CF_OK;
  case C_SHEET_ANGLE: c->sheet_angle = v; return CF_OK;
  case C_TURN: c->turn = v; return CF_OK;
  case C_ALPHA: c->alpha_in = v; return CF_OK;
  }
  return CF_EINVAL;
}

static cf_status set_vertex(cf_miura *m, const cf_param *prm, double v)
{
  int i = prm->index;
  switch (prm->member) {
  case V_S:
    if (i == 0) m->u1 = v;
    else m->u2 = v;
    return m->u1 < m->uv && m->uv < m->u2 ? CF_OK : CF_EINVAL;
  case V_AT: m->uv = v; return m->u1 < v && v < m->u2 ? CF_OK : CF_EINVAL;
  case V_WIDTH: m->b = v; return CF_OK;
  case V_ORIGIN: m->origin[i] = v; return CF_OK;
  case V_AXIS1: m->p1[i] = v; return CF_OK;
  case V_AXIS2: m->p2[i] = v; return CF_OK;
  case V_AXIS: {
    /* the planes' angle reference, as the file reader chose it: any direction across the axis */
    m->axis[i] = v;
    double al = sqrt(m->axis[0] * m->axis[0] + m->axis[1] * m->axis[1] + m->axis[2] * m->axis[2]);
    m->ref[0] = 1, m->ref[1] = 0, m->ref[2] = 0;
    if (fabs(m->axis[0]) > 0.9 * al) m->ref[0] = 0, m->ref[1] = 1;
    return al > 0 ? CF_OK : CF_EINVAL;
  }
  case V_DIRECTION: m->dir[i] = v; return CF_OK;
  case V_LSECTOR: m->sector[i] = v; return CF_OK;
  case V_LFOLD:
    /* a number replaces an expression in t */
    cf_field_free(m->foldf);
    m->foldf = NULL;
    m->lfold[1] = v;
    return CF_OK;
  case V_LLENGTH: m->length = v; return CF_OK;
  case V_LBEND: return set_field(&m->bend, v);
  case V_LSPEED: return set_field(&m->speedf[i], v);
  case V_LFLAT: return set_field(&m->flatk[i], v);
  case V_LAXIS: /* a number replaces smooth */
    m->lsmooth = 0;
    m->laxis = v;
    return CF_OK;
  case V_THICKNESS:
    for (int k = 0; k < m->n; k++)
      if (!(m->hsec[k] > 0)) m->hsec[k] = m->thickness;
    m->hsec[i] = v;
    return CF_OK;
  }
  return CF_EINVAL;
}

/* a named parameter: its value, in every field of the problem that uses it */
static cf_status set_named(cf_problem *p, int k, double v)
{
  const char *name = p->params.name[k];
  p->params.value[k] = v;
  cf_field *fs[10] = {p->crease.kappa, p->crease.tau, p->crease.kappa0, p->crease.gamma, p->crease.right.kappa0,
                      p->crease.right.gamma, p->tile[0].h, p->tile[0].hx, p->tile[1].h, p->tile[1].hx};
  for (int i = 0; i < 10; i++) cf_field_set_parameter(fs[i], name, v);
  for (int side = 0; side < 2; side++) {
    cf_boundary *b = &p->tile[side].boundary;
    for (size_t i = 0; i < b->n; i++) {
      cf_field_set_parameter(b->pieces[i].x, name, v);
      cf_field_set_parameter(b->pieces[i].y, name, v);
    }
  }
  if (p->structure) {
    cf_field_set_parameter(p->structure->phi1, name, v);
    cf_field_set_parameter(p->structure->X, name, v);
    cf_field_set_parameter(p->structure->Y, name, v);
  }
  if (p->vertex) {
    cf_field_set_parameter(p->vertex->X, name, v);
    cf_field_set_parameter(p->vertex->Y, name, v);
    cf_field_set_parameter(p->vertex->bend, name, v);
    cf_field_set_parameter(p->vertex->foldf, name, v);
    for (int q = 0; q < CF_MIURA_MAX; q++)
      cf_field_set_parameter(p->vertex->speedf[q], name, v), cf_field_set_parameter(p->vertex->flatk[q], name, v);
  }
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
  case P_KAPPA0: return set_field(prm->side == CF_RIGHT ? &c->right.kappa0 : &c->kappa0, v);
  case P_GAMMA: return set_field(prm->side == CF_RIGHT ? &c->right.gamma : &c->gamma, v);
  case P_S:
    if (prm->index == 0) c->s1 = v;
    else c->s2 = v;
    /* the limit of a file's crease.s (problem.c), so that a scan row is what energy says */
    return c->s1 < c->s2 && c->s2 - c->s1 <= CF_CREASE_MAX_LENGTH ? CF_OK : CF_EINVAL;
  case P_START:
    if (prm->side == CF_RIGHT && !c->right.own_start) /* from now on its own: the other coordinate as it stands */
      c->right.start[0] = c->start[0], c->right.start[1] = c->start[1], c->right.own_start = 1;
    (prm->side == CF_RIGHT ? c->right.start : c->start)[prm->index] = v;
    return CF_OK;
  case P_HEADING:
  case P_HEADING_DEG:
    if (prm->side == CF_RIGHT) c->right.own_heading = 1;
    *(prm->side == CF_RIGHT ? &c->right.heading : &c->heading) = prm->kind == P_HEADING ? v : v * CF_PI / 180.0;
    return CF_OK;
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
  case P_NAMED: return set_named(p, prm->index, v);
  case P_CELL: return p->structure ? set_cell(p->structure, prm, v) : CF_EINVAL;
  case P_VERTEX: return p->vertex ? set_vertex(p->vertex, prm, v) : CF_EINVAL;
  }
  return CF_EINVAL;
}

/* the key's value in p (the start of a path over it) */
cf_status cf_param_get(const cf_problem *p, const cf_param *prm, double *v)
{
  int i = prm->index;
  double d3[3];
  switch (prm->kind) {
  case P_T: *v = p->t; return CF_OK;
  case P_MODULUS: *v = p->modulus; return CF_OK;
  case P_YOUNG: *v = p->young; return CF_OK;
  case P_POISSON: *v = p->poisson; return CF_OK;
  case P_THICKNESS: *v = p->thickness; return CF_OK;
  case P_NAMED: *v = p->params.value[prm->index]; return CF_OK;
  case P_CELL: {
    const cf_tcell *c = p->structure;
    if (!c) return CF_EINVAL;
    switch (prm->member) {
    case C_S: *v = i ? c->s2 : c->s1; return CF_OK;
    case C_THICKNESS: *v = c->htile[i] > 0 ? c->htile[i] : c->thickness; return CF_OK;
    case C_ETA: *v = c->eta; return CF_OK;
    case C_CUT_AT: *v = c->a; return CF_OK;
    case C_CUT_NORMAL: case C_CUT: *v = c->b0[i]; return CF_OK;
    case C_APEX: *v = c->apex[i]; return CF_OK;
    case C_RULING: case C_T1: *v = c->t1[i]; return CF_OK;
    case C_T2: *v = c->t2[i]; return CF_OK;
    case C_U1: *v = c->u1[i]; return CF_OK;
    case C_U2: *v = c->u2[i]; return CF_OK;
    case C_OFFSETS: *v = i ? c->b : c->a; return CF_OK;
    case C_ORIGIN: *v = c->origin[i]; return CF_OK;
    case C_AXIS1: *v = c->p1[i]; return CF_OK;
    case C_AXIS2: *v = c->p2[i]; return CF_OK;
    case C_START: *v = c->y_start[i]; return CF_OK;
    case C_V1: *v = c->v1; return CF_OK;
    case C_V2: *v = c->v2; return CF_OK;
    case C_PHI2: *v = c->phi2_start; return CF_OK;
    case C_RULINGS: *v = c->rulings[i]; return CF_OK;
    case C_SHEET_ANGLE: *v = c->sheet_angle > 0 ? c->sheet_angle : c->turn > 0 ? c->turn : 2 * CF_PI / c->order; return CF_OK;
    case C_TURN: *v = c->turn; return CF_OK;
    case C_ALPHA: *v = c->alpha_in; return CF_OK;
    case C_PHI1:
      /* an angle that is a number in the file */
      if (!c->phi1 || cf_field_get_kind(c->phi1) != CF_FIELD_CONST) return CF_EINVAL;
      cf_field_eval(c->phi1, 0, 0, 0, d3);
      *v = d3[0];
      return CF_OK;
    }
    return CF_EINVAL;
  }
  case P_VERTEX: {
    const cf_miura *m = p->vertex;
    if (!m) return CF_EINVAL;
    switch (prm->member) {
    case V_S: *v = i ? m->u2 : m->u1; return CF_OK;
    case V_AT: *v = m->uv; return CF_OK;
    case V_WIDTH: *v = m->b; return CF_OK;
    case V_ORIGIN: *v = m->origin[i]; return CF_OK;
    case V_AXIS1: *v = m->p1[i]; return CF_OK;
    case V_AXIS2: *v = m->p2[i]; return CF_OK;
    case V_AXIS: *v = m->axis[i]; return CF_OK;
    case V_DIRECTION: *v = m->dir[i]; return CF_OK;
    case V_THICKNESS: *v = m->hsec[i] > 0 ? m->hsec[i] : m->thickness; return CF_OK;
    case V_LSECTOR: *v = m->sector[i]; return CF_OK;
    case V_LFOLD:
      if (m->foldf) return CF_EINVAL; /* an expression in t has no single value */
      *v = m->lfold[1];
      return CF_OK;
    case V_LLENGTH: *v = m->length; return CF_OK;
    case V_LAXIS: *v = m->laxis; return CF_OK; /* smooth: the angle found by the last build */
    case V_LBEND:
    case V_LSPEED:
    case V_LFLAT: {
      /* a number in the file (an expression has no single value) */
      const cf_field *f = prm->member == V_LBEND ? m->bend : prm->member == V_LSPEED ? m->speedf[i] : m->flatk[i];
      if (!f || cf_field_get_kind(f) != CF_FIELD_CONST) return CF_EINVAL;
      double dv[3] = {0, 0, 0};
      cf_field_eval(f, 0, 0, 0, dv);
      *v = dv[0];
      return CF_OK;
    }
    }
    return CF_EINVAL;
  }
  }
  return CF_EINVAL; /* a key of a single crease's fields or boundary: give the start explicitly */
}
