/* Pictures through gnuplot: the one place that starts it. */
#define _POSIX_C_SOURCE 200809L
#include "io/io.h"

#include <stdio.h>

cf_status cf_gnuplot(const char *script)
{
  /* gnuplot writes its pictures to the files its script names: its stdout and stderr are never the
   * user's (a failed "set output" would otherwise send a PNG to the terminal) */
  FILE *g = popen("gnuplot >/dev/null 2>&1", "w");
  if (!g) return CF_EIO;
  fputs(script, g);
  return pclose(g) == 0 ? CF_OK : CF_EIO;
}
