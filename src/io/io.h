/* src/io: the output layer: VTK, OBJ, FOLD, CSV and JSON writers, pictures through gnuplot and
 * drawn in process (raster.c).
 * Internal to the library (not installed); a module includes the header of its own layer, which
 * includes those of the layers below. */
#ifndef CF_IO_INTERNAL_H
#define CF_IO_INTERNAL_H

#include "app/app.h"
#include "curvefold/output.h"

/* text.c: a growable text buffer (bad: out of memory or a format error; cf_bp then does nothing) */
typedef struct {
  char *b;
  size_t n, cap;
  int bad;
} cf_buf;
void cf_bp(cf_buf *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* write the buffer atomically to path and free it (CF_ENOMEM when it went bad) */
cf_status cf_buf_finish(cf_buf *o, const char *path);
/* a JSON string ("" for NULL), escaped (cf_json_quote, output.h) */
void cf_json_str(FILE *f, const char *s);
/* gnuplot wrote `tmp`: rename it to `final` when st is CF_OK, else remove it (CF_EIO) */
cf_status cf_plot_commit(const char *tmp, const char *final, cf_status st);

/* Strings and paths for gnuplot scripts, quoted so that gnuplot takes them literally (never as
 * commands; text.c says how): every cf_gpq_str of one script is kept in q until cf_gpq_free.  Out
 * of memory or longer than 1024 bytes quoted: "" and q->bad set (the plot then fails on the empty
 * name). */
#define CF_GPQ_MAX 32
typedef struct {
  char *s[CF_GPQ_MAX];
  int n, bad;
} cf_gpq;
const char *cf_gpq_str(cf_gpq *q, const char *s);
void cf_gpq_free(cf_gpq *q);

/* ascending doubles, for qsort */
int cf_cmp_double(const void *a, const void *b);

/* raster.c: pictures drawn in process.  An RGB canvas (3 bytes a pixel, rows from the top); rect
 * fills [x0, x1) x [y0, y1); line is antialiased, alpha in [0, 1] its strength; text draws UTF-8
 * text in a font of the given pixel size, y (for vertical text x) through its middle, align -1
 * from x, 0 centred on x, 1 ending at x (vertical: from y upwards), and returns its width (0: none
 * drawn; with im NULL it only measures); encode_png makes its PNG file (malloc'd).  cf_font_open: DejaVu
 * Sans (or the font file CURVEFOLD_FONT names, when set), NULL when there is none; one per thread (FreeType's objects are not shared). */
typedef struct {
  int w, h;
  unsigned char *px;
} cf_img;
typedef struct cf_font cf_font;
cf_status cf_img_new(cf_img *im, int w, int h, unsigned bg);
void cf_img_free(cf_img *im);
void cf_img_rect(cf_img *im, int x0, int y0, int x1, int y1, unsigned rgb);
void cf_img_line(cf_img *im, double x0, double y0, double x1, double y1, unsigned rgb, double alpha);
cf_font *cf_font_open(int pixels);
void cf_font_close(cf_font *f);
int cf_img_text(cf_img *im, cf_font *f, int x, int y, const char *s, unsigned rgb, int align, int vertical);
cf_status cf_img_encode_png(const cf_img *im, unsigned char **png, size_t *pngn);

/* plot.c: run a gnuplot script (CF_EIO when gnuplot is missing or fails); or start one (NULL when
 * it cannot) and wait for it later, so that several draw at once */
cf_status cf_gnuplot(const char *script);
FILE *cf_gnuplot_start(const char *script);
cf_status cf_gnuplot_wait(FILE *g);

#endif
