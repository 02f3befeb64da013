/* Status codes and their messages: the single list in curvefold.h (CF_STATUS_LIST). */
#include "curvefold.h"

const char *cf_strerror(cf_status status)
{
  switch (status) {
#define CF_X(name, code, msg) \
  case name:                  \
    return msg;
    CF_STATUS_LIST(CF_X)
#undef CF_X
  }
  return "unknown status";
}

int cf_status_is_domain(cf_status status) { return status > 0; }
