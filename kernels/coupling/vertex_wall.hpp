#pragma once
// Membrane vertices and the capillary wall (docs/physics.md, membrane–solvent coupling): a
// short-range repulsion keeps every vertex inside,
//   U(delta) = eps (r_w / delta - 1)^2   for a distance delta < r_w from the wall, 0 beyond,
//   F = -dU/delta n_in = 2 eps r_w (r_w / delta - 1) / delta^2 n_in,
// n_in the wall's inward normal. U and F are continuous at r_w (both 0 there) and U diverges at
// the wall, so no finite-energy path crosses it; with the defaults r_w = a/2 and eps = kBT,
// U = kBT at delta = a/4 and 81 kBT at a/20. The solvent sees the wall through its own
// bounce-back; the vertices' solvent neighbours keep them off it in equilibrium anyway.
// Kernel: one thread per vertex; reads x (3 Real), adds to f (3 Real) and energy (1 Real) of
// the vertices in range only; counts vertices at or beyond the wall (delta <= 0), which the
// caller treats as an instability.
#include "kernels/common/types.hpp"

namespace mpcflow::coupling {
template <class Real> struct VertexWallParams {
  Real range = Real(0.5);    // r_w
  Real strength = Real(1);  // eps
};

template <class Real, class Wall, class Exec>
int vertex_wall_force(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& f,
                      const View1<Real, Exec>& energy, const Wall& wall, const VertexWallParams<Real>& p) {
  int outside = 0;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("coupling::vertex_wall"), Kokkos::RangePolicy<Exec>(exec, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(const int i, int& out) {
        const Vec3<Real> r = load3(x, i);
        const Real delta = wall.depth(r);
        if (delta >= p.range) return;
        if (delta <= Real(0)) { ++out; return; }
        const Real q = p.range / delta - Real(1);
        const Real mag = Real(2) * p.strength * p.range * q / (delta * delta);
        const Vec3<Real> n = wall.inward_normal(r);
        for (int d = 0; d < 3; ++d) f(i, d) += mag * n[d];
        energy(i) += p.strength * q * q;
      },
      outside);
  return outside;
}
}  // namespace mpcflow::coupling
