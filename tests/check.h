/* A tiny check helper for the tests: every check states its case as a sentence and its
 * tolerance; NaN never passes; the program ends with "N passed, N failed" and its exit code
 * says whether all passed. */
#ifndef CF_CHECK_H
#define CF_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_passed, check_failed;

static inline int check_rel(double got, double want, double rtol, const char *what)
{
  double err = fabs(got - want), scale = fabs(want);
  int ok = isfinite(got) && isfinite(want) && err <= rtol * (scale > 0 ? scale : 1.0);
  if (ok) check_passed++;
  else {
    check_failed++;
    printf("FAIL: %s (got %.17g, want %.17g, rel err %.3g > %.3g)\n", what, got, want,
           scale > 0 ? err / scale : err, rtol);
  }
  return ok;
}

static inline int check_abs(double got, double want, double atol, const char *what)
{
  int ok = isfinite(got) && isfinite(want) && fabs(got - want) <= atol;
  if (ok) check_passed++;
  else {
    check_failed++;
    printf("FAIL: %s (got %.17g, want %.17g, abs err %.3g > %.3g)\n", what, got, want,
           fabs(got - want), atol);
  }
  return ok;
}

static inline int check_true(int cond, const char *what)
{
  if (cond) check_passed++;
  else {
    check_failed++;
    printf("FAIL: %s\n", what);
  }
  return cond;
}

static inline int check_int(long got, long want, const char *what)
{
  if (got == want) check_passed++;
  else {
    check_failed++;
    printf("FAIL: %s (got %ld, want %ld)\n", what, got, want);
  }
  return got == want;
}

static inline int check_summary(void)
{
  printf("%d passed, %d failed\n", check_passed, check_failed);
  return check_failed == 0 && check_passed > 0 ? 0 : 1;
}

#endif
