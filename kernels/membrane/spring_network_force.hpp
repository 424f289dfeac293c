#pragma once
// RBC elastic network (PHYSICS.md §4): zero-rest-length harmonic springs (k_el/2)|r_i - r_j|^2
// on a fixed bond list built once from the initial mesh (never flipped), stored as its own CSR
// adjacency. Shear modulus of the prestressed network mu = sqrt(3) k_el.
// Thread mapping: one thread per vertex, a gather over its springs (no atomics); traffic per
// vertex: its springs' partner positions, 3 force components and 1 energy written.
// Energy: half of each spring to each end.
#include "kernels/common/types.hpp"

namespace mpcflow::membrane {
template <class Space> struct SpringNetwork {
  View1<int, Space> offset, partner;  // N+1, 2 * n_springs
};

template <class Real, class Space>
void spring_network_force(const Space& space, const SpringNetwork<Space>& net, const Vec3View<Real, Space>& x,
                          const Vec3View<Real, Space>& f, const View1<Real, Space>& e, Real k_el) {
  const int n = int(x.extent(0));
  const auto offset = net.offset, partner = net.partner;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::spring_network_force"), Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        const Vec3<Real> xi = load3(x, i);
        Vec3<Real> d{0, 0, 0};
        Real r2 = 0;
        for (int s = offset(i); s < offset(i + 1); ++s) {
          const Vec3<Real> dij = xi - load3(x, partner(s));
          d += dij;
          r2 += norm2(dij);
        }
        f(i, 0) -= k_el * d.x; f(i, 1) -= k_el * d.y; f(i, 2) -= k_el * d.z;
        e(i) += Real(0.25) * k_el * r2;
      });
}
}  // namespace mpcflow::membrane
