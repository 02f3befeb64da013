/* libFuzzer target: the expression reader (parse, derivatives, evaluation). */
#include "curvefold.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > 4096) return 0;
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = 0;
  cf_field *f;
  char err[256];
  /* with named parameters: the parser's name lookup, the slots, set and clone */
  static const cf_parameters prm = {2, {"amp", "w_2"}, {0.3, 2.0}};
  if (cf_field_expr_with(text, "st", &prm, &f, err, sizeof err) == CF_OK) {
    double d[3];
    cf_field_eval(f, 0.25, 0.5, 2, d);
    cf_field_set_parameter(f, "amp", 0.7);
    cf_field *g = cf_field_clone(f);
    if (g) cf_field_eval(g, 0.25, 0.5, 2, d);
    cf_field_free(g);
    cf_field_free(f);
  }
  free(text);
  return 0;
}
