// Physics validations of the membrane model (long runs, ctest entry "physics").
#include <gtest/gtest.h>
#include <cmath>
#include "src/analysis/membrane_shape.hpp"
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;

// Gompper–Kroll energy of a sphere mesh -> 8 pi kappa as N grows. The cotangent formula is
// second-order accurate on regular meshes: error ~ C (b / R)^2 ~ C' / N. Bounds: |error| at
// N = 500 below 3% (PHYSICS.md quotes 1.2% at N = 162 and 0.5% at 642 for icosahedral meshes;
// Fibonacci meshes are less regular) and a decrease by at least 2x from N = 200 to N = 2000.
TEST(PhysicsMembraneBending, SphereApproachesEightPiKappa) {
  const double kappa = 1.0;
  std::vector<std::pair<int, double>> err;
  for (int n : {200, 500, 1000, 2000}) {
    const MembraneMesh mesh = make_sphere_mesh(n, 5.0);
    auto s = MembraneState<double, test::PhysicsSpace>::from_mesh(mesh, {1.0});
    MembraneModel model;
    model.kappa = kappa;
    MembraneDynamics<double, test::PhysicsSpace> dyn(model, s);
    const double e = dyn.bending_energy(s)[0];
    err.push_back({n, e / (8 * M_PI * kappa) - 1});
    std::printf("[bending sphere] N = %4d  E / (8 pi kappa) - 1 = %+.4e\n", n, err.back().second);
  }
  EXPECT_LT(std::fabs(err[1].second), 0.03);
  EXPECT_LT(std::fabs(err[3].second), 0.5 * std::fabs(err[0].second));
  const double slope = std::log(std::fabs(err[3].second / err[0].second)) / std::log(10.0);
  std::printf("[bending sphere] fitted exponent d ln|err| / d ln N = %.2f\n", slope);
}

namespace {
// The paper's vesicle (N = 500, S0 = 0.41 so A = 996 S0 = 408 a^2, V0 = 450 a^3, V* = 0.59,
// kappa = 20) started as an oblate ellipsoid of axis ratio 0.7.
struct Vesicle {
  MembraneMesh mesh;
  MembraneModel model;
  Vesicle() {
    const auto p = test::paper_sphere(500);
    mesh = p.mesh;
    deform_to_spheroid(mesh, 0.7);
    model = p.model;
    model.bond_length = mean_bond_length(mesh);
    model.volume_ramp_steps = 5000;
    model.seed = 2026;
  }
};
}  // namespace

// Relaxation at V* = 0.59 (volume ramped over the first 5000 steps of dt = 0.01, Langevin gamma
// = 1, one flip sweep per step). The literature's ground state from an oblate start is the
// biconcave discocyte. Criterion (classifier): the symmetry axis is the short one and pierces
// the membrane twice, with the midpoint of the two within a quarter of the axial extent of the
// centroid (not a cup) and a centre thickness below 80% of the axial extent;
// here we require the class in every sample of steps 8000..12000 and a mean centre thickness
// below half the extent (measured ~0.3; an oblate ellipsoid has 1). Area and volume: means over
// those samples within 1% of 407 and 450 (thermal fluctuations of V ~ sqrt(kBT / k_V) = 1 a^3).
TEST(PhysicsMembraneRelax, VesicleReachesDiscocyte) {
  Vesicle v;
  auto s = MembraneState<double, test::PhysicsSpace>::from_mesh(v.mesh, {450.0});
  MembraneDynamics<double, test::PhysicsSpace> dyn(v.model, s);
  dyn.compute_forces(s);
  double area = 0, volume = 0, ratio = 0, eb = 0;
  int samples = 0;
  for (int step = 1; step <= 12000; ++step) {
    dyn.step(s);
    if (step < 8000 || step % 500 != 0) continue;
    const MembraneShape sh = analyse_membrane(s.to_mesh(), 0);
    EXPECT_EQ(sh.shape_class, "discocyte") << "step " << step;
    ASSERT_EQ(sh.profile.crossings.size(), 2u);
    area += sh.area;
    volume += sh.volume;
    ratio += (sh.profile.crossings[1] - sh.profile.crossings[0]) / sh.profile.length;
    eb += dyn.bending_energy(s)[0];
    ++samples;
  }
  area /= samples; volume /= samples; ratio /= samples; eb /= samples;
  std::printf("[relax] A = %.1f  V = %.1f  V* = %.3f  centre/extent = %.3f  E_b / 8 pi kappa = %.2f  flips %lld/%lld\n", area,
              volume, volume / (4 * M_PI / 3 * std::pow(area / (4 * M_PI), 1.5)), ratio, eb / (8 * M_PI * 20),
              (long long)dyn.flips().accepted, (long long)dyn.flips().proposed);
  EXPECT_NEAR(area, 407.0, 0.01 * 407.0);
  EXPECT_NEAR(volume, 450.0, 0.01 * 450.0);
  EXPECT_LT(ratio, 0.5);

  // RBC: the relaxed discocyte's bonds become the spring network (k_el = 1.96, mu R0^2 / kBT =
  // 110), which makes the discocyte its stress-free shape: it must stay a discocyte (every
  // sample of 3000 further steps).
  dyn.enable_spring_network(s, 1.96);
  for (int step = 1; step <= 3000; ++step) {
    dyn.step(s);
    if (step % 500 == 0) {
      EXPECT_EQ(analyse_membrane(s.to_mesh(), 0).shape_class, "discocyte") << "rbc step " << step;
    }
  }
}

// Stiff RBC: k_S = 4000, spring network k_el = 16 (mu R0^2 / kBT = sqrt(3) 16 5.7^2 = 900, the
// paper's upper end), kappa = 40, at the scene time step dt = 0.01 with flips on, 10000 steps
// from the 500-vertex sphere: no instability is reported and the area stays within 1% of 996 S0.
// The zero-rest-length network is prestressed: its energy scales with the area, a tension
// sigma = U_el / A that the weak volume term (k_V = 1) balances by a Laplace pressure, so the
// volume settles below V0 by dV = 2 sigma / (R k_V) (~11 a^3 here). Required: the measured
// deficit within 25% of that (thermal fluctuations and the area term's small share of the
// tension are the neglected parts).
TEST(PhysicsMembraneStiff, StiffRbcStableAtSceneTimeStep) {
  auto p = test::paper_sphere(500);
  const double v0 = p.v0;
  MembraneModel& model = p.model;
  model.kappa = 40;
  model.spring_network = true;
  model.k_el = 16;
  auto s = MembraneState<double, test::PhysicsSpace>::from_mesh(p.mesh, {v0});
  s.freeze_spring_network();
  MembraneDynamics<double, test::PhysicsSpace> dyn(model, s);
  dyn.compute_forces(s);
  EXPECT_NO_THROW(for (int step = 0; step < 10000; ++step) dyn.step(s));
  const MembraneShape sh = analyse_membrane(s.to_mesh(), 0);
  EXPECT_NEAR(sh.area, 996 * 0.41, 0.01 * 996 * 0.41);
  Vec3View<double, test::PhysicsSpace> f("f", s.n_vertices());
  View1<double, test::PhysicsSpace> e("e", s.n_vertices());
  dyn.term_forces(MembraneTerm::springs, s, f, e);
  const double sigma = test::sum_host(e) / sh.area, radius = std::sqrt(sh.area / (4 * M_PI));
  const double predicted = 2 * sigma / (radius * model.k_V);
  std::printf("[stiff] V0 - V = %.2f, Laplace prediction 2 sigma / (R k_V) = %.2f\n", v0 - sh.volume, predicted);
  EXPECT_NEAR(v0 - sh.volume, predicted, 0.25 * predicted);
}
