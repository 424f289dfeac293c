#pragma once
// Thread placement for the OpenMP backend unless the user chose one: one thread per core,
// spread, so that the per-thread chunks of the cell sort stay on their core's cache.
#include <cstdlib>

namespace mpcflow {
inline void set_openmp_defaults() {
  setenv("OMP_PROC_BIND", "spread", 0);
  setenv("OMP_PLACES", "threads", 0);
}
}  // namespace mpcflow
