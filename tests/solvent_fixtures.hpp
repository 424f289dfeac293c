#pragma once
// Shared set-up for the solvent kernel tests: random particles inside a geometry, copied
// between reference vectors and Kokkos Views.
#include <random>
#include <Kokkos_Core.hpp>
#include "kernels/common/types.hpp"
#include "kernels/solvent/stream.hpp"
#include "kernels/walls/cylinder_wall.hpp"
#include "kernels/walls/slit_wall.hpp"
#include "src/reference/solvent_reference.hpp"

namespace mpcflow::testing {
template <class R, class E> struct Config {
  using Real = R;
  using Exec = E;
};
using Backends = ::testing::Types<Config<double, Kokkos::Serial>, Config<double, Kokkos::DefaultExecutionSpace>,
                                  Config<float, Kokkos::Serial>, Config<float, Kokkos::DefaultExecutionSpace>>;
// The host backends (the kernels that run a host task beside a launch: overlap_membrane.hpp).
using HostBackends = ::testing::Types<Config<double, Kokkos::Serial>, Config<double, Kokkos::DefaultHostExecutionSpace>,
                                      Config<float, Kokkos::DefaultHostExecutionSpace>>;

// Cylinder of radius 5 in an 12 x 12 x 10 box; slit of width 8 in 10 x 10 x 10.
template <class Real> reference::BoxSpec<Real> cylinder_box() { return {12, 12, 10, Real(1)}; }
template <class Real> reference::WallSpec<Real> cylinder_spec() {
  reference::WallSpec<Real> w;
  w.kind = reference::WallKind::cylinder;
  w.radius = 5; w.cx = 6; w.cy = 6;
  return w;
}
template <class Real> walls::CylinderWall<Real> cylinder_wall() { return {Real(5), Real(6), Real(6)}; }
template <class Real> reference::BoxSpec<Real> slit_box() { return {10, 10, 10, Real(1)}; }
template <class Real> reference::WallSpec<Real> slit_spec() {
  reference::WallSpec<Real> w;
  w.kind = reference::WallKind::slit;
  w.y_lo = 1; w.y_hi = 9;
  return w;
}
template <class Real> walls::SlitWall<Real> slit_wall() { return {Real(1), Real(9)}; }

// n particles uniform in the fluid domain, Gaussian velocities of variance kT plus a drift.
template <class Real>
reference::Particles<Real> random_particles(int n, const reference::BoxSpec<Real>& box,
                                            const reference::WallSpec<Real>& w, unsigned seed,
                                            double sigma = 1.0, double drift = 0.0) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> ux(0, box.a * box.nx), uy(0, box.a * box.ny), uz(0, box.a * box.nz);
  std::normal_distribution<double> gauss(0.0, sigma);
  reference::Particles<Real> p;
  while (int(p.r.size()) < n) {
    std::array<Real, 3> r{Real(ux(gen)), Real(uy(gen)), Real(uz(gen))};
    bool ok = true;
    if (w.kind == reference::WallKind::cylinder)
      ok = (r[0] - w.cx) * (r[0] - w.cx) + (r[1] - w.cy) * (r[1] - w.cy) < w.radius * w.radius * Real(0.999);
    if (w.kind == reference::WallKind::slit) ok = r[1] > w.y_lo + Real(1e-3) && r[1] < w.y_hi - Real(1e-3);
    if (!ok) continue;
    p.r.push_back(r);
    p.v.push_back({Real(gauss(gen)), Real(gauss(gen)), Real(gauss(gen) + drift)});
  }
  return p;
}

template <class Real, class Exec>
Vec3View<Real, Exec> to_view(const std::vector<std::array<Real, 3>>& a, const std::string& label) {
  Vec3View<Real, Exec> v(label, a.size());
  auto h = Kokkos::create_mirror_view(v);
  for (size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < 3; ++d) h(i, d) = a[i][d];
  Kokkos::deep_copy(v, h);
  return v;
}

template <class View>
std::vector<std::array<typename View::non_const_value_type, 3>> from_view(const View& v) {
  using Real = typename View::non_const_value_type;
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  std::vector<std::array<Real, 3>> a(v.extent(0));
  for (size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < 3; ++d) a[i][d] = h(i, d);
  return a;
}

template <class Real> std::array<Real, 3> arr(Vec3<Real> a) { return {a.x, a.y, a.z}; }
template <class Real> Grid<Real> grid_of(const reference::BoxSpec<Real>& b) { return {b.nx, b.ny, b.nz, b.a}; }
// One streaming step; returns how many particles ended outside the wall.
template <class Exec, class Real, class Wall>
int stream_escapes(const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v, const Wall& wall,
                   const solvent::StreamParams<Real>& sp) {
  Kokkos::View<int, typename Exec::memory_space> escaped("escaped");
  solvent::stream(Exec(), x, v, wall, sp, escaped);
  int out = 0;
  Kokkos::deep_copy(out, escaped);
  return out;
}
}  // namespace mpcflow::testing
