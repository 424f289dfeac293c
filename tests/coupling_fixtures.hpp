#pragma once
// Shared set-up of the coupling tests: membranes (sphere meshes) placed across z = 0 and moved
// over one step, copied to Views and to the reference's vectors.
#include <random>
#include "kernels/coupling/triangle_bins.hpp"
#include "src/reference/coupling_reference.hpp"
#include "src/state/membrane_mesh.hpp"
#include "tests/solvent_fixtures.hpp"

namespace mpcflow::testing {
// Two n-vertex spheres of radius rad, centred at (cx0, cy, z0) and (cx1, cy, z0) (z0 < rad: both
// cross z = 0, vertices below it unwrapped), and end-of-step positions: a common drift plus an
// independent displacement of each vertex, uniform in [-jitter, jitter].
inline reference::SurfaceSpec moving_spheres(int n, double rad, std::array<double, 4> centres, double jitter,
                                             std::array<double, 3> drift, unsigned seed) {
  MembraneMesh mesh;
  const MembraneMesh one = make_sphere_mesh(n, rad);
  append_membrane(mesh, one, {centres[0], centres[2], centres[3]});
  append_membrane(mesh, one, {centres[1], centres[2], centres[3]});
  reference::SurfaceSpec s;
  s.tri = mesh.triangles;
  s.x0 = mesh.x;
  s.x1 = mesh.x;
  for (int m = 0; m < 2; ++m)
    for (int t = mesh.triangle_offset[m]; t < mesh.triangle_offset[m + 1]; ++t) s.membrane.push_back(m);
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (auto& x : s.x1)
    for (int d = 0; d < 3; ++d) x[d] += drift[d] + u(gen);
  return s;
}

template <class Space> Kokkos::View<int* [3], Kokkos::LayoutRight, typename Space::memory_space> triangles_view(
    const std::vector<std::array<int, 3>>& t) {
  Kokkos::View<int* [3], Kokkos::LayoutRight, typename Space::memory_space> v("tri", t.size());
  auto h = Kokkos::create_mirror_view(v);
  for (size_t k = 0; k < t.size(); ++k)
    for (int d = 0; d < 3; ++d) h(k, d) = t[k][d];
  Kokkos::deep_copy(v, h);
  return v;
}

// Membrane of each vertex (from the triangles' membranes) and the vertex ranges of the two spheres.
template <class Space> View1<int, Space> vertex_membranes(const reference::SurfaceSpec& s) {
  View1<int, Space> id("membrane_id", s.x0.size());
  auto h = Kokkos::create_mirror_view(id);
  for (size_t t = 0; t < s.tri.size(); ++t)
    for (int k = 0; k < 3; ++k) h(s.tri[t][k]) = s.membrane[t];
  Kokkos::deep_copy(id, h);
  return id;
}
template <class Space> View1<int, Space> sphere_vertex_offsets(const reference::SurfaceSpec& s) {
  View1<int, Space> vo("vertex_offset", 3);
  auto h = Kokkos::create_mirror_view(vo);
  h(0) = 0;
  h(1) = int(s.x0.size()) / 2;
  h(2) = int(s.x0.size());
  Kokkos::deep_copy(vo, h);
  return vo;
}
// The bounce-back's bins (a/2, padded by push) of the surface moving x0 -> x1.
template <class Real, class Space, class TriView>
void bin_surface(coupling::TriangleBins<Real, Space>& bins, const TriView& tri, const Vec3View<Real, Space>& x0,
                 const Vec3View<Real, Space>& x1, const View1<int, Space>& membrane_id, const Grid<Real>& g, Real push) {
  coupling::bin_triangles(Space(), bins, tri, x0, x1, membrane_id, 2, coupling::box_of(g), Real(0.5) * g.a, push, false);
}

template <class Real> std::vector<std::array<Real, 3>> as_real(const std::vector<std::array<double, 3>>& a) {
  std::vector<std::array<Real, 3>> out(a.size());
  for (size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < 3; ++d) out[i][d] = Real(a[i][d]);
  return out;
}
template <class Real> std::vector<std::array<double, 3>> as_double(const std::vector<std::array<Real, 3>>& a) {
  std::vector<std::array<double, 3>> out(a.size());
  for (size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < 3; ++d) out[i][d] = double(a[i][d]);
  return out;
}
}  // namespace mpcflow::testing
