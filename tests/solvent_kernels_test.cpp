// Every solvent kernel against its serial reference (src/reference) on random input, on
// Serial and OpenMP, in float and double.
#include <gtest/gtest.h>
#include "kernels/solvent/cell_list.hpp"
#include "kernels/solvent/srd_collision.hpp"
#include "kernels/solvent/stream.hpp"
#include "src/state/solvent_state.hpp"
#include "tests/solvent_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;

template <class C> class SolventKernels : public ::testing::Test {};
TYPED_TEST_SUITE(SolventKernels, Backends);

namespace {
// Streaming is the same arithmetic in the kernel and the reference: agreement to a few ulps
// (the kernel's quadratic root is written differently: B = b/2).
template <class Real> Real stream_tol() { return sizeof(Real) == 4 ? Real(2e-5) : Real(1e-12); }

template <class Real, class Exec, class Wall>
void check_stream(const reference::BoxSpec<Real>& box, const reference::WallSpec<Real>& spec,
                  const Wall& wall, Real h, Real g) {
  auto p = random_particles<Real>(20000, box, spec, 7u, 3.0);  // fast particles: many bounces
  auto x = to_view<Real, Exec>(p.r, "x");
  auto v = to_view<Real, Exec>(p.v, "v");
  const solvent::StreamParams<Real> sp{h, g, box.a * box.nx, box.a * box.ny, box.a * box.nz};
  const int bad = stream_escapes<Exec>(x, v, wall, sp);
  const int bad_ref = reference::stream_reference(p, spec, box, h, g);
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(bad_ref, 0);
  const auto xr = from_view(x), vr = from_view(v);
  for (size_t i = 0; i < p.r.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      ASSERT_NEAR(xr[i][d], p.r[i][d], stream_tol<Real>() * 10) << "particle " << i << " dim " << d;
      ASSERT_NEAR(vr[i][d], p.v[i][d], stream_tol<Real>() * 10) << "particle " << i << " dim " << d;
    }
}
}  // namespace

TYPED_TEST(SolventKernels, StreamCylinderMatchesReference) {
  using Real = typename TypeParam::Real;
  check_stream<Real, typename TypeParam::Exec>(cylinder_box<Real>(), cylinder_spec<Real>(),
                                               cylinder_wall<Real>(), Real(0.5), Real(0.3));
}

TYPED_TEST(SolventKernels, StreamSlitMatchesReference) {
  using Real = typename TypeParam::Real;
  check_stream<Real, typename TypeParam::Exec>(slit_box<Real>(), slit_spec<Real>(), slit_wall<Real>(),
                                               Real(0.5), Real(0.3));
}

TYPED_TEST(SolventKernels, StreamPeriodicMatchesReference) {
  using Real = typename TypeParam::Real;
  check_stream<Real, typename TypeParam::Exec>(slit_box<Real>(), reference::WallSpec<Real>{},
                                               walls::NoWall<Real>{}, Real(0.5), Real(0.3));
}

namespace {
// A cell list equal to the reference's: same cell per particle, same members in the same order.
template <class Exec>
void expect_same_cell_list(const solvent::CellList<Exec>& cl, const std::vector<int>& cell_ref,
                           const std::vector<std::vector<int>>& members_ref, int chunks) {
  auto cell = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cl.cell);
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cl.offset);
  auto mem = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cl.members);
  for (size_t i = 0; i < cell_ref.size(); ++i) ASSERT_EQ(cell(i), cell_ref[i]) << "chunks " << chunks;
  for (size_t c = 0; c < members_ref.size(); ++c) {
    ASSERT_EQ(off(c + 1) - off(c), int(members_ref[c].size())) << "cell " << c << " chunks " << chunks;
    for (int j = off(c); j < off(c + 1); ++j) ASSERT_EQ(mem(j), members_ref[c][j - off(c)]);
  }
}
}  // namespace

// The cell lists must agree exactly: same cells, same members in the same (index) order, for
// the chunked path at several chunk counts and the atomic path.
TYPED_TEST(SolventKernels, CellListMatchesReference) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = cylinder_box<Real>();
  auto p = random_particles<Real>(15000, box, reference::WallSpec<Real>{}, 11u);
  auto x = to_view<Real, Exec>(p.r, "x");
  const auto g = grid_of(box);
  const auto s = solvent::grid_shift<Real>(42u, 17u, box.a);
  const auto s_ref = reference::grid_shift_reference<Real>(42u, 17u, box.a);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(s[d], s_ref[d]);
  std::vector<int> cell_ref;
  std::vector<std::vector<int>> members_ref;
  reference::cell_list_reference(p, s_ref, box, cell_ref, members_ref);
  for (int chunks : {0, 1, 2, 3, 7}) {
    solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), chunks);
    solvent::build_cell_list(Exec(), x, s, g, cl);
    expect_same_cell_list(cl, cell_ref, members_ref, chunks);
  }
  // Uneven cuts (chunk_balance.hpp moves them) give the same list: chunk k of C starts at
  // n (k / C)^2, and an adaptive cut after a timed pass.
  if constexpr (solvent::host_backend<Exec>::value) {
    const int n = int(p.r.size());
    for (int chunks : {2, 3, 7}) {
      solvent::CellList<Exec> cl(n, g.n_cells(), chunks);
      for (int k = 0; k <= chunks; ++k) cl.part.bound(k) = int(int64_t(n) * k * k / (chunks * chunks));
      cl.part.cut_sub_blocks();
      solvent::build_cell_list(Exec(), x, s, g, cl);
      expect_same_cell_list(cl, cell_ref, members_ref, chunks);
      cl.part.adaptive = true;
      for (int pass = 0; pass < 3; ++pass) {
        solvent::build_cell_list(Exec(), x, s, g, cl);
        expect_same_cell_list(cl, cell_ref, members_ref, chunks);
      }
    }
  }
}

// Particles that end a step outside the wall are counted, by the stream and by the fused stream
// + count pass alike: 7 particles start 0.5 beyond the cylinder (R = 5), moving outwards slowly,
// and are still outside after the step; the 1000 inside stay inside.
TYPED_TEST(SolventKernels, StreamCountsEscapedParticles) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = cylinder_box<Real>();
  const auto g = grid_of(box);
  auto p = random_particles<Real>(1000, box, cylinder_spec<Real>(), 23u);
  for (int k = 0; k < 7; ++k) {
    const double phi = 2 * M_PI * k / 7;
    p.r.push_back({Real(6 + 5.5 * std::cos(phi)), Real(6 + 5.5 * std::sin(phi)), Real(1 + k)});
    p.v.push_back({Real(0.3 * std::cos(phi)), Real(0.3 * std::sin(phi)), Real(0)});
  }
  const solvent::StreamParams<Real> sp{Real(0.1), Real(0), box.a * box.nx, box.a * box.ny, box.a * box.nz};
  auto x = to_view<Real, Exec>(p.r, "x");
  auto v = to_view<Real, Exec>(p.v, "v");
  EXPECT_EQ(stream_escapes<Exec>(x, v, cylinder_wall<Real>(), sp), 7);
  for (int chunks : {0, 2}) {
    Kokkos::View<int, typename Exec::memory_space> escaped("escaped");
    solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), chunks);
    solvent::stream_and_count(Exec(), x, v, cylinder_wall<Real>(), sp, escaped, solvent::grid_shift<Real>(1u, 1u, box.a), g, cl);
    int out = 0;
    Kokkos::deep_copy(out, escaped);
    EXPECT_EQ(out, 7) << "chunks " << chunks;
  }
}

// The fused stream + count pass: positions and velocities as the stream reference gives them
// (to the stream's round-off), and, after finish_cell_list, exactly the cell list the reference
// builds from the streamed positions, on the chunked and the atomic path.
TYPED_TEST(SolventKernels, StreamAndCountMatchesReference) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = cylinder_box<Real>();
  const auto g = grid_of(box);
  const auto s = solvent::grid_shift<Real>(8u, 3u, box.a);
  const solvent::StreamParams<Real> sp{Real(0.5), Real(0.3), box.a * box.nx, box.a * box.ny, box.a * box.nz};
  for (int chunks : {0, 1, 2, 3}) {
    auto p = random_particles<Real>(15000, box, cylinder_spec<Real>(), 19u, 3.0);
    auto x = to_view<Real, Exec>(p.r, "x");
    auto v = to_view<Real, Exec>(p.v, "v");
    solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), chunks);
    Kokkos::View<int, typename Exec::memory_space> escaped("escaped");
    solvent::stream_and_count(Exec(), x, v, cylinder_wall<Real>(), sp, escaped, s, g, cl);
    solvent::finish_cell_list(Exec(), cl);
    int out = -1;
    Kokkos::deep_copy(out, escaped);
    EXPECT_EQ(out, 0);
    EXPECT_EQ(reference::stream_reference(p, cylinder_spec<Real>(), box, sp.h, sp.g), 0);
    auto streamed = p;
    streamed.r = from_view(x);
    streamed.v = from_view(v);
    for (size_t i = 0; i < p.r.size(); ++i)
      for (int d = 0; d < 3; ++d) {
        ASSERT_NEAR(streamed.r[i][d], p.r[i][d], stream_tol<Real>() * 10) << "particle " << i << " chunks " << chunks;
        ASSERT_NEAR(streamed.v[i][d], p.v[i][d], stream_tol<Real>() * 10) << "particle " << i << " chunks " << chunks;
      }
    std::vector<int> cell_ref;
    std::vector<std::vector<int>> members_ref;
    reference::cell_list_reference(streamed, arr(s), box, cell_ref, members_ref);
    expect_same_cell_list(cl, cell_ref, members_ref, chunks);
  }
}

// Reordering permutes the particles into cell order exactly as the reference does, and leaves a
// cell list (identity members, permuted cells) equal to a fresh sort of the new order.
TYPED_TEST(SolventKernels, ReorderMatchesReference) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = cylinder_box<Real>();
  auto p = random_particles<Real>(12000, box, cylinder_spec<Real>(), 13u);
  const auto g = grid_of(box);
  const auto s = solvent::grid_shift<Real>(5u, 1u, box.a);
  SolventState<Real, Exec> st(int(p.r.size()), g.n_cells());
  Kokkos::deep_copy(st.x, to_view<Real, Exec>(p.r, "x"));
  Kokkos::deep_copy(st.v, to_view<Real, Exec>(p.v, "v"));
  solvent::build_cell_list(Exec(), st.x, s, g, st.cells);
  st.reorder(Exec());
  std::vector<int> cell_ref;
  std::vector<std::vector<int>> members_ref;
  reference::cell_list_reference(p, arr(s), box, cell_ref, members_ref);
  reference::reorder_reference(p, cell_ref, members_ref);
  const auto xr = from_view(st.x), vr = from_view(st.v);
  auto cell = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.cells.cell);
  auto mem = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), st.cells.members);
  for (size_t k = 0; k < p.r.size(); ++k) {
    ASSERT_EQ(xr[k], p.r[k]) << k;
    ASSERT_EQ(vr[k], p.v[k]) << k;
    ASSERT_EQ(cell(k), cell_ref[k]) << k;
    ASSERT_EQ(mem(k), int(k));
  }
}

namespace {
// The kernel rotates with Rodrigues' formula in Real, the reference with a rotation matrix in
// double: agreement to round-off of the working precision times the velocity scale (~5).
template <class Real> double collision_tol() { return sizeof(Real) == 4 ? 5e-5 : 1e-11; }

template <class Real, class Exec, class Wall, bool Thermo>
void check_collision(const reference::BoxSpec<Real>& box, const reference::WallSpec<Real>& spec,
                     const Wall& wall, int fill, bool mirror = false) {
  auto p = random_particles<Real>(box.nx * box.ny * box.nz * 5, box, spec, 5u, 1.0, 0.3);
  auto x = to_view<Real, Exec>(p.r, "x");
  auto v = to_view<Real, Exec>(p.v, "v");
  const auto g = grid_of(box);
  const auto s = solvent::grid_shift<Real>(3u, 9u, box.a);
  solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), solvent::default_chunks<Exec>());
  solvent::build_cell_list(Exec(), x, s, g, cl);
  const double alpha = 130.0 * M_PI / 180.0;
  const solvent::CollisionParams<Real> cp{Real(std::cos(alpha)), Real(std::sin(alpha)), Real(1.0), fill, mirror, 3u, 9u};
  solvent::srd_collision<Real, Wall, Thermo>(Exec(), x, v, cl, s, g, wall, cp);
  std::vector<int> cell_ref;
  std::vector<std::vector<int>> members_ref;
  reference::cell_list_reference(p, arr(s), box, cell_ref, members_ref);
  reference::srd_collision_reference(p, members_ref, arr(s), box, spec, {alpha, 1.0, Thermo, fill, mirror, 3u, 9u});
  const auto vr = from_view(v);
  for (size_t i = 0; i < p.r.size(); ++i)
    for (int d = 0; d < 3; ++d)
      ASSERT_NEAR(vr[i][d], p.v[i][d], collision_tol<Real>() * (1 + std::fabs(p.v[i][d])))
          << "particle " << i << " dim " << d;
}
}  // namespace

TYPED_TEST(SolventKernels, CollisionBulkMatchesReference) {
  using Real = typename TypeParam::Real;
  check_collision<Real, typename TypeParam::Exec, walls::NoWall<Real>, false>(
      slit_box<Real>(), reference::WallSpec<Real>{}, walls::NoWall<Real>{}, 0);
}

TYPED_TEST(SolventKernels, CollisionThermostatMatchesReference) {
  using Real = typename TypeParam::Real;
  check_collision<Real, typename TypeParam::Exec, walls::NoWall<Real>, true>(
      slit_box<Real>(), reference::WallSpec<Real>{}, walls::NoWall<Real>{}, 0);
}

TYPED_TEST(SolventKernels, CollisionCylinderVirtualMatchesReference) {
  using Real = typename TypeParam::Real;
  check_collision<Real, typename TypeParam::Exec, walls::CylinderWall<Real>, true>(
      cylinder_box<Real>(), cylinder_spec<Real>(), cylinder_wall<Real>(), 10);
}

TYPED_TEST(SolventKernels, CollisionSlitVirtualMatchesReference) {
  using Real = typename TypeParam::Real;
  check_collision<Real, typename TypeParam::Exec, walls::SlitWall<Real>, true>(
      slit_box<Real>(), slit_spec<Real>(), slit_wall<Real>(), 10);
}

TYPED_TEST(SolventKernels, CollisionCylinderMirrorMatchesReference) {
  using Real = typename TypeParam::Real;
  check_collision<Real, typename TypeParam::Exec, walls::CylinderWall<Real>, true>(
      cylinder_box<Real>(), cylinder_spec<Real>(), cylinder_wall<Real>(), 10, true);
}

TYPED_TEST(SolventKernels, CollisionSlitMirrorMatchesReference) {
  using Real = typename TypeParam::Real;
  check_collision<Real, typename TypeParam::Exec, walls::SlitWall<Real>, false>(
      slit_box<Real>(), slit_spec<Real>(), slit_wall<Real>(), 10, true);
}
