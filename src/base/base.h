/* src/base: the base layer: status, number formatting, clocks, atomic files, small helpers.
 * Internal to the library (not installed); a module includes the header of its own layer, which
 * includes those of the layers below. */
#ifndef CF_BASE_INTERNAL_H
#define CF_BASE_INTERNAL_H

#include "curvefold/status.h"
#include "curvefold/atomic.h"
#include <stdio.h>
#include <math.h>
#include <sys/types.h>
#include <string.h>

/* atomic.c: a temporary file next to `path`, renamed over it by commit when ok (else removed). */
FILE *cf_atomic_open(const char *path, char **tmpname);
/* the process's umask (read once; nothing in the library changes it) */
mode_t cf_umask(void);
cf_status cf_atomic_commit(FILE *f, char *tmpname, const char *path, int ok);
/* cf_write_atomic and cf_atomic_commit without the fsync, for files their reader verifies whole
 * (atomic.c says when) */
cf_status cf_write_atomic_unsynced(const char *path, const char *data, size_t len);
cf_status cf_atomic_commit_unsynced(FILE *f, char *tmpname, const char *path, int ok);

/* fmt.c: exactly printf's "%.17g", faster; returns the length written (at most 25 + 1). */
int cf_fmt17(double v, char *out);

/* zip.c (the one file that includes zlib): a CRC-32 continued over n bytes (start from
 * cf_crc32_start()), and one zlib stream of n bytes (malloc'd into *out) */
unsigned long cf_crc32_start(void);
unsigned long cf_crc32(unsigned long crc, const void *data, size_t n);
cf_status cf_deflate(const void *in, size_t n, unsigned char **out, size_t *outn);
/* one zlib stream given piece by piece (put: -1 once out of memory, and after; finish: the whole
 * stream, malloc'd, or CF_ENOMEM; either way the stream is gone) */
typedef struct cf_zstream cf_zstream;
cf_zstream *cf_zstream_open(int level);
int cf_zstream_put(cf_zstream *s, const void *in, size_t n);
cf_status cf_zstream_finish(cf_zstream *s, unsigned char **out, size_t *outn);

/* clock.c: seconds on the monotonic clock, for the timings reports print */
double cf_now_s(void);

/* 3-vectors: the one definition of the products (the orbit layer's geometry) */
static inline double cf_dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double cf_norm3(const double a[3]) { return sqrt(cf_dot3(a, a)); }
/* c = a x b (c may alias a or b) */
static inline void cf_cross3(const double a[3], const double b[3], double c[3])
{
  double r[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  memcpy(c, r, sizeof r);
}

#define CF_PI 3.14159265358979323846

static inline double cf_sq(double x) { return x * x; }

/* Copy a string, cut to the buffer (messages and labels only). */
static inline void cf_copy_str(char *dst, size_t cap, const char *src)
{
  size_t n = strlen(src);
  if (n >= cap) n = cap - 1;
  memcpy(dst, src, n);
  dst[n] = 0;
}

#endif
