// Bond flips: one sweep against the serial reference (same proposals, same acceptances, same
// triangles), identical on Serial and OpenMP, and the topology rules hold.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <set>
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;

namespace {
// A distorted 162-vertex sphere (bond 1, displacements up to 8%) with the soft test model.
struct FlipSetup {
  MembraneMesh mesh = test::distorted_sphere(162, 1.0, 0.08, 21);
  MembraneModel model = test::soft_model(0.8, 1.2, 77);
  std::vector<double> v0{70.0};
};

template <class Space> std::vector<std::array<int, 3>> sweep_triangles(const FlipSetup& f, int sweeps, int& accepted) {
  auto s = MembraneState<double, Space>::from_mesh(f.mesh, f.v0);
  MembraneDynamics<double, Space> dyn(f.model, s);
  accepted = 0;
  for (int k = 0; k < sweeps; ++k) accepted += dyn.flip_sweep(s).accepted;
  return s.to_mesh().triangles;
}
}  // namespace

TEST(MembraneFlip, SweepMatchesReference) {
  FlipSetup f;
  auto s = MembraneState<double>::from_mesh(f.mesh, f.v0);
  MembraneDynamics<double> dyn(f.model, s);
  reference::RefMesh rm = test::to_ref(f.mesh);
  const auto& m = f.model;
  int total = 0;
  for (uint32_t sweep = 0; sweep < 6; ++sweep) {
    const auto got = dyn.flip_sweep(s);
    const reference::RefFlipParams rp{m.seed, sweep, m.kBT, m.kappa, m.k_S, m.S0, m.k_V,
                                      {m.k_b, m.l_min, m.l_c1, m.l_c0, m.l_max}, m.deg_min, m.deg_max, f.v0};
    const int want = reference::bond_flip_reference(rm, rp);
    EXPECT_EQ(got.accepted, want) << "sweep " << sweep;
    EXPECT_GT(got.proposed, got.accepted);
    EXPECT_EQ(s.to_mesh().triangles, rm.tri) << "sweep " << sweep;
    total += want;
  }
  EXPECT_GT(total, 5) << "too few acceptances to test anything";
}

TEST(MembraneFlip, SerialEqualsOpenMP) {
  FlipSetup f;
  int a_serial = 0, a_omp = 0;
  const auto t_serial = sweep_triangles<Kokkos::Serial>(f, 20, a_serial);
  const auto t_omp = sweep_triangles<Kokkos::DefaultExecutionSpace>(f, 20, a_omp);
  EXPECT_EQ(a_serial, a_omp);
  EXPECT_EQ(t_serial, t_omp);
  EXPECT_GT(a_serial, 0);
}

// Many sweeps at fixed positions: the mesh stays a closed oriented surface, coordination stays in
// [deg_min, deg_max] and no bond is duplicated (check_closed_surface would see a repeated
// directed edge).
TEST(MembraneFlip, TopologyRulesHold) {
  FlipSetup f;
  f.model.deg_max = 8;
  auto s = MembraneState<double>::from_mesh(f.mesh, f.v0);
  MembraneDynamics<double> dyn(f.model, s);
  for (int k = 0; k < 200; ++k) dyn.flip_sweep(s);
  const MembraneMesh m = s.to_mesh();
  EXPECT_NO_THROW(check_closed_surface(m));
  auto deg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.topo.deg);
  for (int i = 0; i < m.n_vertices(); ++i) {
    EXPECT_GE(deg(i), f.model.deg_min);
    EXPECT_LE(deg(i), f.model.deg_max);
  }
}

// 1e5 flip proposals on the paper's 500-vertex vesicle with MD in between (Langevin, dt = 0.01,
// one sweep per step): the surface stays closed and oriented with V - E + F = 2, coordination in
// [3, 9], and area and volume stay within 1% of their targets (996 S0 and the sphere's volume;
// their thermal fluctuations are ~0.1%).
TEST(PhysicsMembraneFlip, ManyAttemptsKeepTopologyAndTargets) {
  const auto p = test::paper_sphere(500);
  const double v0 = p.v0;
  auto s = MembraneState<double, test::PhysicsSpace>::from_mesh(p.mesh, {v0});
  MembraneDynamics<double, test::PhysicsSpace> dyn(p.model, s);
  dyn.compute_forces(s);
  while (dyn.flips().proposed < 100000) {
    dyn.step(s);
    if (dyn.substeps_done() % 500 == 0) {
      ASSERT_NO_THROW(check_closed_surface(s.to_mesh()));
    }
  }
  const MembraneMesh m = s.to_mesh();
  EXPECT_NO_THROW(check_closed_surface(m));
  auto deg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.topo.deg);
  for (int i = 0; i < m.n_vertices(); ++i) {
    EXPECT_GE(deg(i), 3);
    EXPECT_LE(deg(i), 9);
  }
  const auto rv = reference::membrane_volume_reference(test::to_ref(m));
  EXPECT_NEAR(mesh_area(m), 996 * 0.41, 0.01 * 996 * 0.41);
  EXPECT_NEAR(rv[0], v0, 0.01 * v0);
  std::printf("[flips] %lld of %lld proposals accepted\n", (long long)dyn.flips().accepted, (long long)dyn.flips().proposed);
  EXPECT_GT(dyn.flips().accepted, 100);
}

// A flip whose energy change is not finite is rejected (a NaN dU fails both "dU <= 0" and
// "u < exp(-dU)", and was accepted by the former "reject if dU > 0 and u >= exp(-dU)"). A NaN
// target volume makes every dU NaN while the geometry and sigma stay finite: no flip may be
// made, in the kernel and in the reference.
TEST(MembraneFlip, NonFiniteEnergyChangeIsRejected) {
  FlipSetup f;
  const std::vector<double> nan_v0{std::nan("")};
  auto s = MembraneState<double>::from_mesh(f.mesh, nan_v0);
  MembraneDynamics<double> dyn(f.model, s);
  int nonfinite = 0;
  for (int k = 0; k < 5; ++k) {
    const auto c = dyn.flip_sweep(s);
    EXPECT_EQ(c.accepted, 0);
    nonfinite += c.rejected_nonfinite;
  }
  EXPECT_GT(nonfinite, 10) << "the test must reach the energy test";
  EXPECT_EQ(s.to_mesh().triangles, f.mesh.triangles);
  reference::RefMesh rm = test::to_ref(f.mesh);
  const auto& m = f.model;
  const reference::RefFlipParams rp{m.seed, 0, m.kBT, m.kappa, m.k_S, m.S0, m.k_V,
                                    {m.k_b, m.l_min, m.l_c1, m.l_c0, m.l_max}, m.deg_min, m.deg_max, nan_v0};
  EXPECT_EQ(reference::bond_flip_reference(rm, rp), 0);
}

// A flip that would leave sigma_i <= 0 at one of its four vertices is rejected. A strongly
// distorted sphere (displacements up to 35% of a bond) has such proposals; kernel and reference
// agree sweep by sweep, and no vertex has sigma <= 0 after a sweep unless it had before.
TEST(MembraneFlip, NonPositiveSigmaIsRejected) {
  FlipSetup f;
  f.mesh = test::distorted_sphere(162, 1.0, 0.35, 23);
  f.model.l_max = 2.5;
  f.model.l_min = 0.05;
  auto s = MembraneState<double>::from_mesh(f.mesh, f.v0);
  MembraneDynamics<double> dyn(f.model, s);
  reference::RefMesh rm = test::to_ref(f.mesh);
  const auto& m = f.model;
  int sigma_rejections = 0, accepted = 0;
  for (uint32_t sweep = 0; sweep < 30; ++sweep) {
    const auto sigma0 = reference::vertex_sigma_reference(rm);
    const auto c = dyn.flip_sweep(s);
    const reference::RefFlipParams rp{m.seed, sweep, m.kBT, m.kappa, m.k_S, m.S0, m.k_V,
                                      {m.k_b, m.l_min, m.l_c1, m.l_c0, m.l_max}, m.deg_min, m.deg_max, f.v0};
    EXPECT_EQ(c.accepted, reference::bond_flip_reference(rm, rp)) << "sweep " << sweep;
    ASSERT_EQ(s.to_mesh().triangles, rm.tri) << "sweep " << sweep;
    const auto sigma1 = reference::vertex_sigma_reference(rm);
    for (size_t i = 0; i < sigma1.size(); ++i) {
      if (!(sigma1[i] > 0)) { EXPECT_FALSE(sigma0[i] > 0) << "vertex " << i << " sweep " << sweep; }
    }
    sigma_rejections += c.rejected_sigma;
    accepted += c.accepted;
  }
  std::printf("[flips] sigma <= 0 rejections %d, accepted %d\n", sigma_rejections, accepted);
  EXPECT_GT(sigma_rejections, 0) << "the test must reach the sigma rule";
  EXPECT_GT(accepted, 0);
}

// The pipeline's veto: a mask vetoing every edge stops all flips; a functor vetoing flips that
// touch the first half of the vertices leaves those untouched, and the topology patched in
// place equals the topology rebuilt from the triangles.
namespace {
struct VetoLowHalf {  // the four-argument form
  int half;
  KOKKOS_INLINE_FUNCTION bool operator()(int a, int b, int c, int d) const {
    return a < half || b < half || c < half || d < half;
  }
};
}  // namespace
TEST(MembraneFlip, VetoAndInPlaceTopology) {
  FlipSetup f;
  auto s = MembraneState<double>::from_mesh(f.mesh, f.v0);
  MembraneDynamics<double> dyn(f.model, s);
  View1<int> all("mask", s.topo.n_edges());
  Kokkos::deep_copy(all, 1);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(dyn.flip_sweep(s, membrane::EdgeMaskVeto<ExecSpace>{all}).accepted, 0);
  EXPECT_EQ(s.to_mesh().triangles, f.mesh.triangles);
  const int half = s.n_vertices() / 2;
  int accepted = 0;
  for (int k = 0; k < 30; ++k) accepted += dyn.flip_sweep(s, VetoLowHalf{half}).accepted;
  EXPECT_GT(accepted, 0);
  const MembraneMesh after = s.to_mesh();
  std::set<std::array<int, 3>> t0, t1;
  auto canon = [](std::array<int, 3> t) {
    while (t[0] != std::min({t[0], t[1], t[2]})) std::rotate(t.begin(), t.begin() + 1, t.end());
    return t;
  };
  for (const auto& t : f.mesh.triangles)
    if (std::min({t[0], t[1], t[2]}) < half) t0.insert(canon(t));
  for (const auto& t : after.triangles)
    if (std::min({t[0], t[1], t[2]}) < half) t1.insert(canon(t));
  EXPECT_EQ(t0, t1) << "no triangle with a vetoed vertex changed";
  // patched topology == rebuilt topology (as sets: ring starts may differ)
  auto rebuilt = MembraneState<double>::from_mesh(after, f.v0);
  auto edges_of = [](const MembraneState<double>& st) {
    auto e = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.topo.edges);
    auto et = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.topo.edge_tri);
    std::set<std::array<int, 6>> out;
    for (int i = 0; i < int(e.extent(0)); ++i) out.insert({e(i, 0), e(i, 1), e(i, 2), e(i, 3), et(i, 0), et(i, 1)});
    return out;
  };
  EXPECT_EQ(edges_of(s), edges_of(rebuilt));
  auto ring_sets = [](const MembraneState<double>& st) {
    auto deg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.topo.deg);
    auto ring = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.topo.ring);
    auto rt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.topo.ring_tri);
    auto re = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.topo.ring_edge);
    auto e = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.topo.edges);
    auto te = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.topo.tri_edge);
    auto tri = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.topo.triangles);
    std::set<std::array<int, 5>> out;  // (vertex, neighbour, next neighbour, triangle, bond ends ok)
    for (int i = 0; i < int(deg.extent(0)); ++i)
      for (int k = 0; k < deg(i); ++k) {
        const int j = ring(i, k), b = re(i, k);
        const bool bond_ok = std::minmax(e(b, 0), e(b, 1)) == std::minmax(i, j);
        out.insert({i, j, ring(i, (k + 1) % deg(i)), rt(i, k), int(bond_ok)});
      }
    for (int t = 0; t < int(tri.extent(0)); ++t)
      for (int k = 0; k < 3; ++k) {
        const int b = te(t, k);
        EXPECT_EQ(std::minmax(e(b, 0), e(b, 1)), std::minmax(tri(t, k), tri(t, (k + 1) % 3))) << "triangle " << t;
      }
    return out;
  };
  const auto patched = ring_sets(s);
  EXPECT_EQ(patched, ring_sets(rebuilt));
  for (const auto& r : patched) EXPECT_EQ(r[4], 1);
}
