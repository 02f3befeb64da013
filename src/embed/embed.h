/* src/embed: the embedding layer, on top of the library: handles and plain arrays for host
 * programs and bindings.  Internal to the library (not installed). */
#ifndef CF_EMBED_INTERNAL_H
#define CF_EMBED_INTERNAL_H

#include "io/io.h"
#include "curvefold/embed.h"

#endif
