#pragma once
// Detects a membrane time step that is too large before it explodes silently: a vertex is bad
// when its position, velocity or force is not finite, when it moved more than max_step in one
// substep (|v| dt), or when one of its bonds left the tether range (l_min, l_max), where the
// smooth potentials are singular. Returns the lowest bad vertex id (n if none) and its reason,
// so the report is the same on every backend; the caller names the force term (see
// membrane_dynamics.hpp).
// Thread mapping: one thread per vertex, a min-reduction; traffic 9 reals + deg positions.
#include "kernels/membrane/topology_rebuild.hpp"

namespace mpcflow::membrane {
// (beyond_wall: set by the membrane force pass for a vertex at or beyond the vertex wall)
enum class Instability : int { none = 0, not_finite = 1, large_step = 2, bond_short = 3, bond_long = 4, beyond_wall = 5 };

template <class Real> KOKKOS_INLINE_FUNCTION bool finite(Real a) { return a == a && a - a == Real(0); }

template <class Real, class Space>
int stability_check(const Space& space, const MeshTopology<Space>& topo, const Vec3View<Real, Space>& x,
                    const Vec3View<Real, Space>& v, const Vec3View<Real, Space>& f, Real dt, Real max_step,
                    Real l_min, Real l_max, Instability& reason) {
  const int n = int(x.extent(0));
  const auto t = topo;
  auto classify = KOKKOS_LAMBDA(int i) {
    const Vec3<Real> xi = load3(x, i), vi = load3(v, i), fi = load3(f, i);
    if (!finite(norm2(xi)) || !finite(norm2(vi)) || !finite(norm2(fi))) return int(Instability::not_finite);
    if (norm(vi) * dt > max_step) return int(Instability::large_step);
    for (int k = 0; k < t.deg(i); ++k) {
      const Real r = norm(xi - load3(x, t.ring(i, k)));
      if (r <= l_min) return int(Instability::bond_short);
      if (r >= l_max) return int(Instability::bond_long);
    }
    return int(Instability::none);
  };
  int first = n;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("membrane::stability_check"), Kokkos::RangePolicy<Space>(space, 0, n),
      KOKKOS_LAMBDA(int i, int& lo) {
        if (classify(i) != int(Instability::none) && i < lo) lo = i;
      },
      Kokkos::Min<int>(first));
  if (first > n) first = n;  // the Min reducer starts at INT_MAX
  reason = Instability::none;
  if (first < n) {
    int r = 0;
    Kokkos::parallel_reduce(
        MPCFLOW_LABEL("membrane::stability_reason"), Kokkos::RangePolicy<Space>(space, first, first + 1),
        KOKKOS_LAMBDA(int i, int& out) { out = classify(i); }, r);
    reason = Instability(r);
  }
  return first;
}
}  // namespace mpcflow::membrane
