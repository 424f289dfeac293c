// Membrane kernels and the full membrane substep at N = 500 (one vesicle) and N = 50,000 (100
// copies on a grid 14 a apart), float and double, on a static sphere (the whole collision step
// on a relaxed cell is membrane_step_bench.cpp). Set-up outside the timed loop, a fence before
// each stop, manual time, vertices per second as items. The force terms are each the whole
// force launch with that one term on (cell_forces.hpp); all_forces has every term.
// MembraneLaunch/empty measures the cost of one kernel launch on a 500-item range.
#include <benchmark/benchmark.h>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include "src/pipeline/membrane_dynamics.hpp"

using namespace mpcflow;

namespace {
const MembraneMesh& paper_mesh(int copies) {
  static std::map<int, MembraneMesh> cache;
  auto it = cache.find(copies);
  if (it != cache.end()) return it->second;
  const MembraneMesh one = make_sphere_mesh(500, sphere_radius_for_triangle_area(500, 0.41));
  MembraneMesh all;
  for (int c = 0; c < copies; ++c)
    append_membrane(all, one, {14.0 * (c % 5), 14.0 * ((c / 5) % 5), 14.0 * (c / 25)});
  return cache[copies] = all;
}

template <class Real> struct Bed {
  MembraneModel model;
  MembraneState<Real> s;
  std::unique_ptr<MembraneDynamics<Real>> dyn;
  explicit Bed(int n) {
    const MembraneMesh& mesh = paper_mesh(n / 500);
    model.bond_length = mean_bond_length(mesh);
    model.spring_network = true;
    model.k_el = 1;
    model.gamma = 1;
    model.dt = 0.01;
    s = MembraneState<Real>::from_mesh(mesh, std::vector<double>(mesh.n_membranes(), 700.0));
    s.freeze_spring_network();
    dyn = std::make_unique<MembraneDynamics<Real>>(model, s);
    dyn->compute_forces(s);
  }
};

template <class F> void timed(benchmark::State& st, int n, F&& body) {
  for (auto _ : st) {
    Kokkos::fence();
    const auto t0 = std::chrono::steady_clock::now();
    body();
    Kokkos::fence();
    st.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * n);
}

template <class Real> void bench_kernel(benchmark::State& st, const std::string& what, int n) {
  Bed<Real> b(n);
  auto& s = b.s;
  auto& d = *b.dyn;
  const ExecSpace space;
  if (what == "tether") timed(st, n, [&] { d.term_forces(MembraneTerm::tether, s, s.f, s.energy); });
  if (what == "bending") timed(st, n, [&] { d.term_forces(MembraneTerm::bending, s, s.f, s.energy); });
  if (what == "area_volume") timed(st, n, [&] { d.term_forces(MembraneTerm::area_volume, s, s.f, s.energy); });
  if (what == "springs") timed(st, n, [&] { d.term_forces(MembraneTerm::springs, s, s.f, s.energy); });
  if (what == "all_forces") timed(st, n, [&] { d.compute_forces(s); });
  if (what == "kick_drift") {
    const membrane::LangevinParams<Real> p{Real(0.001), Real(10), Real(1), Real(1), 1u, 0u};
    timed(st, n, [&] { membrane::kick_drift<true>(space, s.x, s.v, s.f, p); });
  }
  if (what == "stability_check") timed(st, n, [&] {
      membrane::Instability why;
      benchmark::DoNotOptimize(membrane::stability_check(space, s.topo, s.x, s.v, s.f, Real(0.01), Real(1),
                                                         Real(0.1), Real(10), why));
    });
  if (what == "flip_sweep") timed(st, n, [&] { benchmark::DoNotOptimize(d.flip_sweep(s)); });
  if (what == "topology_rebuild") timed(st, n, [&] { membrane::rebuild_topology(space, s.topo, n); });
  if (what == "substep") timed(st, n, [&] { d.substep(s); });
}

void bench_empty_launch(benchmark::State& st, int n) {
  View1<double> a("a", n);
  timed(st, n, [&] {
    Kokkos::parallel_for(MPCFLOW_LABEL("bench::empty"), Kokkos::RangePolicy<ExecSpace>(0, n),
                         KOKKOS_LAMBDA(int i) { a(i) += 1.0; });
  });
}

const bool registered = [] {
  const char* forces[] = {"tether", "bending", "area_volume", "springs", "all_forces"};
  const char* others[] = {"kick_drift", "stability_check", "flip_sweep", "topology_rebuild"};
  for (int n : {500, 50000}) {
    for (const std::string real : {"float", "double"}) {
      auto reg = [&](const std::string& family, const std::string& what) {
        const std::string name = family + "/" + what + "/" + real + "/" + std::to_string(n);
        std::function<void(benchmark::State&)> fn;
        if (real == "float") fn = [what, n](benchmark::State& st) { bench_kernel<float>(st, what, n); };
        else fn = [what, n](benchmark::State& st) { bench_kernel<double>(st, what, n); };
        benchmark::RegisterBenchmark(name.c_str(), fn)->UseManualTime()->Unit(benchmark::kMicrosecond);
      };
      for (const char* w : forces) reg("MembraneForce", w);
      for (const char* w : others) reg("MembraneKernel", w);
      reg("MembraneSubstep", "substep");
    }
    benchmark::RegisterBenchmark(("MembraneLaunch/empty/double/" + std::to_string(n)).c_str(),
                                 [n](benchmark::State& st) { bench_empty_launch(st, n); })
        ->UseManualTime()
        ->Unit(benchmark::kMicrosecond);
  }
  return true;
}();
}  // namespace
