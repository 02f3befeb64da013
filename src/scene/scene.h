/* src/scene: the scene layer: problem files, keys, one energy for every kind of scene. Internal to
 * the library (not installed); a module includes the header of its own layer, which includes those
 * of the layers below. */
#ifndef CF_SCENE_INTERNAL_H
#define CF_SCENE_INTERNAL_H

#include "orbit/orbit.h"
#include "curvefold/problem_file.h"

/* A structure's or a vertex's state (scene.c): q's cell rebuilt at q's t and material, validated as
 * energy validates it, its energies into e (E_left/E_right: tile 1/2 over the cells, or the sheet
 * left/right of the vertex); the failure's status in e->status and returned, its reason in msg. */
cf_status cf_scene_energy(cf_problem *q, cf_energy *e, char *msg, size_t len);

/* an energy record without margins (structures, vertices, failed points): the margins infinite,
 * no failing s */
void cf_energy_no_margins(cf_energy *e);

#endif
