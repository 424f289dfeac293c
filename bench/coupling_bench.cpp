// Membrane–solvent coupling kernels and the coupled step in the paper's capillary (R = 8, L = 80,
// 10 particles per cell, 1.6e5 particles) with one 500-vertex RBC, on the state of a real run:
// configs/rbc_capillary.toml advanced kWarmSteps steps by the program's own pipeline, once per
// process (the kernels' fixture copies its solvent and its membrane's last step, x0 -> x1).
// Rates are solvent particle-steps per second (items/s), so a kernel compares directly with
// Stream/StreamCount/SolventStep of solvent_bench.cpp. Names: <Kernel>/rbc_capillary/<precision>/<particles>.
// CoupledStep/rbc_capillary: one whole coupled step (membrane substeps, stream with bounce-back,
// sort, impulses, flip sweep with veto, closing forces, collision with the vertices, leak check
// every run.sync_every steps, reordering); CoupledStep/rbc_capillary_z20 the same with the cell at
// z = 20 instead of 40 (the particle order puts it inside one thread's half); SolventStep/rbc_capillary: the same scene without
// its [membrane] section, through the same program path (the ratio the target is on).
// StreamCount/rbc_capillary is the plain fused stream on the same state, the baseline of
// BounceBack (the stream with the bounce-back, fused with the count, plus the impulse fold);
// both start every call from the run's solvent state (untimed copy): streamed on and on against
// the one recorded membrane step, the particles piled up against it (hits per step rose from
// ~80 to ~960 over 1000 calls, and more calls at more threads made the 2-thread time look
// unscaled);
// Collision/rbc_capillary that of VertexCollision (the vertices' cell list and the collision
// with them). LeakCheck, FlipVeto, VertexWall: the other coupling kernels, per solvent
// particle-step as well, to show their share of a step. MovingTriangle: the crossing test alone,
// per triangle-chord pair.
#include <benchmark/benchmark.h>
#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>
#include "bench/timed_loop.hpp"
#include "kernels/coupling/flip_veto.hpp"
#include "kernels/coupling/leak_check.hpp"
#include "kernels/coupling/membrane_bounce_back.hpp"
#include "kernels/coupling/overlap_membrane.hpp"
#include "kernels/coupling/vertex_collision.hpp"
#include "kernels/coupling/vertex_wall.hpp"
#include "kernels/membrane/topology_rebuild.hpp"
#include "kernels/walls/cylinder_wall.hpp"
#include <fstream>
#include <random>
#include <sstream>
#include "src/pipeline/coupled_pipeline.hpp"
#include "src/pipeline/pipeline.hpp"
#include "src/scene/scene.hpp"
#include "src/state/solvent_state.hpp"

namespace {
using Exec = Kokkos::DefaultExecutionSpace;
using namespace mpcflow;
using Small = SmallSpace<Exec>;  // as CoupledPipeline runs the membrane-sized kernels

constexpr uint32_t kWarmSteps = 100;

std::string rbc_capillary_toml() {
  std::ifstream in(std::string(MPCFLOW_SOURCE_DIR) + "/configs/rbc_capillary.toml");
  std::stringstream t;
  t << in.rdbuf();
  if (t.str().empty()) throw std::runtime_error("coupling_bench: cannot read configs/rbc_capillary.toml");
  return t.str();
}

using RealPipe = CoupledPipeline<double, Exec, walls::CylinderWall<double>, true>;
// The scene's pipeline after kWarmSteps steps, and the next step number (shared by all users).
struct RealRun {
  std::unique_ptr<RealPipe> p;
  uint32_t step = 0;
};
RealRun make_real_run(std::vector<std::string> set) {
  set.push_back("run.precision=double");
  const Scene s = load_scene("", set, rbc_capillary_toml());
  RealRun run{std::make_unique<RealPipe>(s, walls::CylinderWall<double>{8.0, 9.0, 9.0},
                                         observables::ProfileGeometry<double>{observables::ProfileAxis::radial, 9, 9, 0.5}, 16)};
  for (; run.step < kWarmSteps; ++run.step) run.p->advance(run.step);
  return run;
}
// The run kept for all users of one placement, freed before Kokkos ends.
RealRun& kept(RealRun& r) {
  Kokkos::push_finalize_hook([&r] { r.p.reset(); });
  return r;
}
// The scene as it starts: the cell at z = lz / 2, where two threads' equal halves of the
// (cell-ordered) particles meet, so each half holds half its near particles.
RealRun& real_run() {
  static RealRun r = make_real_run({});
  static RealRun& once = kept(r);
  return once;
}
// The cell at z = lz / 4, inside one half: where a real run's cell is most of the time (it drifts
// through the periodic box with the flow).
RealRun& real_run_quarter() {
  static RealRun r = make_real_run({"membrane.z=20"});
  static RealRun& once = kept(r);
  return once;
}

template <class Real, class V> void copy_into(const V& from, const Vec3View<Real, Exec>& to) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), from);
  auto t = Kokkos::create_mirror_view(to);
  for (size_t i = 0; i < h.extent(0); ++i)
    for (int d = 0; d < 3; ++d) t(i, d) = Real(h(i, d));
  Kokkos::deep_copy(to, t);
}

template <class Real> struct CellInCapillary {
  walls::CylinderWall<Real> wall{Real(8), Real(9), Real(9)};
  Grid<Real> grid{18, 18, 80, Real(1)};
  SolventState<Real, Exec> s;
  solvent::StreamParams<Real> sp{Real(0.025), Real(0.0102), Real(18), Real(18), Real(80)};
  Kokkos::View<int, Exec::memory_space> escaped{"escaped"};
  coupling::MembraneBounce<Real, Exec, walls::CylinderWall<Real>> mb;
  Vec3View<Real, Exec> vertex_v;
  membrane::MeshTopology<Exec> topo;
  View1<int, Exec> membrane_id, vertex_offset;
  Vec3<Real> shift{Real(0.3), Real(0.6), Real(0.1)};

  CellInCapillary() : s(real_run().p->solvent().size(), 18 * 18 * 80) {
    const auto& run = *real_run().p;
    copy_into<Real>(run.solvent().x, s.x);
    copy_into<Real>(run.solvent().v, s.v);
    solvent::build_cell_list(Exec(), s.x, Vec3<Real>{0, 0, 0}, grid, s.cells);
    s.reorder(Exec());  // cell order, as the running step keeps it (sorted every 20 steps)
    const auto& ms = run.membrane();
    const int nv = ms.n_vertices();
    coupling::MovingSurface<Real, Exec> m;
    m.tri = decltype(m.tri)("bench::tri", ms.topo.triangles.extent(0));
    Kokkos::deep_copy(m.tri, ms.topo.triangles);
    m.x0 = Vec3View<Real, Exec>("bench::x0", nv);
    m.x1 = Vec3View<Real, Exec>("bench::x1", nv);
    copy_into<Real>(ms.x0, m.x0);  // the last step's motion
    copy_into<Real>(ms.x, m.x1);
    membrane_id = View1<int, Exec>("bench::membrane_id", nv);
    vertex_offset = View1<int, Exec>("bench::vertex_offset", 2);
    Kokkos::deep_copy(Kokkos::subview(vertex_offset, 1), nv);
    coupling::bin_triangles(Small(), m.bins, m.tri, m.x0, m.x1, membrane_id, 1, coupling::box_of(grid), Real(0.5),
                            coupling::BounceParams<Real>::defaults(Real(1)).push, false);
    mb = {m, coupling::BounceParams<Real>::defaults(Real(1)), coupling::HitBuffer<Real, Exec>(16 * int(m.tri.extent(0)))};
    vertex_v = Vec3View<Real, Exec>("bench::vertex_v", nv);
    topo.triangles = m.tri;
    membrane::rebuild_topology(Exec(), topo, nv);
    solvent::build_cell_list(Exec(), s.x, shift, grid, s.cells);
    x_start = Vec3View<Real, Exec>("bench::x_start", s.size());
    v_start = Vec3View<Real, Exec>("bench::v_start", s.size());
    Kokkos::deep_copy(x_start, s.x);
    Kokkos::deep_copy(v_start, s.v);
  }
  // The solvent as the real run left it: the streaming benchmarks start every call from it, as
  // the membrane's motion x0 -> x1 is that of the step after it.
  Vec3View<Real, Exec> x_start, v_start;
  void restore() {
    Kokkos::deep_copy(s.x, x_start);
    Kokkos::deep_copy(s.v, v_start);
  }
};

using bench::timed_loop;

template <class Real> void BM_StreamCount(benchmark::State& state) {
  CellInCapillary<Real> c;
  uint32_t k = 0;
  timed_loop(state, c.s.size(), [&] { c.restore(); }, [&] {
    solvent::stream_and_count(Exec(), c.s.x, c.s.v, c.wall, c.sp, c.escaped, solvent::grid_shift<Real>(1u, k++, Real(1)),
                              c.grid, c.s.cells);
  });
}
template <class Real> void BM_BounceBack(benchmark::State& state) {
  CellInCapillary<Real> c;
  uint32_t k = 0;
  int hits = 0;
  timed_loop(state, c.s.size(), [&] { c.restore(); }, [&] {
    coupling::stream_bounce_back_and_count(Exec(), c.s.x, c.s.v, c.wall, c.sp, c.escaped, c.mb,
                                           solvent::grid_shift<Real>(1u, k++, Real(1)), c.grid, c.s.cells);
    hits += coupling::apply_bounce_impulses(Small(), c.mb.hits, c.mb.m.tri, c.vertex_v, Real(10)).hits;
  });
  state.counters["hits_per_step"] = double(hits) / double(state.iterations());
  // particles that take the bounce-back path (their free flight's box touches an occupied bin)
  int near = 0;
  const auto x = c.s.x, v = c.s.v;
  const auto mb = c.mb;
  const Real h = c.sp.h, g = c.sp.g;
  const auto wall = c.wall;
  Kokkos::parallel_reduce(
      "bench::near", Kokkos::RangePolicy<Exec>(0, c.s.size()),
      KOKKOS_LAMBDA(const int i, int& n) { n += mb.near(load3(x, i), load3(v, i), wall, h, g); }, near);
  state.counters["near_fraction"] = double(near) / double(c.s.size());
}
// The same step as the pipeline runs it with two or more threads (overlap_membrane.hpp): the
// far particles' stream beside the bins' build (Serial), then the marked ones with the count,
// then the impulses. Compare with BounceBack + TriangleBins (the sequence).
template <class Real> void BM_BounceBackBeside(benchmark::State& state) {
  if constexpr (!solvent::host_backend<Exec>::value) {
    state.SkipWithError("host backends only");
  } else {
    CellInCapillary<Real> c;
    uint32_t k = 0;
    int hits = 0;
    coupling::MembraneReach<Real, Exec> reach;
    auto mb = c.mb;
    const auto far = [&](Vec3<Real> s) {
      coupling::build_reach(Small(), reach, mb.m.x0, c.vertex_offset, coupling::box_of(c.grid),
                            Real(real_run().p->max_move_per_step()), mb.p.reach_margin());
      coupling::stream_far_beside(Exec(), c.s.x, c.s.v, c.wall, c.sp, c.escaped, reach, s, c.grid, c.s.cells, [&] {
        coupling::bin_triangles(Small(), mb.m.bins, mb.m.tri, mb.m.x0, mb.m.x1, c.membrane_id, 1,
                                coupling::box_of(c.grid), Real(0.5), mb.p.push, false);
      });
    };
    timed_loop(state, c.s.size(), [&] { c.restore(); }, [&] {
      const auto s = solvent::grid_shift<Real>(1u, k++, Real(1));
      far(s);
      coupling::stream_marked_and_count(Exec(), c.s.x, c.s.v, c.wall, c.sp, c.escaped, mb, s, c.grid, c.s.cells);
      hits += coupling::apply_bounce_impulses(Small(), mb.hits, mb.m.tri, c.vertex_v, Real(10)).hits;
    });
    state.counters["hits_per_step"] = double(hits) / double(state.iterations());
    // the particles in the membrane's reach, which phase 2 streams
    c.restore();
    far(solvent::grid_shift<Real>(1u, 0u, Real(1)));
    const auto cell = c.s.cells.cell;
    int marked = 0;
    Kokkos::parallel_reduce(
        "bench::marked", Kokkos::RangePolicy<Exec>(0, c.s.size()), [=](const int i, int& n) { n += cell(i) < 0; },
        marked);
    state.counters["marked_fraction"] = double(marked) / double(c.s.size());
  }
}
template <class Real> void BM_TriangleBins(benchmark::State& state) {
  CellInCapillary<Real> c;
  auto m = c.mb.m;
  timed_loop(state, c.s.size(), [&] {
    coupling::bin_triangles(Small(), m.bins, m.tri, m.x0, m.x1, c.membrane_id, 1, coupling::box_of(c.grid), Real(0.5),
                            c.mb.p.push, false);
  });
}

// The crossing test alone (moving_triangle.hpp), one earliest_crossing per item: the RBC's
// triangles moving x0 -> x1 against 2^18 chords of a step's length (u h, |u| ~ 2) from points
// within 0.05 of the triangles' start centroids (counter: the fraction that hits). Items: crossings tested.
template <class Real> void BM_MovingTriangle(benchmark::State& state) {
  CellInCapillary<Real> c;
  const int n = 1 << 18;
  Kokkos::View<coupling::MovingTriangle<Real>*, Exec::memory_space> cases("bench::cases", n);
  auto h = Kokkos::create_mirror_view(cases);
  const auto tri = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.mb.m.tri);
  const auto x0 = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.mb.m.x0);
  const auto x1 = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.mb.m.x1);
  std::mt19937 gen(1u);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < n; ++i) {
    const int t = i % int(tri.extent(0));
    Vec3<Real> p{0, 0, 0}, v0[3], v1[3];
    for (int k = 0; k < 3; ++k) {
      v0[k] = load3(x0, tri(t, k));
      v1[k] = load3(x1, tri(t, k));
      p += (Real(1) / Real(3)) * v0[k];
    }
    p += Vec3<Real>{Real(0.05 * u(gen)), Real(0.05 * u(gen)), Real(0.05 * u(gen))};
    auto& m = h(i);
    m.a = v0[0] - p;
    m.b = v0[1] - p;
    m.c = v0[2] - p;
    m.da = v1[0] - v0[0];
    m.db = v1[1] - v0[1];
    m.dc = v1[2] - v0[2];
    m.d = Vec3<Real>{Real(0.05 * u(gen)), Real(0.05 * u(gen)), Real(0.05 * u(gen))};
  }
  Kokkos::deep_copy(cases, h);
  const Real tol = c.mb.p.bary_tol;
  int hits = 0;
  timed_loop(state, n, [&] {
    Kokkos::parallel_reduce(
        "bench::moving_triangle", Kokkos::RangePolicy<Exec>(0, n),
        KOKKOS_LAMBDA(const int i, int& sum) {
          Real s, w[3], f0;
          Vec3<Real> nrm;
          sum += coupling::earliest_crossing(cases(i), tol, s, w, nrm, f0) ? 1 : 0;
        },
        hits);
  });
  state.counters["hit_fraction"] = double(hits) / n;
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
  coupling::build_mesh_inside(Small(), inside, c.mb.m.tri, c.mb.m.x1, c.membrane_id, c.vertex_offset, c.grid);
  View1<int, Exec> label("bench::label", c.s.size());
  coupling::label_particles(Exec(), c.s.x, label, inside);
  timed_loop(state, c.s.size(), [&] {
    coupling::build_mesh_inside(Small(), inside, c.mb.m.tri, c.mb.m.x1, c.membrane_id, c.vertex_offset, c.grid);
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

// The whole coupled step of the real run, and the solvent-only step of the same scene through
// the same program path (make_pipeline of rbc_capillary.toml without its [membrane] section).
template <RealRun& (*Run)()> void BM_CoupledStep(benchmark::State& state) {
  RealRun& r = Run();
  timed_loop(state, r.p->solvent().size(), [&] { r.p->advance(r.step++); });
}
void BM_SolventStepSameScene(benchmark::State& state) {
  std::string t = rbc_capillary_toml();
  t = t.substr(0, t.find("[membrane]"));
  auto p = make_pipeline(load_scene("", {"run.precision=double"}, t));
  uint32_t k = 0;
  for (; k < 20; ++k) p->advance(k);
  timed_loop(state, p->n_particles(), [&] { p->advance(k++); });
}

template <class Real> void register_all(const char* precision) {
  const std::pair<const char*, void (*)(benchmark::State&)> kernels[] = {
      {"StreamCount", BM_StreamCount<Real>},   {"BounceBack", BM_BounceBack<Real>},
      {"BounceBackBeside", BM_BounceBackBeside<Real>},
      {"TriangleBins", BM_TriangleBins<Real>}, {"MovingTriangle", BM_MovingTriangle<Real>},
      {"Collision", BM_Collision<Real>},
      {"VertexCollision", BM_VertexCollision<Real>}, {"LeakCheck", BM_LeakCheck<Real>},
      {"FlipVeto", BM_FlipVeto<Real>},         {"VertexWall", BM_VertexWall<Real>}};
  for (const auto& [name, fn] : kernels) {
    const std::string full = std::string(name) + "/rbc_capillary/" + precision + "/" + std::to_string(std::lround(10 * M_PI * 64 * 80));
    benchmark::RegisterBenchmark(full.c_str(), fn)->UseManualTime();
  }
}
void register_steps() {
  // names from the scene (read at registration; the pipelines are built when a benchmark runs)
  std::string t = rbc_capillary_toml();
  const long n_coupled = long(load_scene("", {}, t).n_particles());
  const long n_solvent = long(load_scene("", {}, t.substr(0, t.find("[membrane]"))).n_particles());
  benchmark::RegisterBenchmark(("CoupledStep/rbc_capillary/double/" + std::to_string(n_coupled)).c_str(), BM_CoupledStep<real_run>)
      ->UseManualTime();
  benchmark::RegisterBenchmark(("CoupledStep/rbc_capillary_z20/double/" + std::to_string(n_coupled)).c_str(),
                               BM_CoupledStep<real_run_quarter>)
      ->UseManualTime();
  benchmark::RegisterBenchmark(("SolventStep/rbc_capillary/double/" + std::to_string(n_solvent)).c_str(),
                               BM_SolventStepSameScene)
      ->UseManualTime();
}
const bool registered = (register_all<double>("double"), register_all<float>("float"), register_steps(), true);
}  // namespace
