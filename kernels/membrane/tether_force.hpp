#pragma once
// Tether bonds and vertex excluded volume (PHYSICS.md §4, smooth potentials with a flat middle),
// functions of r / b with b the mesh's bond length, so the shape does not change with N:
//   U_rep(r) = k_b exp(b/(r - l_c1)) b / (r - l_min)   for r < l_c1, every vertex pair;
//   U_att(r) = k_b exp(b/(l_c0 - r)) b / (l_max - r)   for r > l_c0, bonded pairs only.
// Force on i: -sum_j U'(r_ij) (r_i - r_j)/r_ij, a gather over the ring (bonds) and over the
// neighbour list (all pairs of the membrane), in the membrane force pass (cell_forces.hpp).
#include "kernels/membrane/topology_rebuild.hpp"

namespace mpcflow::membrane {
template <class Real> struct TetherParams {
  Real k_b, l_min, l_c1, l_c0, l_max;  // limits in absolute lengths
  Real b = Real(1);                     // length unit of the potentials (the mean bond)

  // U_rep and dU_rep/dr (zero beyond l_c1). With s = b/(r - l_c1), t = 1/(r - l_min):
  // U = k_b b t e^s, dU/dr = -U (s^2/b + t).
  KOKKOS_INLINE_FUNCTION void repulsion(Real r, Real& u, Real& du) const {
    u = du = Real(0);
    if (r >= l_c1) return;
    const Real s = b / (r - l_c1), t = Real(1) / (r - l_min), ex = k_b * math::exp(s);
    u = ex * b * t;
    du = -u * (s * s / b + t);
  }
  // U_att and dU_att/dr (zero below l_c0); s = b/(l_c0 - r), t = 1/(l_max - r).
  KOKKOS_INLINE_FUNCTION void attraction(Real r, Real& u, Real& du) const {
    u = du = Real(0);
    if (r <= l_c0) return;
    const Real s = b / (l_c0 - r), t = Real(1) / (l_max - r), ex = k_b * math::exp(s);
    u = ex * b * t;
    du = u * (s * s / b + t);
  }
};

}  // namespace mpcflow::membrane
