// The wall policies (kernels/walls) against their references (src/reference/*_wall_reference.cpp)
// on random points, velocities and cell corners: inside test, crossing time, cut cells, depth.
#include <gtest/gtest.h>
#include <random>
#include "kernels/walls/cylinder_wall.hpp"
#include "kernels/walls/no_wall.hpp"
#include "kernels/walls/slit_wall.hpp"
#include "src/reference/wall_reference.hpp"
#include "tests/solvent_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;

template <class R> class WallGeometry : public ::testing::Test {};
using Precisions = ::testing::Types<float, double>;
TYPED_TEST_SUITE(WallGeometry, Precisions);

namespace {
// Same formulas in a different arrangement (the kernel's B is the reference's qb / 2): agreement
// to a few ulps of the crossing time's scale (the step, ~1).
template <class Real> double time_tol() { return sizeof(Real) == 4 ? 2e-4 : 1e-11; }

template <class Real, class Wall>
void check_wall(const Wall& wall, const reference::WallSpec<Real>& spec) {
  std::mt19937_64 gen(17);
  std::uniform_real_distribution<double> pos(0.0, 12.0), vel(-3.0, 3.0);
  int cut = 0;
  for (int k = 0; k < 20000; ++k) {
    const std::array<Real, 3> r{Real(pos(gen)), Real(pos(gen)), Real(pos(gen))};
    const std::array<Real, 3> v{Real(vel(gen)), Real(vel(gen)), Real(vel(gen))};
    const Vec3<Real> rk{r[0], r[1], r[2]}, vk{v[0], v[1], v[2]};
    const bool in = reference::wall_inside(spec, r);
    ASSERT_EQ(wall.inside(rk), in) << k;
    if (in) {
      const Real t_ref = reference::wall_hit_time(spec, r, v);
      const Real t = wall.crossing_time(rk, vk, Real(100));
      if (std::isfinite(t_ref)) ASSERT_NEAR(t, t_ref, time_tol<Real>() * (1 + t_ref)) << k;
      else ASSERT_GT(t, Real(100)) << k;
      ASSERT_NEAR(wall.depth(rk), reference::wall_depth(spec, r), time_tol<Real>() * 10) << k;
    }
    const std::array<double, 3> lo{double(r[0]), double(r[1]), double(r[2])};
    const bool c = reference::wall_cuts_cell(spec, lo, 1.0);
    ASSERT_EQ(wall.cuts_cell(Vec3<Real>{r[0], r[1], r[2]}, Real(1)), c) << k;
    cut += c;
  }
  EXPECT_GT(cut, 1000);  // the random corners do exercise cut cells
}
}  // namespace

TYPED_TEST(WallGeometry, CylinderMatchesReference) { check_wall<TypeParam>(cylinder_wall<TypeParam>(), cylinder_spec<TypeParam>()); }
TYPED_TEST(WallGeometry, SlitMatchesReference) { check_wall<TypeParam>(slit_wall<TypeParam>(), slit_spec<TypeParam>()); }

// The empty policy: everything inside, never a crossing, no cut cell (src/reference/no_wall_reference.cpp).
TYPED_TEST(WallGeometry, NoWallMatchesReference) {
  using Real = TypeParam;
  const reference::WallSpec<Real> none{};
  const walls::NoWall<Real> wall;
  const std::array<Real, 3> r{Real(3), Real(4), Real(5)};
  EXPECT_EQ(wall.inside(Vec3<Real>{3, 4, 5}), reference::wall_inside(none, r));
  EXPECT_FALSE(std::isfinite(reference::wall_hit_time(none, r, r)));
  EXPECT_GT(wall.crossing_time(Vec3<Real>{3, 4, 5}, Vec3<Real>{1, 1, 1}, Real(1)), Real(1));
  EXPECT_EQ(wall.cuts_cell(Vec3<Real>{3, 4, 5}, Real(1)), reference::wall_cuts_cell(none, {3.0, 4.0, 5.0}, 1.0));
}
