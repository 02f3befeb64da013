/* The monotonic clock, for the timings that reports print. */
#define _POSIX_C_SOURCE 200809L
#include "base/base.h"

#include <time.h>

/* seconds on the monotonic clock (for the reports' timings; internal.h) */
double cf_now_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
