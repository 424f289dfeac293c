// Membrane vertices in the SRD collision (kernels/coupling/vertex_collision.hpp) against their
// twin (src/reference/vertex_collision_reference.cpp) on random input: the vertices' cell list
// exactly (same wrap and cell arithmetic in Real), the collision to a tolerance (the twin sums in
// double, the kernel in Real, as the solvent collision test); conservation without thermostat;
// equipartition with it; the collision split around a side task (overlap_membrane.hpp) equals
// the single launch bit for bit.
#include <gtest/gtest.h>
#include "kernels/coupling/overlap_membrane.hpp"
#include "kernels/coupling/vertex_collision.hpp"
#include "kernels/observables/cell_temperature.hpp"
#include "src/reference/vertex_collision_reference.hpp"
#include "tests/coupling_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;

template <class C> class VertexCollision : public ::testing::Test {};
TYPED_TEST_SUITE(VertexCollision, Backends);

namespace {
// n vertices anywhere in the box and beyond it (unwrapped, z in [-L, 2L)), velocities of
// variance 1/M plus a drift.
template <class Real> reference::Particles<Real> random_vertices(int n, const reference::BoxSpec<Real>& box,
                                                                 const reference::WallSpec<Real>& wall, unsigned seed) {
  auto v = random_particles<Real>(n, box, wall, seed, 1.0 / std::sqrt(10.0), 0.1);
  std::mt19937_64 gen(seed);
  std::uniform_int_distribution<int> image(-1, 1);
  for (auto& r : v.r) r[2] += Real(box.a * box.nz * image(gen));
  return v;
}

template <class Real> double collision_tol() { return sizeof(Real) == 4 ? 5e-5 : 1e-11; }

// One collision of solvent + vertices in the kernel and in the reference.
template <class Real, class Exec, class Wall, bool Thermo>
void check_collision(const reference::BoxSpec<Real>& box, const reference::WallSpec<Real>& spec, const Wall& wall,
                     int fill, bool mirror) {
  auto p = random_particles<Real>(box.nx * box.ny * box.nz * 5, box, spec, 5u, 1.0, 0.3);
  auto vert = random_vertices<Real>(600, box, spec, 8u);
  auto x = to_view<Real, Exec>(p.r, "x");
  auto v = to_view<Real, Exec>(p.v, "v");
  auto vx = to_view<Real, Exec>(vert.r, "vx");
  auto vv = to_view<Real, Exec>(vert.v, "vv");
  const auto g = grid_of(box);
  const auto s = solvent::grid_shift<Real>(3u, 9u, box.a);
  solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), solvent::default_chunks<Exec>());
  solvent::build_cell_list(Exec(), x, s, g, cl);
  solvent::CellList<Exec> vcl(int(vert.r.size()), g.n_cells(), 0);
  coupling::build_vertex_cell_list(Exec(), vx, s, g, vcl);
  const double alpha = 130.0 * M_PI / 180.0;
  const solvent::CollisionParams<Real> cp{Real(std::cos(alpha)), Real(std::sin(alpha)), Real(1.0), fill, mirror, 3u, 9u};
  solvent::srd_collision<Real, Wall, Thermo>(Exec(), x, v, cl, s, g, wall, cp,
                                             coupling::VertexMembers<Real, Exec>(vv, vcl, Real(10)));
  std::vector<int> cell_ref;
  std::vector<std::vector<int>> members_ref;
  reference::cell_list_reference(p, arr(s), box, cell_ref, members_ref);
  reference::vertex_collision_reference(p, members_ref, arr(s), box, spec, {alpha, 1.0, Thermo, fill, mirror, 3u, 9u},
                                        vert, 10.0);
  const auto vr = from_view(v), vvr = from_view(vv);
  for (size_t i = 0; i < p.r.size(); ++i)
    for (int d = 0; d < 3; ++d)
      ASSERT_NEAR(vr[i][d], p.v[i][d], collision_tol<Real>() * (1 + std::fabs(p.v[i][d]))) << "particle " << i;
  for (size_t j = 0; j < vert.r.size(); ++j)
    for (int d = 0; d < 3; ++d)
      ASSERT_NEAR(vvr[j][d], vert.v[j][d], collision_tol<Real>() * (1 + std::fabs(vert.v[j][d]))) << "vertex " << j;
}
}  // namespace

// The vertices' cell list equals the twin's exactly (same cell per vertex, same members in
// vertex order), for vertices up to a box length outside the box on every axis and on the
// wrap's edges (0, L, just below 0 and 2L, where float rounds r - L floor(r / L) to L).
TYPED_TEST(VertexCollision, CellListMatchesTwin) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = cylinder_box<Real>();
  auto vert = random_vertices<Real>(3000, box, reference::WallSpec<Real>{}, 21u);
  std::mt19937_64 gen(22u);
  std::uniform_int_distribution<int> image(-1, 1);
  const Real L[3] = {box.a * box.nx, box.a * box.ny, box.a * box.nz};
  for (auto& r : vert.r)
    for (int d = 0; d < 2; ++d) r[d] += L[d] * Real(image(gen));
  for (int d = 0; d < 3; ++d)
    for (const Real x : {Real(0), L[d], Real(-1e-9), Real(2) * L[d] - Real(1e-9) * L[d]}) {
      std::array<Real, 3> r{Real(2.5), Real(3.5), Real(4.5)};
      r[d] = x;
      vert.r.push_back(r);
    }
  const auto g = grid_of(box);
  const auto s = solvent::grid_shift<Real>(5u, 3u, box.a);
  solvent::CellList<Exec> vcl(int(vert.r.size()), g.n_cells(), 0);
  coupling::build_vertex_cell_list(Exec(), to_view<Real, Exec>(vert.r, "vx"), s, g, vcl);
  std::vector<int> cell_ref;
  std::vector<std::vector<int>> members_ref;
  reference::vertex_cell_list_reference(vert.r, arr(s), box, cell_ref, members_ref);
  auto cell = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), vcl.cell);
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), vcl.offset);
  auto mem = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), vcl.members);
  std::vector<int> cell_k(cell.data(), cell.data() + vert.r.size());
  std::vector<std::vector<int>> members_k(g.n_cells());
  for (int c = 0; c < g.n_cells(); ++c)
    for (int j = off(c); j < off(c + 1); ++j) members_k[c].push_back(mem(j));
  EXPECT_EQ(cell_k, cell_ref);
  EXPECT_EQ(members_k, members_ref);
}

TYPED_TEST(VertexCollision, BulkMatchesReference) {
  using Real = typename TypeParam::Real;
  check_collision<Real, typename TypeParam::Exec, walls::NoWall<Real>, false>(slit_box<Real>(), reference::WallSpec<Real>{},
                                                                              walls::NoWall<Real>{}, 0, false);
}
TYPED_TEST(VertexCollision, ThermostatMatchesReference) {
  using Real = typename TypeParam::Real;
  check_collision<Real, typename TypeParam::Exec, walls::NoWall<Real>, true>(slit_box<Real>(), reference::WallSpec<Real>{},
                                                                             walls::NoWall<Real>{}, 0, false);
}
TYPED_TEST(VertexCollision, CylinderMirrorMatchesReference) {
  using Real = typename TypeParam::Real;
  check_collision<Real, typename TypeParam::Exec, walls::CylinderWall<Real>, true>(
      cylinder_box<Real>(), cylinder_spec<Real>(), cylinder_wall<Real>(), 10, true);
}
TYPED_TEST(VertexCollision, SlitVirtualMatchesReference) {
  using Real = typename TypeParam::Real;
  check_collision<Real, typename TypeParam::Exec, walls::SlitWall<Real>, true>(slit_box<Real>(), slit_spec<Real>(),
                                                                               slit_wall<Real>(), 10, false);
}

namespace {
struct Totals {
  double p[3] = {0, 0, 0}, e = 0;
};
template <class Real> Totals totals(const reference::Particles<Real>& s, const reference::Particles<Real>& vert, double M) {
  Totals t;
  for (const auto& w : s.v)
    for (int d = 0; d < 3; ++d) { t.p[d] += w[d]; t.e += 0.5 * double(w[d]) * w[d]; }
  for (const auto& w : vert.v)
    for (int d = 0; d < 3; ++d) { t.p[d] += M * w[d]; t.e += 0.5 * M * double(w[d]) * w[d]; }
  return t;
}
// Solvent and vertices in the periodic box, collided in place (no streaming: the random grid
// shift mixes the cells).
template <class Real, class Exec> struct Bath {
  reference::BoxSpec<Real> box = slit_box<Real>();
  Grid<Real> g = grid_of(box);
  Vec3View<Real, Exec> x, v, vx, vv;
  solvent::CellList<Exec> cl, vcl;
  Bath(const reference::Particles<Real>& p, const reference::Particles<Real>& vert)
      : x(to_view<Real, Exec>(p.r, "x")), v(to_view<Real, Exec>(p.v, "v")), vx(to_view<Real, Exec>(vert.r, "vx")),
        vv(to_view<Real, Exec>(vert.v, "vv")), cl(int(p.r.size()), g.n_cells(), solvent::default_chunks<Exec>()),
        vcl(int(vert.r.size()), g.n_cells(), 0) {}
  template <bool Thermo> void collide(uint64_t seed, uint32_t step) {
    const auto s = solvent::grid_shift<Real>(seed, step, box.a);
    solvent::build_cell_list(Exec(), x, s, g, cl);
    coupling::build_vertex_cell_list(Exec(), vx, s, g, vcl);
    const solvent::CollisionParams<Real> cp{Real(0), Real(1), Real(1), 0, false, seed, step};
    solvent::srd_collision<Real, walls::NoWall<Real>, Thermo>(Exec(), x, v, cl, s, g, walls::NoWall<Real>{}, cp,
                                                              coupling::VertexMembers<Real, Exec>(vv, vcl, Real(10)));
  }
};
}  // namespace

// Without thermostat and walls every cell keeps its momentum and kinetic energy, vertices
// included (mass 10): totals unchanged over 20 collisions to round-off (1e-11 relative in
// double, 1e-4 in float over ~1e4 terms). The vertices do take part: their velocities change.
TYPED_TEST(VertexCollision, ConservesMomentumAndEnergy) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  auto p = random_particles<Real>(5000, box, reference::WallSpec<Real>{}, 2u, 1.0, 0.3);
  auto vert = random_vertices<Real>(500, box, reference::WallSpec<Real>{}, 4u);
  const Totals before = totals(p, vert, 10.0);
  Bath<Real, Exec> bath(p, vert);
  for (uint32_t step = 0; step < 20; ++step) bath.template collide<false>(7u, step);
  reference::Particles<Real> ps, vs;
  ps.v = from_view(bath.v);
  vs.v = from_view(bath.vv);
  const Totals after = totals(ps, vs, 10.0);
  const double tol = sizeof(Real) == 4 ? 1e-4 : 1e-11;
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(after.p[d], before.p[d], tol * 5000) << d;
  EXPECT_NEAR(after.e, before.e, tol * before.e);
  EXPECT_NE(vs.v, vert.v);
}

// Equipartition with the thermostat: vertices of mass 10 in a solvent at kT = 1 reach
// M <|V|^2> / 3 = kT. 500 vertices start at rest; after 100 collisions the mean over the next
// 400 (2e5 vertex samples, correlated over a few collisions) has a statistical error of ~0.5%;
// tolerance 3%. Measured 1.0016; with the Gamma shape counting only the solvent, 3(n_s - 1)/2
// (~0.5 vertices per cell), it is 0.805.
TYPED_TEST(VertexCollision, EquipartitionWithThermostat) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  auto p = random_particles<Real>(10000, box, reference::WallSpec<Real>{}, 12u, 1.0);
  auto vert = random_vertices<Real>(500, box, reference::WallSpec<Real>{}, 14u);
  for (auto& w : vert.v) w = {0, 0, 0};
  Bath<Real, Exec> bath(p, vert);
  double sum = 0, sum_solvent = 0;
  int samples = 0;
  for (uint32_t step = 0; step < 500; ++step) {
    bath.template collide<true>(9u, step);
    if (step < 100) continue;
    for (const auto& w : from_view(bath.vv)) sum += 10.0 * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) / 3.0;
    for (const auto& w : from_view(bath.v)) sum_solvent += (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) / 3.0;
    ++samples;
  }
  EXPECT_NEAR(sum / (samples * 500.0), 1.0, 0.03);
  EXPECT_NEAR(sum_solvent / (samples * 10000.0), 1.0, 0.01);
}

// The collision in two phases, the cells without vertices beside a side task, then the cells
// that hold vertices (srd_collision_beside, as the coupled pipeline runs it on host backends),
// gives srd_collision's solvent and vertex velocities bit for bit, with the thermostat and the
// cylinder's virtual particles; occupied_cells lists exactly the cells that hold vertices in the
// twin's cell list (reference::vertex_cell_list_reference), in order.
template <class C> class VertexCollisionOnHost : public ::testing::Test {};
TYPED_TEST_SUITE(VertexCollisionOnHost, HostBackends);
TYPED_TEST(VertexCollisionOnHost, BesideEqualsSingleLaunchBitwise) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = cylinder_box<Real>();
  const auto spec = cylinder_spec<Real>();
  const auto p = random_particles<Real>(box.nx * box.ny * box.nz * 5, box, spec, 15u, 1.0, 0.3);
  const auto vert = random_vertices<Real>(600, box, spec, 16u);
  const auto g = grid_of(box);
  const auto s = solvent::grid_shift<Real>(3u, 4u, box.a);
  const double alpha = 130.0 * M_PI / 180.0;
  const solvent::CollisionParams<Real> cp{Real(std::cos(alpha)), Real(std::sin(alpha)), Real(1.0), 10, true, 3u, 4u};
  using Members = coupling::VertexMembers<Real, Exec>;
  std::vector<std::vector<std::array<Real, 3>>> out;
  for (const bool beside : {false, true}) {
    auto x = to_view<Real, Exec>(p.r, "x");
    auto v = to_view<Real, Exec>(p.v, "v");
    auto vv = to_view<Real, Exec>(vert.v, "vv");
    solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), solvent::default_chunks<Exec>());
    solvent::build_cell_list(Exec(), x, s, g, cl);
    solvent::CellList<Exec> vcl(int(vert.r.size()), g.n_cells(), 0);
    coupling::build_vertex_cell_list(Exec(), to_view<Real, Exec>(vert.r, "vx"), s, g, vcl);
    if (!beside) {
      solvent::srd_collision<Real, walls::CylinderWall<Real>, true>(Exec(), x, v, cl, s, g, cylinder_wall<Real>(), cp,
                                                                     Members(vv, vcl, Real(10)));
    } else {
      Kokkos::View<int*, typename Exec::memory_space> occupied;
      const int n_occupied = coupling::occupied_cells<Exec, Exec>(vcl, occupied);
      std::vector<int> cell_ref, expect, got(occupied.data(), occupied.data() + n_occupied);
      std::vector<std::vector<int>> members_ref;
      reference::vertex_cell_list_reference(vert.r, arr(s), box, cell_ref, members_ref);
      for (int c = 0; c < g.n_cells(); ++c)
        if (!members_ref[c].empty()) expect.push_back(c);
      EXPECT_EQ(got, expect);
      ASSERT_GT(n_occupied, 300);
      bool ran = false;
      const solvent::CellCollision<Real, walls::CylinderWall<Real>, true, Exec, Members> collide{
          x, v, cl.offset, cl.members, s, g, cylinder_wall<Real>(), cp, Members(vv, vcl, Real(10))};
      coupling::srd_collision_beside(Exec(), collide, g.n_cells(), occupied, n_occupied, [&] { ran = true; });
      EXPECT_TRUE(ran);
    }
    out.push_back(from_view(v));
    out.push_back(from_view(vv));
  }
  EXPECT_EQ(out[0], out[2]);
  EXPECT_EQ(out[1], out[3]);
  EXPECT_NE(out[1], vert.v);
}
