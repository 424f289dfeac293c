#pragma once
// Local triangle-area constraint and global volume constraint (PHYSICS.md §4):
//   U_S = (k_S/2) sum_t (S_t - S0)^2,   dS_t/dr_i = (1/2) (r_a - r_b) x n_t  for t = (i, a, b);
//   U_V = (k_V/2) sum_m (V_m - V0_m)^2, V_m = (1/6) sum_t r1.(r2 x r3) (taken relative to the
//   membrane's first vertex, which leaves V unchanged on a closed surface and keeps float
//   precision far from the origin), dV/dr_i = (1/6) sum_{t=(i,a,b)} (r_a - r_i) x (r_b - r_i)
//   (the r_i terms telescope to zero around a closed ring).
// The forces are computed in the membrane force pass (cell_forces.hpp); this file keeps
//   membrane_volume: one thread per membrane, a serial sum over its triangles in index order
//                    (deterministic for any thread count); reads 9 reals per triangle; for the
//                    volume ramp, which needs V before the first force pass (the force pass
//                    and the flip sweep sum V per block of triangles, membrane_team.hpp).
#include "kernels/membrane/topology_rebuild.hpp"

namespace mpcflow::membrane {
template <class Real, class Space>
void membrane_volume(const Space& space, const MeshTopology<Space>& topo, const Vec3View<Real, Space>& x,
                     const View1<int, Space>& triangle_offset, const View1<Real, Space>& volume) {
  const int nm = int(volume.extent(0));
  const auto tri = topo.triangles;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::volume"), Kokkos::RangePolicy<Space>(space, 0, nm), KOKKOS_LAMBDA(int m) {
        const int t0 = triangle_offset(m), t1 = triangle_offset(m + 1);
        const Vec3<Real> o = load3(x, tri(t0, 0));
        Real v = 0;
        for (int t = t0; t < t1; ++t)
          v += dot(load3(x, tri(t, 0)) - o, cross(load3(x, tri(t, 1)) - o, load3(x, tri(t, 2)) - o));
        volume(m) = v / Real(6);
      });
}

}  // namespace mpcflow::membrane
