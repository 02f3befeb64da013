/* curvefold/output.h: writers (VTK, OBJ, FOLD, JSON) and pictures.  Layer: io (src/io); part of curvefold.h. */
#ifndef CURVEFOLD_OUTPUT_H
#define CURVEFOLD_OUTPUT_H

#include <stddef.h>
#include "design.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Writers.  Each writes to a temporary file in the same directory and renames it over
 * `path` only when complete: a failed write never leaves a partial file. */
cf_status cf_write_vtp(const cf_mesh *m, int folded, const char *path);
/* the cutting pattern (SVG in millimetres, mm_per_unit > 0): cut lines, mountain and valley creases */
cf_status cf_write_svg(const cf_mesh *m, double mm_per_unit, const char *path);
/* the same in VTK's ASCII format (ascii != 0; cf_write_vtp: binary, zlib-compressed) */
cf_status cf_write_vtp_format(const cf_mesh *m, int folded, int ascii, const char *path);
cf_status cf_write_obj(const cf_mesh *m, const char *path);
cf_status cf_write_fold(const cf_mesh *m, const char *path);
/* A PNG picture through gnuplot: the flat sheet and the folded tiles, coloured by the
 * energy density.  CF_EIO when gnuplot is missing or fails (nothing is left behind). */
cf_status cf_write_shape_png(const cf_mesh *m, const char *title, const char *path);
/* DIR/scan.json: what was scanned (problem, overrides, axes, t, version), the columns of
 * scan.csv (and of scan.nc), counts per status, the lowest total energy and the files (scan.csv
 * when csv, the pictures when pictures); no times or thread counts, so that equal scans give equal files. */
cf_status cf_write_scan_json(const cf_scan *r, const char *problem, const char *const *sets,
                             size_t nsets, double t, int csv, int pictures, const char *path);
/* DIR/scan.csv from a collected scan: one row per point (axis values, status name, E_left,
 * E_right, E_total, abserr, margins, fail_s as %.17g, empty where not finite), rows formatted on
 * `threads` threads (0: all cores), written in order and atomically. */
cf_status cf_write_scan_csv(const cf_scan *r, const char *path, int threads);
/* DIR/scan.nc (NetCDF-4, written atomically): a dimension and a coordinate variable per axis named
 * by its key (the first axis is the last dimension), E_left, E_right, E_total, abserr, the margins
 * and fail_s as doubles (NaN where absent), status as bytes with CF flag_values/flag_meanings, the
 * problem (its path and, when not NULL, its text), overrides, t and version as attributes.  On
 * failure, why (when not NULL) says NetCDF's reason. */
cf_status cf_write_scan_nc(const cf_scan *r, const char *problem, const char *problem_text, const char *const *sets,
                           size_t nsets, double t, const char *path, char *why, size_t wl);
/* The same in steps, for a scan whose points stream in (curvefold scan writes them as the chunks
 * are computed): begin needs r's axes and npoints only, and writes the file's definitions to a
 * temporary next to path; put writes the points [first, first + count) in cf_scan's layout (from
 * any thread, each range once); end(ok) fsyncs and renames it to path, end(0) removes it.  The
 * file is the one cf_write_scan_nc writes of the same values, byte for byte. */
typedef struct cf_scan_nc cf_scan_nc;
cf_status cf_scan_nc_begin(const cf_scan *r, const char *problem, const char *problem_text, const char *const *sets,
                           size_t nsets, double t, const char *path, cf_scan_nc **out, char *why, size_t wl);
cf_status cf_scan_nc_put(cf_scan_nc *s, long first, long count, const int *status, const double *E,
                         const double *abserr, const double *margin, const double *fail_s);
cf_status cf_scan_nc_end(cf_scan_nc *s, int ok, char *why, size_t wl);
/* Pictures of a scan: 1 axis: DIR/scan.png through gnuplot (energies against the axis, the
 * infeasible points marked by cause); 2 axes: DIR/total.png, left.png, right.png, drawn in process
 * (heat maps with contour lines and a colour bar, the infeasible region masked and labelled by
 * cause; the text in DejaVu Sans, the font file CURVEFOLD_FONT when set).  More axes: no pictures
 * (CF_OK).  CF_EIO when gnuplot fails or no font is found (then no map is kept). */
cf_status cf_plot_scan(const cf_scan *r, const char *dir, const char *title);
/* The same in two steps, so that the pictures are drawn while the caller writes the other files:
 * start starts the drawing (gnuplot, or a thread for the maps; *job NULL for more than 2 axes),
 * finish waits for it and keeps the whole pictures (its status is cf_plot_scan's).  Every started
 * job must be finished, and r must stay as it is until then (the maps are drawn from it).  The
 * maps are drawn on one thread when `threads` is 1, else on three at once (one a map). */
typedef struct cf_plot_job cf_plot_job;
cf_status cf_plot_scan_start(const cf_scan *r, const char *dir, const char *title, int threads, cf_plot_job **job);
cf_status cf_plot_scan_finish(cf_plot_job *job);

/* DIR/design.json, design.csv, overrides.txt (lines KEY=VALUE for --set-file), thickness.vtp
 * (the flat sheet with the thickness), thickness.png (before and after), energy.png. */
cf_status cf_write_design_files(const cf_problem *p, const cf_design *r, const cf_design_opts *o,
                                const char *problem_file, const char *dir, cf_diag *d);
/* The files of a structure's or vertex's thickness design (design.json, design.csv, energy.png). */
cf_status cf_write_tdesign_files(const cf_tdesign *r, const cf_design_opts *o, const char *problem_file, const char *dir,
                                 int vertex);

/* The files of a path of either kind (cf_path.kind), with the options it was found with (r->opts,
 * r->kopts): path.csv, path.json, energy.png (the energy against progress), landscape.png (a
 * crease path of two parameters, or a key path of two keys: the path on the energy map; one key:
 * the energy against the key), motion.pvd with frames/frame-NNNN.vtp and .obj (key paths: when
 * verified). */
cf_status cf_write_path_files(const cf_problem *p, const cf_path *r, const char *problem_file, const char *dir,
                              int frames, cf_diag *d);

/* A single crease's energy e at t as the JSON object of `curvefold energy --json` (one line, no
 * newline) into buf; CF_EINVAL when cap is too small.  The thickness model of a tile as it names
 * it ("constant", "profile h(s)", ...). */
cf_status cf_energy_json(const cf_problem *p, const cf_energy *e, double t, char *buf, size_t cap);
const char *cf_tile_thickness_model(const cf_tile *t);

/* A JSON string literal of s (with its quotes; "" for NULL), malloc'd (NULL: out of memory): quotes,
 * backslashes and control characters escaped, and every byte that is not valid UTF-8 written as
 * \u00XX (a file name is any bytes; the JSON must parse).  Every JSON curvefold writes uses it. */
char *cf_json_quote(const char *s);

#ifdef __cplusplus
}
#endif
#endif
