// Membrane–solvent coupling kernels in the paper's capillary (R = 8, L = 80, 10 particles per
// cell, 1.6e5 particles) with one 500-vertex cell (an oblate sphere mesh, axis along z, across
// z = 0) moving by a flow-like drift per step. Rates are solvent particle-steps per second
// (items/s), so a kernel compares directly with Stream/StreamCount/SolventStep of
// solvent_bench.cpp. Names: <Kernel>/rbc_capillary/<precision>/<particles>.
// StreamCount/rbc_capillary is the plain fused stream on the same state, the baseline of
// BounceBack (the stream with the bounce-back, fused with the count, plus the impulse fold);
// Collision/rbc_capillary that of VertexCollision (the vertices' cell list and the collision
// with them). LeakCheck, FlipVeto, VertexWall: the other coupling kernels, per solvent
// particle-step as well, to show their share of a step.
#include <benchmark/benchmark.h>
#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>
#include "bench/timed_loop.hpp"
#include "kernels/coupling/flip_veto.hpp"
#include "kernels/coupling/leak_check.hpp"
#include "kernels/coupling/membrane_bounce_back.hpp"
#include "kernels/coupling/vertex_collision.hpp"
#include "kernels/coupling/vertex_wall.hpp"
#include "kernels/membrane/topology_rebuild.hpp"
#include "kernels/walls/cylinder_wall.hpp"
#include "src/state/membrane_mesh.hpp"
#include "src/state/solvent_state.hpp"

namespace {
using Exec = Kokkos::DefaultExecutionSpace;
using namespace mpcflow;

template <class Real> Vec3View<Real, Exec> upload(const std::vector<std::array<double, 3>>& a) {
  Vec3View<Real, Exec> v("bench::x", a.size());
  auto h = Kokkos::create_mirror_view(v);
  for (size_t i = 0; i < a.size(); ++i)
    for (int d = 0; d < 3; ++d) h(i, d) = Real(a[i][d]);
  Kokkos::deep_copy(v, h);
  return v;
}

template <class Real> struct CellInCapillary {
  walls::CylinderWall<Real> wall{Real(8), Real(9), Real(9)};
  Grid<Real> grid{18, 18, 80, Real(1)};
  SolventState<Real, Exec> s;
  solvent::StreamParams<Real> sp{Real(0.025), Real(0.02), Real(18), Real(18), Real(80)};
  Kokkos::View<int, Exec::memory_space> escaped{"escaped"};
  coupling::MembraneBounce<Real, Exec, walls::CylinderWall<Real>> mb;
  Vec3View<Real, Exec> vertex_v;
  membrane::MeshTopology<Exec> topo;
  View1<int, Exec> membrane_id{"bench::membrane_id", 500}, vertex_offset{"bench::vertex_offset", 2};
  Vec3<Real> shift{Real(0.3), Real(0.6), Real(0.1)};

  CellInCapillary() : s(int(std::llround(10 * M_PI * 64 * 80)), 18 * 18 * 80) {
    const auto w = wall;
    initialize_solvent(s, Vec3<Real>{18, 18, 80}, Real(1), 1u, [w](Vec3<Real> r) { return w.inside(r); });
    solvent::build_cell_list(Exec(), s.x, Vec3<Real>{0, 0, 0}, grid, s.cells);
    s.reorder(Exec());  // cell order, as the running step keeps it (sorted every 20 steps)
    MembraneMesh mesh = make_sphere_mesh(500, sphere_radius_for_triangle_area(500, 0.41));
    deform_to_oblate(mesh, 0.5);
    auto x1 = mesh.x;
    for (size_t i = 0; i < mesh.x.size(); ++i) {
      mesh.x[i] = {mesh.x[i][0] + 9, mesh.x[i][1] + 9, mesh.x[i][2]};
      // drift vm h = 0.17 * 0.025 along z and a small deformation
      x1[i] = {mesh.x[i][0] + 1e-3 * std::sin(double(i)), mesh.x[i][1], mesh.x[i][2] + 0.0042};
    }
    coupling::MovingSurface<Real, Exec> m;
    m.tri = decltype(m.tri)("bench::tri", mesh.triangles.size());
    auto ht = Kokkos::create_mirror_view(m.tri);
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) ht(t, k) = mesh.triangles[t][k];
    Kokkos::deep_copy(m.tri, ht);
    m.x0 = upload<Real>(mesh.x);
    m.x1 = upload<Real>(x1);
    m.grid = grid;
    coupling::bin_triangles(Exec(), m.bins, m.tri, m.x0, m.x1, grid, coupling::box_of(grid));
    mb = {m, coupling::BounceParams<Real>::defaults(Real(1)), coupling::HitBuffer<Real, Exec>(8 * int(mesh.triangles.size()))};
    vertex_v = Vec3View<Real, Exec>("bench::vertex_v", mesh.x.size());
    topo.triangles = m.tri;
    membrane::rebuild_topology(Exec(), topo, int(mesh.x.size()));
    Kokkos::deep_copy(Kokkos::subview(vertex_offset, 1), int(mesh.x.size()));
    solvent::build_cell_list(Exec(), s.x, shift, grid, s.cells);
  }
};

using bench::timed_loop;

template <class Real> void BM_StreamCount(benchmark::State& state) {
  CellInCapillary<Real> c;
  uint32_t k = 0;
  timed_loop(state, c.s.size(), [&] {
    solvent::stream_and_count(Exec(), c.s.x, c.s.v, c.wall, c.sp, c.escaped, solvent::grid_shift<Real>(1u, k++, Real(1)),
                              c.grid, c.s.cells);
  });
}
template <class Real> void BM_BounceBack(benchmark::State& state) {
  CellInCapillary<Real> c;
  uint32_t k = 0;
  int hits = 0;
  timed_loop(state, c.s.size(), [&] {
    coupling::stream_bounce_back_and_count(Exec(), c.s.x, c.s.v, c.wall, c.sp, c.escaped, c.mb,
                                           solvent::grid_shift<Real>(1u, k++, Real(1)), c.grid, c.s.cells);
    coupling::apply_bounce_impulses(Exec(), c.mb.hits, c.mb.m.tri, c.vertex_v, Real(10));
    auto stats = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.mb.hits.stats);
    hits += stats(0);
  });
  state.counters["hits_per_step"] = double(hits) / double(state.iterations());
  // particles that take the bounce-back path (their free flight's box touches an occupied bin)
  int near = 0;
  const auto x = c.s.x, v = c.s.v;
  const auto mb = c.mb;
  const Real h = c.sp.h, g = c.sp.g;
  Kokkos::parallel_reduce(
      "bench::near", Kokkos::RangePolicy<Exec>(0, c.s.size()),
      KOKKOS_LAMBDA(const int i, int& n) {
        const Vec3<Real> u = load3(v, i);
        n += mb.near(load3(x, i), Vec3<Real>{u.x * h, u.y * h, (u.z + Real(0.5) * g * h) * h});
      },
      near);
  state.counters["near_fraction"] = double(near) / double(c.s.size());
}
template <class Real> void BM_TriangleBins(benchmark::State& state) {
  CellInCapillary<Real> c;
  auto m = c.mb.m;
  timed_loop(state, c.s.size(), [&] { coupling::bin_triangles(Exec(), m.bins, m.tri, m.x0, m.x1, m.grid, coupling::box_of(m.grid)); });
}

// The SRD collision of the same state without and with the vertices (their cell list included).
template <class Real> void BM_Collision(benchmark::State& state) {
  CellInCapillary<Real> c;
  const solvent::CollisionParams<Real> cp{Real(0), Real(1), Real(1), 10, true, 1u, 0u};
  timed_loop(state, c.s.size(), [&] {
    solvent::srd_collision<Real, walls::CylinderWall<Real>, true>(Exec(), c.s.x, c.s.v, c.s.cells, c.shift, c.grid, c.wall, cp);
  });
}
template <class Real> void BM_VertexCollision(benchmark::State& state) {
  CellInCapillary<Real> c;
  const solvent::CollisionParams<Real> cp{Real(0), Real(1), Real(1), 10, true, 1u, 0u};
  solvent::CellList<Exec> vcl(500, c.grid.n_cells(), 0);
  timed_loop(state, c.s.size(), [&] {
    coupling::build_vertex_cell_list(Exec(), c.mb.m.x1, c.shift, c.grid, vcl);
    solvent::srd_collision<Real, walls::CylinderWall<Real>, true>(Exec(), c.s.x, c.s.v, c.s.cells, c.shift, c.grid, c.wall, cp,
                                                                  coupling::VertexMembers<Real, Exec>(c.vertex_v, vcl, Real(10)));
  });
}
// The leak check as the step would run it: column bins and centres rebuilt, then the check.
template <class Real> void BM_LeakCheck(benchmark::State& state) {
  CellInCapillary<Real> c;
  coupling::MeshInside<Real, Exec> inside;
  coupling::build_mesh_inside(Exec(), inside, c.mb.m.tri, c.mb.m.x1, c.membrane_id, c.vertex_offset, c.grid);
  View1<int, Exec> label("bench::label", c.s.size());
  coupling::label_particles(Exec(), c.s.x, label, inside);
  timed_loop(state, c.s.size(), [&] {
    coupling::build_mesh_inside(Exec(), inside, c.mb.m.tri, c.mb.m.x1, c.membrane_id, c.vertex_offset, c.grid);
    benchmark::DoNotOptimize(coupling::check_leaks(Exec(), c.s.x, label, c.s.cells, c.shift, c.grid, inside, c.mb.m.bins, c.mb.p.push));
  });
}
template <class Real> void BM_FlipVeto(benchmark::State& state) {
  CellInCapillary<Real> c;
  View1<int, Exec> veto("bench::veto", c.topo.n_edges());
  timed_loop(state, c.s.size(), [&] {
    benchmark::DoNotOptimize(coupling::mark_flip_vetoes(Exec(), c.topo.edges, c.mb.m.x1, c.s.x, c.s.cells, c.shift, c.grid, veto));
  });
}
template <class Real> void BM_VertexWall(benchmark::State& state) {
  CellInCapillary<Real> c;
  Vec3View<Real, Exec> f("bench::f", 500);
  View1<Real, Exec> e("bench::e", 500);
  timed_loop(state, c.s.size(), [&] {
    benchmark::DoNotOptimize(coupling::vertex_wall_force(Exec(), c.mb.m.x1, f, e, c.wall, coupling::VertexWallParams<Real>{}));
  });
}

template <class Real> void register_all(const char* precision) {
  const std::pair<const char*, void (*)(benchmark::State&)> kernels[] = {
      {"StreamCount", BM_StreamCount<Real>},   {"BounceBack", BM_BounceBack<Real>},
      {"TriangleBins", BM_TriangleBins<Real>}, {"Collision", BM_Collision<Real>},
      {"VertexCollision", BM_VertexCollision<Real>}, {"LeakCheck", BM_LeakCheck<Real>},
      {"FlipVeto", BM_FlipVeto<Real>},         {"VertexWall", BM_VertexWall<Real>}};
  for (const auto& [name, fn] : kernels) {
    const std::string full = std::string(name) + "/rbc_capillary/" + precision + "/" + std::to_string(std::lround(10 * M_PI * 64 * 80));
    benchmark::RegisterBenchmark(full.c_str(), fn)->UseManualTime();
  }
}
const bool registered = (register_all<double>("double"), register_all<float>("float"), true);
}  // namespace
