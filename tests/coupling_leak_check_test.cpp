// Leak detector (kernels/coupling/leak_check.hpp): ray-parity labels against the winding-number
// reference; wrong-side particles found, counted and put back as the reference does.
#include <gtest/gtest.h>
#include "kernels/coupling/leak_check.hpp"
#include "tests/coupling_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;

template <class C> class LeakCheck : public ::testing::Test {};
TYPED_TEST_SUITE(LeakCheck, Backends);

namespace {
template <class Real, class Exec> struct Mesh {
  Kokkos::View<int* [3], Kokkos::LayoutRight, typename Exec::memory_space> tri;
  Vec3View<Real, Exec> x;
  View1<int, Exec> membrane_id;
  coupling::TriangleBins<Real, Exec> near;
  coupling::MeshInside<Real, Exec> inside;
  Mesh(const reference::SurfaceSpec& s, const Grid<Real>& g) {
    tri = triangles_view<Exec>(s.tri);
    x = to_view<Real, Exec>(as_real<Real>(s.x1), "x1");
    membrane_id = vertex_membranes<Exec>(s);
    coupling::build_mesh_inside(Exec(), inside, tri, x, membrane_id, sphere_vertex_offsets<Exec>(s), g);
    bin_surface(near, tri, x, x, membrane_id, g, sizeof(Real) == 4 ? Real(1e-4) : Real(1e-9));
  }
};
}  // namespace

// Labels of 2e4 random points in the periodic box with two spheres across z = 0 (one also across
// x = 10): the kernel's parity and the reference's winding number agree on every point.
TYPED_TEST(LeakCheck, LabelsMatchReference) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  const auto g = grid_of(box);
  const auto surf = moving_spheres(200, 2.4, {3.5, 8.4, 6.0, 0.3}, 0.02, {0.03, -0.02, 0.05}, 5u);
  const auto p = random_particles<Real>(20000, box, reference::WallSpec<Real>{}, 41u);
  Mesh<Real, Exec> mesh(surf, g);
  View1<int, Exec> label("label", p.r.size());
  coupling::label_particles(Exec(), to_view<Real, Exec>(p.r, "x"), label, mesh.inside);
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), label);
  const auto ref = reference::label_reference(p.r, surf, box);
  int mismatch = 0, in[2] = {0, 0};
  for (size_t i = 0; i < p.r.size(); ++i) {
    mismatch += h(i) != ref[i];
    if (ref[i] >= 0) ++in[ref[i]];
  }
  EXPECT_EQ(mismatch, 0);
  // the spheres hold their volume's share of the particles (~57 each of 2e4 in 1000 a^3 / 0.057)
  EXPECT_GT(in[0], 1000);
  EXPECT_GT(in[1], 1000);
}

// 120 particles near the spheres' surfaces are moved radially by 0.06 (from 0.02-0.04 below the
// sphere to above it and the reverse; the faces lie up to ~0.02 below the sphere, so most but not
// all cross) after the labels were set. The check finds exactly those the reference finds on the
// wrong side, puts every one back where the reference does, leaves the labels equal to a fresh
// winding-number labelling (velocities it never sees: momentum untouched). Positions agree to 2 push + round-off: where
// the nearest point is on an edge, the two triangles sharing it tie and either one's normal
// gives the push direction.
TYPED_TEST(LeakCheck, FindsAndRestoresWrongSide) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  const auto g = grid_of(box);
  const double R = 2.4;
  const std::array<double, 4> centres{3.5, 8.4, 6.0, 0.3};
  const auto surf = moving_spheres(200, R, centres, 0.0, {0.0, 0.0, 0.0}, 5u);
  auto p = random_particles<Real>(20000, box, reference::WallSpec<Real>{}, 43u);
  Mesh<Real, Exec> mesh(surf, g);
  auto x = to_view<Real, Exec>(p.r, "x");
  View1<int, Exec> label("label", p.r.size());
  coupling::label_particles(Exec(), x, label, mesh.inside);
  // move particles across, radially about their sphere's centre
  int moved = 0;
  const double Lx = box.a * box.nx, Lz = box.a * box.nz;
  for (size_t i = 0; i < p.r.size() && moved < 120; ++i)
    for (int s = 0; s < 2; ++s) {
      double d[3] = {double(p.r[i][0]) - centres[s], double(p.r[i][1]) - centres[2], double(p.r[i][2]) - centres[3]};
      d[0] -= Lx * std::floor(d[0] / Lx + 0.5);
      d[2] -= Lz * std::floor(d[2] / Lz + 0.5);
      const double rr = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      double shift = 0;
      if (rr > R - 0.04 && rr < R - 0.02) shift = 0.06;
      if (rr > R + 0.02 && rr < R + 0.04) shift = -0.06;
      if (shift == 0) continue;
      for (int c = 0; c < 3; ++c) {
        const double L = box.a * (c == 0 ? box.nx : c == 1 ? box.ny : box.nz);
        double v = double(p.r[i][c]) + shift * d[c] / rr;
        v -= L * std::floor(v / L);
        p.r[i][c] = Real(v);
      }
      ++moved;
    }
  ASSERT_EQ(moved, 120);
  Kokkos::deep_copy(x, to_view<Real, Exec>(p.r, "moved"));
  auto labels = [&] {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), label);
    return std::vector<int>(h.data(), h.data() + h.extent(0));
  };
  std::vector<int> label_ref = labels();
  solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), solvent::default_chunks<Exec>());
  const auto shift = solvent::grid_shift<Real>(2u, 5u, box.a);
  solvent::build_cell_list(Exec(), x, shift, g, cl);
  const Real push = sizeof(Real) == 4 ? Real(1e-4) : Real(1e-9);
  const auto c = coupling::check_leaks(Exec(), x, label, cl, shift, g, mesh.inside, mesh.near, push);
  auto ref = p;
  int crossed = 0;
  const auto now = reference::label_reference(p.r, surf, box);
  for (size_t i = 0; i < p.r.size(); ++i) crossed += now[i] != label_ref[i];
  EXPECT_GT(crossed, 80);
  const auto cr = reference::check_leaks_reference(ref, label_ref, surf, box, double(push));
  EXPECT_EQ(cr.wrong, crossed);
  EXPECT_EQ(c.wrong, cr.wrong);
  EXPECT_EQ(c.restored, cr.restored);
  EXPECT_EQ(c.restored, crossed);
  const auto xr = from_view(x);
  const double tol = 2 * double(push) + (sizeof(Real) == 4 ? 2e-5 : 1e-12);
  for (size_t i = 0; i < p.r.size(); ++i)
    for (int d = 0; d < 3; ++d) ASSERT_NEAR(xr[i][d], ref.r[i][d], tol) << "particle " << i;
  EXPECT_EQ(labels(), label_ref);
  EXPECT_EQ(labels(), reference::label_reference(xr, surf, box));
}
