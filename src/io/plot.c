/* Pictures through gnuplot: the one place that starts it. */
#define _POSIX_C_SOURCE 200809L
#include "io/io.h"

#include <stdio.h>
#include <stdlib.h>

FILE *cf_gnuplot_start(const char *script)
{
  /* gnuplot writes its pictures to the files its script names: its stdout and stderr are never the
   * user's (a failed "set output" would otherwise send a PNG to the terminal) */
  FILE *g = popen("gnuplot >/dev/null 2>&1", "w");
  if (!g) return NULL;
  fputs(script, g);
  fflush(g); /* it draws while the caller goes on: several pictures at once */
  return g;
}

cf_status cf_gnuplot_wait(FILE *g)
{
  return pclose(g) == 0 ? CF_OK : CF_EIO;
}

cf_status cf_gnuplot(const char *script)
{
  FILE *g = cf_gnuplot_start(script);
  return g ? cf_gnuplot_wait(g) : CF_EIO;
}
