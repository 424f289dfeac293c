#pragma once
// Tether bonds and vertex excluded volume (PHYSICS.md §4, smooth potentials with a flat middle),
// functions of r / b with b the mesh's bond length, so the shape does not change with N:
//   U_rep(r) = k_b exp(b/(r - l_c1)) b / (r - l_min)   for r < l_c1, every vertex pair;
//   U_att(r) = k_b exp(b/(l_c0 - r)) b / (l_max - r)   for r > l_c0, bonded pairs only.
// Force on i: -sum_j U'(r_ij) (r_i - r_j)/r_ij, a gather over the ring (bonds) and over the
// hashed cells (all pairs), so each pair is evaluated twice, once per end, with no atomics.
// Energy: half of every pair term is added to each end, e(i) += .
// Thread mapping: one thread per vertex. Traffic per vertex: its position, its deg ring
// neighbours and ~27 cells' members (positions), 3 force components and 1 energy written.
#include "kernels/membrane/topology_rebuild.hpp"
#include "kernels/membrane/vertex_cells.hpp"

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

template <class Real, class Space>
void tether_force(const Space& space, const MeshTopology<Space>& topo, const VertexCells<Real, Space>& cells,
                  const Vec3View<Real, Space>& x, const Vec3View<Real, Space>& f, const View1<Real, Space>& e,
                  TetherParams<Real> p) {
  const int n = int(x.extent(0));
  const auto ring_offset = topo.ring_offset, ring = topo.ring;
  const auto c = cells;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::tether_force"), Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        const Vec3<Real> xi = load3(x, i);
        Vec3<Real> fi{0, 0, 0};
        Real ei = 0;
        auto add = [&](int j, bool bonded) {
          const Vec3<Real> d = xi - load3(x, j);
          const Real r = norm(d);
          Real u, du;
          if (bonded) p.attraction(r, u, du);
          else p.repulsion(r, u, du);
          fi -= (du / r) * d;
          ei += Real(0.5) * u;
        };
        for (int s = ring_offset(i); s < ring_offset(i + 1); ++s) add(ring(s), true);
        for_each_nearby(c, x, xi, i, [&](int j) { add(j, false); });
        f(i, 0) += fi.x; f(i, 1) += fi.y; f(i, 2) += fi.z;
        e(i) += ei;
      });
}
}  // namespace mpcflow::membrane
