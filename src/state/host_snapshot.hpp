#pragma once
// Host copy of a particle set's positions and velocities, interleaved per particle
// (x, vx, y, vy, z, vz): what the determinism tests compare bit for bit.
#include <vector>
#include <Kokkos_Core.hpp>

namespace mpcflow {
template <class X, class V> std::vector<double> host_snapshot(const X& x, const V& v) {
  auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), x);
  auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  std::vector<double> out;
  out.reserve(6 * x.extent(0));
  for (size_t i = 0; i < x.extent(0); ++i)
    for (int d = 0; d < 3; ++d) {
      out.push_back(hx(i, d));
      out.push_back(hv(i, d));
    }
  return out;
}
}  // namespace mpcflow
