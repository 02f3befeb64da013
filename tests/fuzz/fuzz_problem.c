/* libFuzzer target: the problem-file reader (YAML, overrides, validation) and, when the
 * input is a valid problem, one energy evaluation (a structure's cell or a vertex built and
 * checked).  No crash, hang or leak on any input. */
#include "curvefold.h"

#include <stddef.h>
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  cf_problem p;
  cf_diag d;
  const char *sets[1] = {"quadrature.max_panels=64"};
  if (cf_problem_parse((const char *)data, size, "fuzz", sets, 1, &p, &d) != CF_OK) return 0;
  /* a structure or a vertex: built and checked (no mesh: its size follows the copies) */
  if (p.structure) {
    if (cf_tcell_build(p.structure, NULL, 0) == CF_OK) {
      cf_tcheck r;
      cf_tstructure_check(p.structure, p.copies[0], &r);
      cf_tstructure_energy(p.structure, p.copies, NULL);
    }
  }
  if (p.vertex) {
    if (cf_miura_build(p.vertex, NULL, 0) == CF_OK) {
      cf_tcheck r;
      cf_miura_check(p.vertex, &r);
    }
  }
  cf_plan *plan;
  if (!p.structure && !p.vertex && cf_plan_alloc(&p, &plan) == CF_OK) {
    cf_energy e;
    cf_plan_energy(plan, p.t, &e);
    cf_plan_free(plan);
  }
  cf_problem_clear(&p);
  return 0;
}
