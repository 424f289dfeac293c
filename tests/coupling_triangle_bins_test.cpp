// Triangle bins (kernels/coupling/triangle_bins.hpp) against their twin
// (src/reference/triangle_bins_reference.cpp) on random moving meshes: several membranes (one
// across z = 0, one across x = L, one coarse enough that its bins grow, a random triangle soup, one
// without triangles), built on Serial (no atomics) and on the default backend (atomic count and
// fill) and, on a host, on Serial into the default backend's memory (the pipeline's way). The twin
// does the kernel's operations in the same order: geometry bitwise equal, the same triangles in
// every bin (sorted: the atomic fill's order is not fixed; in triangle order on Serial).
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <random>
#include "kernels/coupling/membrane_bounce_back.hpp"
#include "src/reference/triangle_bins_reference.hpp"
#include "tests/coupling_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;

template <class C> class TriangleBins : public ::testing::Test {};
TYPED_TEST_SUITE(TriangleBins, Backends);

namespace {
struct Meshes {
  std::vector<std::array<int, 3>> tri;
  std::vector<std::array<double, 3>> x0, x1;
  std::vector<int> membrane_id;  // per vertex
  int n_membranes = 0;
};
// Four membranes in a 10^3 box plus an empty fifth; each moves by its own drift plus a jitter of
// 0.05 per vertex. radius_scale enlarges the spheres (a too large one must be refused).
Meshes random_meshes(unsigned seed, double radius_scale = 1) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Meshes M;
  auto add = [&](const std::vector<std::array<double, 3>>& x, const std::vector<std::array<int, 3>>& t) {
    const int off = int(M.x0.size());
    for (const auto& tr : t) M.tri.push_back({tr[0] + off, tr[1] + off, tr[2] + off});
    const std::array<double, 3> drift{0.1 * u(gen), 0.1 * u(gen), 0.1 * u(gen)};
    for (const auto& p : x) {
      M.x0.push_back(p);
      M.x1.push_back({p[0] + drift[0] + 0.05 * u(gen), p[1] + drift[1] + 0.05 * u(gen), p[2] + drift[2] + 0.05 * u(gen)});
      M.membrane_id.push_back(M.n_membranes);
    }
    ++M.n_membranes;
  };
  auto sphere = [&](int n, double r, std::array<double, 3> c) {
    MembraneMesh mesh;
    append_membrane(mesh, make_sphere_mesh(n, r * radius_scale), c);
    add(mesh.x, mesh.triangles);
  };
  sphere(80, 1.5, {3, 4, 0.4});     // across z = 0 (unwrapped: z < 0 below)
  sphere(120, 1.8, {9.5, 5, 5});    // across x = L
  sphere(12, 2.5, {5, 5, 6});       // 20 triangles over ~11^3 bins of a/2: the bins grow
  std::vector<std::array<double, 3>> soup_x(40);  // a random soup of 60 triangles in a ball
  for (auto& p : soup_x) p = {2 + u(gen), 8 + u(gen), 7 + u(gen)};
  std::vector<std::array<int, 3>> soup_t(60);
  std::uniform_int_distribution<int> pick(0, 39);
  for (auto& t : soup_t) t = {pick(gen), pick(gen), pick(gen)};
  add(soup_x, soup_t);
  ++M.n_membranes;  // no triangles
  return M;
}

template <class Real, class Run, class Exec>
void check_bins(const Meshes& M, const std::array<Real, 3>& L, Real bin, Real pad, bool columns) {
  const auto ref = reference::triangle_bins_reference<Real>(M.tri, as_real<Real>(M.x0), as_real<Real>(M.x1),
                                                           M.membrane_id, M.n_membranes, L, bin, pad, columns);
  coupling::TriangleBins<Real, Exec> bins;
  View1<int, Exec> mid("membrane_id", M.membrane_id.size());
  {
    auto h = Kokkos::create_mirror_view(mid);
    for (size_t i = 0; i < M.membrane_id.size(); ++i) h(i) = M.membrane_id[i];
    Kokkos::deep_copy(mid, h);
  }
  const auto tri = triangles_view<Exec>(M.tri);
  const auto x0 = to_view<Real, Exec>(as_real<Real>(M.x0), "x0"), x1 = to_view<Real, Exec>(as_real<Real>(M.x1), "x1");
  coupling::bin_triangles(Run(), bins, tri, x0, x1, mid, M.n_membranes, Vec3<Real>{L[0], L[1], L[2]}, bin, pad, columns);
  const std::string where = std::string(columns ? "columns" : "boxes") + ", run on " + Run::name();

  // the bin boxes, bitwise
  int n_bins = 0;
  for (int m = 0; m < M.n_membranes; ++m) {
    const auto& G = bins.grid_host(m);
    const auto& R = ref.grid[m];
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(G.c[d], R.c[d]) << where << " membrane " << m << " axis " << d;
      EXPECT_EQ(G.half[d], R.half[d]) << where << " membrane " << m << " axis " << d;
      EXPECT_EQ(G.n[d], R.n[d]) << where << " membrane " << m << " axis " << d;
    }
    EXPECT_EQ(G.inv_b, R.inv_b) << where << " membrane " << m;
    EXPECT_EQ(G.base, R.base) << where << " membrane " << m;
    n_bins += G.n[0] * G.n[1] * G.n[2];
  }
  ASSERT_EQ(n_bins, int(ref.bins.size())) << where;
  // the coarse sphere's boxes grew (11^3 bins of a/2 > 32 per triangle), the empty membrane has
  // none, the others keep bin = a/2
  if (!columns) {
    EXPECT_LT(ref.grid[2].inv_b, Real(1) / bin) << where;
  }
  EXPECT_EQ(ref.grid[4].n[0], 0) << where;
  EXPECT_EQ(ref.grid[0].inv_b, Real(1) / bin) << where;

  // per triangle geometry, bitwise
  auto bounds = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins.bounds);
  auto shape = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins.shape);
  auto plane = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins.plane);
  auto tmem = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins.tri_membrane);
  for (size_t t = 0; t < M.tri.size(); ++t) {
    ASSERT_EQ(tmem(t), ref.tri_membrane[t]) << where << " triangle " << t;
    for (int k = 0; k < 6; ++k) ASSERT_EQ(bounds(t, k), ref.bounds[t][k]) << where << " triangle " << t << " bounds " << k;
    for (int k = 0; k < 18; ++k) ASSERT_EQ(shape(t, k), ref.shape[t][k]) << where << " triangle " << t << " shape " << k;
    for (int k = 0; k < 5; ++k) ASSERT_EQ(plane(t, k), ref.plane[t][k]) << where << " triangle " << t << " plane " << k;
  }

  // the same triangles in every bin; on Serial in triangle order
  auto offset = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins.offset);
  auto member = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins.member);
  const bool serial = std::is_same<Run, Kokkos::Serial>::value;
  size_t entries = 0, occupied = 0;
  for (int b = 0; b < n_bins; ++b) {
    std::vector<int> got;
    for (int j = offset(b); j < offset(b + 1); ++j) got.push_back(member(j));
    if (!serial) std::sort(got.begin(), got.end());
    ASSERT_EQ(got, ref.bins[b]) << where << " bin " << b;
    entries += got.size();
    occupied += !got.empty();
  }
  EXPECT_GT(entries, 2 * M.tri.size()) << where;  // most triangles span several bins
  EXPECT_GT(occupied, size_t(n_bins) / 20) << where;

  // independent of the twin: each of a triangle's six swept vertex positions, and random points
  // of their convex hull (the moving triangle never leaves it: every point a particle path can
  // meet it at), lie in a bin that lists it (the points are inside the padded box, the bins tile
  // the membrane's box)
  const Real inv_L[3] = {Real(1) / L[0], Real(1) / L[1], Real(1) / L[2]};
  auto listed_at = [&](size_t t, const double w[6]) {
    const auto& G = bins.grid_host(tmem(t));
    int idx[3] = {0, 0, 0};
    for (int d = 0; d < (columns ? 2 : 3); ++d) {
      double p = double(bounds(t, d));  // relative to the bin box's centre
      for (int k = 0; k < 6; ++k) p += w[k] * double(shape(t, 3 * k + d));
      const double rel = p - double(L[d]) * std::floor(p * double(inv_L[d]) + 0.5) + double(G.half[d]);
      idx[d] = std::min(std::max(int(std::floor(rel * double(G.inv_b))), 0), G.n[d] - 1);
    }
    const int b = G.base + (idx[2] * G.n[1] + idx[1]) * G.n[0] + idx[0];
    for (int j = offset(b); j < offset(b + 1); ++j)
      if (member(j) == int(t)) return true;
    return false;
  };
  std::mt19937_64 gen(11);
  std::exponential_distribution<double> expo(1.0);
  for (size_t t = 0; t < M.tri.size(); ++t) {
    for (int k = 0; k < 6; ++k) {
      double w[6] = {0, 0, 0, 0, 0, 0};
      w[k] = 1;
      ASSERT_TRUE(listed_at(t, w)) << where << " triangle " << t << " vertex position " << k << " not in its bin";
    }
    for (int q = 0; q < 16; ++q) {
      double w[6], sum = 0;  // uniform on the simplex of weights
      for (double& x : w) sum += (x = expo(gen));
      for (double& x : w) x /= sum;
      ASSERT_TRUE(listed_at(t, w)) << where << " triangle " << t << ": a point of its swept hull not in its bin";
    }
  }
}

template <class Real, class Exec> void check_all_paths(bool columns) {
  const Meshes M = random_meshes(7u);
  const std::array<Real, 3> L{Real(10), Real(10), Real(10)};
  const Real pad = coupling::BounceParams<Real>::defaults(Real(1)).push;
  check_bins<Real, Exec, Exec>(M, L, Real(0.5), pad, columns);
  if constexpr (!std::is_same<Exec, Kokkos::Serial>::value &&
                Kokkos::SpaceAccessibility<Kokkos::Serial, typename Exec::memory_space>::accessible)
    check_bins<Real, Kokkos::Serial, Exec>(M, L, Real(0.5), pad, columns);
}
}  // namespace

TYPED_TEST(TriangleBins, BoxBinsMatchTwin) {
  check_all_paths<typename TypeParam::Real, typename TypeParam::Exec>(false);
}
TYPED_TEST(TriangleBins, ColumnBinsMatchTwin) {
  check_all_paths<typename TypeParam::Real, typename TypeParam::Exec>(true);
}

// A membrane as long as the periodic box is refused by both, naming the membrane.
TYPED_TEST(TriangleBins, TooLargeMembraneRefused) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const Meshes M = random_meshes(7u, 2.1);  // the third sphere's radius 5.25: wider than L = 10
  const std::array<Real, 3> L{Real(10), Real(10), Real(10)};
  EXPECT_THROW(reference::triangle_bins_reference<Real>(M.tri, as_real<Real>(M.x0), as_real<Real>(M.x1), M.membrane_id,
                                                       M.n_membranes, L, Real(0.5), Real(1e-4), false),
               std::runtime_error);
  coupling::TriangleBins<Real, Exec> bins;
  View1<int, Exec> mid("membrane_id", M.membrane_id.size());
  auto h = Kokkos::create_mirror_view(mid);
  for (size_t i = 0; i < M.membrane_id.size(); ++i) h(i) = M.membrane_id[i];
  Kokkos::deep_copy(mid, h);
  try {
    coupling::bin_triangles(Exec(), bins, triangles_view<Exec>(M.tri), to_view<Real, Exec>(as_real<Real>(M.x0), "x0"),
                            to_view<Real, Exec>(as_real<Real>(M.x1), "x1"), mid, M.n_membranes,
                            Vec3<Real>{L[0], L[1], L[2]}, Real(0.5), Real(1e-4), false);
    ADD_FAILURE() << "bin_triangles accepted a membrane wider than the box";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("membrane 2 spans"), std::string::npos) << e.what();
  }
}
