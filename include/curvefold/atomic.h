/* curvefold/atomic.h: atomic files: a temporary file renamed over the target when complete.  Layer: base (src/base); part of curvefold.h. */
#ifndef CURVEFOLD_ATOMIC_H
#define CURVEFOLD_ATOMIC_H

#include <stddef.h>
#include "status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Write `len` bytes atomically (temporary file + rename): a failed write never leaves a
 * partial file. */
cf_status cf_write_atomic(const char *path, const char *data, size_t len);

#ifdef __cplusplus
}
#endif
#endif
