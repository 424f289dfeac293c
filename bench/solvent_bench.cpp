// Solvent kernels and the full solvent step in the paper's capillary (R = 8, 10 particles per
// cell), at 1.6e5 (L = 80) and 1.6e6 (L = 800) particles, float and double. Rates are
// particle-steps per second (items/s). Thread count: set OMP_NUM_THREADS (reported as the
// "threads" counter). Names: <Kernel>/<geometry>/<precision>/<particles>.
#include <benchmark/benchmark.h>
#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>
#include "bench/timed_loop.hpp"
#include "kernels/observables/cell_temperature.hpp"
#include "kernels/observables/flow_field.hpp"
#include "kernels/observables/flow_profile.hpp"
#include "kernels/solvent/cell_list.hpp"
#include "kernels/solvent/srd_collision.hpp"
#include "kernels/solvent/stream.hpp"
#include "kernels/walls/cylinder_wall.hpp"
#include "src/pipeline/pipeline.hpp"
#include "src/state/solvent_state.hpp"

namespace {
using Exec = Kokkos::DefaultExecutionSpace;
using namespace mpcflow;

// The capillary of length lz, filled and equilibrated for a few steps (so the cell list and the
// physical order are those of a running simulation).
template <class Real> struct Capillary {
  walls::CylinderWall<Real> wall{Real(8), Real(9), Real(9)};
  Grid<Real> grid;
  SolventState<Real, Exec> s;
  solvent::StreamParams<Real> sp;
  solvent::CollisionParams<Real> cp;
  Vec3<Real> shift{0, 0, 0};
  Kokkos::View<int, Exec::memory_space> escaped{"escaped"};

  explicit Capillary(int lz)
      : grid{18, 18, lz, Real(1)},
        s(int(std::llround(10 * M_PI * 64 * lz)), grid.n_cells()),
        sp{Real(0.025), Real(0.02), Real(18), Real(18), Real(lz)},
        cp{Real(0), Real(1), Real(1), 10, true, 1u, 0u} {
    const auto w = wall;
    initialize_solvent(s, Vec3<Real>{18, 18, Real(lz)}, Real(1), 1u, [w](Vec3<Real> r) { return w.inside(r); });
    for (uint32_t k = 0; k < 3; ++k) step(k);
    s.reorder(Exec());
    sort(3);
  }
  void sort(uint32_t k) {
    shift = solvent::grid_shift<Real>(1u, k, Real(1));
    solvent::build_cell_list(Exec(), s.x, shift, grid, s.cells);
  }
  void step(uint32_t k) {
    solvent::stream(Exec(), s.x, s.v, wall, sp, escaped);
    sort(k);
    cp.step = k;
    solvent::srd_collision<Real, walls::CylinderWall<Real>, true>(Exec(), s.x, s.v, s.cells, shift, grid, wall, cp);
  }
};

using bench::timed_loop;

template <class Real> void BM_Stream(benchmark::State& state, int lz) {
  Capillary<Real> c(lz);
  timed_loop(state, c.s.size(), [&] { solvent::stream(Exec(), c.s.x, c.s.v, c.wall, c.sp, c.escaped); });
}
// The step's form of the stream: fused with the sort's count pass (scan and scatter not included).
template <class Real> void BM_StreamCount(benchmark::State& state, int lz) {
  Capillary<Real> c(lz);
  uint32_t k = 4;
  timed_loop(state, c.s.size(), [&] {
    solvent::stream_and_count(Exec(), c.s.x, c.s.v, c.wall, c.sp, c.escaped, solvent::grid_shift<Real>(1u, k++, Real(1)), c.grid, c.s.cells);
  });
}
template <class Real> void BM_CellSort(benchmark::State& state, int lz) {
  Capillary<Real> c(lz);
  uint32_t k = 4;
  timed_loop(state, c.s.size(), [&] { c.sort(k++); });
}
template <class Real> void BM_Collision(benchmark::State& state, int lz) {
  Capillary<Real> c(lz);
  timed_loop(state, c.s.size(), [&] {
    solvent::srd_collision<Real, walls::CylinderWall<Real>, true>(Exec(), c.s.x, c.s.v, c.s.cells, c.shift, c.grid, c.wall, c.cp);
  });
}
template <class Real> void BM_Reorder(benchmark::State& state, int lz) {
  Capillary<Real> c(lz);
  timed_loop(state, c.s.size(), [&] { c.s.reorder(Exec()); });
}
template <class Real> void BM_CellTemperature(benchmark::State& state, int lz) {
  Capillary<Real> c(lz);
  timed_loop(state, c.s.size(), [&] { benchmark::DoNotOptimize(observables::cell_temperature(Exec(), c.s.v, c.s.cells)); });
}
template <class Real> void BM_FlowProfile(benchmark::State& state, int lz) {
  Capillary<Real> c(lz);
  Kokkos::View<double* [2], Kokkos::LayoutRight, Exec::memory_space> bins("bins", 16);
  const observables::ProfileGeometry<Real> g{observables::ProfileAxis::radial, Real(9), Real(9), Real(0.5)};
  timed_loop(state, c.s.size(), [&] { observables::flow_profile(Exec(), c.s.x, c.s.v, g, bins); });
}
// The vesicle-frame field of the capillary runs: 16 x 160 bins of 0.5 a.
template <class Real> void BM_FlowField(benchmark::State& state, int lz) {
  Capillary<Real> c(lz);
  const observables::FieldGeometry g{9.0, 9.0, 0.5, 0.5, double(lz), 16, 2 * lz};
  Kokkos::View<double* [3], Kokkos::LayoutRight, Exec::memory_space> bins("bins", g.n_r * g.n_z);
  timed_loop(state, c.s.size(), [&] { observables::flow_field(Exec(), c.s.x, c.s.v, g, 0.3 * lz, bins); });
}

// The full step as the program runs it (stream + sort + collision + reordering every 20 steps).
template <class Real> void BM_SolventStep(benchmark::State& state, int lz, int reorder_every = 20) {
  const std::string t = (R"([run]
reorder_every = 20
[box]
lx = 18
ly = 18
[solvent]
gravity = 0.02
[wall]
type = "cylinder"
radius = 8
)");
  auto p = make_pipeline(load_scene("", {"box.lz=" + std::to_string(lz), "run.reorder_every=" + std::to_string(reorder_every),
                                         std::string("run.precision=") + (sizeof(Real) == 4 ? "float" : "double")}, t));
  uint32_t k = 0;
  for (; k < 20; ++k) p->advance(k);
  timed_loop(state, p->n_particles(), [&] { p->advance(k++); });
}

// Registered by hand so that names are exactly <Kernel>/cylinder/<precision>/<particles>.
template <class Real> void register_all(const char* precision) {
  const std::pair<const char*, void (*)(benchmark::State&, int)> kernels[] = {
      {"Stream", BM_Stream<Real>},          {"StreamCount", BM_StreamCount<Real>},
      {"CellSort", BM_CellSort<Real>},
      {"Collision", BM_Collision<Real>},    {"Reorder", BM_Reorder<Real>},
      {"CellTemperature", BM_CellTemperature<Real>}, {"FlowProfile", BM_FlowProfile<Real>},
      {"FlowField", BM_FlowField<Real>},
      {"SolventStep", [](benchmark::State& st, int lz) { BM_SolventStep<Real>(st, lz); }}};
  for (const auto& [name, fn] : kernels)
    for (const int lz : {80, 800}) {
      const long n = std::lround(10 * M_PI * 64 * lz);
      const std::string full = std::string(name) + "/cylinder/" + precision + "/" + std::to_string(n);
      benchmark::RegisterBenchmark(full.c_str(), fn, lz)->UseManualTime();
    }
}
// The full step at several reordering intervals (run.reorder_every), to choose the default.
void register_reorder_sweep() {
  for (const int every : {0, 5, 20, 100})
    benchmark::RegisterBenchmark(("SolventStepReorder/cylinder/double/160850/every_" + std::to_string(every)).c_str(),
                                 BM_SolventStep<double>, 80, every)
        ->UseManualTime();
}
const bool registered = (register_all<double>("double"), register_all<float>("float"), register_reorder_sweep(), true);
}  // namespace
