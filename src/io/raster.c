/* Pictures drawn in process: an RGB canvas, filled rectangles, antialiased lines, text and PNG
 * files.  The one file that includes FreeType (the glyphs of DejaVu Sans, the font gnuplot's
 * pngcairo uses here); the PNG's deflate stream and CRCs are zlib's, through base/zip.c.
 *
 * Why not gnuplot for the scan's heat maps: a gnuplot costs 0.1 s of CPU a picture whatever it
 * draws (its start, fontconfig and libpng's default compression: docs/SPEED.md), three pictures 0.3
 * s, more than a 10^6-point scan's energies.  Drawn here, the three cost about 0.03 s. */
#define _POSIX_C_SOURCE 200809L
#include "io/io.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

cf_status cf_img_new(cf_img *im, int w, int h, unsigned bg)
{
  memset(im, 0, sizeof *im);
  if (w < 1 || h < 1 || w > 8192 || h > 8192) return CF_EINVAL;
  im->px = malloc((size_t)w * (size_t)h * 3);
  if (!im->px) return CF_ENOMEM;
  im->w = w, im->h = h;
  cf_img_rect(im, 0, 0, w, h, bg);
  return CF_OK;
}

void cf_img_free(cf_img *im)
{
  free(im->px);
  memset(im, 0, sizeof *im);
}

void cf_img_rect(cf_img *im, int x0, int y0, int x1, int y1, unsigned rgb)
{
  x0 = x0 < 0 ? 0 : x0, y0 = y0 < 0 ? 0 : y0;
  x1 = x1 > im->w ? im->w : x1, y1 = y1 > im->h ? im->h : y1;
  if (x0 >= x1 || y0 >= y1) return;
  /* the first row pixel by pixel, the others copies of it */
  unsigned char *first = &im->px[3 * ((size_t)y0 * (size_t)im->w + (size_t)x0)];
  for (int x = 0; x < x1 - x0; x++)
    first[3 * x] = (unsigned char)(rgb >> 16), first[3 * x + 1] = (unsigned char)(rgb >> 8), first[3 * x + 2] = (unsigned char)rgb;
  for (int y = y0 + 1; y < y1; y++) memcpy(first + 3 * (size_t)(y - y0) * (size_t)im->w, first, 3 * (size_t)(x1 - x0));
}

/* pixel (x, y) moved towards rgb by a in [0, 1] */
static inline void blend(cf_img *im, int x, int y, unsigned rgb, double a)
{
  if (x < 0 || y < 0 || x >= im->w || y >= im->h || !(a > 0)) return;
  if (a > 1) a = 1;
  unsigned char *p = &im->px[3 * ((size_t)y * (size_t)im->w + (size_t)x)];
  for (int k = 0; k < 3; k++) {
    double c = (double)((rgb >> (16 - 8 * k)) & 255);
    p[k] = (unsigned char)lround(p[k] + a * (c - p[k]));
  }
}

/* Xiaolin Wu's line: each pixel along the major axis shares the line between its two neighbours
 * across it, by distance; alpha scales the whole (a thin line: below 1) */
void cf_img_line(cf_img *im, double x0, double y0, double x1, double y1, unsigned rgb, double alpha)
{
  if (!(isfinite(x0) && isfinite(y0) && isfinite(x1) && isfinite(y1))) return;
  int steep = fabs(y1 - y0) > fabs(x1 - x0);
  if (steep) {
    double t = x0;
    x0 = y0, y0 = t, t = x1, x1 = y1, y1 = t;
  }
  if (x0 > x1) {
    double t = x0;
    x0 = x1, x1 = t, t = y0, y0 = y1, y1 = t;
  }
  double dx = x1 - x0, g = dx > 0 ? (y1 - y0) / dx : 0;
  /* far outside the canvas: nothing (and no loop of 10^300 steps) */
  if (x1 < -2 || x0 > (steep ? im->h : im->w) + 2) return;
  double xa = x0 < -2 ? -2 : x0, xb = x1 > (steep ? im->h : im->w) + 2 ? (steep ? im->h : im->w) + 2 : x1;
  for (int x = (int)floor(xa + 0.5); x <= (int)floor(xb + 0.5); x++) {
    /* the coverage of the pixel column: the part of [x - 0.5, x + 0.5] the segment spans */
    double lo = x - 0.5 > x0 ? x - 0.5 : x0, hi = x + 0.5 < x1 ? x + 0.5 : x1, cover = hi - lo;
    if (dx == 0) cover = 1;
    if (!(cover > 0)) continue;
    double y = y0 + g * ((lo + hi) / 2 - x0), fy = floor(y), f = y - fy;
    int yi = (int)fy;
    if (steep) blend(im, yi, x, rgb, alpha * cover * (1 - f)), blend(im, yi + 1, x, rgb, alpha * cover * f);
    else blend(im, x, yi, rgb, alpha * cover * (1 - f)), blend(im, x, yi + 1, rgb, alpha * cover * f);
  }
}

/* ---------------------------------------------------------------- text */
struct cf_font {
  FT_Library lib;
  FT_Face face;
};

/* where a Debian, Fedora or Arch system keeps DejaVu Sans (CURVEFOLD_FONT instead, when set) */
static const char *const font_paths[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                                         "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
                                         "/usr/share/fonts/TTF/DejaVuSans.ttf", "/usr/share/fonts/dejavu/DejaVuSans.ttf"};

cf_font *cf_font_open(int pixels)
{
  cf_font *f = calloc(1, sizeof *f);
  if (!f) return NULL;
  if (FT_Init_FreeType(&f->lib) != 0) {
    free(f);
    return NULL;
  }
  const char *env = getenv("CURVEFOLD_FONT"); /* when set, that font or none */
  int ok = env && *env && FT_New_Face(f->lib, env, 0, &f->face) == 0;
  for (size_t k = 0; !ok && !(env && *env) && k < sizeof font_paths / sizeof font_paths[0]; k++)
    ok = FT_New_Face(f->lib, font_paths[k], 0, &f->face) == 0;
  /* outlines only: a bitmap font's glyphs are 1 bit a pixel (or colour), not the grey this draws
   * (a BDF font read past its bitmaps: found by review) */
  if (!ok || !FT_IS_SCALABLE(f->face) || FT_Set_Pixel_Sizes(f->face, 0, (FT_UInt)pixels) != 0) {
    if (ok) FT_Done_Face(f->face);
    FT_Done_FreeType(f->lib);
    free(f);
    return NULL;
  }
  return f;
}

void cf_font_close(cf_font *f)
{
  if (!f) return;
  FT_Done_Face(f->face);
  FT_Done_FreeType(f->lib);
  free(f);
}

/* the next code point of UTF-8 text (U+FFFD for a malformed byte) */
static unsigned long utf8_next(const unsigned char **s)
{
  const unsigned char *p = *s;
  unsigned long c = *p++;
  int more = c < 0x80 ? 0 : (c & 0xe0) == 0xc0 ? 1 : (c & 0xf0) == 0xe0 ? 2 : (c & 0xf8) == 0xf0 ? 3 : -1;
  if (more < 0) {
    *s = p;
    return 0xfffd;
  }
  c &= more == 0 ? 0x7f : more == 1 ? 0x1f : more == 2 ? 0x0f : 0x07;
  for (int k = 0; k < more; k++, p++) {
    if ((*p & 0xc0) != 0x80) {
      *s = p;
      return 0xfffd;
    }
    c = (c << 6) | (*p & 0x3f);
  }
  *s = p;
  return c;
}

/* The text's coverage (0..255, w x h, row 0 at the top) and its baseline's row: malloc'd, NULL when
 * out of memory or empty */
/* the text's width: its glyphs' advances (none rendered) */
static long text_width(cf_font *f, const char *s)
{
  long width = 0;
  for (const unsigned char *p = (const unsigned char *)s; *p;) {
    unsigned long c = utf8_next(&p);
    if (FT_Load_Char(f->face, c, FT_LOAD_DEFAULT | FT_LOAD_NO_BITMAP) == 0) width += f->face->glyph->advance.x >> 6;
  }
  return width;
}

static unsigned char *text_coverage(cf_font *f, const char *s, int *w, int *h, int *base)
{
  FT_Face face = f->face;
  int asc = (int)((face->size->metrics.ascender + 63) >> 6), desc = (int)((-face->size->metrics.descender + 63) >> 6);
  long width = text_width(f, s);
  if (width <= 0 || width > 8192) return NULL;
  *w = (int)width + 2, *h = asc + desc, *base = asc;
  unsigned char *cov = calloc((size_t)*w * (size_t)*h, 1);
  if (!cov) return NULL;
  int pen = 0;
  for (const unsigned char *p = (const unsigned char *)s; *p;) {
    unsigned long c = utf8_next(&p);
    if (FT_Load_Char(face, c, FT_LOAD_RENDER | FT_LOAD_NO_BITMAP) != 0) continue;
    FT_GlyphSlot g = face->glyph;
    const FT_Bitmap *bm = &g->bitmap;
    if (bm->pixel_mode != FT_PIXEL_MODE_GRAY) { /* (never from an outline at the default target) */
      pen += (int)(g->advance.x >> 6);
      continue;
    }
    for (unsigned r = 0; r < bm->rows; r++)
      for (unsigned q = 0; q < bm->width; q++) {
        int x = pen + g->bitmap_left + (int)q, y = asc - g->bitmap_top + (int)r;
        if (x < 0 || y < 0 || x >= *w || y >= *h) continue;
        unsigned v = bm->buffer[(size_t)r * (size_t)(bm->pitch < 0 ? -bm->pitch : bm->pitch) + q];
        unsigned char *o = &cov[(size_t)y * (size_t)*w + (size_t)x];
        *o = (unsigned char)(*o + v > 255 ? 255 : *o + v);
      }
    pen += (int)(g->advance.x >> 6);
  }
  return cov;
}

int cf_img_text(cf_img *im, cf_font *f, int x, int y, const char *s, unsigned rgb, int align, int vertical)
{
  if (!f || !s || !*s) return 0;
  if (!im) { /* measured only: the width text_coverage gives, nothing rendered */
    long width = text_width(f, s);
    return width <= 0 || width > 8192 ? 0 : (int)width + 2;
  }
  int w, h, base;
  unsigned char *cov = text_coverage(f, s, &w, &h, &base);
  if (!cov) return 0;
  /* align -1: starts at x (or y, upwards); 0: centred there; 1: ends there; y (x) the text's middle */
  int off = align < 0 ? 0 : align == 0 ? w / 2 : w;
  for (int r = 0; r < h; r++)
    for (int q = 0; q < w; q++) {
      unsigned v = cov[(size_t)r * (size_t)w + (size_t)q];
      if (!v) continue;
      if (vertical) /* turned a quarter anticlockwise: read from the bottom up */
        blend(im, x - h / 2 + r, y + off - q, rgb, v / 255.0);
      else blend(im, x - off + q, y - h / 2 + r, rgb, v / 255.0);
    }
  free(cov);
  return w;
}

/* ---------------------------------------------------------------- PNG */
static void be32(unsigned char *b, uint32_t v)
{
  b[0] = (unsigned char)(v >> 24), b[1] = (unsigned char)(v >> 16), b[2] = (unsigned char)(v >> 8), b[3] = (unsigned char)v;
}

/* a PNG chunk into out at *n: length, type, data, CRC of type and data */
static void png_chunk(unsigned char *out, size_t *n, const char *type, const unsigned char *data, size_t len)
{
  be32(out + *n, (uint32_t)len);
  memcpy(out + *n + 4, type, 4);
  if (len) memcpy(out + *n + 8, data, len);
  unsigned long crc = cf_crc32(cf_crc32_start(), out + *n + 4, len + 4);
  be32(out + *n + 8 + len, (uint32_t)crc);
  *n += 12 + len;
}

cf_status cf_img_encode_png(const cf_img *im, unsigned char **png, size_t *pngn)
{
  /* each row filtered "Up" (its difference from the row above: a map's repeated rows are zeros),
   * the first "None", into one zlib stream row by row at a fast level (no copy of the whole image:
   * the copies' fresh pages cost more than the compression) */
  size_t stride = 3 * (size_t)im->w;
  unsigned char *row = malloc(stride + 1);
  cf_zstream *zs = row ? cf_zstream_open(3) : NULL;
  *png = NULL, *pngn = 0;
  if (!zs) {
    free(row);
    return CF_ENOMEM;
  }
  for (int y = 0; y < im->h; y++) {
    const unsigned char *cur = im->px + (size_t)y * stride, *up = cur - stride;
    row[0] = y ? 2 : 0;
    if (y)
      for (size_t k = 0; k < stride; k++) row[1 + k] = (unsigned char)(cur[k] - up[k]);
    else memcpy(row + 1, cur, stride);
    cf_zstream_put(zs, row, stride + 1);
  }
  free(row);
  unsigned char *z;
  size_t zn;
  cf_status st = cf_zstream_finish(zs, &z, &zn);
  if (st != CF_OK) return st;
  unsigned char *out = malloc(zn + 64);
  if (!out) {
    free(z);
    return CF_ENOMEM;
  }
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  size_t n = 8;
  memcpy(out, sig, 8);
  unsigned char ihdr[13];
  be32(ihdr, (uint32_t)im->w), be32(ihdr + 4, (uint32_t)im->h);
  ihdr[8] = 8, ihdr[9] = 2, ihdr[10] = ihdr[11] = ihdr[12] = 0; /* 8-bit RGB, deflate, filters, no interlace */
  png_chunk(out, &n, "IHDR", ihdr, 13);
  png_chunk(out, &n, "IDAT", z, zn);
  png_chunk(out, &n, "IEND", NULL, 0);
  free(z);
  *png = out, *pngn = n;
  return CF_OK;
}
