#pragma once
// Every SUNDIALS version difference lives here (docs/numerics.md): 6.x creates a
// context with a null communicator pointer, 7.x with SUN_COMM_NULL; 7.x drops
// `realtype` for `sunrealtype` (6.4 already has sunrealtype).
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_types.h>

namespace hybrid::sundials {

inline int create_context(SUNContext* ctx) {
#if SUNDIALS_VERSION_MAJOR >= 7
  return SUNContext_Create(SUN_COMM_NULL, ctx);
#else
  return SUNContext_Create(nullptr, ctx);
#endif
}

static_assert(sizeof(sunrealtype) == sizeof(double), "libhybrid needs SUNDIALS built with double precision");

}  // namespace hybrid::sundials
