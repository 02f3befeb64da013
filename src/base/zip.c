/* zlib, in one file: the CRC-32 of scan chunks (app/scan.c) and the compressed blocks of binary VTK
 * files (io/mesh_out.c) and of PNG pictures (io/raster.c). */
#include "base/base.h"

#include <stdint.h>
#include <stdlib.h>
#include <zlib.h>

unsigned long cf_crc32(unsigned long crc, const void *data, size_t n)
{
  const unsigned char *b = data;
  while (n > 0) { /* zlib takes lengths as uInt */
    uInt k = n > (1u << 30) ? (1u << 30) : (uInt)n;
    crc = crc32(crc, (const Bytef *)b, k);
    b += k;
    n -= k;
  }
  return crc;
}

unsigned long cf_crc32_start(void)
{
  return crc32(0L, Z_NULL, 0);
}

cf_status cf_deflate(const void *in, size_t n, unsigned char **out, size_t *outn)
{
  *out = NULL;
  *outn = 0;
  uLongf cap = compressBound((uLong)n);
  unsigned char *b = malloc(cap ? cap : 1);
  if (!b) return CF_ENOMEM;
  if (compress2(b, &cap, (const Bytef *)in, (uLong)n, 6) != Z_OK) {
    free(b);
    return CF_ENOMEM;
  }
  *out = b;
  *outn = cap;
  return CF_OK;
}

/* a zlib stream written piece by piece into a buffer that grows */
struct cf_zstream {
  z_stream z;
  unsigned char *out;
  size_t cap;
  int bad;
};

cf_zstream *cf_zstream_open(int level)
{
  cf_zstream *s = calloc(1, sizeof *s);
  if (!s) return NULL;
  if (deflateInit(&s->z, level) != Z_OK) {
    free(s);
    return NULL;
  }
  return s;
}

/* deflate the input (flush: Z_NO_FLUSH or Z_FINISH), growing the output as it fills */
static int zs_run(cf_zstream *s, const void *in, size_t n, int flush)
{
  s->z.next_in = (Bytef *)(uintptr_t)in, s->z.avail_in = (uInt)n;
  for (;;) {
    if (s->z.total_out + 65536 > s->cap) {
      size_t cap = s->cap ? 2 * s->cap : (size_t)1 << 18;
      unsigned char *o = realloc(s->out, cap);
      if (!o) return -1;
      s->out = o, s->cap = cap;
    }
    s->z.next_out = s->out + s->z.total_out, s->z.avail_out = (uInt)(s->cap - s->z.total_out);
    int e = deflate(&s->z, flush);
    if (e == Z_STREAM_END) return 0;
    if (e != Z_OK && e != Z_BUF_ERROR) return -1;
    if (s->z.avail_in == 0 && flush == Z_NO_FLUSH && s->z.avail_out > 0) return 0;
  }
}

int cf_zstream_put(cf_zstream *s, const void *in, size_t n)
{
  if (!s->bad && n > (size_t)1 << 30) s->bad = 1;
  if (!s->bad && zs_run(s, in, n, Z_NO_FLUSH) != 0) s->bad = 1;
  return s->bad ? -1 : 0;
}

cf_status cf_zstream_finish(cf_zstream *s, unsigned char **out, size_t *outn)
{
  *out = NULL, *outn = 0;
  if (!s->bad && zs_run(s, NULL, 0, Z_FINISH) != 0) s->bad = 1;
  cf_status st = s->bad ? CF_ENOMEM : CF_OK;
  if (st == CF_OK) *out = s->out, *outn = s->z.total_out;
  else free(s->out);
  deflateEnd(&s->z);
  free(s);
  return st;
}
