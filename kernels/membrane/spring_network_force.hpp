#pragma once
// RBC elastic network (PHYSICS.md §4): zero-rest-length harmonic springs (k_el/2)|r_i - r_j|^2
// on a fixed bond list built once from the initial mesh (never flipped), stored as its own CSR
// adjacency. Shear modulus of the prestressed network mu = sqrt(3) k_el (docs/physics.md §6).
// spring_gather is the per-vertex gather over its springs, half of each spring's energy to each
// end; the membrane force pass (cell_forces.hpp) calls it, and spring_network_force runs it
// alone (one thread per vertex) for the network's own measurements (shear modulus test).
#include "kernels/common/types.hpp"

namespace mpcflow::membrane {
template <class Space> struct SpringNetwork {
  View1<int, Space> offset, partner;  // N+1, 2 * n_springs
};

// Adds vertex i's spring force to fi and its energy share to ei.
template <class Real, class Space, class XV>
KOKKOS_INLINE_FUNCTION void spring_gather(const SpringNetwork<Space>& net, const XV& x, int i, Real k_el,
                                          Vec3<Real>& fi, Real& ei) {
  const Vec3<Real> xi = load3(x, i);
  Vec3<Real> d{0, 0, 0};
  Real r2 = 0;
  for (int q = net.offset(i); q < net.offset(i + 1); ++q) {
    const Vec3<Real> dij = xi - load3(x, net.partner(q));
    d += dij;
    r2 += norm2(dij);
  }
  fi -= k_el * d;
  ei += Real(0.25) * k_el * r2;
}

// f(i) = spring force, e(i) = energy share, for every vertex.
template <class Real, class Space>
void spring_network_force(const Space& space, const SpringNetwork<Space>& net, const Vec3View<Real, Space>& x,
                          const Vec3View<Real, Space>& f, const View1<Real, Space>& e, Real k_el) {
  const SpringNetwork<Space> n = net;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::spring_network_force"), Kokkos::RangePolicy<Space>(space, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(int i) {
        Vec3<Real> fi{0, 0, 0};
        Real ei = 0;
        spring_gather(n, x, i, k_el, fi, ei);
        store3(f, i, fi);
        e(i) = ei;
      });
}
}  // namespace mpcflow::membrane
