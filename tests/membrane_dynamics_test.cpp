// Membrane integration: the BAOAB half step against the reference, the stability check against
// the reference, energy conservation without thermostat, and a too-large time step reported
// with the term and the vertex.
#include <gtest/gtest.h>
#include <algorithm>
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;
using reference::Vec;

namespace {
// The paper's membrane at rest (N = 162), without thermostat and flips, dt set per test.
struct RestSphere {
  MembraneMesh mesh;
  MembraneModel model;
  std::vector<double> v0;
  RestSphere() {
    const auto p = test::paper_sphere(162);
    mesh = p.mesh;
    model = p.model;
    model.gamma = 0;
    model.flip_every = 0;
    v0 = {p.v0};
  }
};

template <class Real, class Space> void thermal_velocities(MembraneState<Real, Space>& s, double kBT, double mass, uint64_t seed) {
  const int n = s.n_vertices();
  std::vector<Vec> v(n);
  Vec mean{0, 0, 0};
  for (int i = 0; i < n; ++i) {
    reference::RandomStream rng(seed, 2u, 0u, uint32_t(i));
    for (int c = 0; c < 3; ++c) { v[i][c] = std::sqrt(kBT / mass) * rng.normal(); mean[c] += v[i][c] / n; }
  }
  auto hv = Kokkos::create_mirror_view(s.v);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) hv(i, c) = Real(v[i][c] - mean[c]);
  Kokkos::deep_copy(s.v, hv);
}

template <class Real, class Space> double kinetic(const MembraneState<Real, Space>& s, double mass) {
  double k = 0;
  for (const auto& vi : test::to_host(s.v))
    for (int c = 0; c < 3; ++c) k += 0.5 * mass * vi[c] * vi[c];
  return k;
}
}  // namespace

template <class Real> class MembraneKickDrift : public ::testing::Test {};
using Reals = ::testing::Types<float, double>;
TYPED_TEST_SUITE(MembraneKickDrift, Reals);

// Same arithmetic in the same order as the reference: double agrees to 1e-13 relative (the
// normals are drawn in double in both); float to 1e-5 (float rounding of x, v, f ~ 6e-8 each).
TYPED_TEST(MembraneKickDrift, KickDriftMatchesReference) {
  using Real = TypeParam;
  const double tol = std::is_same<Real, double>::value ? 1e-13 : 1e-5;
  const int n = 300;
  Vec3View<Real> x("x", n), v("v", n), f("f", n);
  std::vector<Vec> hx(n), hv(n), hf(n);
  for (int i = 0; i < n; ++i) {
    reference::RandomStream rng(5, 1u, 0u, uint32_t(i));
    for (int c = 0; c < 3; ++c) {
      x(i, c) = Real(10 * rng.uniform()); v(i, c) = Real(rng.normal()); f(i, c) = Real(50 * rng.normal());
      hx[i][c] = double(x(i, c)); hv[i][c] = double(v(i, c)); hf[i][c] = double(f(i, c));
    }
  }
  const membrane::LangevinParams<Real> p{Real(0.01), Real(10), Real(0.5), Real(1), 99u, 17u};
  membrane::kick_drift<true>(ExecSpace(), x, v, f, p);
  Kokkos::fence();
  reference::kick_drift_reference(hx, hv, hf, double(p.dt), 10.0, double(p.gamma), 1.0, 99u, 17u);
  EXPECT_LT(test::max_rel_diff(test::to_host(x), hx), tol);
  EXPECT_LT(test::max_rel_diff(test::to_host(v), hv), tol);
}

TEST(MembraneStability, CheckMatchesReference) {
  RestSphere rs;
  auto s = MembraneState<double>::from_mesh(rs.mesh, rs.v0);
  const double b = rs.model.bond_length, dt = 0.01;
  auto run = [&](const char* what) {
    membrane::Instability why;
    const int got = membrane::stability_check(ExecSpace(), s.topo, s.x, s.v, s.f, dt, 0.1 * b, 0.67 * b, 1.4 * b, why);
    reference::RefMesh rm = test::to_ref(s.to_mesh());
    const int want = reference::stability_check_reference(rm, test::to_host(s.v), test::to_host(s.f), dt, 0.1 * b,
                                                           0.67 * b, 1.4 * b);
    EXPECT_EQ(got, want) << what;
    return std::make_pair(got, why);
  };
  EXPECT_EQ(run("at rest").first, s.n_vertices());
  test::set_entry(s.v, 120, 1, 20 * b / dt);
  EXPECT_EQ(run("fast vertex"), std::make_pair(120, membrane::Instability::large_step));
  test::set_entry(s.f, 90, 2, std::nan(""));
  EXPECT_EQ(run("NaN force"), std::make_pair(90, membrane::Instability::not_finite));
  test::set_entry(s.x, 40, 0, test::get_entry(s.x, 40, 0) + 0.5 * b);
  EXPECT_LE(run("stretched bonds").first, 40);
}

// Velocity Verlet without thermostat at dt = 0.002 (vertex mass 10, k_S = 4000, kappa = 20):
// the total energy fluctuates at O(dt^2) (dt omega ~ 0.05 for the stiffest area modes, omega
// ~ sqrt(k_S S0 / m) ~ 25) and must not drift. Bounds: |E(t) - E(0)| < 2% of the initial kinetic
// energy K0 (~1.5 N kBT) over 4000 steps (measured 5e-3: the O(dt^2) fluctuation), and the drift,
// mean E over the last 500 steps minus the first 500, below 0.2% of K0 (a secular error of
// VV with a wrong force would show at the fluctuation scale or above). Total momentum is
// conserved to rounding.
TEST(PhysicsMembraneNVE, EnergyAndMomentumConserved) {
  RestSphere rs;
  rs.model.dt = 0.002;
  auto s = MembraneState<double, test::PhysicsSpace>::from_mesh(rs.mesh, rs.v0);
  thermal_velocities(s, 1.0, rs.model.mass, 8);
  MembraneDynamics<double, test::PhysicsSpace> dyn(rs.model, s);
  dyn.compute_forces(s);
  const double e0 = kinetic(s, 10.0) + dyn.potential_energy(s);
  const double k0 = kinetic(s, 10.0);
  double worst = 0, first = 0, last = 0;
  for (int step = 0; step < 4000; ++step) {
    dyn.step(s);
    const double e = kinetic(s, 10.0) + dyn.potential_energy(s);
    worst = std::max(worst, std::fabs(e - e0));
    if (step < 500) first += e / 500;
    if (step >= 3500) last += e / 500;
  }
  std::printf("[nve] max |E - E0| / K0 = %.2e, drift (last - first 500 steps) / K0 = %.2e (K0 = %.1f)\n",
              worst / k0, (last - first) / k0, k0);
  EXPECT_LT(worst, 0.02 * k0);
  EXPECT_LT(std::fabs(last - first), 2e-3 * k0);
  Vec p{0, 0, 0};
  for (const auto& vi : test::to_host(s.v))
    for (int c = 0; c < 3; ++c) p[c] += 10.0 * vi[c];
  for (int c = 0; c < 3; ++c) EXPECT_LT(std::fabs(p[c]), 1e-9 * std::sqrt(10.0 * s.n_vertices()));
}

// dt = 0.5 with k_S = 4000 is far past the area term's stability limit (~2 sqrt(m / k_eff)
// ~ 0.1): the check must stop the run within a few substeps and name a term and a vertex.
TEST(MembraneStability, TooLargeTimeStepIsReported) {
  RestSphere rs;
  rs.model.dt = 0.5;
  auto s = MembraneState<double>::from_mesh(rs.mesh, rs.v0);
  thermal_velocities(s, 1.0, rs.model.mass, 9);
  MembraneDynamics<double> dyn(rs.model, s);
  dyn.compute_forces(s);
  std::string message;
  int steps = 0;
  try {
    for (; steps < 100; ++steps) dyn.step(s);
  } catch (const MembraneInstabilityError& e) {
    message = e.what();
  }
  EXPECT_LT(steps, 20);
  EXPECT_NE(message.find("vertex "), std::string::npos) << message;
  EXPECT_NE(message.find("largest force there: "), std::string::npos) << message;
  std::printf("[stability] %s\n", message.c_str());
}

// The whole membrane step (Langevin substeps, flip sweeps, topology rebuilds) gives the same
// trajectory bit for bit on Serial and OpenMP: forces are gathers in a fixed order, volumes
// serial sums per membrane, random numbers counter-based.
TEST(MembraneDynamicsDeterminism, SerialEqualsOpenMP) {
  RestSphere rs;
  rs.model.gamma = 1.0;
  rs.model.dt = 0.01;
  rs.model.flip_every = 1;
  auto run = [&](auto space_tag) {
    using Space = decltype(space_tag);
    auto s = MembraneState<double, Space>::from_mesh(rs.mesh, rs.v0);
    MembraneDynamics<double, Space> dyn(rs.model, s);
    dyn.compute_forces(s);
    for (int k = 0; k < 200; ++k) dyn.step(s);
    return std::make_pair(test::to_host(s.x), s.to_mesh().triangles);
  };
  const auto serial = run(Kokkos::Serial());
  const auto omp = run(Kokkos::DefaultExecutionSpace());
  EXPECT_EQ(serial.second, omp.second);
  ASSERT_EQ(serial.first.size(), omp.first.size());
  for (size_t i = 0; i < serial.first.size(); ++i) EXPECT_EQ(serial.first[i], omp.first[i]) << "vertex " << i;
}

// flip_sweeps = 3 makes a flip step three sweeps in a row on the patched topology: the same
// trajectory bit for bit, and the same totals, as three explicit sweeps of a one-sweep model.
TEST(MembraneDynamics, FlipSweepsAreConsecutiveSweeps) {
  RestSphere rs;
  rs.model.gamma = 1.0;
  rs.model.dt = 0.01;
  rs.model.flip_every = 1;
  auto run = [&](int sweeps_in_model, int sweeps_called) {
    MembraneModel m = rs.model;
    m.flip_sweeps = sweeps_in_model;
    auto s = MembraneState<double>::from_mesh(rs.mesh, rs.v0);
    MembraneDynamics<double> dyn(m, s);
    dyn.compute_forces(s);
    for (int k = 0; k < 100; ++k) {
      dyn.begin_step(s);
      dyn.run_substeps(s);
      for (int j = 0; j < sweeps_called; ++j) dyn.flip_sweep(s);
      dyn.finish_step(s);
    }
    return std::make_tuple(test::to_host(s.x), s.to_mesh().triangles, dyn.flips().proposed, dyn.flips().accepted);
  };
  const auto model = run(3, 1), explicit_sweeps = run(1, 3), one = run(1, 1);
  EXPECT_EQ(std::get<1>(model), std::get<1>(explicit_sweeps));
  EXPECT_EQ(std::get<0>(model), std::get<0>(explicit_sweeps));
  EXPECT_EQ(std::get<2>(model), std::get<2>(explicit_sweeps));
  EXPECT_EQ(std::get<3>(model), std::get<3>(explicit_sweeps));
  // three sweeps propose about three times as many flips as one (each sweep a conflict-free set)
  EXPECT_NEAR(double(std::get<2>(model)) / std::get<2>(one), 3.0, 0.3);
}

// flip_and_finish_step runs the flip sweeps and the closing force pass in one launch
// (flip_sweeps_and_close): the same trajectory, topology and flip totals bit for bit as
// flip_sweep then finish_step, with and without the Langevin thermostat, with a veto, on two
// distorted cells with different sizes (a league of two teams, the cross-membrane repulsion on),
// and on Serial and the default space.
namespace {
struct VetoEven {  // rejects the flips of even-numbered bonds: the veto reaches the fused launch
  KOKKOS_INLINE_FUNCTION bool operator()(int e, int, int, int, int) const { return e % 2 == 0; }
};
}  // namespace
TEST(MembraneDynamics, FlipAndFinishStepIsSweepsThenFinish) {
  MembraneMesh mesh;  // the soft model of membrane_engine_test: a good fraction of flips accepted
  append_membrane(mesh, test::distorted_sphere(162, 1.0, 0.08, 7), {0.0, 0.0, 0.0});
  append_membrane(mesh, test::distorted_sphere(92, 1.0, 0.08, 8), {7.0, 0.0, 0.0});
  const auto volumes = reference::membrane_volume_reference(test::to_ref(mesh));
  for (double gamma : {0.0, 1.0}) {
    MembraneModel m = test::soft_model(1.5, 1.55, 5);
    m.gamma = gamma;
    m.dt = 0.01;
    m.substeps = 2;
    m.flip_every = 2;
    m.flip_sweeps = 3;
    m.cross_repulsion = true;
    auto run = [&](auto space, bool fused) {
      using Space = decltype(space);
      auto s = MembraneState<double, Space>::from_mesh(mesh, {0.95 * volumes[0], 0.95 * volumes[1]});
      thermal_velocities(s, 1.0, m.mass, 11);
      MembraneDynamics<double, Space> dyn(m, s);
      dyn.compute_forces(s);
      for (int k = 0; k < 60; ++k) {
        dyn.begin_step(s);
        dyn.run_substeps(s);
        if (fused) {
          dyn.flip_and_finish_step(s, VetoEven{});
          continue;
        }
        if (dyn.flip_due()) dyn.flip_sweep(s, VetoEven{});
        dyn.finish_step(s);
      }
      const auto f = dyn.flips();
      return std::make_tuple(test::to_host(s.x), test::to_host(s.v), test::to_host(s.f), s.to_mesh().triangles,
                             std::vector<int64_t>{f.proposed, f.accepted, f.rejected_sigma, f.rejected_nonfinite});
    };
    const auto seq = run(Kokkos::Serial(), false);
    EXPECT_GT(std::get<4>(seq)[1], 0) << "gamma " << gamma << ": no flip accepted, nothing compared";
    for (const auto& got : {run(Kokkos::Serial(), true), run(Kokkos::DefaultExecutionSpace(), true)}) {
      EXPECT_EQ(std::get<0>(got), std::get<0>(seq)) << "gamma " << gamma;
      EXPECT_EQ(std::get<1>(got), std::get<1>(seq)) << "gamma " << gamma;
      EXPECT_EQ(std::get<2>(got), std::get<2>(seq)) << "gamma " << gamma;
      EXPECT_EQ(std::get<3>(got), std::get<3>(seq)) << "gamma " << gamma;
      EXPECT_EQ(std::get<4>(got), std::get<4>(seq)) << "gamma " << gamma;
    }
  }
}
