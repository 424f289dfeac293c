// Invariants of the SRD kernels on hand-made and random input: per-cell conservation, relaxation
// to Maxwell–Boltzmann, and no particle ever outside the walls.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include "kernels/solvent/cell_list.hpp"
#include "kernels/solvent/srd_collision.hpp"
#include "kernels/solvent/stream.hpp"
#include "tests/solvent_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;

template <class C> class SolventInvariants : public ::testing::Test {};
TYPED_TEST_SUITE(SolventInvariants, Backends);

// Without thermostat and walls the collision conserves each cell's momentum and kinetic energy;
// the residual is round-off of the working precision (sums of ~10 terms of size ~ 10).
TYPED_TEST(SolventInvariants, CollisionConservesCellMomentumAndEnergy) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  auto p = random_particles<Real>(10000, box, reference::WallSpec<Real>{}, 21u, 1.0, 0.5);
  auto x = to_view<Real, Exec>(p.r, "x");
  auto v = to_view<Real, Exec>(p.v, "v");
  const auto g = grid_of(box);
  const auto s = solvent::grid_shift<Real>(1u, 2u, box.a);
  solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), solvent::default_chunks<Exec>());
  solvent::build_cell_list(Exec(), x, s, g, cl);
  const solvent::CollisionParams<Real> cp{Real(0), Real(1), Real(1), 0, false, 1u, 2u};
  solvent::srd_collision<Real, walls::NoWall<Real>, false>(Exec(), x, v, cl, s, g, walls::NoWall<Real>{}, cp);
  const auto after = from_view(v);
  auto cell = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cl.cell);
  std::vector<std::array<double, 4>> before_sum(g.n_cells(), {0, 0, 0, 0}), after_sum = before_sum;
  for (size_t i = 0; i < p.v.size(); ++i) {
    auto& b = before_sum[cell(i)];
    auto& a = after_sum[cell(i)];
    for (int d = 0; d < 3; ++d) {
      b[d] += p.v[i][d];
      a[d] += after[i][d];
      b[3] += 0.5 * p.v[i][d] * p.v[i][d];
      a[3] += 0.5 * after[i][d] * after[i][d];
    }
  }
  const double tol = sizeof(Real) == 4 ? 1e-4 : 1e-12;
  double changed = 0;
  for (int c = 0; c < g.n_cells(); ++c)
    for (int k = 0; k < 4; ++k) {
      ASSERT_NEAR(after_sum[c][k], before_sum[c][k], tol * (1 + std::fabs(before_sum[c][k]))) << "cell " << c << " k " << k;
    }
  for (size_t i = 0; i < p.v.size(); ++i) changed += std::fabs(after[i][0] - p.v[i][0]);
  EXPECT_GT(changed / p.v.size(), 0.1) << "the collision did not change the velocities";
}

// One step of streaming with large velocities, time step and gravity: every particle stays
// inside (the kernel counts escapes; the positions are checked here independently too).
TYPED_TEST(SolventInvariants, NoParticleLeavesCylinderOrSlit) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  for (int geometry = 0; geometry < 2; ++geometry) {
    const auto box = geometry == 0 ? cylinder_box<Real>() : slit_box<Real>();
    const auto spec = geometry == 0 ? cylinder_spec<Real>() : slit_spec<Real>();
    auto p = random_particles<Real>(20000, box, spec, 3u, 4.0);
    auto x = to_view<Real, Exec>(p.r, "x");
    auto v = to_view<Real, Exec>(p.v, "v");
    const solvent::StreamParams<Real> sp{Real(0.7), Real(0.5), box.a * box.nx, box.a * box.ny, box.a * box.nz};
    for (int step = 0; step < 20; ++step) {
      const int out = geometry == 0 ? stream_escapes<Exec>(x, v, cylinder_wall<Real>(), sp)
                                    : stream_escapes<Exec>(x, v, slit_wall<Real>(), sp);
      ASSERT_EQ(out, 0) << "step " << step;
    }
    const auto r = from_view(x);
    const double band = sizeof(Real) == 4 ? 1e-4 : 1e-10;
    for (const auto& q : r) {
      if (geometry == 0) ASSERT_LE(std::hypot(q[0] - 6.0, q[1] - 6.0), 5.0 + band);
      else ASSERT_TRUE(q[1] >= 1.0 - band && q[1] <= 9.0 + band) << q[1];
    }
  }
}

namespace {
// Upper chi-square quantile by Wilson–Hilferty (accurate to ~1% for df >= 10).
double chi2_quantile(double df, double z) {
  const double c = 2.0 / (9.0 * df);
  return df * std::pow(1.0 - c + z * std::sqrt(c), 3);
}
}  // namespace

// Start from uniform (non-Gaussian) velocities of variance kT = 1 in a periodic box and let SRD
// (no thermostat) relax them: after 50 collisions each velocity component must be Maxwell–
// Boltzmann. Chi-square over 20 equiprobable bins of N(0, T_measured); 3 components of 20,000
// particles, sampled once. Rejected if p < 1e-4 (z = 3.72): a false alarm once in 10^4 runs;
// a visibly non-Gaussian distribution (the uniform start gives chi2 ~ 10^4) always fails.
TEST(PhysicsSolventEquilibrium, VelocitiesRelaxToMaxwellBoltzmann) {
  using Real = double;
  using Exec = Kokkos::DefaultExecutionSpace;
  const reference::BoxSpec<Real> box{14, 14, 10, 1.0};
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> pos(0, 10), vel(-std::sqrt(3.0), std::sqrt(3.0));
  reference::Particles<Real> p;
  for (int i = 0; i < 20000; ++i) {
    p.r.push_back({pos(gen) * 1.4, pos(gen) * 1.4, pos(gen)});
    p.v.push_back({vel(gen), vel(gen), vel(gen)});
  }
  auto x = to_view<Real, Exec>(p.r, "x");
  auto v = to_view<Real, Exec>(p.v, "v");
  const auto g = grid_of(box);
  solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), solvent::default_chunks<Exec>());
  const solvent::StreamParams<Real> sp{0.1, 0.0, 14.0, 14.0, 10.0};
  const double alpha = 130 * M_PI / 180;
  for (uint32_t step = 0; step < 50; ++step) {
    ASSERT_EQ(stream_escapes<Exec>(x, v, walls::NoWall<Real>{}, sp), 0);
    const auto s = solvent::grid_shift<Real>(8u, step, 1.0);
    solvent::build_cell_list(Exec(), x, s, g, cl);
    const solvent::CollisionParams<Real> cp{std::cos(alpha), std::sin(alpha), 1.0, 0, false, 8u, step};
    solvent::srd_collision<Real, walls::NoWall<Real>, false>(Exec(), x, v, cl, s, g, walls::NoWall<Real>{}, cp);
  }
  const auto u = from_view(v);
  double var = 0;
  for (const auto& q : u)
    for (double c : q) var += c * c;
  var /= 3.0 * u.size();
  EXPECT_NEAR(var, 1.0, 0.02);  // energy conserved up to the initial sample's fluctuation (~0.6%)
  const int bins = 20;
  std::vector<double> edges;  // equiprobable bins of N(0, var): edges at Phi^-1(k / bins)
  for (int k = 1; k < bins; ++k) {
    double lo = -10, hi = 10;  // invert Phi by bisection
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(-mid / std::sqrt(2.0)) < double(k) / bins ? lo : hi) = mid;
    }
    edges.push_back(lo * std::sqrt(var));
  }
  std::vector<double> count(bins, 0);
  for (const auto& q : u)
    for (double c : q) count[std::upper_bound(edges.begin(), edges.end(), c) - edges.begin()] += 1;
  const double expected = 3.0 * u.size() / bins;
  double chi2 = 0;
  for (double c : count) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, chi2_quantile(bins - 1, 3.72)) << "chi2 = " << chi2;
}
