// Bounce-back on moving triangles (kernels/coupling/membrane_bounce_back.hpp) against the
// all-pairs reference on random input, on Serial and OpenMP, float and double, in its three
// launch forms (segmented, fused with the count, overlapped with the membrane's work:
// overlap_membrane.hpp); momentum conservation; Serial vs OpenMP and fused vs overlapped bitwise.
#include <gtest/gtest.h>
#include "kernels/coupling/membrane_bounce_back.hpp"
#include "kernels/coupling/overlap_membrane.hpp"
#include "tests/coupling_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;

template <class C> class BounceBack : public ::testing::Test {};
TYPED_TEST_SUITE(BounceBack, Backends);

namespace {
// The kernel's outcome for one step: particles, vertex velocities and the counters.
template <class Real> struct Outcome {
  reference::Particles<Real> p;
  std::vector<std::array<double, 3>> vertex_v;
  std::vector<int> cell;  // each particle's cell after the step (fused and overlapped forms)
  int marked = -1;        // overlapped: particles in the membranes' reach, left to phase 2
  int hits = 0, multi = 0, capped = 0, lost = 0, escaped = 0;
  double rigid_heating = 0;  // sum over hits of |J|^2 sum w^2 / (2 M_v): the rigid rule's energy gain
  std::vector<std::array<int, 2>> hit_list;  // (particle, triangle) of every hit
};

// segmented: stream_bounce_back alone; fused: with the count; overlapped: the far particles'
// stream beside a side task that builds the bins, then the rest with the count (the coupled
// pipeline's form on host backends with two or more threads).
enum class Form { segmented, fused, overlapped };
const char* name(Form f) { return f == Form::segmented ? "segmented" : f == Form::fused ? "fused" : "overlapped"; }

// The largest displacement of a vertex along any axis from x0 to x1 in the working precision:
// the reach's max_move.
template <class Real> Real max_move(const reference::SurfaceSpec& surf) {
  Real m = 0;
  for (size_t i = 0; i < surf.x0.size(); ++i)
    for (int d = 0; d < 3; ++d) m = std::max(m, std::fabs(Real(surf.x1[i][d]) - Real(surf.x0[i][d])));
  return m;
}

// The surface's triangles and vertex positions as Views (no bins).
template <class Real, class Exec> coupling::MovingSurface<Real, Exec> surface_views(const reference::SurfaceSpec& surf) {
  coupling::MovingSurface<Real, Exec> m;
  m.tri = triangles_view<Exec>(surf.tri);
  m.x0 = to_view<Real, Exec>(as_real<Real>(surf.x0), "x0");
  m.x1 = to_view<Real, Exec>(as_real<Real>(surf.x1), "x1");
  return m;
}

template <class Real, class Exec, class Wall>
Outcome<Real> run_kernel(const reference::Particles<Real>& in, const Wall& wall, const reference::BoxSpec<Real>& box,
                         const reference::SurfaceSpec& surf, const std::vector<std::array<double, 3>>& vertex_v,
                         Real h, Real g, Real vertex_mass, Form form, bool recoil = false) {
  const Grid<Real> grid = grid_of(box);
  coupling::MovingSurface<Real, Exec> m = surface_views<Real, Exec>(surf);
  const Real push = coupling::BounceParams<Real>::defaults(Real(1)).push;
  const auto membrane = vertex_membranes<Exec>(surf);
  if (form != Form::overlapped) bin_surface(m.bins, m.tri, m.x0, m.x1, membrane, grid, push);
  coupling::MembraneBounce<Real, Exec, Wall> mb{
      m, coupling::BounceParams<Real>::defaults(Real(1), recoil ? Real(1) / vertex_mass : Real(0)),
      coupling::HitBuffer<Real, Exec>(8 * int(surf.tri.size()))};
  auto x = to_view<Real, Exec>(in.r, "x");
  auto v = to_view<Real, Exec>(in.v, "v");
  auto vv = to_view<Real, Exec>(as_real<Real>(vertex_v), "vertex_v");
  const solvent::StreamParams<Real> sp{h, g, box.a * box.nx, box.a * box.ny, box.a * box.nz};
  Kokkos::View<int, typename Exec::memory_space> escaped("escaped");
  Outcome<Real> out;
  const auto shift = solvent::grid_shift<Real>(3u, 1u, box.a);
  solvent::CellList<Exec> cl(int(in.r.size()), grid.n_cells(), solvent::default_chunks<Exec>());
  if (form == Form::segmented) {
    coupling::stream_bounce_back(Exec(), x, v, wall, sp, escaped, mb);
  } else if (form == Form::fused) {
    coupling::stream_bounce_back_and_count(Exec(), x, v, wall, sp, escaped, mb, shift, grid, cl);
  } else if constexpr (solvent::host_backend<Exec>::value) {
    coupling::MembraneReach<Real, Exec> reach;
    const auto offset = sphere_vertex_offsets<Exec>(surf);
    coupling::build_reach(Exec(), reach, m.x0, offset, coupling::box_of(grid), max_move<Real>(surf),
                          mb.p.reach_margin());
    coupling::stream_far_beside(Exec(), x, v, wall, sp, escaped, reach, shift, grid, cl, [&] {
      // on Serial, as the pipeline's side task: a launch on the team from inside it would nest
      coupling::bin_triangles(Kokkos::Serial(), m.bins, m.tri, m.x0, m.x1, membrane, 2, coupling::box_of(grid),
                              Real(0.5) * grid.a, push, false);
      mb.m.bins = m.bins;  // the bins' views, (re)allocated by the build
    });
    EXPECT_EQ(coupling::reach_excess(Exec(), reach, m.x1, membrane), Real(0));
    Kokkos::parallel_reduce(
        Kokkos::RangePolicy<Exec>(0, int(in.r.size())), [&](const int i, int& k) { k += cl.cell(i) < 0; },
        out.marked);
    coupling::stream_marked_and_count(Exec(), x, v, wall, sp, escaped, mb, shift, grid, cl);
  } else {
    ADD_FAILURE() << "the overlapped form runs on host backends only";
  }
  if (form != Form::segmented) {
    auto c = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cl.cell);
    out.cell.assign(c.data(), c.data() + in.r.size());
  }
  out.lost = coupling::apply_bounce_impulses(Exec(), mb.hits, m.tri, vv, vertex_mass).lost;
  auto stats = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), mb.hits.stats);
  {
    auto J = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), mb.hits.J);
    auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), mb.hits.w);
    for (int k = 0; k < std::min(int(stats(0)), mb.hits.capacity()); ++k) {
      const double j2 = double(J(k, 0)) * J(k, 0) + double(J(k, 1)) * J(k, 1) + double(J(k, 2)) * J(k, 2);
      const double w2 = double(w(k, 0)) * w(k, 0) + double(w(k, 1)) * w(k, 1) + double(w(k, 2)) * w(k, 2);
      out.rigid_heating += j2 * w2 / (2 * double(vertex_mass));
    }
    auto key = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), mb.hits.key);
    auto tri = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), mb.hits.tri);
    for (int k = 0; k < std::min(int(stats(0)), mb.hits.capacity()); ++k) out.hit_list.push_back({int(key(k) / 64), tri(k)});
  }
  out.hits = stats(0);
  out.multi = stats(1);
  out.capped = stats(2);
  Kokkos::deep_copy(out.escaped, escaped);
  out.p.r = from_view(x);
  out.p.v = from_view(v);
  out.vertex_v = as_double(from_view(vv));
  return out;
}

// Tolerances: the kernel finds roots by bracketed Newton in Real, the reference by the closed
// form in double; a hit point is accurate to a few ulps of the coordinates (~10): 1e-11 in
// double, 2e-5 in float (also for velocities, of order 1-5). Ambiguity band of the reference: a
// decision within it of a tie (edge of a triangle, two roots, wall vs membrane) may go either
// way in the other arithmetic: 1e-7 in double, 1e-3 in float, ~100x the kernel's error.
template <class Exec> std::vector<Form> forms() {
  if (solvent::host_backend<Exec>::value) return {Form::segmented, Form::fused, Form::overlapped};
  return {Form::segmented, Form::fused};
}

template <class Real> double tol() { return sizeof(Real) == 4 ? 2e-5 : 1e-11; }
template <class Real> double ambiguity() { return sizeof(Real) == 4 ? 1e-3 : 1e-7; }

template <class Real, class Exec, class Wall>
void check_against_reference(const reference::BoxSpec<Real>& box, const reference::WallSpec<Real>& spec, const Wall& wall,
                             const reference::SurfaceSpec& surf, double sigma, Real h, Real g, int min_hits, int min_multi,
                             bool recoil) {
  const double Mv = 10;
  auto p = random_particles<Real>(20000, box, spec, 31u, sigma, 0.2);
  std::vector<std::array<double, 3>> vv0(surf.x0.size(), {0.1, -0.2, 0.05});
  const reference::BounceSpec bs{h, g, 1.0, Mv, coupling::BounceParams<Real>::defaults(Real(1)).push,
                                 coupling::BounceParams<Real>::defaults(Real(1)).bary_tol, 16, recoil, ambiguity<Real>()};
  // 1. drop the particles whose outcome sits on a tie in the reference's arithmetic
  {
    auto probe = p;
    auto vv = vv0;
    const auto c = reference::bounce_back_reference(probe, spec, box, surf, vv, bs);
    reference::Particles<Real> kept;
    int dropped = 0;
    for (size_t i = 0; i < p.r.size(); ++i) {
      if (c.ambiguous[i]) { ++dropped; continue; }
      kept.r.push_back(p.r[i]);
      kept.v.push_back(p.v[i]);
    }
    EXPECT_LT(dropped, int(p.r.size()) / 200) << "more than 0.5% of the particles near a tie";
    p = kept;
  }
  // 2. the rest must agree particle by particle, in the counters and in the vertex velocities
  auto ref = p;
  auto vv_ref = vv0;
  const auto c = reference::bounce_back_reference(ref, spec, box, surf, vv_ref, bs);
  EXPECT_GE(c.hits, min_hits);
  EXPECT_GE(c.multi, min_multi);
  for (const Form form : forms<Exec>()) {
    const auto k = run_kernel<Real, Exec>(p, wall, box, surf, vv0, h, g, Real(Mv), form, recoil);
    EXPECT_EQ(k.hits, c.hits);
    EXPECT_EQ(k.multi, c.multi);
    EXPECT_EQ(k.capped, c.capped);
    EXPECT_EQ(k.lost, 0);
    EXPECT_EQ(k.escaped, 0);
    for (size_t i = 0; i < p.r.size(); ++i)
      for (int d = 0; d < 3; ++d) {
        // a position may wrap on one side of L and not on the other
        const double L = box.a * (d == 0 ? box.nx : d == 1 ? box.ny : box.nz);
        const double dx = std::remainder(double(k.p.r[i][d]) - double(ref.r[i][d]), L);
        ASSERT_LT(std::fabs(dx), tol<Real>() * 10) << "particle " << i << " dim " << d << " " << name(form);
        ASSERT_NEAR(k.p.v[i][d], ref.v[i][d], tol<Real>() * 10) << "particle " << i << " dim " << d;
      }
    for (size_t j = 0; j < vv_ref.size(); ++j)
      for (int d = 0; d < 3; ++d) ASSERT_NEAR(k.vertex_v[j][d], vv_ref[j][d], tol<Real>() * 10) << "vertex " << j;
  }
}
}  // namespace

// Periodic box, two spheres 0.1 apart across z = 0 (the second also across x = 10), fast particles
// (sigma = 2, h = 0.2): about 900 hits, some particles hit twice (between the spheres). Both
// reflection rules (rigid, pair).
TYPED_TEST(BounceBack, PeriodicMatchesReference) {
  using Real = typename TypeParam::Real;
  const auto surf = moving_spheres(200, 2.4, {3.5, 8.4, 6.0, 0.3}, 0.02, {0.03, -0.02, 0.05}, 5u);
  for (const bool recoil : {false, true})
    check_against_reference<Real, typename TypeParam::Exec>(slit_box<Real>(), reference::WallSpec<Real>{},
                                                            walls::NoWall<Real>{}, surf, 2.0, Real(0.2), Real(0.3), 600, 5,
                                                            recoil);
}

// Cylinder (R = 5) around two spheres close to the wall: wall and membrane events in one step.
TYPED_TEST(BounceBack, CylinderMatchesReference) {
  using Real = typename TypeParam::Real;
  const auto surf = moving_spheres(200, 2.2, {3.7, 8.3, 6.0, 0.3}, 0.02, {0.0, 0.03, -0.04}, 6u);
  for (const bool recoil : {false, true})
    check_against_reference<Real, typename TypeParam::Exec>(cylinder_box<Real>(), cylinder_spec<Real>(),
                                                            cylinder_wall<Real>(), surf, 3.0, Real(0.1), Real(0.3), 500, 3,
                                                            recoil);
}

// Kinetic energy of particles plus vertices (M_v = 10) over one step without gravity, the vertex
// velocities equal to the triangles' chord velocities (x1 - x0) / h, so that u_w is the hit
// point's velocity: the pair rule conserves it to round-off; the rigid rule gains exactly
// sum_hits |J|^2 sum w^2 / (2 M_v) = 2 m^2 |u - u_w|^2 sum w^2 / M_v (docs/physics.md §7). The
// particles are those of 2e4 whose hits touch no vertex another hit touches (a second impulse on
// a vertex meets its velocity already changed by the first: an exchange of second order, through
// the vertex, that the rule does not balance and this test leaves out).
TYPED_TEST(BounceBack, PairRuleConservesEnergy) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  const auto surf = moving_spheres(200, 2.4, {3.5, 8.55, 6.0, 0.3}, 0.02, {0.03, -0.02, 0.05}, 5u);
  const Real h = Real(0.1), Mv = Real(10);
  const auto all = random_particles<Real>(20000, box, reference::WallSpec<Real>{}, 23u, 2.0);
  reference::Particles<Real> p;
  {
    const std::vector<std::array<double, 3>> still(surf.x0.size(), {0, 0, 0});
    const auto probe = run_kernel<Real, Exec>(all, walls::NoWall<Real>{}, box, surf, still, h, Real(0), Mv, Form::fused);
    std::vector<int> hits_of(all.r.size(), 0), vertex_used(surf.x0.size(), 0);
    for (const auto& [i, t] : probe.hit_list) ++hits_of[i];
    for (const auto& [i, t] : probe.hit_list) {
      bool free = hits_of[i] == 1;
      for (int q = 0; q < 3; ++q) free = free && !vertex_used[surf.tri[t][q]];
      if (!free) continue;
      for (int q = 0; q < 3; ++q) vertex_used[surf.tri[t][q]] = 1;
      p.r.push_back(all.r[i]);
      p.v.push_back(all.v[i]);
    }
  }
  std::vector<std::array<double, 3>> vv0(surf.x0.size());
  for (size_t j = 0; j < vv0.size(); ++j)
    for (int d = 0; d < 3; ++d) vv0[j][d] = (surf.x1[j][d] - surf.x0[j][d]) / double(h);
  auto energy = [&](const reference::Particles<Real>& q, const std::vector<std::array<double, 3>>& vv) {
    double e = 0;
    for (const auto& u : q.v) e += 0.5 * (double(u[0]) * u[0] + double(u[1]) * u[1] + double(u[2]) * u[2]);
    for (const auto& u : vv) e += 0.5 * double(Mv) * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    return e;
  };
  const double e0 = energy(p, vv0);
  const double ulp = sizeof(Real) == 4 ? 1.2e-7 : 2.2e-16;
  for (const bool recoil : {false, true}) {
    const auto k = run_kernel<Real, Exec>(p, walls::NoWall<Real>{}, box, surf, vv0, h, Real(0), Mv, Form::fused, recoil);
    ASSERT_EQ(k.hits, int(p.r.size()));  // each kept particle hits once, as in the probe
    ASSERT_GT(k.hits, 40);
    const double gain = energy(k.p, k.vertex_v) - e0;
    // round-off: the particles' energies (~6 each) and the velocities stored in Real
    const double tol = 1e2 * ulp * e0 / std::sqrt(double(p.r.size()));
    if (recoil) {
      EXPECT_NEAR(gain, 0.0, tol);
    } else {
      EXPECT_GT(k.rigid_heating, 0.1 * k.hits);  // ~0.4 kBT per hit at these speeds
      EXPECT_NEAR(gain, k.rigid_heating, tol + 1e-6 * k.rigid_heating);
    }
  }
}

// Linear momentum of particles plus vertices (M_v = 10), for both reflection rules: unchanged by
// the bounce-back up to the gravity impulse N m g h along z, to round-off: |dP| < 1e3 ulps of the
// largest term (the sum runs over 2e4 particles of momentum ~2).
TYPED_TEST(BounceBack, ConservesMomentum) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  const auto surf = moving_spheres(200, 2.4, {3.5, 8.55, 6.0, 0.3}, 0.02, {0.03, -0.02, 0.05}, 5u);
  const auto p = random_particles<Real>(20000, box, reference::WallSpec<Real>{}, 17u, 2.0);
  const std::vector<std::array<double, 3>> vv0(surf.x0.size(), {0, 0, 0});
  const Real h = Real(0.1), g = Real(0.3);
  for (const bool recoil : {false, true}) {
    const auto k = run_kernel<Real, Exec>(p, walls::NoWall<Real>{}, box, surf, vv0, h, g, Real(10), Form::fused, recoil);
    ASSERT_GT(k.hits, 300);
    for (int d = 0; d < 3; ++d) {
      double before = 0, after = 0, scale = 0;
      for (size_t i = 0; i < p.r.size(); ++i) {
        before += double(p.v[i][d]);
        after += double(k.p.v[i][d]);
        scale = std::max(scale, std::fabs(double(k.p.v[i][d])));
      }
      for (const auto& w : k.vertex_v) after += 10 * w[d];
      if (d == 2) before += double(p.r.size()) * double(g) * double(h);
      const double ulp = sizeof(Real) == 4 ? 1.2e-7 : 2.2e-16;
      EXPECT_NEAR(after, before, 1e3 * ulp * scale * std::sqrt(double(p.r.size())))
          << "component " << d << (recoil ? " (pair rule)" : " (rigid rule)");
    }
  }
}

// Same input on Serial and the default backend: bitwise the same particles and vertices.
TYPED_TEST(BounceBack, SerialEqualsDefaultBitwise) {
  using Real = typename TypeParam::Real;
  const auto box = cylinder_box<Real>();
  const auto surf = moving_spheres(200, 2.2, {3.7, 8.3, 6.0, 0.3}, 0.02, {0.0, 0.03, -0.04}, 6u);
  const auto p = random_particles<Real>(20000, box, cylinder_spec<Real>(), 3u, 3.0);
  const std::vector<std::array<double, 3>> vv0(surf.x0.size(), {0, 0, 0});
  const auto a = run_kernel<Real, Kokkos::Serial>(p, cylinder_wall<Real>(), box, surf, vv0, Real(0.1), Real(0.3), Real(10), Form::fused);
  const auto b = run_kernel<Real, typename TypeParam::Exec>(p, cylinder_wall<Real>(), box, surf, vv0, Real(0.1), Real(0.3),
                                                            Real(10), Form::fused);
  ASSERT_GT(a.hits, 500);
  EXPECT_EQ(a.hits, b.hits);
  EXPECT_EQ(a.p.r, b.p.r);
  EXPECT_EQ(a.p.v, b.p.v);
  EXPECT_EQ(a.vertex_v, b.vertex_v);
}

// No leak: after a step of the bounce-back, every particle is on the same side of each membrane
// (at x1) as it was (at x0), by the winding-number reference. Two jittered, drifting spheres
// across z = 0 and 2e4 fast particles (about 950 hits): none may change side.
TYPED_TEST(BounceBack, KeepsEveryParticleOnItsSide) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  const auto surf = moving_spheres(200, 2.4, {3.5, 8.4, 6.0, 0.3}, 0.02, {0.03, -0.02, 0.05}, 5u);
  auto at_start = surf;
  at_start.x1 = surf.x0;
  const auto p = random_particles<Real>(20000, box, reference::WallSpec<Real>{}, 31u, 2.0, 0.2);
  const std::vector<std::array<double, 3>> vv0(surf.x0.size(), {0, 0, 0});
  const auto k = run_kernel<Real, Exec>(p, walls::NoWall<Real>{}, box, surf, vv0, Real(0.2), Real(0.3), Real(10), Form::fused);
  ASSERT_GT(k.hits, 600);
  const auto before = reference::label_reference(p.r, at_start, box);
  const auto after = reference::label_reference(k.p.r, surf, box);
  int changed = 0, inside = 0;
  for (size_t i = 0; i < p.r.size(); ++i) {
    changed += before[i] != after[i];
    inside += before[i] >= 0;
  }
  EXPECT_EQ(changed, 0);
  EXPECT_GT(inside, 1000);
}

// The overlapped form on the host backends, where it runs.
template <class C> class BounceBackOnHost : public ::testing::Test {};
TYPED_TEST_SUITE(BounceBackOnHost, HostBackends);

namespace {
// The reach of the two spheres (vertex halves) of `surf` at x0 in `box`.
template <class Real, class Exec>
coupling::MembraneReach<Real, Exec> reach_of(const reference::SurfaceSpec& surf, const reference::BoxSpec<Real>& box,
                                             Real max_move, Real margin) {
  coupling::MembraneReach<Real, Exec> reach;
  coupling::build_reach(Exec(), reach, to_view<Real, Exec>(as_real<Real>(surf.x0), "x0"), sphere_vertex_offsets<Exec>(surf),
                        coupling::box_of(grid_of(box)), max_move, margin);
  return reach;
}
}  // namespace

// The overlapped form (the far particles streamed beside the bins' build, the rest after it)
// gives the fused pass's particles, cells, hits and vertex velocities bit for bit, in a cylinder
// with two spheres near the wall (wall and membrane events in one step; the spheres' reach
// boxes, ~5 a wide, hold less than half of the particles, the rest streams in phase 1).
TYPED_TEST(BounceBackOnHost, OverlappedEqualsFusedBitwise) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = cylinder_box<Real>();
  const auto surf = moving_spheres(200, 2.2, {3.7, 8.3, 6.0, 0.3}, 0.02, {0.0, 0.03, -0.04}, 6u);
  const auto p = random_particles<Real>(20000, box, cylinder_spec<Real>(), 3u, 3.0);
  const std::vector<std::array<double, 3>> vv0(surf.x0.size(), {0.1, 0, -0.1});
  const auto a = run_kernel<Real, Exec>(p, cylinder_wall<Real>(), box, surf, vv0, Real(0.1), Real(0.3), Real(10), Form::fused);
  const auto b =
      run_kernel<Real, Exec>(p, cylinder_wall<Real>(), box, surf, vv0, Real(0.1), Real(0.3), Real(10), Form::overlapped);
  ASSERT_GT(a.hits, 500);
  EXPECT_GT(b.marked, 2 * a.hits);  // both phases stream a share
  EXPECT_LT(b.marked, int(p.r.size()) / 2);
  EXPECT_EQ(a.hits, b.hits);
  EXPECT_EQ(a.multi, b.multi);
  EXPECT_EQ(a.cell, b.cell);
  EXPECT_EQ(a.p.r, b.p.r);
  EXPECT_EQ(a.p.v, b.p.v);
  EXPECT_EQ(a.vertex_v, b.vertex_v);
}

// The particles phase 1 leaves to phase 2 are the twin's (reference::reach_reference): fast
// particles (sigma 3, h = 0.1, so that many path boxes leave the wall) around two spheres near
// the cylinder's wall. Ties within 1e-9 (double) or 1e-4 (float) of a reach face are excluded.
TYPED_TEST(BounceBackOnHost, ReachMatchesTwin) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = cylinder_box<Real>();
  const auto surf = moving_spheres(200, 2.2, {3.7, 8.3, 6.0, 0.3}, 0.02, {0.0, 0.03, -0.04}, 6u);
  const auto p = random_particles<Real>(20000, box, cylinder_spec<Real>(), 9u, 3.0);
  const Real h = Real(0.1), g = Real(0.3), max_move = Real(0.1), margin = Real(1e-3);
  const auto reach = reach_of<Real, Exec>(surf, box, max_move, margin);
  const Grid<Real> grid = grid_of(box);
  auto x = to_view<Real, Exec>(p.r, "x");
  auto v = to_view<Real, Exec>(p.v, "v");
  Kokkos::View<int, typename Exec::memory_space> escaped("escaped");
  solvent::CellList<Exec> cl(int(p.r.size()), grid.n_cells(), solvent::default_chunks<Exec>());
  const solvent::StreamParams<Real> sp{h, g, box.a * box.nx, box.a * box.ny, box.a * box.nz};
  coupling::stream_far_beside(Exec(), x, v, cylinder_wall<Real>(), sp, escaped, reach, solvent::grid_shift<Real>(3u, 1u, box.a),
                              grid, cl, [] {});
  const auto cell = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cl.cell);
  const int half = int(surf.x0.size()) / 2;
  const auto twin = reference::reach_reference(p, cylinder_spec<Real>(), box, surf, {0, half, 2 * half}, double(max_move),
                                               double(margin), double(h), double(g), sizeof(Real) == 4 ? 1e-4 : 1e-9);
  int marked = 0, ties = 0;
  for (size_t i = 0; i < p.r.size(); ++i) {
    marked += twin.in_reach[i];
    if (twin.ambiguous[i]) { ++ties; continue; }
    ASSERT_EQ(cell(i) < 0, bool(twin.in_reach[i])) << "particle " << i;
  }
  EXPECT_GT(marked, 1000);
  EXPECT_LT(marked, int(p.r.size()) / 2);
  EXPECT_LT(ties, int(p.r.size()) / 1000);
}

// The premise of phase 1: the segmented stream flies a particle that meets no triangle as the
// plain stream does, bit for bit, wall reflections included (fast particles, sigma 3 at h = 0.1
// in the cylinder; the spheres in the box's corners, beyond the wall).
TYPED_TEST(BounceBackOnHost, SegmentedStreamWithoutHitIsThePlainStream) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = cylinder_box<Real>();
  const auto surf = moving_spheres(200, 0.5, {0.7, 11.3, 0.7, 0.3}, 0.02, {0.0, 0.0, 0.0}, 6u);
  const auto p = random_particles<Real>(20000, box, cylinder_spec<Real>(), 4u, 3.0);
  const auto wall = cylinder_wall<Real>();
  const Grid<Real> grid = grid_of(box);
  coupling::MovingSurface<Real, Exec> m = surface_views<Real, Exec>(surf);
  const Real push = coupling::BounceParams<Real>::defaults(Real(1)).push;
  bin_surface(m.bins, m.tri, m.x0, m.x1, vertex_membranes<Exec>(surf), grid, push);
  const coupling::MembraneBounce<Real, Exec, walls::CylinderWall<Real>> mb{
      m, coupling::BounceParams<Real>::defaults(Real(1)), coupling::HitBuffer<Real, Exec>(16)};
  const Real h = Real(0.1), g = Real(0.3);
  int reflected = 0;
  for (size_t i = 0; i < p.r.size(); ++i) {
    Vec3<Real> r{p.r[i][0], p.r[i][1], p.r[i][2]}, u{p.v[i][0], p.v[i][1], p.v[i][2]}, r1 = r, u1 = u;
    mb.stream_near(int(i), r, u, wall, h, g);
    solvent::stream_one(r1, u1, wall, h, g);
    reflected += u1.x != Real(p.v[i][0]);
    ASSERT_TRUE(r.x == r1.x && r.y == r1.y && r.z == r1.z && u.x == u1.x && u.y == u1.y && u.z == u1.z) << "particle " << i;
  }
  EXPECT_GT(reflected, 500);
  int hits = 0;
  Kokkos::deep_copy(hits, Kokkos::subview(mb.hits.stats, 0));
  EXPECT_EQ(hits, 0);
}

// The side task's exception reaches the caller after the launch, with the far particles streamed.
TYPED_TEST(BounceBackOnHost, OverlappedRethrowsTheSideTasksError) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  const auto surf = moving_spheres(200, 2.4, {3.5, 8.4, 6.0, 0.3}, 0.02, {0.03, -0.02, 0.05}, 5u);
  const auto p = random_particles<Real>(5000, box, reference::WallSpec<Real>{}, 7u, 1.0);
  const Grid<Real> grid = grid_of(box);
  auto x = to_view<Real, Exec>(p.r, "x");
  auto v = to_view<Real, Exec>(p.v, "v");
  const auto reach = reach_of<Real, Exec>(surf, box, Real(0.1), Real(1e-3));
  Kokkos::View<int, typename Exec::memory_space> escaped("escaped");
  solvent::CellList<Exec> cl(int(p.r.size()), grid.n_cells(), solvent::default_chunks<Exec>());
  const solvent::StreamParams<Real> sp{Real(0.1), Real(0), box.a * box.nx, box.a * box.ny, box.a * box.nz};
  EXPECT_THROW(coupling::stream_far_beside(Exec(), x, v, walls::NoWall<Real>{}, sp, escaped, reach,
                                           solvent::grid_shift<Real>(3u, 1u, box.a), grid, cl,
                                           [] { throw std::runtime_error("membrane unstable"); }),
               std::runtime_error);
}

// The reach's premise check: with max_move 0.1, the vertex of largest y moved by 0.3 along y
// lies 0.2 beyond box(x0) + max_move (any other vertex moved within it: 0).
TYPED_TEST(BounceBackOnHost, ReachExcessFindsTheVertexBeyond) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  auto surf = moving_spheres(200, 2.4, {3.5, 8.4, 6.0, 0.3}, 0.02, {0.0, 0.0, 0.0}, 5u);
  const auto membrane = vertex_membranes<Exec>(surf);
  const auto reach = reach_of<Real, Exec>(surf, box, Real(0.1), Real(1e-3));
  size_t top = 0;
  for (size_t i = 0; i < surf.x0.size(); ++i)
    if (surf.x0[i][1] > surf.x0[top][1]) top = i;
  auto x1 = surf.x0;
  x1[top ^ 1][0] += 0.05;  // a neighbour's move within max_move
  EXPECT_EQ(coupling::reach_excess(Exec(), reach, to_view<Real, Exec>(as_real<Real>(x1), "x1"), membrane), Real(0));
  x1[top][1] += 0.3;
  EXPECT_NEAR(double(coupling::reach_excess(Exec(), reach, to_view<Real, Exec>(as_real<Real>(x1), "x1"), membrane)), 0.2,
              1e-5);
}
