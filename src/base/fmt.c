/* A fast "%.17g": the 17 significant digits that make a double round-trip, 4-6 times faster
 * than printf, which dominates the cost of a scan of a cheap scene (10^6 points x 11
 * numbers).  The digits are computed in 80-bit long double (one rounding, relative error
 * 2^-64, so at most 0.006 units of the 17th digit); when that cannot decide the rounding (a
 * fraction within 0.01 of one half), or the scale is beyond exact powers of ten, it falls
 * back to snprintf.  tests/test_fmt.c compares it with snprintf on 10^6 random doubles. */
#include "base/base.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const long double pow10l_tab[28] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L,
    1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};

int cf_fmt17(double v, char *out)
{
  /* the fast path needs the x87 80-bit format (64-bit mantissa) and arithmetic that honours
   * it: valgrind, for one, computes long doubles in 64 bits, and then printf is used */
  volatile long double one = 1.0L, tiny = 0x1p-63L;
  if (!isfinite(v) || LDBL_MANT_DIG < 64 || one + tiny == one) return sprintf(out, "%.17g", v);
  if (v == 0) return sprintf(out, "%s", signbit(v) ? "-0" : "0");
  char *p = out;
  double a = fabs(v);
  int e10 = (int)floor(log10(a));
  unsigned long long D = 0;
  int found = 0;
  for (int attempt = 0; attempt < 3 && !found; attempt++) {
    int k = 16 - e10;
    if (k > 27 || k < -27) return sprintf(out, "%.17g", v);
    long double x = k >= 0 ? (long double)a * pow10l_tab[k] : (long double)a / pow10l_tab[-k];
    /* the scale is decided before rounding: 10^16 <= x < 10^17 */
    if (x < 1e16L) {
      e10--;
      continue;
    }
    if (x >= 1e17L) {
      e10++;
      continue;
    }
    long double fl = floorl(x), frac = x - fl;
    /* too close to a rounding tie or to a change of scale for 64 bits to decide */
    if (fabsl(frac - 0.5L) < 0.01L || x < 1e16L + 0.01L || x > 1e17L - 0.01L) return sprintf(out, "%.17g", v);
    D = (unsigned long long)fl + (frac > 0.5L ? 1u : 0u);
    if (D == 100000000000000000ULL) { /* rounded up to the next power of ten */
      D = 10000000000000000ULL;
      e10++;
    }
    found = 1;
  }
  if (!found) return sprintf(out, "%.17g", v);
  if (D < 10000000000000000ULL || D >= 100000000000000000ULL) return sprintf(out, "%.17g", v);
  char dig[18];
  for (int i = 16; i >= 0; i--) {
    dig[i] = (char)('0' + D % 10);
    D /= 10;
  }
  int nd = 17;
  while (nd > 1 && dig[nd - 1] == '0') nd--; /* %g drops trailing zeros */
  if (v < 0) *p++ = '-';
  if (e10 < -4 || e10 >= 17) {
    *p++ = dig[0];
    if (nd > 1) {
      *p++ = '.';
      memcpy(p, dig + 1, (size_t)(nd - 1));
      p += nd - 1;
    }
    p += sprintf(p, "e%c%02d", e10 < 0 ? '-' : '+', e10 < 0 ? -e10 : e10);
  } else if (e10 >= 0) {
    int ip = e10 + 1;
    for (int i = 0; i < ip; i++) *p++ = i < nd ? dig[i] : '0';
    if (nd > ip) {
      *p++ = '.';
      memcpy(p, dig + ip, (size_t)(nd - ip));
      p += nd - ip;
    }
  } else {
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -e10 - 1; i++) *p++ = '0';
    memcpy(p, dig, (size_t)nd);
    p += nd;
  }
  *p = 0;
  return (int)(p - out);
}
