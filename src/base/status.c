/* Status codes and their messages: the single list in curvefold.h (CF_STATUS_LIST). */
#include "base/base.h"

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

const char *cf_status_name(cf_status status)
{
  switch (status) {
  case CF_OK: return "ok";
  case CF_EKAPPA: return "kappa";
  case CF_EFLAT: return "flat";
  case CF_ECROSS: return "cross";
  case CF_EMISS: return "miss";
  case CF_ETANGENT: return "tangent";
  case CF_EINFLECT: return "inflect";
  case CF_ENOPATH: return "nopath";
  case CF_ESELF: return "self";
  case CF_ETILES: return "tiles";
  case CF_EDESIGN: return "design";
  case CF_EANGLE: return "angle";
  case CF_ECLOSE: return "close";
  case CF_ESTRAIGHT: return "straight";
  case CF_EINVAL: return "invalid";
  case CF_ENOMEM: return "nomem";
  case CF_EEXPR: return "expr";
  case CF_ESOLVER: return "solver";
  case CF_EQUAD: return "quad";
  case CF_ENONFINITE: return "nonfinite";
  case CF_EIO: return "io";
  case CF_ESTEP: return "step";
  }
  return "unknown";
}
