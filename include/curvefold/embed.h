/* curvefold/embed.h: the library for a host program or a language binding.  Layer: embed (src/embed); part of curvefold.h.
 *
 * Opaque handles and caller-owned plain arrays: nothing here needs a struct layout, so a binding
 * (python/curvefold uses ctypes) declares only these functions.  Every function returns a
 * cf_status; a failure's message goes to msg (msglen bytes) as the CLI prints it ("FILE:LINE:COL:
 * ..." for input errors); the library never prints.  Exit codes the CLI would give:
 * cf_embed_exit_code.  Thread safety: one handle is used by one thread at a time; different
 * handles may be used at once (a scan uses its own threads inside). */
#ifndef CURVEFOLD_EMBED_H
#define CURVEFOLD_EMBED_H

#include <stddef.h>
#include "output.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cf_embed cf_embed; /* a problem, its plan and its last mesh */

/* A problem from a file (text == NULL) or from YAML text (text, len; file is then only its name
 * (name, for messages, may be NULL), with overrides "key.path=value" as --set takes them. */
cf_status cf_embed_open(const char *file, const char *text, size_t len, const char *const *sets, size_t nsets,
                        cf_embed **out, char *msg, size_t msglen);
void cf_embed_close(cf_embed *h);
/* 0 single crease, 1 structure, 2 vertex */
int cf_embed_kind(const cf_embed *h);
/* the CLI's exit code for a status: 0, 1 (internal or numerical), 2 (usage or input), 3 (no fold) */
int cf_embed_exit_code(cf_status st);

/* A single crease's energy at t (has_t = 0: the file's t) as the JSON object `curvefold energy
 * --json` prints, into json (cap bytes). */
cf_status cf_embed_energy_json(cf_embed *h, int has_t, double t, char *json, size_t cap, char *msg, size_t msglen);

/* A scan over naxes keys (keys[k] from a[k] to b[k] in n[k] points, as --x KEY=A:B:N) into the
 * caller's arrays of N = prod n[k] points (first axis fastest): see cf_scan_grid. */
cf_status cf_embed_scan(cf_embed *h, size_t naxes, const char *const *keys, const double *a, const double *b,
                        const long *n, int threads, double *E, double *abserr, double *margin, double *fail_s,
                        int *status, char *msg, size_t msglen);

/* A single crease's folded shape at t (has_t = 0: the file's t) on ns x nv divisions, kept in h:
 * its numbers of vertices and triangles; cf_embed_shape_copy then fills flat (2 np), folded
 * (3 np), normal (3 np), faces (3 nt, vertex indices) and tile (nt: 0 left, 1 right). */
cf_status cf_embed_shape(cf_embed *h, int has_t, double t, long ns, long nv, long *np, long *nt, char *msg,
                         size_t msglen);
void cf_embed_shape_copy(const cf_embed *h, double *flat, double *folded, double *normal, int *faces, int *tile);

/* A single crease's least-energy folding path from the flat sheet (start_t NaN; else from the
 * state at start_t) to the state at t (has_t = 0: the file's t), as `curvefold path` computes it:
 * objective 0 barrier, 1 integral; images, modes (kappa, tau), reference grid (0: none); its files
 * (path.csv, path.json, pictures, frames of the motion) written into dir as `path --out dir`. */
cf_status cf_embed_path(cf_embed *h, int has_t, double t, double start_t, int objective, int images, int modes_kappa,
                        int modes_tau, int reference, int frames, const char *dir, char *msg, size_t msglen);

/* A thickness design, as `curvefold design --out dir` computes and writes it (design.json,
 * design.csv, overrides.txt, the pictures): for a single crease its models, for a structure or a
 * vertex its tiles.  The options by their CLI names without dashes (names[k], values[k]: "model" =
 * "profile:8", "target-branch" = "B", "target" = "energy:left@1=0.5" (repeatable), "no-budget" =
 * NULL; cf_design_opts_set), t the design state (has_t = 0: the file's).  CF_EDESIGN (exit 3) when
 * the goal is not reached and CF_ESOLVER when the design fails its re-check, both with the files
 * written; other failures write nothing. */
cf_status cf_embed_design(cf_embed *h, size_t nopt, const char *const *names, const char *const *values, int has_t,
                          double t, const char *dir, char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif
#endif
