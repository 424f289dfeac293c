#pragma once
// Local triangle-area constraint and global volume constraint (PHYSICS.md §4):
//   U_S = (k_S/2) sum_t (S_t - S0)^2,   dS_t/dr_i = (1/2) (r_a - r_b) x n_t  for t = (i, a, b);
//   U_V = (k_V/2) sum_m (V_m - V0_m)^2, V_m = (1/6) sum_t r1.(r2 x r3) (taken relative to the
//   membrane's first vertex, which leaves V unchanged on a closed surface and keeps float
//   precision far from the origin), dV/dr_i = (1/6) sum_{t=(i,a,b)} (r_a - r_i) x (r_b - r_i)
//   (the r_i terms telescope to zero around a closed ring).
// Kernels:
//   membrane_volume: one thread per membrane, a serial sum over its triangles in index order
//                    (deterministic for any thread count); reads 9 reals per triangle.
//   area_volume_force: one thread per vertex, a gather over its deg incident triangles
//                    (2 ring neighbours' positions each); writes 3 force components, 1 energy.
// Energies: a third of each triangle's U_S to each corner; U_V of membrane m to its first vertex.
#include "kernels/membrane/topology_rebuild.hpp"

namespace mpcflow::membrane {
template <class Real> struct AreaVolumeParams {
  Real k_S, S0, k_V;
};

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

template <class Real, class Space>
void area_volume_force(const Space& space, const MeshTopology<Space>& topo, const Vec3View<Real, Space>& x,
                       const View1<int, Space>& membrane_id, const View1<int, Space>& vertex_offset,
                       const View1<Real, Space>& volume, const View1<Real, Space>& volume0,
                       const Vec3View<Real, Space>& f, const View1<Real, Space>& e, AreaVolumeParams<Real> p) {
  const int n = int(x.extent(0));
  const auto ring_offset = topo.ring_offset, ring = topo.ring;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::area_volume_force"), Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        const int off = ring_offset(i), deg = ring_offset(i + 1) - off, m = membrane_id(i);
        const Real dv = volume(m) - volume0(m);
        const Vec3<Real> xi = load3(x, i);
        Vec3<Real> fi{0, 0, 0}, gv{0, 0, 0};
        Real ei = i == vertex_offset(m) ? Real(0.5) * p.k_V * dv * dv : Real(0);
        for (int k = 0; k < deg; ++k) {
          const Vec3<Real> ra = load3(x, ring(off + k)) - xi, rb = load3(x, ring(off + (k + 1) % deg)) - xi;
          const Vec3<Real> nrm = cross(ra, rb);
          const Real two_s = norm(nrm), ds = Real(0.5) * two_s - p.S0;
          // dS/dr_i = (1/2)(r_a - r_b) x n_hat
          fi -= (p.k_S * ds * Real(0.5) / two_s) * cross(ra - rb, nrm);
          ei += p.k_S * ds * ds / Real(6);
          gv += cross(ra, rb);
        }
        fi -= (p.k_V * dv / Real(6)) * gv;
        f(i, 0) += fi.x; f(i, 1) += fi.y; f(i, 2) += fi.z;
        e(i) += ei;
      });
}
}  // namespace mpcflow::membrane
