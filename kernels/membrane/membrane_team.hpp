#pragma once
// The team of one membrane in the league-over-membranes kernels (force pass, substeps, flip sweep).
#include "kernels/common/types.hpp"

namespace mpcflow::membrane {
// Threads per membrane: on a CPU the threads shared out over the membranes (one cell on two
// threads: a team of two; a hundred cells: one thread each); on a device a block per membrane.
// Results do not depend on it (gathers in a fixed order, the volume summed alike by every thread).
template <class Space> int membrane_team_size(const Space& space, int n_membranes) {
  if (!Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible) return 128;
  const int t = space.concurrency() / (n_membranes > 0 ? n_membranes : 1);
  return t < 1 ? 1 : t;
}
}  // namespace mpcflow::membrane
