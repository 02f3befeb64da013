/* Pictures through gnuplot: the one place that starts it. */
#define _POSIX_C_SOURCE 200809L
#include "io/io.h"

#include <stdio.h>

cf_status cf_gnuplot(const char *script)
{
  FILE *g = popen("gnuplot 2>/dev/null", "w");
  if (!g) return CF_EIO;
  fputs(script, g);
  return pclose(g) == 0 ? CF_OK : CF_EIO;
}
