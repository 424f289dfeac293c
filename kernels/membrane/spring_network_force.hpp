#pragma once
// RBC elastic network (PHYSICS.md §4): zero-rest-length harmonic springs (k_el/2)|r_i - r_j|^2
// on a fixed bond list built once from the initial mesh (never flipped), stored as its own CSR
// adjacency. Shear modulus of the prestressed network mu = sqrt(3) k_el.
// The force, a gather over each vertex's springs with half of each spring's energy to each end,
// is part of the membrane force pass (cell_forces.hpp).
#include "kernels/common/types.hpp"

namespace mpcflow::membrane {
template <class Space> struct SpringNetwork {
  View1<int, Space> offset, partner;  // N+1, 2 * n_springs
};

}  // namespace mpcflow::membrane
