/* src/io: the output layer: VTK, OBJ, FOLD, CSV and JSON writers, pictures through gnuplot.  Internal to the library (not installed); a module includes the header of its
 * own layer, which includes those of the layers below. */
#ifndef CF_IO_INTERNAL_H
#define CF_IO_INTERNAL_H

#include "app/app.h"
#include "curvefold/output.h"

/* plot.c: run a gnuplot script (CF_EIO when gnuplot is missing or fails) */
cf_status cf_gnuplot(const char *script);

#endif
