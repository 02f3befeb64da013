/* libFuzzer target: the problem-file reader (YAML, overrides, validation) and, when the
 * input is a valid problem, one energy evaluation.  No crash, hang or leak on any input. */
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
  cf_plan *plan;
  if (cf_plan_alloc(&p, &plan) == CF_OK) {
    cf_energy e;
    cf_plan_energy(plan, p.t, &e);
    cf_plan_free(plan);
  }
  cf_problem_clear(&p);
  return 0;
}
