/* Problem files: YAML (libyaml) -> a tree with exact line/column marks -> overrides from
 * the command line -> a validated cf_problem.  The only file that touches the YAML library.
 *
 * libyaml rather than libcyaml's schemas: values here are unions (a number, an expression
 * or a table; one boundary piece or a list), overrides must be applied to the tree before
 * validation, and every message needs the exact line and column of the offending value,
 * which libcyaml only gives approximately.  libyaml is the parser libcyaml itself uses. */
#define _POSIX_C_SOURCE 200809L
#include "scene/scene.h"

#include <errno.h>
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#define MAX_NODES 100000 /* a bound on alias expansion ("billion laughs") */
#define MAX_DEPTH 64

typedef enum { N_SCALAR, N_MAP, N_SEQ } nkind;
typedef struct node node;
struct node {
  nkind kind;
  char *text; /* scalar */
  int line, col;
  int cli;    /* from --set: no file position */
  size_t n;
  char **keys;  /* map keys */
  node **vals;  /* map values / sequence items */
  int *used;    /* map: key consumed by the schema */
};

typedef struct {
  cf_diag *d;
  const char *file;
  size_t count;
  const cf_parameters *prm; /* the file's named parameters, once read */
} ctx;

static void node_free(node *n)
{
  if (!n) return;
  free(n->text);
  for (size_t i = 0; i < n->n; i++) {
    if (n->keys) free(n->keys[i]);
    node_free(n->vals[i]);
  }
  free(n->keys);
  free(n->vals);
  free(n->used);
  free(n);
}

static char *dup(const char *s, size_t len)
{
  char *r = malloc(len + 1);
  if (r) {
    memcpy(r, s, len);
    r[len] = 0;
  }
  return r;
}

static cf_status fail(ctx *c, const node *n, const char *key, cf_status st, const char *fmt, ...)
{
  cf_diag *d = c->d;
  if (!d) return st;
  snprintf(d->file, sizeof d->file, "%s", n && n->cli ? "--set" : c->file);
  d->line = n && !n->cli ? n->line : 0;
  d->col = n && !n->cli ? n->col : 0;
  snprintf(d->key, sizeof d->key, "%s", key ? key : "");
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(d->msg, sizeof d->msg, fmt, ap);
  va_end(ap);
  return st;
}

/* ---------------------------------------------------------------- YAML -> tree */
static node *convert(ctx *c, yaml_document_t *doc, yaml_node_t *y, int depth, cf_status *st)
{
  if (++c->count > MAX_NODES || depth > MAX_DEPTH) {
    node where = {.line = (int)y->start_mark.line + 1, .col = (int)y->start_mark.column + 1};
    if (depth > MAX_DEPTH)
      *st = fail(c, &where, NULL, CF_EINVAL, "too deeply nested; expected a problem file of at most %d levels", MAX_DEPTH);
    else
      *st = fail(c, &where, NULL, CF_EINVAL, "too many values (more than %d, counting what aliases repeat); expected "
                 "a smaller file (a long table can be given as an expression)", MAX_NODES);
    return NULL;
  }
  node *n = calloc(1, sizeof *n);
  if (!n) {
    *st = CF_ENOMEM;
    return NULL;
  }
  n->line = (int)y->start_mark.line + 1;
  n->col = (int)y->start_mark.column + 1;
  if (y->type == YAML_SCALAR_NODE) {
    n->kind = N_SCALAR;
    n->text = dup((const char *)y->data.scalar.value, y->data.scalar.length);
    if (!n->text) goto nomem;
    if (strlen(n->text) != y->data.scalar.length) {
      /* the message needs the node's position: report, then free */
      *st = fail(c, n, NULL, CF_EINVAL, "NUL byte in a value; expected text");
      node_free(n);
      return NULL;
    }
    return n;
  }
  if (y->type == YAML_SEQUENCE_NODE) {
    n->kind = N_SEQ;
    size_t k = (size_t)(y->data.sequence.items.top - y->data.sequence.items.start);
    n->vals = calloc(k ? k : 1, sizeof *n->vals);
    if (!n->vals) goto nomem;
    for (size_t i = 0; i < k; i++) {
      yaml_node_t *it = yaml_document_get_node(doc, y->data.sequence.items.start[i]);
      if (!it || !(n->vals[i] = convert(c, doc, it, depth + 1, st))) {
        node_free(n);
        return NULL;
      }
      n->n++;
    }
    return n;
  }
  if (y->type == YAML_MAPPING_NODE) {
    n->kind = N_MAP;
    size_t k = (size_t)(y->data.mapping.pairs.top - y->data.mapping.pairs.start);
    n->vals = calloc(k ? k : 1, sizeof *n->vals);
    n->keys = calloc(k ? k : 1, sizeof *n->keys);
    n->used = calloc(k ? k : 1, sizeof *n->used);
    if (!n->vals || !n->keys || !n->used) goto nomem;
    for (size_t i = 0; i < k; i++) {
      yaml_node_pair_t *pr = &y->data.mapping.pairs.start[i];
      yaml_node_t *ky = yaml_document_get_node(doc, pr->key);
      yaml_node_t *vy = yaml_document_get_node(doc, pr->value);
      if (!ky || !vy || ky->type != YAML_SCALAR_NODE) {
        *st = fail(c, n, NULL, CF_EINVAL, "a mapping key must be a plain name");
        node_free(n);
        return NULL;
      }
      char *key = dup((const char *)ky->data.scalar.value, ky->data.scalar.length);
      if (!key) goto nomem;
      for (size_t j = 0; j < n->n; j++)
        if (strcmp(n->keys[j], key) == 0) {
          node tmp = {.line = (int)ky->start_mark.line + 1, .col = (int)ky->start_mark.column + 1};
          *st = fail(c, &tmp, key, CF_EINVAL, "duplicate key \"%s\"; expected each key once", key);
          free(key);
          node_free(n);
          return NULL;
        }
      n->keys[i] = key;
      if (!(n->vals[i] = convert(c, doc, vy, depth + 1, st))) {
        free(key);
        n->keys[i] = NULL;
        node_free(n);
        return NULL;
      }
      n->n++;
    }
    return n;
  }
  *st = fail(c, n, NULL, CF_EINVAL, "unsupported YAML node");
  node_free(n);
  return NULL;
nomem:
  node_free(n);
  *st = CF_ENOMEM;
  return NULL;
}

/* A first pass over libyaml's events, before it builds the document: the nesting depth and the
 * number of values are refused as soon as they pass their bounds (libyaml would otherwise build
 * a document of any depth first: 10^5 levels took most of a minute), and a second document is
 * refused instead of being ignored.  0 when the text passes; malformed text is reported here, with
 * its position. */
/* libyaml's error in parser (of text) as the problem's error, at its line and column */
static cf_status yaml_fail(ctx *c, const yaml_parser_t *parser, const char *text, size_t len)
{
  if (parser->error == YAML_MEMORY_ERROR) return CF_ENOMEM;
  int line = (int)parser->problem_mark.line + 1, col = (int)parser->problem_mark.column + 1;
  if (parser->error == YAML_READER_ERROR) {
    /* the line and column of the byte offset, as libyaml counts them: characters (not a UTF-8
     * continuation byte), a break at \n and at a \r not before \n, no BOM; in UTF-16 no
     * position (line 0: the message names the file only) */
    size_t off = parser->problem_offset, i = 0;
    line = 1, col = 1;
    if (parser->encoding != YAML_UTF8_ENCODING && parser->encoding != YAML_ANY_ENCODING) line = 0;
    if (len >= 3 && (unsigned char)text[0] == 0xEF && (unsigned char)text[1] == 0xBB && (unsigned char)text[2] == 0xBF)
      i = 3;
    for (; line > 0 && i < off && i < len; i++) {
      unsigned char b = (unsigned char)text[i];
      if (b == '\n' || (b == '\r' && !(i + 1 < len && text[i + 1] == '\n'))) line++, col = 1;
      else if (b != '\r' && (b & 0xC0) != 0x80) col++;
    }
  }
  node where = {.line = line, .col = col};
  return fail(c, &where, NULL, CF_EINVAL, "malformed YAML: %s%s%s; expected a YAML mapping",
              parser->problem ? parser->problem : "syntax error", parser->context ? " " : "",
              parser->context ? parser->context : "");
}

static int prescan(ctx *c, const char *text, size_t len, cf_status *st)
{
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) {
    *st = CF_ENOMEM;
    return -1;
  }
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
  int depth = 0, docs = 0, rc = 0;
  long values = 0;
  for (;;) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&parser, &ev)) {
      /* malformed: said here, where it is (the loader reads the first document only, so text
       * after its end -- "x" + 3, a stray "]]]" after "..." -- went unread, found by a red-team
       * helper).  A reader error (bytes that are not UTF-8) has its offset only */
      *st = yaml_fail(c, &parser, text, len);
      rc = -1;
      break;
    }
    yaml_event_type_t ty = ev.type;
    node where = {.line = (int)ev.start_mark.line + 1, .col = (int)ev.start_mark.column + 1};
    if (ty == YAML_MAPPING_START_EVENT || ty == YAML_SEQUENCE_START_EVENT) depth++;
    if (ty == YAML_MAPPING_END_EVENT || ty == YAML_SEQUENCE_END_EVENT) depth--;
    if (ty == YAML_MAPPING_START_EVENT || ty == YAML_SEQUENCE_START_EVENT || ty == YAML_SCALAR_EVENT ||
        ty == YAML_ALIAS_EVENT)
      values++;
    if (ty == YAML_DOCUMENT_START_EVENT && ++docs > 1) {
      *st = fail(c, &where, NULL, CF_EINVAL, "a second YAML document (after ---); expected one problem per file");
      rc = -1;
    } else if (depth > MAX_DEPTH) {
      *st = fail(c, &where, NULL, CF_EINVAL, "too deeply nested; expected a problem file of at most %d levels", MAX_DEPTH);
      rc = -1;
    } else if (values > MAX_NODES) {
      *st = fail(c, &where, NULL, CF_EINVAL, "too many values (more than %d); expected a smaller file (a long table can "
                 "be given as an expression)", MAX_NODES);
      rc = -1;
    }
    yaml_event_delete(&ev);
    if (rc || ty == YAML_STREAM_END_EVENT) break;
  }
  yaml_parser_delete(&parser);
  return rc;
}

static node *parse_yaml(ctx *c, const char *text, size_t len, cf_status *st)
{
  if (prescan(c, text, len, st) != 0) return NULL;
  yaml_parser_t parser;
  yaml_document_t doc;
  if (!yaml_parser_initialize(&parser)) {
    *st = CF_ENOMEM;
    return NULL;
  }
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
  node *root = NULL;
  if (!yaml_parser_load(&parser, &doc)) {
    *st = yaml_fail(c, &parser, text, len);
    yaml_parser_delete(&parser);
    return NULL;
  }
  yaml_node_t *y = yaml_document_get_root_node(&doc);
  if (!y) {
    node where = {.line = 1, .col = 1};
    *st = fail(c, &where, NULL, CF_EINVAL, "empty document; expected a YAML mapping");
  } else {
    root = convert(c, &doc, y, 0, st);
  }
  yaml_document_delete(&doc);
  yaml_parser_delete(&parser);
  return root;
}

/* ---------------------------------------------------------------- overrides */
static void mark_cli(node *n)
{
  n->cli = 1;
  for (size_t i = 0; i < n->n; i++) mark_cli(n->vals[i]);
}

static cf_status apply_set(ctx *c, node *root, const char *set)
{
  const char *eq = strchr(set, '=');
  node cli = {.cli = 1};
  if (!eq || eq == set)
    return fail(c, &cli, set, CF_EINVAL, "override \"%s\" is not KEY.PATH=VALUE", set);
  char path[160];
  size_t plen = (size_t)(eq - set);
  if (plen >= sizeof path) return fail(c, &cli, NULL, CF_EINVAL, "override key path too long");
  memcpy(path, set, plen);
  path[plen] = 0;
  ctx vc = {c->d, "--set", 0, NULL};
  cf_status st = CF_OK;
  node *val = parse_yaml(&vc, eq + 1, strlen(eq + 1), &st);
  if (!val) {
    if (st == CF_EINVAL && c->d) {
      char why[200];
      size_t wl = strlen(c->d->msg) < sizeof why - 1 ? strlen(c->d->msg) : sizeof why - 1;
      memcpy(why, c->d->msg, wl);
      why[wl] = 0;
      char *semi = strstr(why, "; expected");
      if (semi) *semi = 0;
      fail(c, &cli, path, CF_EINVAL, "malformed value \"%.80s\" for %s (%s); expected a number, "
           "a string, or a YAML flow list [..] or mapping {..}", eq + 1, path, why);
    }
    return st;
  }
  mark_cli(val);
  node *cur = root;
  char *save = NULL, *tok = strtok_r(path, ".", &save);
  char walked[160] = "";
  while (tok) {
    char *next = strtok_r(NULL, ".", &save);
    size_t wl = strlen(walked);
    snprintf(walked + wl, sizeof walked - wl, "%s%s", wl ? "." : "", tok);
    node **slot = NULL;
    if (cur->kind == N_MAP) {
      for (size_t i = 0; i < cur->n; i++)
        if (strcmp(cur->keys[i], tok) == 0) slot = &cur->vals[i];
      if (!slot) {
        /* a new key: appended here, judged by the schema like any other key */
        node **nv = realloc(cur->vals, (cur->n + 1) * sizeof *nv);
        if (nv) cur->vals = nv;
        char **nk = realloc(cur->keys, (cur->n + 1) * sizeof *nk);
        if (nk) cur->keys = nk;
        int *nu = realloc(cur->used, (cur->n + 1) * sizeof *nu);
        if (nu) cur->used = nu;
        char *k = dup(tok, strlen(tok));
        node *fresh = calloc(1, sizeof *fresh);
        if (!nv || !nk || !nu || !k || !fresh) {
          free(k);
          free(fresh);
          node_free(val);
          return CF_ENOMEM;
        }
        fresh->kind = N_MAP;
        fresh->cli = 1;
        cur->keys[cur->n] = k;
        cur->vals[cur->n] = fresh;
        cur->used[cur->n] = 0;
        slot = &cur->vals[cur->n];
        cur->n++;
      }
    } else if (cur->kind == N_SEQ) {
      char *end;
      errno = 0;
      long idx = strtol(tok, &end, 10);
      if (*end || errno || idx < 0 || (size_t)idx >= cur->n) {
        node_free(val);
        return fail(c, &cli, walked, CF_EINVAL,
                    "override path \"%s\": \"%s\" is not an index of this list; expected 0..%zu",
                    set, tok, cur->n ? cur->n - 1 : 0);
      }
      slot = &cur->vals[idx];
    } else {
      node_free(val);
      return fail(c, &cli, walked, CF_EINVAL,
                  "override path \"%s\" goes below a plain value at \"%s\"", set, walked);
    }
    if (!next) {
      node_free(*slot);
      *slot = val;
      return CF_OK;
    }
    cur = *slot;
    tok = next;
  }
  node_free(val);
  return fail(c, &cli, set, CF_EINVAL, "empty override path");
}

/* ---------------------------------------------------------------- schema helpers */
typedef struct {
  ctx *c;
  char path[160];
} where;

static void sub(const where *w, const char *key, where *out)
{
  out->c = w->c;
  /* key paths longer than the buffer are cut (they only label messages) */
  size_t a = strlen(w->path), k = strlen(key), cap = sizeof out->path - 1, n = 0;
  memcpy(out->path, w->path, a < cap ? a : cap);
  n = a < cap ? a : cap;
  if (a && n < cap) out->path[n++] = '.';
  size_t m = k < cap - n ? k : cap - n;
  memcpy(out->path + n, key, m);
  out->path[n + m] = 0;
}

static node *get(node *map, const char *key)
{
  for (size_t i = 0; i < map->n; i++)
    if (strcmp(map->keys[i], key) == 0) {
      map->used[i] = 1;
      return map->vals[i];
    }
  return NULL;
}

static cf_status need_map(const where *w, node *n)
{
  if (n->kind != N_MAP)
    return fail(w->c, n, w->path, CF_EINVAL, "wrong type at \"%s\": %s; expected a mapping",
                w->path, n->kind == N_SEQ ? "a list" : "a plain value");
  return CF_OK;
}

static cf_status no_unknown(const where *w, node *map, const char *allowed)
{
  for (size_t i = 0; i < map->n; i++)
    if (!map->used[i]) {
      where s;
      sub(w, map->keys[i], &s);
      return fail(w->c, map->vals[i], s.path, CF_EINVAL,
                  "unknown key \"%s\" in \"%s\"; expected one of: %s", map->keys[i],
                  w->path[0] ? w->path : "the top level", allowed);
    }
  return CF_OK;
}

static int parse_number(const char *s, double *v)
{
  if (!s || !*s) return 0;
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  if (end == s) return 0; /* no number at all (a text of spaces read as 0 once) */
  while (*end == ' ') end++;
  return *end == 0;
}

static cf_status number(const where *w, node *n, double *v)
{
  if (n->kind != N_SCALAR)
    return fail(w->c, n, w->path, CF_EINVAL, "wrong type at \"%s\": %s; expected a number",
                w->path, n->kind == N_SEQ ? "a list" : "a mapping");
  const char *t = n->text;
  int nonfinite = strstr(t, "nan") || strstr(t, "NaN") || strstr(t, "NAN") ||
                  strstr(t, "inf") || strstr(t, "Inf") || strstr(t, "INF");
  if (nonfinite || (parse_number(t, v) && !isfinite(*v)))
    return fail(w->c, n, w->path, CF_EINVAL, "\"%s\" at \"%s\" is not finite; expected a finite number",
                t, w->path);
  if (!parse_number(t, v))
    return fail(w->c, n, w->path, CF_EINVAL, "\"%s\" at \"%s\" is not a number; expected a number",
                t, w->path);
  return CF_OK;
}

static cf_status opt_number(const where *w, node *map, const char *key, double *v, double lo,
                            double hi, int lo_open)
{
  node *n = get(map, key);
  if (!n) return CF_OK;
  where s;
  sub(w, key, &s);
  cf_status st = number(&s, n, v);
  if (st != CF_OK) return st;
  if ((lo_open ? !(*v > lo) : !(*v >= lo)) || !(*v <= hi))
    return fail(w->c, n, s.path, CF_EINVAL, "%s = %g is out of range; expected %s %g%s", s.path,
                *v, lo_open ? ">" : ">=", lo, hi < 1e300 ? " and below the upper bound" : "");
  return CF_OK;
}

static cf_status vec(const where *w, node *n, int k, double *out)
{
  if (n->kind != N_SEQ || (int)n->n != k)
    return fail(w->c, n, w->path, CF_EINVAL, "wrong type at \"%s\"; expected a list of %d numbers",
                w->path, k);
  for (int i = 0; i < k; i++) {
    cf_status st = number(w, n->vals[i], &out[i]);
    if (st != CF_OK) return st;
  }
  return CF_OK;
}

static cf_status opt_vec(const where *w, node *map, const char *key, int k, double *out)
{
  node *n = get(map, key);
  if (!n) return CF_OK;
  where s;
  sub(w, key, &s);
  return vec(&s, n, k, out);
}

static cf_status req(const where *w, node *map, const char *key, node **out)
{
  *out = get(map, key);
  if (!*out)
    return fail(w->c, map, w->path, CF_EINVAL, "missing key \"%s\" in \"%s\"; expected it to be given",
                key, w->path[0] ? w->path : "the top level");
  return CF_OK;
}

/* a required number: map's key into v, its node and path into *out and *wk (for messages) */
static cf_status req_number(const where *w, node *map, const char *key, node **out, where *wk, double *v)
{
  cf_status st = req(w, map, key, out);
  if (st != CF_OK) return st;
  sub(w, key, wk);
  return number(wk, *out, v);
}

static cf_status list_numbers(const where *w, node *n, size_t *k, double **out)
{
  if (n->kind != N_SEQ || n->n < 1)
    return fail(w->c, n, w->path, CF_EINVAL, "wrong type at \"%s\"; expected a list of numbers",
                w->path);
  *out = malloc(n->n * sizeof **out);
  if (!*out) return CF_ENOMEM;
  *k = n->n;
  for (size_t i = 0; i < n->n; i++) {
    cf_status st = number(w, n->vals[i], &(*out)[i]);
    if (st != CF_OK) {
      free(*out);
      *out = NULL;
      return st;
    }
  }
  return CF_OK;
}

/* A field: a number, an expression in `vars`, or {table: {s: [...], values: [...]}}. */
static cf_status field(const where *w, node *n, const char *vars, cf_field **out)
{
  *out = NULL;
  if (n->kind == N_SCALAR) {
    double v;
    if (parse_number(n->text, &v)) {
      cf_status st = number(w, n, &v);
      if (st != CF_OK) return st;
      *out = cf_field_const(v);
      return *out ? CF_OK : CF_ENOMEM;
    }
    char err[300];
    cf_status st = cf_field_expr_with(n->text, vars, w->c->prm, out, err, sizeof err);
    if (st == CF_EEXPR)
      return fail(w->c, n, w->path, CF_EEXPR, "bad expression at \"%s\": %s; expected a number or "
                  "an expression in %s", w->path, err, strcmp(vars, "st") == 0 ? "s and t" : strcmp(vars, "xy") == 0 ? "x and y" : vars);
    return st;
  }
  if (n->kind == N_MAP) {
    node *tb = get(n, "table");
    cf_status st = no_unknown(w, n, "table");
    if (st != CF_OK) return st;
    if (!tb) return fail(w->c, n, w->path, CF_EINVAL, "\"%s\" is a mapping without \"table\"; "
                         "expected a number, an expression or {table: {s: [...], values: [...]}}", w->path);
    where wt;
    sub(w, "table", &wt);
    if ((st = need_map(&wt, tb)) != CF_OK) return st;
    node *ns, *nv;
    if ((st = req(&wt, tb, "s", &ns)) != CF_OK || (st = req(&wt, tb, "values", &nv)) != CF_OK)
      return st;
    if ((st = no_unknown(&wt, tb, "s, values")) != CF_OK) return st;
    where ws, wv;
    sub(&wt, "s", &ws);
    sub(&wt, "values", &wv);
    double *s = NULL, *v = NULL;
    size_t k1, k2;
    if ((st = list_numbers(&ws, ns, &k1, &s)) != CF_OK) return st;
    if ((st = list_numbers(&wv, nv, &k2, &v)) != CF_OK) {
      free(s);
      return st;
    }
    if (k1 != k2) st = fail(w->c, nv, wv.path, CF_EINVAL, "%zu values for %zu abscissae; expected "
                            "as many values as s samples", k2, k1);
    else {
      char err[200];
      st = cf_field_table(k1, s, v, out, err, sizeof err);
      if (st == CF_EINVAL) st = fail(w->c, ns, ws.path, CF_EINVAL, "%s", err);
    }
    free(s);
    free(v);
    return st;
  }
  return fail(w->c, n, w->path, CF_EINVAL, "wrong type at \"%s\": a list; expected a number, an "
              "expression or {table: ...}", w->path);
}

static cf_status req_field(const where *w, node *map, const char *key, const char *vars,
                           cf_field **out)
{
  node *n;
  cf_status st = req(w, map, key, &n);
  if (st != CF_OK) return st;
  where s;
  sub(w, key, &s);
  return field(&s, n, vars, out);
}

/* ---------------------------------------------------------------- sections */
static cf_status piece(const where *w, node *n, cf_boundary *b, int item)
{
  cf_status st = need_map(w, n);
  if (st != CF_OK) return st;
  if (n->n != 1)
    return fail(w->c, n, w->path, CF_EINVAL, "a boundary piece has %zu keys; expected exactly one "
                "of circle, line, constant, polyline, curve", n->n);
  const char *kind = n->keys[0];
  node *v = n->vals[0];
  n->used[0] = 1;
  where s;
  sub(w, kind, &s);
  if ((st = need_map(&s, v)) != CF_OK) return st;
  cf_piece pc;
  memset(&pc, 0, sizeof pc);
  size_t add = 1;
  cf_piece *extra = NULL;
  if (strcmp(kind, "circle") == 0) {
    pc.kind = CF_PIECE_CIRCLE;
    node *t;
    if ((st = req(&s, v, "center", &t)) != CF_OK || (st = req(&s, v, "radius", &t)) != CF_OK) return st;
    if ((st = opt_vec(&s, v, "center", 2, pc.c)) != CF_OK) return st;
    if ((st = opt_number(&s, v, "radius", &pc.r, 0, INFINITY, 1)) != CF_OK) return st;
    if ((st = no_unknown(&s, v, "center, radius")) != CF_OK) return st;
  } else if (strcmp(kind, "line") == 0) {
    pc.kind = CF_PIECE_LINE;
    node *t;
    if ((st = req(&s, v, "point", &t)) != CF_OK || (st = req(&s, v, "direction", &t)) != CF_OK) return st;
    if ((st = opt_vec(&s, v, "point", 2, pc.p)) != CF_OK) return st;
    if ((st = opt_vec(&s, v, "direction", 2, pc.q)) != CF_OK) return st;
    if ((st = no_unknown(&s, v, "point, direction")) != CF_OK) return st;
    if (pc.q[0] == 0 && pc.q[1] == 0)
      return fail(w->c, t, s.path, CF_EINVAL, "the direction of a line is zero; expected a nonzero vector");
  } else if (strcmp(kind, "constant") == 0) {
    pc.kind = CF_PIECE_CONSTANT;
    node *t;
    if ((st = req(&s, v, "length", &t)) != CF_OK) return st;
    if ((st = opt_number(&s, v, "length", &pc.length, 0, INFINITY, 1)) != CF_OK) return st;
    if ((st = no_unknown(&s, v, "length")) != CF_OK) return st;
  } else if (strcmp(kind, "polyline") == 0) {
    node *pts;
    if ((st = req(&s, v, "points", &pts)) != CF_OK) return st;
    if ((st = no_unknown(&s, v, "points")) != CF_OK) return st;
    where wp;
    sub(&s, "points", &wp);
    if (pts->kind != N_SEQ || pts->n < 2)
      return fail(w->c, pts, wp.path, CF_EINVAL, "wrong type at \"%s\"; expected a list of at least "
                  "2 points [x, y]", wp.path);
    add = pts->n - 1;
    extra = calloc(add, sizeof *extra);
    if (!extra) return CF_ENOMEM;
    double prev[2];
    for (size_t i = 0; i < pts->n; i++) {
      double q[2];
      if ((st = vec(&wp, pts->vals[i], 2, q)) != CF_OK) {
        free(extra);
        return st;
      }
      if (i > 0) {
        extra[i - 1].kind = CF_PIECE_SEGMENT;
        memcpy(extra[i - 1].p, prev, sizeof prev);
        memcpy(extra[i - 1].q, q, sizeof q);
      }
      memcpy(prev, q, sizeof q);
    }
  } else if (strcmp(kind, "curve") == 0) {
    pc.kind = CF_PIECE_CURVE;
    pc.samples = 64;
    double u[2] = {0, 1}, smp = 64;
    if ((st = req_field(&s, v, "x", "u", &pc.x)) != CF_OK) return st;
    if ((st = req_field(&s, v, "y", "u", &pc.y)) != CF_OK) goto curve_fail;
    node *t;
    if ((st = req(&s, v, "u", &t)) != CF_OK) goto curve_fail;
    if ((st = opt_vec(&s, v, "u", 2, u)) != CF_OK) goto curve_fail;
    if ((st = opt_number(&s, v, "samples", &smp, 2, 100000, 0)) != CF_OK) goto curve_fail;
    if ((st = no_unknown(&s, v, "x, y, u, samples")) != CF_OK) goto curve_fail;
    if (!(u[0] < u[1])) {
      st = fail(w->c, t, s.path, CF_EINVAL, "curve parameter range [%g, %g]; expected u1 < u2", u[0], u[1]);
      goto curve_fail;
    }
    pc.u1 = u[0];
    pc.u2 = u[1];
    pc.samples = (int)smp;
    goto curve_ok;
  curve_fail:
    cf_field_free(pc.x);
    cf_field_free(pc.y);
    return st;
  curve_ok:;
  } else {
    return fail(w->c, n, s.path, CF_EINVAL, "unknown boundary piece \"%s\"; expected one of circle, "
                "line, constant, polyline, curve", kind);
  }
  cf_piece *np = realloc(b->pieces, (b->n + add) * sizeof *np);
  if (!np) {
    free(extra);
    cf_field_free(pc.x);
    cf_field_free(pc.y);
    return CF_ENOMEM;
  }
  b->pieces = np;
  if (extra) {
    for (size_t k = 0; k < add; k++) {
      extra[k].item = item;
      extra[k].sub = (int)k;
    }
    memcpy(b->pieces + b->n, extra, add * sizeof *extra);
    free(extra);
  } else {
    pc.item = item;
    b->pieces[b->n] = pc;
  }
  b->n += add;
  return CF_OK;
}

/* keys: the tile's keys (the right tile has its own reference sheet too) */
static cf_status tile(const where *w, node *n, cf_tile *t, double default_h, double s1, double s2, const char *keys)
{
  cf_status st = need_map(w, n);
  if (st != CF_OK) return st;
  node *bn;
  if ((st = req(w, n, "boundary", &bn)) != CF_OK) return st;
  where wb;
  sub(w, "boundary", &wb);
  if (bn->kind == N_SEQ) {
    if (bn->n == 0) return fail(w->c, bn, wb.path, CF_EINVAL, "empty boundary; expected at least one piece");
    for (size_t i = 0; i < bn->n; i++) {
      where wi;
      char idx[24];
      snprintf(idx, sizeof idx, "%zu", i);
      sub(&wb, idx, &wi);
      if ((st = piece(&wi, bn->vals[i], &t->boundary, (int)i)) != CF_OK) return st;
    }
  } else if ((st = piece(&wb, bn, &t->boundary, -1)) != CF_OK) {
    return st;
  }
  t->thickness = default_h;
  node *hn = get(n, "thickness");
  t->h_given = hn != NULL;
  if (hn) {
    where wh;
    sub(w, "thickness", &wh);
    node *bn2 = hn->kind == N_MAP ? get(hn, "bernstein") : NULL, *sh = hn->kind == N_MAP ? get(hn, "sheet") : NULL;
    if (bn2 || sh) {
      if ((st = no_unknown(&wh, hn, bn2 ? "bernstein" : "sheet")) != CF_OK) return st;
    }
    if (bn2) {
      /* {bernstein: [c0, ..., c_{n-1}]}: a profile over the crease's interval (what `design` writes) */
      where wb2;
      sub(&wh, "bernstein", &wb2);
      double *c = NULL;
      size_t k = 0;
      if ((st = list_numbers(&wb2, bn2, &k, &c)) != CF_OK) return st;
      for (size_t i = 0; i < k && st == CF_OK; i++)
        if (!(c[i] > 0)) st = fail(w->c, bn2, wb2.path, CF_EINVAL, "%s coefficient %zu = %g; expected > 0 "
                                   "(the thickness lies between its least and largest coefficient)", wb2.path, i, c[i]);
      if (st == CF_OK && (k < 1 || k > 64))
        st = fail(w->c, bn2, wb2.path, CF_EINVAL, "%zu coefficients; expected 1 to 64", k);
      if (st == CF_OK) st = cf_field_bernstein(k, c, s1, s2, &t->h);
      free(c);
      return st != CF_OK ? st : no_unknown(w, n, keys);
    }
    if (sh) {
      /* {sheet: "expression in x and y"}: a thickness over the flat sheet */
      where ws2;
      sub(&wh, "sheet", &ws2);
      if (sh->kind != N_SCALAR) return fail(w->c, sh, ws2.path, CF_EINVAL, "wrong type at \"%s\"; expected a "
                                            "number or an expression in x and y", ws2.path);
      if ((st = field(&ws2, sh, "xy", &t->hx)) != CF_OK) return st;
      return no_unknown(w, n, keys);
    }
    if (hn->kind == N_MAP && !get(hn, "table"))
      return fail(w->c, hn, wh.path, CF_EINVAL, "\"%s\" is a mapping without table, bernstein or sheet; expected "
                  "a number, an expression in s, {table: ...}, {bernstein: [c0, c1, ...]} or {sheet: \"expression in "
                  "x and y\"}", wh.path);
    cf_field *h;
    if ((st = field(&wh, hn, "s", &h)) != CF_OK) return st;
    if (cf_field_get_kind(h) == CF_FIELD_CONST) {
      double d[3];
      cf_field_eval(h, 0, 0, 0, d);
      cf_field_free(h);
      if (!(d[0] > 0)) return fail(w->c, hn, wh.path, CF_EINVAL, "%s = %g; expected a thickness > 0", wh.path, d[0]);
      t->thickness = d[0];
    } else {
      t->h = h;
    }
  }
  return no_unknown(w, n, keys);
}


/* {origin: [..], axes: [[..], [..]]}: a plane through origin spanned by two directions (a vertex's
 * sheet, a structure's crease plane) */
static cf_status plane(const where *wp, node *pl, double origin[3], double p1[3], double p2[3])
{
  cf_status st;
  if ((st = need_map(wp, pl)) != CF_OK) return st;
  if ((st = opt_vec(wp, pl, "origin", 3, origin)) != CF_OK) return st;
  node *axn;
  if ((st = req(wp, pl, "axes", &axn)) != CF_OK) return st;
  where wax;
  sub(wp, "axes", &wax);
  if (axn->kind != N_SEQ || axn->n != 2)
    return fail(wp->c, axn, wax.path, CF_EINVAL, "wrong type at \"%s\"; expected two directions [[..], [..]]", wax.path);
  if ((st = vec(&wax, axn->vals[0], 3, p1)) != CF_OK || (st = vec(&wax, axn->vals[1], 3, p2)) != CF_OK) return st;
  return no_unknown(wp, pl, "origin, axes");
}

/* vertex.loops.cell: {copies: [m, n], fit: [i, j], axis}: the vertex as the unit cell of a doubly
 * periodic sheet (src/lcell.c) */
static cf_status loops_cell(const where *w, node *ce, cf_miura *m)
{
  where wc, wcp, wf, wa;
  sub(w, "cell", &wc);
  cf_status st = need_map(&wc, ce);
  if (st != CF_OK) return st;
  node *cp, *fn = get(ce, "fit"), *an = get(ce, "axis");
  if ((st = req(&wc, ce, "copies", &cp)) != CF_OK) return st;
  sub(&wc, "copies", &wcp);
  double v[2];
  if (cp->kind != N_SEQ || cp->n != 2)
    return fail(w->c, cp, wcp.path, CF_EINVAL, "wrong type at \"%s\"; expected [m, n]: the cells along the two generators",
                wcp.path);
  if ((st = vec(&wcp, cp, 2, v)) != CF_OK) return st;
  for (int i = 0; i < 2; i++)
    if (!(v[i] >= 1 && v[i] <= 1000 && v[i] == floor(v[i])))
      return fail(w->c, cp->vals[i], wcp.path, CF_EINVAL, "%s.%d = %g; expected a whole number of cells 1..1000", wcp.path, i, v[i]);
  m->lcopies[0] = (int)v[0], m->lcopies[1] = (int)v[1];
  if (fn) {
    sub(&wc, "fit", &wf);
    if (fn->kind != N_SEQ || (fn->n != 2 && fn->n != 3))
      return fail(w->c, fn, wf.path, CF_EINVAL, "wrong type at \"%s\"; expected [i, j]: two speeds (entries 0..3 of "
                  "speeds) to scale until the outer loop is a parallelogram, or [i, j, k] for a rectangle", wf.path);
    double v3[3];
    if ((st = vec(&wf, fn, fn->n, v3)) != CF_OK) return st;
    for (size_t i = 0; i < fn->n; i++) {
      int dup = 0;
      for (size_t q = 0; q < i; q++) dup |= v3[q] == v3[i];
      if (!(v3[i] >= 0 && v3[i] <= 3 && v3[i] == floor(v3[i])) || dup)
        return fail(w->c, fn->vals[i], wf.path, CF_EINVAL, "%s.%zu = %g; expected different speeds among 0..3", wf.path, i,
                    v3[i]);
      m->lfit[i] = (int)v3[i];
    }
  }
  if (an) {
    sub(&wc, "axis", &wa);
    if (an->kind == N_SCALAR && strcmp(an->text, "smooth") == 0) m->lsmooth = 1;
    else if ((st = number(&wa, an, &m->laxis)) != CF_OK) return st;
  }
  node *cl = get(ce, "close"), *vy = get(ce, "vary");
  if (cl || vy) {
    where wcl, wv;
    sub(&wc, "close", &wcl);
    sub(&wc, "vary", &wv);
    if (!cl || !vy)
      return fail(w->c, cl ? cl : vy, cl ? wcl.path : wv.path, CF_EINVAL, "%s gives %s without %s; expected both: close: "
                  "[p*, q*] and vary: two quantities adjusted until g_A^p* g_B^q* = I", wc.path, cl ? "close" : "vary",
                  cl ? "vary" : "close");
    if (cl->kind != N_SEQ || cl->n != 2)
      return fail(w->c, cl, wcl.path, CF_EINVAL, "wrong type at \"%s\"; expected [p*, q*]: two integers, not both 0", wcl.path);
    if ((st = vec(&wcl, cl, 2, v)) != CF_OK) return st;
    for (int i = 0; i < 2; i++)
      if (!(fabs(v[i]) <= 1000 && v[i] == floor(v[i])) || (i == 1 && v[0] == 0 && v[1] == 0))
        return fail(w->c, cl->vals[i], wcl.path, CF_EINVAL, "%s.%d = %g; expected integers p*, q* in -1000..1000, not both 0",
                    wcl.path, i, v[i]);
    m->lcpq[0] = (int)v[0], m->lcpq[1] = (int)v[1];
    if (vy->kind != N_SEQ || vy->n != 2)
      return fail(w->c, vy, wv.path, CF_EINVAL, "wrong type at \"%s\"; expected two of fold, bending, length, axis, "
                  "sectors.0, sectors.1, sectors.2", wv.path);
    for (int i = 0; i < 2; i++) {
      node *e = vy->vals[i];
      int code = 0;
      for (int c = 1; cf_lvary_name(c); c++)
        if (e->kind == N_SCALAR && strcmp(e->text, cf_lvary_name(c)) == 0) code = c;
      if (!code || (i == 1 && code == m->lvary[0]) || (code == CF_LVARY_AXIS && m->lsmooth) ||
          (code == CF_LVARY_FOLD && m->foldf))
        return fail(w->c, e, wv.path, CF_EINVAL, "%s.%d = \"%s\"; expected two different quantities among fold (a number), "
                    "bending, length, axis (not with axis: smooth), sectors.0, sectors.1, sectors.2", wv.path, i,
                    e->kind == N_SCALAR ? e->text : "?");
      m->lvary[i] = code;
    }
    m->lclose = 1;
  }
  m->lcell = 1;
  return no_unknown(&wc, ce, "copies, fit, axis, close, vary");
}

/* vertex.loops: {sectors: [a1, a2, a3], fold, branch, speeds: [c1, c2, c3, c4], bending, length}: four
 * creases whose rulings close into loops (src/loops.c) */
static cf_status loops_section(const where *w, node *n, cf_miura *m)
{
  cf_status st = need_map(w, n);
  if (st != CF_OK) return st;
  m->loops = 1;
  m->n = 4;
  node *sn, *fn, *bn, *cn = NULL, *ln, *gn = NULL, *kn = get(n, "flat");
  if ((st = req(w, n, "sectors", &sn)) != CF_OK || (st = req(w, n, "fold", &fn)) != CF_OK ||
      (st = req(w, n, "length", &ln)) != CF_OK)
    return st;
  if (kn) {
    /* a given flat sheet folds: the speeds and the bending follow */
    node *x = get(n, "speeds") ? get(n, "speeds") : get(n, "bending");
    if (x)
      return fail(w->c, x, w->path, CF_EINVAL, "%s gives flat together with %s; expected either flat (a given sheet "
                  "that folds) or speeds and bending (a vertex designed by them)", w->path,
                  get(n, "speeds") ? "speeds" : "bending");
    m->lsheet = 1;
  } else if ((st = req(w, n, "speeds", &cn)) != CF_OK || (st = req(w, n, "bending", &gn)) != CF_OK) {
    return st;
  }
  where ws, wf, wc, wl, wg;
  sub(w, "sectors", &ws);
  sub(w, "fold", &wf);
  sub(w, "speeds", &wc);
  sub(w, "length", &wl);
  sub(w, "bending", &wg);
  if (sn->kind != N_SEQ || sn->n != 3)
    return fail(w->c, sn, ws.path, CF_EINVAL, "wrong type at \"%s\"; expected a list of 3 flat sector angles (rad; "
                "the fourth is 2 pi minus their sum)", ws.path);
  if ((st = vec(&ws, sn, 3, m->sector)) != CF_OK) return st;
  /* the fold: a number, or an expression in t (the folding time moves the vertex) */
  if ((st = field(&wf, fn, "t", &m->foldf)) != CF_OK) return st;
  if (cf_field_get_kind(m->foldf) == CF_FIELD_CONST) {
    double d[3] = {0, 0, 0};
    cf_field_eval(m->foldf, 0, 0, 0, d);
    m->lfold[1] = d[0];
    cf_field_free(m->foldf);
    m->foldf = NULL;
  }
  if ((st = number(&wl, ln, &m->length)) != CF_OK) return st;
  if (!(m->length > 0)) return fail(w->c, ln, wl.path, CF_EINVAL, "%s = %g; expected a length > 0", wl.path, m->length);
  m->lbranch = 1;
  if ((bn = get(n, "branch"))) {
    where wb;
    sub(w, "branch", &wb);
    double b;
    if ((st = number(&wb, bn, &b)) != CF_OK) return st;
    if (b != 1 && b != -1)
      return fail(w->c, bn, wb.path, CF_EINVAL, "%s = %g; expected 1 or -1 (the two sides on which crease 4 closes "
                  "the tangent cone)", wb.path, b);
    m->lbranch = (int)b;
  }
  if (kn) {
    where wk;
    sub(w, "flat", &wk);
    if (kn->kind != N_SEQ || kn->n != 4)
      return fail(w->c, kn, wk.path, CF_EINVAL, "wrong type at \"%s\"; expected a list of 4 flat curvatures, one per "
                  "crease (numbers or expressions in s, the crease's arc length, and t)", wk.path);
    for (int k = 0; k < 4; k++) {
      where wi;
      char idx[12];
      snprintf(idx, sizeof idx, "%d", k);
      sub(&wk, idx, &wi);
      if ((st = field(&wi, kn->vals[k], "st", &m->flatk[k])) != CF_OK) return st;
    }
    if (get(n, "cell"))
      return fail(w->c, get(n, "cell"), w->path, CF_EINVAL, "%s gives cell together with flat; expected a cell of a vertex "
                  "designed by speeds and bending (a given sheet's loops move across it as it folds: no fixed cell)", w->path);
    return no_unknown(w, n, "sectors, fold, branch, flat, length");
  }
  if (cn->kind != N_SEQ || cn->n != 4)
    return fail(w->c, cn, wc.path, CF_EINVAL, "wrong type at \"%s\"; expected a list of 4 speeds, one per crease "
                "(numbers or expressions in s and t)", wc.path);
  for (int k = 0; k < 4; k++) {
    where wi;
    char idx[12];
    snprintf(idx, sizeof idx, "%d", k);
    sub(&wc, idx, &wi);
    if ((st = field(&wi, cn->vals[k], "st", &m->speedf[k])) != CF_OK) return st;
  }
  if ((st = field(&wg, gn, "st", &m->bend)) != CF_OK) return st;
  node *ce = get(n, "cell");
  if (ce && (st = loops_cell(w, ce, m)) != CF_OK) return st;
  return no_unknown(w, n, "sectors, fold, branch, speeds, bending, length, cell");
}

/* vertex: {sheet: {plane, directrix: {x, y}, s: [u1, u2], at: uv, width: b}, axis, creases: [{direction, adjust}]}
 * or {loops: {...}} */
static cf_status vertex_section(const where *w, node *n, cf_problem *p)
{
  cf_status st = need_map(w, n);
  if (st != CF_OK) return st;
  cf_miura *m = calloc(1, sizeof *m);
  if (!m) return CF_ENOMEM;
  cf_miura_opts_default(m);
  p->vertex = m; /* freed by cf_problem_clear from here on */
  m->modulus = p->modulus;
  m->thickness = p->thickness;
  node *lp = get(n, "loops"), *sh, *ax, *cr;
  if (lp) {
    where wl;
    sub(w, "loops", &wl);
    if ((st = loops_section(&wl, lp, m)) != CF_OK) return st;
  } else {
    if ((st = req(w, n, "sheet", &sh)) != CF_OK || (st = req(w, n, "axis", &ax)) != CF_OK ||
        (st = req(w, n, "creases", &cr)) != CF_OK)
      return st;
    where ws, wa, wc;
    sub(w, "sheet", &ws);
    sub(w, "axis", &wa);
    sub(w, "creases", &wc);
    if ((st = need_map(&ws, sh)) != CF_OK) return st;
    node *pl, *dn, *sn, *an, *bn;
    if ((st = req(&ws, sh, "plane", &pl)) != CF_OK || (st = req(&ws, sh, "directrix", &dn)) != CF_OK ||
        (st = req(&ws, sh, "s", &sn)) != CF_OK || (st = req(&ws, sh, "at", &an)) != CF_OK ||
        (st = req(&ws, sh, "width", &bn)) != CF_OK)
      return st;
    where wp, wd, wsn, wat, wb;
    sub(&ws, "plane", &wp);
    sub(&ws, "directrix", &wd);
    sub(&ws, "s", &wsn);
    sub(&ws, "at", &wat);
    sub(&ws, "width", &wb);
    if ((st = plane(&wp, pl, m->origin, m->p1, m->p2)) != CF_OK) return st;
    if ((st = need_map(&wd, dn)) != CF_OK) return st;
    if ((st = req_field(&wd, dn, "x", "st", &m->X)) != CF_OK || (st = req_field(&wd, dn, "y", "st", &m->Y)) != CF_OK) return st;
    if ((st = no_unknown(&wd, dn, "x, y")) != CF_OK) return st;
    double sv[2];
    if ((st = vec(&wsn, sn, 2, sv)) != CF_OK) return st;
    if ((st = number(&wat, an, &m->uv)) != CF_OK || (st = number(&wb, bn, &m->b)) != CF_OK) return st;
    if (!(sv[0] < m->uv && m->uv < sv[1]))
      return fail(w->c, an, wat.path, CF_EINVAL, "%s = %g with s = [%g, %g]; expected the vertex inside the sheet, s1 < at < s2",
                  wat.path, m->uv, sv[0], sv[1]);
    if (!(m->b > 0)) return fail(w->c, bn, wb.path, CF_EINVAL, "%s = %g; expected a half-width > 0", wb.path, m->b);
    m->u1 = sv[0], m->u2 = sv[1];
    if ((st = no_unknown(&ws, sh, "plane, directrix, s, at, width")) != CF_OK) return st;
    if ((st = vec(&wa, ax, 3, m->axis)) != CF_OK) return st;
    if (cr->kind != N_SEQ || cr->n < 2 || cr->n > CF_MIURA_MAX || cr->n % 2)
      return fail(w->c, cr, wc.path, CF_EINVAL, "%s has %zu creases; expected a list of an even number of creases, 2..%d "
                  "(Theorem 5.1: P1 ... Pn = I holds only for even n)", wc.path, cr->kind == N_SEQ ? cr->n : 0, CF_MIURA_MAX);
    m->n = (int)cr->n;
    m->use_dir = 1;
    for (size_t i = 0; i < cr->n; i++) {
      where wi, wdi;
      char idx[24];
      snprintf(idx, sizeof idx, "%zu", i);
      sub(&wc, idx, &wi);
      node *ci = cr->vals[i], *dd, *adj;
      if ((st = need_map(&wi, ci)) != CF_OK || (st = req(&wi, ci, "direction", &dd)) != CF_OK) return st;
      sub(&wi, "direction", &wdi);
      if ((st = number(&wdi, dd, &m->dir[i])) != CF_OK) return st;
      if ((adj = get(ci, "adjust"))) {
        where wad;
        sub(&wi, "adjust", &wad);
        if (adj->kind != N_SCALAR || (strcmp(adj->text, "true") != 0 && strcmp(adj->text, "false") != 0))
          return fail(w->c, adj, wad.path, CF_EINVAL, "%s: expected true or false", wad.path);
        if (strcmp(adj->text, "true") == 0) {
          if (m->adjust >= 0)
            return fail(w->c, adj, wad.path, CF_EINVAL, "%s: crease %d is adjusted already; expected at most one crease with "
                        "adjust: true (one condition, Theorem 5.1, fixes one direction)", wad.path, m->adjust + 1);
          m->adjust = (int)i;
        }
      }
      if ((st = no_unknown(&wi, ci, "direction, adjust")) != CF_OK) return st;
    }
    /* the planes' angle reference: any direction across the axis */
    double al = sqrt(m->axis[0] * m->axis[0] + m->axis[1] * m->axis[1] + m->axis[2] * m->axis[2]);
    if (!(al > 0)) return fail(w->c, ax, wa.path, CF_EINVAL, "%s is zero; expected the crease planes' common line", wa.path);
    double ref[3] = {1, 0, 0};
    if (fabs(m->axis[0]) > 0.9 * al) ref[0] = 0, ref[1] = 1;
    memcpy(m->ref, ref, sizeof ref);
  }
  node *thn = get(n, "thickness");
  if (thn) {
    /* the sectors' own thickness, one per sector in the order energy lists them */
    where wth;
    sub(w, "thickness", &wth);
    if (thn->kind != N_SEQ || (int)thn->n != m->n)
      return fail(w->c, thn, wth.path, CF_EINVAL, "%s: expected a list of %d thicknesses, one per sector", wth.path, m->n);
    for (size_t i = 0; i < thn->n; i++) {
      where wi;
      char idx[24];
      snprintf(idx, sizeof idx, "%zu", i);
      sub(&wth, idx, &wi);
      if ((st = number(&wi, thn->vals[i], &m->hsec[i])) != CF_OK) return st;
      if (!(m->hsec[i] > 0)) return fail(w->c, thn->vals[i], wi.path, CF_EINVAL, "%s = %g; expected a thickness > 0", wi.path, m->hsec[i]);
    }
  }
  node *cpn = m->loops ? NULL : get(n, "copies");
  if (cpn) {
    where wcp;
    sub(w, "copies", &wcp);
    double v;
    if ((st = number(&wcp, cpn, &v)) != CF_OK) return st;
    if (!(v >= 1 && v <= 10000 && v == floor(v)))
      return fail(w->c, cpn, wcp.path, CF_EINVAL, "%s = %g; expected a whole number of cells 1..10000", wcp.path, v);
    m->copies = (int)v;
  }
  return no_unknown(w, n, m->loops ? "loops, thickness" : "sheet, axis, creases, copies, thickness");
}

/* structure: the group's kind and what the group's keys set, for the cell */
typedef struct {
  int circle, helical, conformal, rotation;
  node *cp;  /* structure.copies, or NULL */
  node *tn0; /* the folded turn's node (structure.turn, or structure.alpha: an open fan), or NULL */
  node *al;  /* structure.alpha, or NULL */
  double order, turn, alpha, eta;
  int scaled; /* the copies' thickness by the scaling law (else one sheet) */
} sgroup;

/* structure.group: translation, circle, helical, conformal or rotation */
static cf_status group_kind(const where *w, node *g, sgroup *sg)
{
  where wg;
  sub(w, "group", &wg);
  sg->circle = g->kind == N_SCALAR && strcmp(g->text, "circle") == 0;
  sg->helical = g->kind == N_SCALAR && strcmp(g->text, "helical") == 0;
  sg->conformal = g->kind == N_SCALAR && strcmp(g->text, "conformal") == 0;
  sg->rotation = g->kind == N_SCALAR && strcmp(g->text, "rotation") == 0;
  if (g->kind != N_SCALAR ||
      (strcmp(g->text, "translation") != 0 && !sg->circle && !sg->helical && !sg->conformal && !sg->rotation))
    return fail(w->c, g, wg.path, CF_EINVAL, "unknown group \"%s\"; expected translation, circle, helical, conformal or "
                "rotation (a curved Miura vertex is a vertex: section)", g->kind == N_SCALAR ? g->text : "?");
  return CF_OK;
}

/* structure.copies: N or [N1, N2], whole numbers in 1..10000 (default [3, 1]) */
static cf_status structure_copies(const where *w, node *n, cf_problem *p, sgroup *sg)
{
  cf_status st = CF_OK;
  p->copies[0] = 3, p->copies[1] = 1;
  node *cp = sg->cp = get(n, "copies");
  if (!cp) return CF_OK;
  where wc;
  sub(w, "copies", &wc);
  double v[2] = {1, 1};
  if (cp->kind == N_SCALAR) st = number(&wc, cp, &v[0]);
  else if (cp->kind == N_SEQ && (cp->n == 1 || cp->n == 2)) {
    for (size_t i = 0; i < cp->n && st == CF_OK; i++) st = number(&wc, cp->vals[i], &v[i]);
  } else st = fail(w->c, cp, wc.path, CF_EINVAL, "wrong type at \"%s\"; expected N or [N1, N2]", wc.path);
  if (st != CF_OK) return st;
  for (int i = 0; i < 2; i++)
    if (!(v[i] >= 1 && v[i] <= 10000 && v[i] == floor(v[i])))
      return fail(w->c, cp, wc.path, CF_EINVAL, "%s = %g; expected whole numbers of copies in 1..10000", wc.path, v[i]);
  p->copies[0] = (int)v[0], p->copies[1] = (int)v[1];
  return CF_OK;
}

/* a rotation's folded turn: structure.turn in (0, 2 pi), or structure.alpha (an open fan: no
 * order); either one, and with structure.copies */
static cf_status folded_turn(const where *w, node *n, sgroup *sg)
{
  cf_status st;
  sg->tn0 = sg->rotation ? get(n, "turn") : NULL, sg->al = sg->rotation ? get(n, "alpha") : NULL;
  if (sg->al) {
    where wa;
    sub(w, "alpha", &wa);
    if ((st = number(&wa, sg->al, &sg->alpha)) != CF_OK) return st;
    if (sg->tn0)
      return fail(w->c, sg->al, w->path, CF_EINVAL, "structure.turn and structure.alpha both set the folded turn; expected one");
    if (!sg->cp)
      return fail(w->c, sg->al, w->path, CF_EINVAL, "structure.alpha makes an open fan of cells; expected structure.copies too");
    sg->tn0 = sg->al; /* an open fan: no order */
  } else if (sg->tn0) {
    where wt;
    sub(w, "turn", &wt);
    if ((st = number(&wt, sg->tn0, &sg->turn)) != CF_OK) return st;
    if (!(sg->turn > 0 && sg->turn < 2 * CF_PI))
      return fail(w->c, sg->tn0, wt.path, CF_EINVAL, "%s = %g; expected the folded cells' turn about the axis in (0, 2 pi)",
                  wt.path, sg->turn);
    if (!sg->cp)
      return fail(w->c, sg->tn0, w->path, CF_EINVAL, "structure.turn makes an open fan of cells; expected structure.copies "
                  "too");
  }
  return CF_OK;
}

/* structure.order (a circle group, a rotation without a turn): the cells around, 2..10000; the
 * copies default to it and do not exceed it */
static cf_status circle_order(const where *w, node *n, cf_problem *p, sgroup *sg)
{
  if (!(sg->circle || (sg->rotation && !sg->tn0))) return CF_OK;
  cf_status st;
  node *on;
  where wo;
  if ((st = req_number(w, n, "order", &on, &wo, &sg->order)) != CF_OK) return st;
  if (!(sg->order >= 2 && sg->order <= 10000 && sg->order == floor(sg->order)))
    return fail(w->c, on, wo.path, CF_EINVAL, "%s = %g; expected a whole number of cells around, 2..10000", wo.path,
                sg->order);
  if (!sg->cp) p->copies[0] = (int)sg->order;
  if (p->copies[0] > (int)sg->order)
    return fail(w->c, sg->cp ? sg->cp : on, w->path, CF_EINVAL, "%d copies around a circle group of order %d: the cells "
                "would overlap; expected at most %d", p->copies[0], (int)sg->order, (int)sg->order);
  return CF_OK;
}

/* structure.eta (a conformal group): the dilatation, > 0 and != 1 */
static cf_status dilatation(const where *w, node *n, sgroup *sg)
{
  if (!sg->conformal) return CF_OK;
  cf_status st;
  node *en;
  where we;
  if ((st = req_number(w, n, "eta", &en, &we, &sg->eta)) != CF_OK) return st;
  if (!(sg->eta > 0) || !(fabs(sg->eta - 1) > 1e-9))
    return fail(w->c, en, we.path, CF_EINVAL, "%s = %g; expected a dilatation eta > 0, eta != 1", we.path, sg->eta);
  return CF_OK;
}

/* structure.copy_thickness (conformal, rotation): the dilated copies' thickness, scaled or uniform;
 * conformal copies default to the scaling law, a rotation cell's rings to one sheet (every ring
 * stores the same energy) */
static cf_status copy_thickness(const where *w, node *n, sgroup *sg)
{
  if (!(sg->conformal || sg->rotation)) return CF_OK;
  node *ct = get(n, "copy_thickness");
  sg->scaled = sg->conformal;
  if (!ct) return CF_OK;
  where wt;
  sub(w, "copy_thickness", &wt);
  if (ct->kind != N_SCALAR || (strcmp(ct->text, "scaled") != 0 && strcmp(ct->text, "uniform") != 0))
    return fail(w->c, ct, wt.path, CF_EINVAL, "%s = \"%s\"; expected scaled (copy q is eta^q thick: the elasticity "
                "scaling law) or uniform (one sheet); default %s", wt.path, ct->kind == N_SCALAR ? ct->text : "?",
                sg->conformal ? "scaled" : "uniform");
  sg->scaled = strcmp(ct->text, "scaled") == 0;
  return CF_OK;
}

/* the folded turn set once, and no key the group does not take */
static cf_status group_keys(const where *w, node *n, const sgroup *sg)
{
  if (sg->rotation && sg->tn0 && get(n, "order"))
    return fail(w->c, sg->tn0, w->path, CF_EINVAL, "structure.%s and structure.order both set the folded turn; expected one",
                sg->al ? "alpha" : "turn");
  return no_unknown(w, n, sg->rotation ? "group, copies, order, turn, alpha, copy_thickness, cell"
                          : sg->circle  ? "group, copies, order, cell"
                          : sg->conformal ? "group, copies, eta, copy_thickness, cell"
                                          : "group, copies, cell");
}

/* structure.cell, a mapping: the cell (p's from here on) with the material and the tiles' own
 * thickness [h1, h2] */
static cf_status new_cell(const where *wcell, node *cl, cf_problem *p, cf_tcell **out)
{
  cf_status st;
  if ((st = need_map(wcell, cl)) != CF_OK) return st;
  cf_tcell *c = calloc(1, sizeof *c);
  if (!c) return CF_ENOMEM;
  cf_tcell_opts_default(c);
  p->structure = c; /* freed by cf_problem_clear from here on */
  *out = c;
  c->modulus = p->modulus;
  c->thickness = p->thickness;
  node *thn = get(cl, "thickness");
  if (thn) {
    where wth;
    sub(wcell, "thickness", &wth);
    if ((st = vec(&wth, thn, 2, c->htile)) != CF_OK) return st;
    if (!(c->htile[0] > 0) || !(c->htile[1] > 0))
      return fail(wcell->c, thn, wth.path, CF_EINVAL, "%s = [%g, %g]; expected the two tiles' thickness > 0", wth.path,
                  c->htile[0], c->htile[1]);
  }
  return CF_OK;
}

/* the cell's s (the node sn): [s1, s2], s1 < s2 */
static cf_status cell_span(const where *wcell, node *sn, cf_tcell *c)
{
  cf_status st;
  double sv[2];
  where ws;
  sub(wcell, "s", &ws);
  if ((st = vec(&ws, sn, 2, sv)) != CF_OK) return st;
  if (!(sv[0] < sv[1])) return fail(wcell->c, sn, ws.path, CF_EINVAL, "%s = [%g, %g]; expected s1 < s2", ws.path, sv[0], sv[1]);
  c->s1 = sv[0], c->s2 = sv[1];
  return CF_OK;
}

/* the cell's crease (the node cr): {x, y}, functions of s and t */
static cf_status cell_crease(const where *wcell, node *cr, cf_tcell *c)
{
  cf_status st;
  where wcr;
  sub(wcell, "crease", &wcr);
  if ((st = need_map(&wcr, cr)) != CF_OK) return st;
  if ((st = req_field(&wcr, cr, "x", "st", &c->X)) != CF_OK) return st;
  if ((st = req_field(&wcr, cr, "y", "st", &c->Y)) != CF_OK) return st;
  return no_unknown(&wcr, cr, "x, y");
}

/* a rotation cell's sheet_angle, in (0, 2 pi), and branch: folded (default) or unfolded */
static cf_status rotation_options(const where *wcell, node *cl, cf_tcell *c)
{
  cf_status st;
  node *an, *bn;
  if ((an = get(cl, "sheet_angle"))) {
    where wa;
    sub(wcell, "sheet_angle", &wa);
    if ((st = number(&wa, an, &c->sheet_angle)) != CF_OK) return st;
    if (!(c->sheet_angle > 0 && c->sheet_angle < 2 * CF_PI))
      return fail(wcell->c, an, wa.path, CF_EINVAL, "%s = %g; expected the cell's angle on the sheet in (0, 2 pi) (default "
                  "2 pi/order: a full disc)", wa.path, c->sheet_angle);
  }
  if ((bn = get(cl, "branch"))) {
    where wb;
    sub(wcell, "branch", &wb);
    if (bn->kind != N_SCALAR || (strcmp(bn->text, "folded") != 0 && strcmp(bn->text, "unfolded") != 0))
      return fail(wcell->c, bn, wb.path, CF_EINVAL, "%s = \"%s\"; expected folded (default) or unfolded (the root of the "
                  "folding condition continuous with the flat sheet)", wb.path, bn->kind == N_SCALAR ? bn->text : "?");
    c->branch_unfolded = strcmp(bn->text, "unfolded") == 0;
  }
  return CF_OK;
}

/* a rotation cell: {s, crease: {x, y} (on the sheet, around the centre), rulings: [r1, r2],
 * sheet_angle, branch}; an open fan needs its cells' angle on the sheet */
static cf_status rotation_cell(const where *wcell, node *cl, const sgroup *sg, cf_tcell *c)
{
  c->kind = CF_CELL_ROTATION;
  c->order = (int)sg->order;
  c->scaled = sg->scaled;
  c->turn = sg->turn;
  c->use_alpha = sg->al != NULL;
  c->alpha_in = sg->alpha;
  cf_status st;
  node *sn, *cr, *ru;
  if ((st = req(wcell, cl, "s", &sn)) != CF_OK || (st = req(wcell, cl, "crease", &cr)) != CF_OK ||
      (st = req(wcell, cl, "rulings", &ru)) != CF_OK)
    return st;
  where wr;
  sub(wcell, "rulings", &wr);
  if ((st = cell_span(wcell, sn, c)) != CF_OK || (st = cell_crease(wcell, cr, c)) != CF_OK ||
      (st = vec(&wr, ru, 2, c->rulings)) != CF_OK || (st = rotation_options(wcell, cl, c)) != CF_OK)
    return st;
  if ((c->turn > 0 || c->use_alpha) && !(c->sheet_angle > 0))
    return fail(wcell->c, cl, wcell->path, CF_EINVAL, "structure.%s makes an open fan of cells; expected its cells' angle on "
                "the sheet too (structure.cell.sheet_angle)", c->use_alpha ? "alpha" : "turn");
  return no_unknown(wcell, cl, "s, crease, rulings, sheet_angle, branch, thickness");
}

/* a conformal cell's cut (the node of): {normal, at}, the plane's normal and its place on the
 * ruling from the apex (0) to the crease (1) or beyond */
static cf_status conformal_cut(const where *wcell, node *cl, node *of, cf_tcell *c)
{
  cf_status st;
  node *nn, *an;
  where wof;
  sub(wcell, "cut", &wof);
  if ((st = need_map(&wof, of)) != CF_OK || (st = req(&wof, of, "normal", &nn)) != CF_OK ||
      (st = req(&wof, of, "at", &an)) != CF_OK)
    return st;
  where wn, wa;
  sub(&wof, "normal", &wn);
  sub(&wof, "at", &wa);
  if ((st = vec(&wn, nn, 3, c->b0)) != CF_OK || (st = number(&wa, an, &c->a)) != CF_OK) return st;
  if (!(c->a > 0) || !(fabs(c->a - 1) > 1e-9))
    return fail(wcell->c, an, wa.path, CF_EINVAL, "%s = %g; expected the cut's place on the ruling from the apex (0) to the "
                "crease (1) or beyond: at > 0, at != 1", wa.path, c->a);
  if ((st = no_unknown(&wof, of, "normal, at")) != CF_OK) return st;
  return no_unknown(wcell, cl, "s, plane, crease, apex, cut, thickness");
}

/* a helical cell's cut b0 (the node of) and its closing [p*, q*] (whole numbers, not both 0) */
static cf_status helical_cut(const where *wcell, node *cl, node *of, cf_tcell *c)
{
  cf_status st;
  where wof;
  sub(wcell, "cut", &wof);
  if ((st = vec(&wof, of, 3, c->b0)) != CF_OK) return st;
  node *cn2 = get(cl, "close");
  if (cn2) {
    where wcl;
    sub(wcell, "close", &wcl);
    double pq[2];
    if ((st = vec(&wcl, cn2, 2, pq)) != CF_OK) return st;
    if (pq[0] != floor(pq[0]) || pq[1] != floor(pq[1]) || (pq[0] == 0 && pq[1] == 0) || fabs(pq[0]) > 1000 ||
        fabs(pq[1]) > 1000)
      return fail(wcell->c, cn2, wcl.path, CF_EINVAL, "%s = [%g, %g]; expected whole numbers (p*, q*), not both 0, "
                  "|p*|, |q*| <= 1000", wcl.path, pq[0], pq[1]);
    c->close[0] = (int)pq[0], c->close[1] = (int)pq[1];
  }
  return no_unknown(wcell, cl, "s, plane, crease, ruling, cut, close, thickness");
}

/* a circle, helical or conformal cell: {s, plane: {origin, axes: [p1, p2]}, crease: {x, y},
 * ruling, offsets: [a, b]} (circle) or {..., ruling, cut: b0, close: [p*, q*]} (helical) or
 * {..., apex, cut: {normal, at}} (conformal) */
static cf_status curve_cell(const where *wcell, node *cl, const sgroup *sg, cf_tcell *c)
{
  c->kind = sg->circle ? CF_CELL_CIRCLE : sg->helical ? CF_CELL_HELICAL : CF_CELL_CONFORMAL;
  c->order = (int)sg->order;
  c->eta = sg->eta;
  c->scaled = sg->scaled;
  cf_status st;
  node *sn, *pl, *cr, *ru, *of;
  if ((st = req(wcell, cl, "s", &sn)) != CF_OK || (st = cell_span(wcell, sn, c)) != CF_OK) return st;
  if ((st = req(wcell, cl, "plane", &pl)) != CF_OK || (st = req(wcell, cl, "crease", &cr)) != CF_OK ||
      (st = req(wcell, cl, sg->conformal ? "apex" : "ruling", &ru)) != CF_OK ||
      (st = req(wcell, cl, sg->circle ? "offsets" : "cut", &of)) != CF_OK)
    return st;
  where wp, wr;
  sub(wcell, "plane", &wp);
  sub(wcell, sg->conformal ? "apex" : "ruling", &wr);
  if ((st = plane(&wp, pl, c->origin, c->p1, c->p2)) != CF_OK || (st = cell_crease(wcell, cr, c)) != CF_OK ||
      (st = vec(&wr, ru, 3, sg->conformal ? c->apex : c->t1)) != CF_OK)
    return st;
  if (sg->conformal) return conformal_cut(wcell, cl, of, c);
  if (sg->helical) return helical_cut(wcell, cl, of, c);
  where wof;
  sub(wcell, "offsets", &wof);
  double ab[2];
  if ((st = vec(&wof, of, 2, ab)) != CF_OK) return st;
  c->a = ab[0], c->b = ab[1];
  return no_unknown(wcell, cl, "s, plane, crease, ruling, offsets, thickness");
}

/* a translation cell's tile k: tile1 {ruling, reference, length, angle: phi1(s, t)} or tile2
 * {ruling, reference, length, angle_start} */
static cf_status translation_tile(const where *wcell, node *cl, int k, cf_tcell *c)
{
  const char *name = k ? "tile2" : "tile1";
  cf_status st;
  node *tn;
  if ((st = req(wcell, cl, name, &tn)) != CF_OK) return st;
  where wt;
  sub(wcell, name, &wt);
  if ((st = need_map(&wt, tn)) != CF_OK) return st;
  node *rn, *un, *ln;
  if ((st = req(&wt, tn, "ruling", &rn)) != CF_OK || (st = req(&wt, tn, "reference", &un)) != CF_OK ||
      (st = req(&wt, tn, "length", &ln)) != CF_OK)
    return st;
  where wr, wu, wl;
  sub(&wt, "ruling", &wr);
  sub(&wt, "reference", &wu);
  sub(&wt, "length", &wl);
  if ((st = vec(&wr, rn, 3, k ? c->t2 : c->t1)) != CF_OK || (st = vec(&wu, un, 3, k ? c->u2 : c->u1)) != CF_OK) return st;
  double L;
  if ((st = number(&wl, ln, &L)) != CF_OK) return st;
  if (!(L > 0)) return fail(wcell->c, ln, wl.path, CF_EINVAL, "%s = %g; expected a ruling length > 0", wl.path, L);
  if (k) c->v2 = L;
  else c->v1 = L;
  if (k == 0) {
    if ((st = req_field(&wt, tn, "angle", "st", &c->phi1)) != CF_OK) return st;
    return no_unknown(&wt, tn, "ruling, reference, length, angle");
  }
  node *an;
  where wa;
  if ((st = req_number(&wt, tn, "angle_start", &an, &wa, &c->phi2_start)) != CF_OK) return st;
  return no_unknown(&wt, tn, "ruling, reference, length, angle_start");
}

/* a translation cell: {s, start, tile1, tile2} */
static cf_status translation_cell(const where *wcell, node *cl, cf_tcell *c)
{
  cf_status st;
  node *sn;
  if ((st = req(wcell, cl, "s", &sn)) != CF_OK || (st = cell_span(wcell, sn, c)) != CF_OK) return st;
  if ((st = opt_vec(wcell, cl, "start", 3, c->y_start)) != CF_OK) return st;
  for (int k = 0; k < 2; k++)
    if ((st = translation_tile(wcell, cl, k, c)) != CF_OK) return st;
  return no_unknown(wcell, cl, "s, start, tile1, tile2, thickness");
}

/* structure: {group: translation, copies: [N1, N2], cell: {s, tile1: {...}, tile2: {...}, start}} */
static cf_status structure(const where *w, node *n, cf_problem *p)
{
  cf_status st = need_map(w, n);
  if (st != CF_OK) return st;
  node *g, *cl;
  if ((st = req(w, n, "group", &g)) != CF_OK || (st = req(w, n, "cell", &cl)) != CF_OK) return st;
  sgroup sg = {.scaled = 1};
  if ((st = group_kind(w, g, &sg)) != CF_OK || (st = structure_copies(w, n, p, &sg)) != CF_OK ||
      (st = folded_turn(w, n, &sg)) != CF_OK || (st = circle_order(w, n, p, &sg)) != CF_OK ||
      (st = dilatation(w, n, &sg)) != CF_OK || (st = copy_thickness(w, n, &sg)) != CF_OK ||
      (st = group_keys(w, n, &sg)) != CF_OK)
    return st;
  where wcell;
  sub(w, "cell", &wcell);
  cf_tcell *c;
  if ((st = new_cell(&wcell, cl, p, &c)) != CF_OK) return st;
  if (sg.rotation) return rotation_cell(&wcell, cl, &sg, c);
  if (sg.circle || sg.helical || sg.conformal) return curve_cell(&wcell, cl, &sg, c);
  return translation_cell(&wcell, cl, c);
}

/* parameters: {name: number, ...}: names every expression of the file may use (identifiers, not
 * a variable s, t, u, x, y, a function or a constant) */
static cf_status parameters(const where *w, node *n, cf_parameters *prm)
{
  cf_status st = need_map(w, n);
  if (st != CF_OK) return st;
  if (n->n > CF_MAX_PARAMETERS)
    return fail(w->c, n, w->path, CF_EINVAL, "%s has %zu parameters; expected at most %d", w->path, n->n, CF_MAX_PARAMETERS);
  for (size_t i = 0; i < n->n; i++) {
    const char *name = n->keys[i];
    where wk;
    sub(w, name, &wk);
    size_t L = strlen(name);
    int ok = L > 0 && L < sizeof prm->name[0] && (isalpha((unsigned char)name[0]) || name[0] == '_');
    for (size_t k = 0; ok && k < L; k++) ok = isalnum((unsigned char)name[k]) || name[k] == '_';
    if (!ok)
      return fail(w->c, n->vals[i], wk.path, CF_EINVAL, "parameter name \"%s\"; expected an identifier (letters, digits, "
                  "_; not starting with a digit; at most %zu characters)", name, sizeof prm->name[0] - 1);
    if ((L == 1 && strchr("stuxy", name[0])) || cf_expr_reserved(name))
      return fail(w->c, n->vals[i], wk.path, CF_EINVAL, "parameter name \"%s\" is taken by %s; expected another name", name,
                  L == 1 ? "a variable of the expressions (s, t, u, x, y)" : "a function or constant of the expressions");
    if ((st = number(&wk, n->vals[i], &prm->value[prm->n])) != CF_OK) return st;
    strcpy(prm->name[prm->n], name);
    prm->n++;
  }
  return CF_OK;
}

/* A flat sheet's reference crease {kappa0 | gamma, start, heading | heading_deg} (crease.reference,
 * tiles.right.reference); start and heading keep their values when not given */
static cf_status reference(const where *wr, node *rn, cf_field **kappa0, cf_field **gamma, double start[2],
                           double *heading, int *got_start, int *got_heading)
{
  cf_status st = need_map(wr, rn);
  if (st != CF_OK) return st;
  node *k0 = get(rn, "kappa0"), *gm = get(rn, "gamma");
  if (!k0 == !gm)
    return fail(wr->c, rn, wr->path, CF_EINVAL, "\"%s\" needs exactly one of kappa0 (folding a given "
                "sheet) and gamma (design mode)", wr->path);
  where wk;
  sub(wr, k0 ? "kappa0" : "gamma", &wk);
  /* kappa0 and gamma describe the flat sheet: functions of s only */
  if ((st = field(&wk, k0 ? k0 : gm, "s", k0 ? kappa0 : gamma)) != CF_OK) return st;
  if ((st = opt_vec(wr, rn, "start", 2, start)) != CF_OK) return st;
  node *hdn = get(rn, "heading_deg"), *hrn = get(rn, "heading");
  if (got_start) *got_start = get(rn, "start") != NULL;
  if (got_heading) *got_heading = hdn || hrn;
  if (hdn && hrn) return fail(wr->c, hrn, wr->path, CF_EINVAL, "both heading and heading_deg given; expected one");
  double hdeg = 0, hrad = *heading;
  if ((st = opt_number(wr, rn, "heading_deg", &hdeg, -1e6, 1e6, 0)) != CF_OK) return st;
  if ((st = opt_number(wr, rn, "heading", &hrad, -1e6, 1e6, 0)) != CF_OK) return st;
  *heading = hdn ? hdeg * CF_PI / 180.0 : hrad;
  return no_unknown(wr, rn, "kappa0, gamma, start, heading_deg, heading");
}

static cf_status build(ctx *c, node *root, cf_problem *p)
{
  where w = {c, ""};
  cf_status st = need_map(&w, root);
  if (st != CF_OK) return st;
  node *prn = get(root, "parameters");
  if (prn) {
    where wp;
    sub(&w, "parameters", &wp);
    if ((st = parameters(&wp, prn, &p->params)) != CF_OK) return st;
  }
  c->prm = &p->params;
  double h = 1.0;
  node *m = get(root, "material");
  if (m) {
    where wm;
    sub(&w, "material", &wm);
    if ((st = need_map(&wm, m)) != CF_OK) return st;
    double E = -1, nu = 0;
    node *mod = get(m, "modulus"), *young = get(m, "young");
    if (mod && young) return fail(c, young, wm.path, CF_EINVAL, "both modulus and young given; expected "
                                  "the plate modulus, or Young's modulus with poisson");
    if ((st = opt_number(&wm, m, "modulus", &p->modulus, 0, INFINITY, 1)) != CF_OK) return st;
    if ((st = opt_number(&wm, m, "young", &E, 0, INFINITY, 1)) != CF_OK) return st;
    if ((st = opt_number(&wm, m, "poisson", &nu, -1, 0.5, 1)) != CF_OK) return st;
    if (young) {
      p->modulus = E / (1 - nu * nu); /* Em = 2 mu + lambda mu/(mu + lambda/2) */
      p->young = E;
      p->poisson = nu;
    }
    if ((st = opt_number(&wm, m, "thickness", &h, 0, INFINITY, 1)) != CF_OK) return st;
    if ((st = no_unknown(&wm, m, "modulus, young, poisson, thickness")) != CF_OK) return st;
  }
  p->thickness = h;
  node *vn = get(root, "vertex");
  if (vn) {
    if (get(root, "crease") || get(root, "tiles") || get(root, "structure"))
      return fail(c, vn, "vertex", CF_EINVAL, "a vertex with crease/tiles or a structure; expected one of them: a vertex "
                  "builds its own creases and tiles");
    where wvn;
    sub(&w, "vertex", &wvn);
    if ((st = vertex_section(&wvn, vn, p)) != CF_OK) return st;
    if ((st = opt_number(&w, root, "t", &p->t, -1e300, 1e300, 0)) != CF_OK) return st;
    p->vertex->t = p->t;
    return no_unknown(&w, root, "parameters, material, vertex, t");
  }
  node *stn = get(root, "structure");
  if (stn) {
    if (get(root, "crease") || get(root, "tiles"))
      return fail(c, stn, "structure", CF_EINVAL, "both structure and crease/tiles given; expected one: a structure "
                  "builds its own creases and tiles");
    where wsn;
    sub(&w, "structure", &wsn);
    if ((st = structure(&wsn, stn, p)) != CF_OK) return st;
    if ((st = opt_number(&w, root, "t", &p->t, -1e300, 1e300, 0)) != CF_OK) return st;
    p->structure->t = p->t;
    return no_unknown(&w, root, "parameters, material, structure, t");
  }
  node *cn;
  if ((st = req(&w, root, "crease", &cn)) != CF_OK) return st;
  where wc;
  sub(&w, "crease", &wc);
  if ((st = need_map(&wc, cn)) != CF_OK) return st;
  cf_crease *cr = &p->crease;
  node *sn;
  if ((st = req(&wc, cn, "s", &sn)) != CF_OK) return st;
  double sv[2];
  where wsv;
  sub(&wc, "s", &wsv);
  if ((st = vec(&wsv, sn, 2, sv)) != CF_OK) return st;
  if (!(sv[0] < sv[1]))
    return fail(c, sn, wsv.path, CF_EINVAL, "arc-length interval [%g, %g]; expected s1 < s2", sv[0], sv[1]);
  if (!(sv[1] - sv[0] <= CF_CREASE_MAX_LENGTH))
    return fail(c, sn, wsv.path, CF_EINVAL, "arc-length interval [%g, %g] is %g long; expected at most %g (the reference "
                "crease is tabulated on panels of 1/8)", sv[0], sv[1], sv[1] - sv[0], CF_CREASE_MAX_LENGTH);
  cr->s1 = sv[0];
  cr->s2 = sv[1];
  node *rn, *fn;
  if ((st = req(&wc, cn, "reference", &rn)) != CF_OK) return st;
  where wr, wf;
  sub(&wc, "reference", &wr);
  cr->start[0] = cr->start[1] = 0; /* default x0(s1): the origin */
  cr->heading = 0;
  if ((st = reference(&wr, rn, &cr->kappa0, &cr->gamma, cr->start, &cr->heading, NULL, NULL)) != CF_OK) return st;
  double hd = cr->heading;

  if ((st = req(&wc, cn, "folded", &fn)) != CF_OK) return st;
  sub(&wc, "folded", &wf);
  if ((st = need_map(&wf, fn)) != CF_OK) return st;
  if ((st = req_field(&wf, fn, "kappa", "st", &cr->kappa)) != CF_OK) return st;
  if ((st = req_field(&wf, fn, "tau", "st", &cr->tau)) != CF_OK) return st;
  /* default initial frame: the flat state's, so that y0 = x0 when the sheet is flat */
  cr->y_start[0] = cr->start[0];
  cr->y_start[1] = cr->start[1];
  cr->y_start[2] = 0;
  double T[3] = {cos(hd), sin(hd), 0}, P[3] = {-sin(hd), cos(hd), 0};
  if ((st = opt_vec(&wf, fn, "start", 3, cr->y_start)) != CF_OK) return st;
  node *tn = get(fn, "tangent"), *pn = get(fn, "normal");
  if ((st = opt_vec(&wf, fn, "tangent", 3, T)) != CF_OK) return st;
  if ((st = opt_vec(&wf, fn, "normal", 3, P)) != CF_OK) return st;
  if ((st = no_unknown(&wf, fn, "kappa, tau, start, tangent, normal")) != CF_OK) return st;
  double nT = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]);
  double nP = sqrt(P[0] * P[0] + P[1] * P[1] + P[2] * P[2]);
  double dot = T[0] * P[0] + T[1] * P[1] + T[2] * P[2];
  if (!(nT > 0) || !(nP > 0) || fabs(dot) > 1e-9 * nT * nP)
    return fail(c, pn ? pn : (tn ? tn : fn), wf.path, CF_EINVAL, "the initial frame (tangent, normal) is "
                "not orthogonal or has a zero vector; expected two orthogonal nonzero vectors");
  for (int i = 0; i < 3; i++) {
    cr->frame_T[i] = T[i] / nT;
    cr->frame_p[i] = P[i] / nP;
  }
  if ((st = no_unknown(&wc, cn, "s, reference, folded")) != CF_OK) return st;

  node *tl;
  if ((st = req(&w, root, "tiles", &tl)) != CF_OK) return st;
  where wt;
  sub(&w, "tiles", &wt);
  if ((st = need_map(&wt, tl)) != CF_OK) return st;
  const char *names[2] = {"left", "right"};
  for (int i = 0; i < 2; i++) {
    node *tn2;
    if ((st = req(&wt, tl, names[i], &tn2)) != CF_OK) return st;
    where wi;
    sub(&wt, names[i], &wi);
    node *ref = tn2->kind == N_MAP ? get(tn2, "reference") : NULL;
    if (ref && i == 0)
      return fail(c, ref, "tiles.left.reference", CF_EINVAL, "the left tile's sheet is crease.reference; expected "
                  "tiles.right.reference for the right tile's own sheet");
    if (ref) {
      /* the right tile's own flat sheet (two sheets joined at the crease, paper Fig. general_case);
       * x0(s1) and heading default to crease.reference's */
      where wref;
      sub(&wi, "reference", &wref);
      cr->right.start[0] = cr->start[0], cr->right.start[1] = cr->start[1], cr->right.heading = cr->heading;
      if ((st = reference(&wref, ref, &cr->right.kappa0, &cr->right.gamma, cr->right.start, &cr->right.heading,
                          &cr->right.own_start, &cr->right.own_heading)) != CF_OK)
        return st;
    }
    if ((st = tile(&wi, tn2, &p->tile[i], h, p->crease.s1, p->crease.s2,
                   i ? "boundary, thickness, reference" : "boundary, thickness")) != CF_OK)
      return st;
  }
  if ((st = no_unknown(&wt, tl, "left, right")) != CF_OK) return st;

  node *bn = get(root, "branch");
  if (bn) {
    where wb;
    sub(&w, "branch", &wb);
    int two = cf_crease_two_sheets(cr), found = -1;
    for (int b = 0; b < 4 && bn->kind == N_SCALAR; b++)
      if (strcmp(bn->text, cf_branch_name((cf_branch)b)) == 0) found = b;
    if (found < 0)
      return fail(c, bn, wb.path, CF_EINVAL, "branch \"%s\"; expected A or B%s",
                  bn->kind == N_SCALAR ? bn->text : "(not a value)", two ? " (or AB, BA: each tile's letter)" : "");
    if ((found == CF_BRANCH_AB || found == CF_BRANCH_BA) && !two)
      return fail(c, bn, wb.path, CF_EINVAL, "branch %s puts the tiles on one surface of one sheet (no fold); expected A or "
                  "B, or a second sheet (tiles.right.reference) for the mixed branches", bn->text);
    p->branch = (cf_branch)found;
  }
  if ((st = opt_number(&w, root, "t", &p->t, -1e300, 1e300, 0)) != CF_OK) return st;

  node *qn = get(root, "quadrature");
  if (qn) {
    where wq;
    sub(&w, "quadrature", &wq);
    if ((st = need_map(&wq, qn)) != CF_OK) return st;
    node *mn = get(qn, "method");
    if (mn) {
      if (mn->kind != N_SCALAR || (strcmp(mn->text, "gauss") && strcmp(mn->text, "adaptive") && strcmp(mn->text, "cvodes")))
        return fail(c, mn, wq.path, CF_EINVAL, "quadrature method \"%s\"; expected gauss, adaptive or cvodes",
                    mn->kind == N_SCALAR ? mn->text : "(not a value)");
      p->quad.method = strcmp(mn->text, "gauss") == 0 ? CF_QUAD_GAUSS
                       : strcmp(mn->text, "adaptive") == 0 ? CF_QUAD_ADAPTIVE : CF_QUAD_CVODES;
    }
    double nodes = p->quad.nodes, mp = p->quad.max_panels, ks = p->quad.kink_samples;
    if ((st = opt_number(&wq, qn, "nodes", &nodes, 2, 64, 0)) != CF_OK) return st;
    if ((st = opt_number(&wq, qn, "rtol", &p->quad.rtol, 0, 1, 1)) != CF_OK) return st;
    if ((st = opt_number(&wq, qn, "atol", &p->quad.atol, 0, INFINITY, 1)) != CF_OK) return st;
    if ((st = opt_number(&wq, qn, "max_panels", &mp, 1, 1e6, 0)) != CF_OK) return st;
    if ((st = opt_number(&wq, qn, "kink_samples", &ks, 2, 256, 0)) != CF_OK) return st;
    p->quad.nodes = (int)nodes;
    p->quad.max_panels = (int)mp;
    p->quad.kink_samples = (int)ks;
    if ((st = no_unknown(&wq, qn, "method, nodes, rtol, atol, max_panels, kink_samples")) != CF_OK) return st;
  }
  node *frn = get(root, "frame");
  if (frn) {
    where wq;
    sub(&w, "frame", &wq);
    if ((st = need_map(&wq, frn)) != CF_OK) return st;
    node *mn = get(frn, "method");
    if (mn) {
      const char *ms[4] = {"auto", "helix", "cvodes", "magnus"};
      int found = -1;
      for (int i = 0; i < 4; i++)
        if (mn->kind == N_SCALAR && strcmp(mn->text, ms[i]) == 0) found = i;
      if (found < 0)
        return fail(c, mn, wq.path, CF_EINVAL, "frame method \"%s\"; expected auto, helix, cvodes or magnus",
                    mn->kind == N_SCALAR ? mn->text : "(not a value)");
      p->frame.method = (cf_frame_method)found;
    }
    double ms = (double)p->frame.max_steps;
    if ((st = opt_number(&wq, frn, "rtol", &p->frame.rtol, 0, 1, 1)) != CF_OK) return st;
    if ((st = opt_number(&wq, frn, "atol", &p->frame.atol, 0, INFINITY, 1)) != CF_OK) return st;
    if ((st = opt_number(&wq, frn, "max_steps", &ms, 1, 1e9, 0)) != CF_OK) return st;
    if ((st = opt_number(&wq, frn, "step", &p->frame.magnus_h, 0, INFINITY, 1)) != CF_OK) return st;
    p->frame.max_steps = (long)ms;
    if ((st = no_unknown(&wq, frn, "method, rtol, atol, max_steps, step")) != CF_OK) return st;
    if (p->frame.method == CF_FRAME_HELIX &&
        !(cf_field_is_const_in_s(cr->kappa) && cf_field_is_const_in_s(cr->tau)))
      return fail(c, mn, wq.path, CF_EINVAL, "frame method helix needs constant kappa and tau; "
                  "expected auto, cvodes or magnus for this crease");
  }
  return no_unknown(&w, root, "parameters, material, crease, tiles, branch, t, quadrature, frame");
}

cf_status cf_problem_parse(const char *text, size_t len, const char *name, const char *const *sets,
                           size_t nsets, cf_problem *p, cf_diag *d)
{
  if (d) memset(d, 0, sizeof *d);
  cf_problem_init(p);
  ctx c = {d, name ? name : "(input)", 0, NULL};
  cf_status st = CF_OK;
  node *root = parse_yaml(&c, text, len, &st);
  if (!root) return st;
  for (size_t i = 0; i < nsets && st == CF_OK; i++) st = apply_set(&c, root, sets[i]);
  if (st == CF_OK) st = build(&c, root, p);
  node_free(root);
  if (st != CF_OK) cf_problem_clear(p);
  return st;
}

cf_status cf_problem_read(const char *path, char **text, size_t *len_out, cf_diag *d)
{
  if (d) memset(d, 0, sizeof *d);
  *text = NULL;
  *len_out = 0;
  FILE *f = fopen(path, "rb");
  if (!f) {
    if (d) {
      snprintf(d->file, sizeof d->file, "%s", path);
      snprintf(d->msg, sizeof d->msg, "cannot open: %s; expected a readable YAML problem file",
               strerror(errno));
    }
    return CF_EIO;
  }
  size_t cap = 4096, len = 0;
  char *buf = malloc(cap + 1);
  while (buf) {
    size_t r = fread(buf + len, 1, cap - len, f);
    len += r;
    if (r == 0) break;
    if (len == cap) {
      if (cap > (64u << 20)) break; /* 64 MiB: not a problem file */
      char *nb = realloc(buf, cap * 2 + 1);
      if (!nb) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = nb;
      cap *= 2;
    }
  }
  int rerr = ferror(f);
  fclose(f);
  if (!buf) return CF_ENOMEM;
  if (rerr || len >= (64u << 20)) {
    free(buf);
    if (d) {
      snprintf(d->file, sizeof d->file, "%s", path);
      snprintf(d->msg, sizeof d->msg, "cannot read the file (error or larger than 64 MiB)");
    }
    return CF_EIO;
  }
  buf[len] = 0;
  *text = buf;
  *len_out = len;
  return CF_OK;
}

cf_status cf_problem_load(const char *path, const char *const *sets, size_t nsets, cf_problem *p,
                          cf_diag *d)
{
  cf_problem_init(p);
  char *buf;
  size_t len;
  cf_status rs = cf_problem_read(path, &buf, &len, d);
  if (rs != CF_OK) return rs;
  cf_status st = cf_problem_parse(buf, len, path, sets, nsets, p, d);
  free(buf);
  return st;
}
