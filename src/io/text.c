/* Helpers of the writers: a growable text buffer written atomically, JSON strings, and the
 * commit of a picture that gnuplot wrote under a temporary name. */
#include "io/io.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

void cf_bp(cf_buf *o, const char *fmt, ...)
{
  if (o->bad) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(o->b ? o->b + o->n : NULL, o->b ? o->cap - o->n : 0, fmt, ap);
    va_end(ap);
    if (k < 0) {
      o->bad = 1;
      return;
    }
    if (o->b && o->n + (size_t)k < o->cap) {
      o->n += (size_t)k;
      return;
    }
    size_t nc = o->cap ? o->cap * 2 : 65536;
    while (nc < o->n + (size_t)k + 1) nc *= 2;
    char *nb = realloc(o->b, nc);
    if (!nb) {
      o->bad = 1;
      return;
    }
    o->b = nb;
    o->cap = nc;
  }
}

cf_status cf_buf_finish(cf_buf *o, const char *path)
{
  cf_status st = o->bad ? CF_ENOMEM : cf_write_atomic(path, o->b, o->n);
  free(o->b);
  return st;
}
/* ---------------------------------------------------------------- scans */
/* the length of the valid UTF-8 sequence at s (1..4; 0: not one: a stray continuation byte, a
 * truncated or overlong sequence, a surrogate, beyond U+10FFFF) */
static size_t utf8_len(const unsigned char *s)
{
  unsigned c = s[0];
  size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
  if (n <= 1) return n;
  unsigned long cp = c & (0x7fu >> n);
  for (size_t k = 1; k < n; k++) {
    if ((s[k] & 0xc0) != 0x80) return 0;
    cp = cp << 6 | (s[k] & 0x3f);
  }
  static const unsigned long least[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < least[n] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return 0;
  return n;
}

char *cf_json_quote(const char *s)
{
  size_t n = s ? strlen(s) : 0;
  char *q = malloc(6 * n + 3), *w = q;
  if (!q) return NULL;
  *w++ = '"';
  const unsigned char *c = (const unsigned char *)(s ? s : "");
  while (*c) {
    size_t u = utf8_len(c);
    if (*c == '"' || *c == '\\') *w++ = '\\', *w++ = (char)*c++;
    else if (*c < 0x20 || *c == 0x7f) w += sprintf(w, "\\u%04x", *c++);
    else if (u == 0) w += sprintf(w, "\\u%04x", *c++); /* a byte that is no UTF-8: as the code point of its value */
    else {
      memcpy(w, c, u);
      w += u, c += u;
    }
  }
  *w++ = '"';
  *w = 0;
  return q;
}

void cf_json_str(FILE *f, const char *s)
{
  char *q = cf_json_quote(s);
  fputs(q ? q : "\"\"", f);
  free(q);
}


/* gnuplot writes to a temporary name that is renamed when it succeeded */
cf_status cf_plot_commit(const char *tmp, const char *final, cf_status st)
{
  /* gnuplot can exit 0 with an empty or cut picture (a full disk): only a whole PNG is kept */
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char iend[8] = {'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  if (st == CF_OK) {
    unsigned char head[8], tail[8];
    FILE *f = fopen(tmp, "rb");
    int whole = f && fread(head, 1, 8, f) == 8 && memcmp(head, sig, 8) == 0 && fseek(f, -8, SEEK_END) == 0 &&
                fread(tail, 1, 8, f) == 8 && memcmp(tail, iend, 8) == 0;
    if (f) fclose(f);
    if (whole && rename(tmp, final) == 0) return CF_OK;
  }
  unlink(tmp);
  return CF_EIO;
}

/* ascending doubles, for qsort */
int cf_cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* A string for a gnuplot script, as a double-quoted string in which every byte but letters, digits
 * and "/._-" is an octal escape \ooo.  gnuplot decodes the escapes after it has read the
 * command, so a quote, a backquote (command substitution), an @ (macro), a newline or a semicolon
 * in a name is only a character of it (checked with gnuplot 5.4: tests/test_hostile.sh runs the
 * injections).  Single quotes with a doubled quote are not enough: gnuplot 5.4 reads  and a
 * leading '' as several tokens.  A string quoted longer than CF_GPQ_LEN gives "" and sets q->bad:
 * the plot then fails on the empty name, and no script buffer is ever cut inside a name. */
#define CF_GPQ_LEN 1024
static int gp_plain(unsigned char c)
{
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '/' || c == '.' || c == '_' ||
         c == '-';
}

const char *cf_gpq_str(cf_gpq *q, const char *s)
{
  if (!s) s = "";
  size_t need = 3, k = 0;
  int esc = 0; /* gnuplot reads more than three octal digits: a digit after an escape is escaped too */
  for (const char *c = s; *c; c++) {
    int plain = gp_plain((unsigned char)*c) && !(esc && *c >= '0' && *c <= '9');
    need += plain ? 1 : 4;
    esc = !plain;
  }
  char *o = q->n < CF_GPQ_MAX && need <= CF_GPQ_LEN ? malloc(need) : NULL;
  if (!o) {
    q->bad = 1;
    return "\"\"";
  }
  o[k++] = '"';
  esc = 0;
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    int plain = gp_plain(c) && !(esc && c >= '0' && c <= '9');
    if (plain) o[k++] = (char)c;
    else k += (size_t)sprintf(o + k, "\\%03o", c);
    esc = !plain;
  }
  o[k++] = '"';
  o[k] = 0;
  q->s[q->n++] = o;
  return o;
}

void cf_gpq_free(cf_gpq *q)
{
  for (int i = 0; i < q->n; i++) free(q->s[i]);
  q->n = 0;
}
