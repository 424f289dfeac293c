// Sphere meshes and the device topology: closed, oriented, Euler characteristic 2; the device
// rings and edges against the reference built from the same triangles.
#include <gtest/gtest.h>
#include <algorithm>
#include <tuple>
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;

TEST(MembraneMesh, SphereIsClosedAndOutward) {
  for (int n : {4, 12, 50, 162, 500, 1001}) {
    SCOPED_TRACE(n);
    const MembraneMesh m = make_sphere_mesh(n, 3.0);
    EXPECT_NO_THROW(check_closed_surface(m));
    EXPECT_EQ(int(m.triangles.size()), 2 * n - 4);
    for (const auto& t : m.triangles) {  // outward: normal . centroid > 0 on a sphere about 0
      double nc = 0;
      const auto &a = m.x[t[0]], &b = m.x[t[1]], &c = m.x[t[2]];
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      for (int d = 0; d < 3; ++d) nc += nrm[d] * (a[d] + b[d] + c[d]);
      EXPECT_GT(nc, 0);
    }
  }
}

// The paper's vesicle: 500 vertices, mean triangle area S0 = 0.41 -> area 996 * 0.41 = 408 a^2
// and mean bond within 3% of a. For a given area the equilateral triangle has the shortest
// sides, so the mean bond is at least sqrt(4 S0 / sqrt 3) = 0.973 a (measured: 1.004 a).
TEST(MembraneMesh, PaperVesicleScale) {
  const double r = sphere_radius_for_triangle_area(500, 0.41);
  const MembraneMesh m = make_sphere_mesh(500, r);
  EXPECT_NEAR(mesh_area(m), 996 * 0.41, 1e-9 * 408);
  EXPECT_GE(mean_bond_length(m), MembraneModel::bond_length_for_area(0.41));
  EXPECT_NEAR(mean_bond_length(m), 1.0, 0.03);
}

TEST(MembraneMesh, OblateKeepsAreaAndFlattens) {
  MembraneMesh m = make_sphere_mesh(500, 5.7);
  const double a0 = mesh_area(m);
  deform_to_spheroid(m, 0.5);
  EXPECT_NEAR(mesh_area(m), a0, 1e-12 * a0);
  double zmax = 0, xmax = 0;
  for (const auto& p : m.x) { zmax = std::max(zmax, std::fabs(p[2])); xmax = std::max(xmax, std::fabs(p[0])); }
  EXPECT_NEAR(zmax / xmax, 0.5, 0.01);
}

// The prolate start of the fluid vesicle's metastable branch (membrane.initial_shape = "prolate"):
// the equal-area map keeps the area and every bond inside the tether's hard limits
// [l_min, l_max] = [0.67, 1.4] b of the relaxation, at the paper's N = 500 and at N = 2000, over
// the allowed prolate_ratio range (1, 6] (measured: 0.73-1.35 b).
TEST(MembraneMesh, ProlateKeepsAreaAndBondsAndElongates) {
  for (const int n : {500, 2000})
    for (const double ratio : {2.0, 3.0, 4.5, 6.0}) {
      const double s0 = 407.0 / (2 * n - 4), b = MembraneModel::bond_length_for_area(s0);
      MembraneMesh m = make_sphere_mesh(n, sphere_radius_for_triangle_area(n, s0));
      const double a0 = mesh_area(m);
      deform_to_spheroid(m, ratio);
      EXPECT_NEAR(mesh_area(m), a0, 1e-12 * a0);
      double zmax = 0, xmax = 0, lo = 1e300, hi = 0;
      for (const auto& p : m.x) { zmax = std::max(zmax, std::fabs(p[2])); xmax = std::max(xmax, std::hypot(p[0], p[1])); }
      for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) {
          const auto &p = m.x[t[k]], &q = m.x[t[(k + 1) % 3]];
          const double l = std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
          lo = std::min(lo, l / b);
          hi = std::max(hi, l / b);
        }
      EXPECT_NEAR(zmax / xmax, ratio, 0.02 * ratio) << n << " " << ratio;
      EXPECT_GT(lo, 0.67) << n << " " << ratio;
      EXPECT_LT(hi, 1.4) << n << " " << ratio;
    }
}

TEST(MembraneMesh, RejectsOpenSurface) {
  MembraneMesh m = make_sphere_mesh(50, 2.0);
  m.triangles.pop_back();
  m.triangle_offset.back() -= 1;
  EXPECT_THROW(check_closed_surface(m), std::runtime_error);
  EXPECT_THROW((MembraneState<double>::from_mesh(m, {1.0})), std::runtime_error);
}

TEST(MembraneTopology, MatchesReference) {
  MembraneMesh mesh = test::distorted_sphere(162, 1.0, 0.1, 3);
  append_membrane(mesh, test::distorted_sphere(50, 1.0, 0.1, 4), {15, 0, 0});
  const auto s = MembraneState<double>::from_mesh(mesh, {1.0, 1.0});
  auto edges = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.topo.edges);
  auto etri = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.topo.edge_tri);
  std::vector<std::tuple<int, int, int, int, int, int>> got, want;
  for (int e = 0; e < int(edges.extent(0)); ++e)
    got.emplace_back(edges(e, 0), edges(e, 1), edges(e, 2), edges(e, 3), etri(e, 0), etri(e, 1));
  for (const auto& e : reference::topology_rebuild_reference(test::to_ref(mesh)))
    want.emplace_back(e.a, e.b, e.c, e.d, e.t0, e.t1);
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);
  // ring slot k of vertex i is triangle (i, nb[k], nb[k+1]) up to rotation
  auto deg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.topo.deg);
  auto ring = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.topo.ring);
  auto rt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.topo.ring_tri);
  auto re = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.topo.ring_edge);
  for (int i = 0; i < mesh.n_vertices(); ++i)
    for (int k = 0; k < deg(i); ++k) {
      const int nxt = ring(i, (k + 1) % deg(i));
      auto t = mesh.triangles[rt(i, k)];
      while (t[0] != i) std::rotate(t.begin(), t.begin() + 1, t.end());
      EXPECT_EQ(t[1], ring(i, k));
      EXPECT_EQ(t[2], nxt);
      // slot k's bond is the edge {i, ring(i, k)}
      EXPECT_EQ(std::minmax(edges(re(i, k), 0), edges(re(i, k), 1)), std::minmax(i, ring(i, k)));
    }
}
