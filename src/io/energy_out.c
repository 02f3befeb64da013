/* A single crease's energy as the JSON object `curvefold energy --json` prints (the CLI and the
 * embedding API, src/embed/embed.c, both print it from here, so that they cannot differ). */
#include "io/io.h"

#include <stdio.h>
#include <stdlib.h>

const char *cf_tile_thickness_model(const cf_tile *t)
{
  if (t->hx) return "sheet h(x, y), numerical along the rulings";
  if (t->h) return cf_field_get_kind(t->h) == CF_FIELD_BERNSTEIN ? "profile h(s), Bernstein" : "profile h(s)";
  return "constant";
}

cf_status cf_energy_json(const cf_problem *p, const cf_energy *e, double t, char *buf, size_t cap)
{
  cf_buf o = {0};
  cf_bp(&o, "{\"schema_version\":1,\"tiles\":[");
  for (int i = 0; i < 2; i++)
    cf_bp(&o, "%s{\"side\":\"%s\",\"surface\":%d,\"energy\":%.17g,\"abserr\":%.3g,\"panels\":%d,"
          "\"evals\":%d,\"kinks\":%zu,\"thickness\":\"%s\"}",
          i ? "," : "", cf_side_name(e->tile[i].side), e->tile[i].surface, e->tile[i].energy, e->tile[i].abserr,
          e->tile[i].panels, e->tile[i].evals, e->tile[i].nkinks, cf_tile_thickness_model(&p->tile[i]));
  cf_bp(&o, "],\"total\":%.17g,\"abserr\":%.3g,\"feasible\":true,\"t\":%.17g,\"branch\":\"%s\",\"method\":\"%s\"",
        e->total, e->abserr, t, cf_branch_name(p->branch), e->method);
  /* only a crease with straight segments has the key: every other document stays as it was */
  if (e->nstraight) {
    cf_bp(&o, ",\"straight\":[");
    for (size_t k = 0; k < e->nstraight; k++)
      cf_bp(&o, "%s[%.17g,%.17g]", k ? "," : "", e->straight[k][0], e->straight[k][1]);
    cf_bp(&o, "]");
  }
  cf_bp(&o, "}");
  cf_status st = o.bad ? CF_ENOMEM : o.n + 1 > cap ? CF_EINVAL : CF_OK;
  if (st == CF_OK) memcpy(buf, o.b, o.n + 1);
  free(o.b);
  return st;
}
