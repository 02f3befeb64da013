/* Test helper: the energy of a problem given as YAML text with overrides. */
#ifndef CF_TEST_SCENE_H
#define CF_TEST_SCENE_H

#include "curvefold.h"

#include <stdio.h>
#include <string.h>

static cf_status scene_energy(const char *text, const char *const *sets, size_t n, double t, cf_energy *e)
{
  cf_problem p;
  cf_diag d;
  memset(e, 0, sizeof *e);
  cf_status st = cf_problem_parse(text, strlen(text), "scene", sets, n, &p, &d);
  if (st != CF_OK) {
    printf("parse: %s:%d:%d %s\n", d.file, d.line, d.col, d.msg);
    return st;
  }
  cf_plan *plan;
  st = cf_plan_alloc(&p, &plan);
  if (st == CF_OK) {
    st = cf_plan_energy(plan, t, e);
    cf_plan_free(plan);
  }
  cf_problem_clear(&p);
  return st;
}

#endif
