// Equipartition of the vertex kinetic energy under the Langevin (BAOAB) thermostat.
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <vector>
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;

// The 500-vertex paper sphere at gamma = 1, dt = 0.01, m = 10, kBT = 1 (flips off, so that the
// stored forces belong to the stored velocities). BAOAB samples positions exactly for harmonic
// modes, and its velocity after the O step, v_mid = v - (dt/2) f / m, is exactly Maxwellian;
// the full-step velocity v is not: <m v^2> = kBT (1 - (dt omega)^2 / 4) per mode, so
// T_full = kBT (1 - dt^2 <|f|^2> / (12 N m kBT)) using sum_modes omega^2 = tr(H) / m =
// <|f|^2> / (m kBT). Required: T_mid within 3 standard errors of kBT and T_full within 3 of that
// prediction. Error: 20 blocks of 500 steps (5 velocity relaxation times 1/gamma each), the
// standard deviation of the block means over sqrt(20); a per-sample estimate sqrt(2 / 3N) /
// sqrt(n_independent) = 0.0365 / sqrt(50) ~ 0.5% gives the same scale.
TEST(PhysicsMembraneThermostat, VertexKineticEnergyEquipartition) {
  auto p = test::paper_sphere(500);
  p.model.flip_every = 0;
  const double m = p.model.mass, dt = p.model.dt, kT = p.model.kBT;
  auto s = MembraneState<double, test::PhysicsSpace>::from_mesh(p.mesh, {p.v0});
  MembraneDynamics<double, test::PhysicsSpace> dyn(p.model, s);
  dyn.compute_forces(s);
  for (int step = 0; step < 2000; ++step) dyn.step(s);
  const int blocks = 20, per_block = 500, every = 5;
  const int n = s.n_vertices();
  std::vector<double> t_mid(blocks, 0), t_full(blocks, 0), f2(blocks, 0);
  for (int b = 0; b < blocks; ++b)
    for (int k = 0; k < per_block; ++k) {
      dyn.step(s);
      if (k % every) continue;
      const auto v = test::to_host(s.v), f = test::to_host(s.f);
      double km = 0, kf = 0, ff = 0;
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
          const double vm = v[i][c] - 0.5 * dt * f[i][c] / m;
          km += m * vm * vm;
          kf += m * v[i][c] * v[i][c];
          ff += f[i][c] * f[i][c];
        }
      const double w = double(every) / per_block;
      t_mid[b] += w * km / (3 * n);
      t_full[b] += w * kf / (3 * n);
      f2[b] += w * ff;
    }
  auto mean_err = [&](const std::vector<double>& x) {
    double mu = 0, var = 0;
    for (double y : x) mu += y / blocks;
    for (double y : x) var += (y - mu) * (y - mu) / (blocks - 1);
    return std::make_pair(mu, std::sqrt(var / blocks));
  };
  const auto mid = mean_err(t_mid), full = mean_err(t_full), ff = mean_err(f2);
  const double predicted = kT * (1 - dt * dt * ff.first / (12.0 * n * m * kT));
  std::printf("[thermostat] T_mid = %.4f +- %.4f (kBT = 1), T_full = %.4f +- %.4f (BAOAB prediction %.4f)\n",
              mid.first, mid.second, full.first, full.second, predicted);
  EXPECT_LT(std::fabs(mid.first - kT), 3 * mid.second);
  EXPECT_LT(std::fabs(full.first - predicted), 3 * full.second);
  EXPECT_LT(mid.second, 0.01);  // the estimate is sharp enough to test anything
}
