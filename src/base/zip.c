/* zlib, in one file: the CRC-32 of scan chunks (app/scan.c) and the compressed blocks of binary VTK
 * files (io/mesh_out.c) and of PNG pictures (io/raster.c). */
#include "base/base.h"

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
  return cf_deflate_level(in, n, 6, out, outn);
}

cf_status cf_deflate_level(const void *in, size_t n, int level, unsigned char **out, size_t *outn)
{
  *out = NULL;
  *outn = 0;
  uLongf cap = compressBound((uLong)n);
  unsigned char *b = malloc(cap ? cap : 1);
  if (!b) return CF_ENOMEM;
  if (compress2(b, &cap, (const Bytef *)in, (uLong)n, level) != Z_OK) {
    free(b);
    return CF_ENOMEM;
  }
  *out = b;
  *outn = cap;
  return CF_OK;
}
