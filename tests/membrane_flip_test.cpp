// Bond flips: one sweep against the serial reference (same proposals, same acceptances, same
// triangles), identical on Serial and OpenMP, and the topology rules hold.
#include <gtest/gtest.h>
#include <algorithm>
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;

namespace {
// A distorted 162-vertex sphere (bond 1, displacements up to 8%) with soft area, bending and
// tether terms and a long tether limit, so that a good fraction of flips is accepted (with the
// production parameters nearly all are rejected at rest: the new diagonal of a near-equilateral
// quad is ~sqrt(3) b).
struct FlipSetup {
  MembraneMesh mesh = test::distorted_sphere(162, 1.0, 0.08, 21);
  MembraneModel model;
  std::vector<double> v0{70.0};
  FlipSetup() {
    model.k_S = 20;
    model.kappa = 5;
    model.k_b = 1;
    model.S0 = 0.43;
    model.bond_length = 1.0;
    model.l_min = 0.6;
    model.l_c1 = 0.8;
    model.l_c0 = 1.2;
    model.l_max = 1.9;
    model.seed = 77;
  }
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
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.topo.ring_offset);
  for (int i = 0; i < m.n_vertices(); ++i) {
    EXPECT_GE(off(i + 1) - off(i), f.model.deg_min);
    EXPECT_LE(off(i + 1) - off(i), f.model.deg_max);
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
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.topo.ring_offset);
  for (int i = 0; i < m.n_vertices(); ++i) {
    EXPECT_GE(off(i + 1) - off(i), 3);
    EXPECT_LE(off(i + 1) - off(i), 9);
  }
  const auto rv = reference::membrane_volume_reference(test::to_ref(m));
  EXPECT_NEAR(mesh_area(m), 996 * 0.41, 0.01 * 996 * 0.41);
  EXPECT_NEAR(rv[0], v0, 0.01 * v0);
  std::printf("[flips] %d of %d proposals accepted\n", dyn.flips().accepted, dyn.flips().proposed);
  EXPECT_GT(dyn.flips().accepted, 100);
}
