// Vertex wall repulsion (kernels/coupling/vertex_wall.hpp) against the reference.
#include <gtest/gtest.h>
#include "kernels/coupling/vertex_wall.hpp"
#include "src/reference/wall_reference.hpp"
#include "tests/coupling_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;

template <class C> class VertexWall : public ::testing::Test {};
TYPED_TEST_SUITE(VertexWall, Backends);

namespace {
// Forces on 5000 vertices placed uniformly in the cylinder's outer shell R - 0.6 < rho < R
// (most inside the range a/2) plus 3 beyond the wall. The kernel takes delta = R - rho in the
// working precision: its relative error eps R / delta (eps the unit round-off) grows threefold in
// F ~ 1/delta^3, so the tolerance is 10 eps (1 + 3 R / delta) of the force (~1e5 near the wall).
template <class Real, class Exec, class Wall>
void check_wall(const reference::WallSpec<double>& spec, const Wall& wall, std::vector<std::array<double, 3>> xv) {
  Vec3View<Real, Exec> f("f", xv.size());
  View1<Real, Exec> e("e", xv.size());
  const int out = coupling::vertex_wall_force(Exec(), to_view<Real, Exec>(as_real<Real>(xv), "x"), f, e, wall,
                                              coupling::VertexWallParams<Real>{});
  int out_ref = 0;
  const auto fr = reference::vertex_wall_reference(as_double(as_real<Real>(xv)), spec, 0.5, 1.0, out_ref);
  EXPECT_EQ(out, 3);
  EXPECT_EQ(out_ref, 3);
  const auto fk = from_view(f);
  const double eps = sizeof(Real) == 4 ? 6e-8 : 1.1e-16, R = 10;  // R: scale of the coordinates
  const auto xr = as_double(as_real<Real>(xv));
  int in_range = 0;
  for (size_t i = 0; i < xv.size(); ++i) {
    const double mag = std::sqrt(fr[i][0] * fr[i][0] + fr[i][1] * fr[i][1] + fr[i][2] * fr[i][2]);
    const double delta = reference::wall_depth(spec, xr[i]);
    in_range += mag > 0;
    const double tol = 10 * eps * (1 + 3 * R / std::max(delta, 1e-6)) * (1 + mag);
    for (int d = 0; d < 3; ++d) ASSERT_NEAR(fk[i][d], fr[i][d], tol) << "vertex " << i;
  }
  EXPECT_GT(in_range, int(xv.size()) * 3 / 4);
}
}  // namespace

TYPED_TEST(VertexWall, CylinderMatchesReference) {
  using Real = typename TypeParam::Real;
  reference::WallSpec<double> spec;
  spec.kind = reference::WallKind::cylinder;
  spec.radius = 5;
  spec.cx = 6;
  spec.cy = 6;
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 3>> xv;
  for (int i = 0; i < 5000; ++i) {
    const double rho = 5 - 0.6 * u(gen), phi = 2 * M_PI * u(gen);
    xv.push_back({6 + rho * std::cos(phi), 6 + rho * std::sin(phi), 10 * u(gen) - 3});
  }
  for (int i = 0; i < 3; ++i) xv.push_back({6 + 5.01 + 0.1 * i, 6, 1});
  check_wall<Real, typename TypeParam::Exec>(spec, cylinder_wall<Real>(), xv);
}

TYPED_TEST(VertexWall, SlitMatchesReference) {
  using Real = typename TypeParam::Real;
  reference::WallSpec<double> spec;
  spec.kind = reference::WallKind::slit;
  spec.y_lo = 1;
  spec.y_hi = 9;
  std::mt19937_64 gen(4);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 3>> xv;
  for (int i = 0; i < 5000; ++i) {
    const double depth = 0.6 * u(gen);
    xv.push_back({10 * u(gen), i % 2 ? 1 + depth : 9 - depth, 10 * u(gen)});
  }
  for (int i = 0; i < 3; ++i) xv.push_back({1, 0.9 - 0.1 * i, 1});
  check_wall<Real, typename TypeParam::Exec>(spec, slit_wall<Real>(), xv);
}
