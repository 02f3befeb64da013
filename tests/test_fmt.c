/* cf_fmt17 writes exactly what printf("%.17g") writes: 10^6 random bit patterns, 10^6 values
 * in the ranges energies take, powers of ten and their neighbours, halfway cases. */
#include "check.h"
#include "base/base.h"

#include <float.h>
#include <stdint.h>
#include <string.h>

static int same(double v, long *bad)
{
  char a[64], b[64];
  cf_fmt17(v, a);
  snprintf(b, sizeof b, "%.17g", v);
  if (strcmp(a, b) != 0) {
    if (*bad < 5) printf("  differs for %a: fast \"%s\", printf \"%s\"\n", v, a, b);
    (*bad)++;
    return 0;
  }
  return 1;
}

int main(void)
{
  uint64_t x = 88172645463325252ULL;
  long bad = 0;
  for (int i = 0; i < 1000000; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    double v;
    memcpy(&v, &x, sizeof v);
    if (isfinite(v)) same(v, &bad);
  }
  check_int(bad, 0, "random bit patterns print as printf %.17g does");
  bad = 0;
  for (int i = 0; i < 1000000; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    double u = (double)(x >> 11) / 9007199254740992.0;
    double v = (i % 2 ? -1 : 1) * pow(10.0, -30 + 60 * u);
    same(v, &bad);
  }
  check_int(bad, 0, "values from 1e-30 to 1e30 print as printf %.17g does");
  bad = 0;
  for (int k = -320; k <= 308; k++) {
    double p = pow(10.0, k);
    same(p, &bad);
    same(nextafter(p, 0), &bad);
    same(nextafter(p, INFINITY), &bad);
  }
  double specials[] = {0.0, -0.0, 1.0, 0.5, 0.1, 1e-5, 1e-4, 12345678901234567.0, 1e17, 9.9999999999999999e16,
                       DBL_MAX, DBL_MIN, 4.9406564584124654e-324, 0.21571201845145019, 2.5, 0.125};
  for (size_t i = 0; i < sizeof specials / sizeof specials[0]; i++) same(specials[i], &bad);
  check_int(bad, 0, "powers of ten, their neighbours and special values print as printf does");
  return check_summary();
}
