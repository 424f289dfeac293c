// One collision step's membrane work at the coupled settings (issue 8): 3 substeps of h/3 with
// h = 0.025, gamma = 0 (the solvent is the heat bath: no Langevin noise), one flip sweep, the
// RBC spring network on, on a relaxed, thermalised discocyte. The discocyte is regenerated once
// per process by the dynamics of configs/rbc_relax.toml (oblate 0.7 start, volume ramp to
// V = 450 over 5000 steps with Langevin gamma = 1, dt = 0.01, one sweep per step; network frozen
// at step 6000 on the relaxed shape, 1000 more steps with it). MembraneStep/rbc/double/50000 is
// 100 copies of that cell on a grid 16 a apart. Items = vertex-steps.
#include <benchmark/benchmark.h>
#include <chrono>
#include <memory>
#include "src/pipeline/membrane_dynamics.hpp"

using namespace mpcflow;

namespace {
MembraneModel rbc_model(const MembraneMesh& mesh) {
  MembraneModel m;
  m.kappa = 20;
  m.S0 = 407.0 / double(mesh.triangles.size());
  m.bond_length = mean_bond_length(mesh);
  m.gamma = 1;
  m.dt = 0.01;
  m.flip_every = 1;
  m.volume_ramp_steps = 5000;
  m.seed = 2026;
  return m;
}

// The relaxed discocyte with its frozen network: positions and triangles after 7000 steps.
const MembraneMesh& relaxed_discocyte() {
  static const MembraneMesh mesh = [] {
    MembraneMesh m = make_sphere_mesh(500, sphere_radius_for_triangle_area(500, 407.0 / 996));
    deform_to_spheroid(m, 0.7);
    const MembraneModel model = rbc_model(m);
    auto s = MembraneState<double>::from_mesh(m, {450.0});
    MembraneDynamics<double> dyn(model, s);
    dyn.compute_forces(s);
    for (int step = 0; step < 6000; ++step) dyn.step(s);
    dyn.enable_spring_network(s, 1.96);
    for (int step = 0; step < 1000; ++step) dyn.step(s);
    return s.to_mesh();
  }();
  return mesh;
}

void bench_step(benchmark::State& st, int cells) {
  const MembraneMesh& one = relaxed_discocyte();
  MembraneMesh all;
  for (int c = 0; c < cells; ++c) append_membrane(all, one, {16.0 * (c % 5), 16.0 * ((c / 5) % 5), 16.0 * (c / 25)});
  MembraneModel model = rbc_model(one);
  model.gamma = 0;
  model.dt = 0.025;
  model.substeps = 3;
  model.volume_ramp_steps = 0;
  model.spring_network = true;
  model.k_el = 1.96;
  auto s = MembraneState<double>::from_mesh(all, std::vector<double>(cells, 450.0));
  // the network of the relaxed cell: its bonds at the end of the relaxation (a stand-in for the
  // frozen network, which flips have since moved away from by a few bonds)
  s.freeze_spring_network();
  MembraneDynamics<double> dyn(model, s);
  dyn.compute_forces(s);
  for (auto _ : st) {
    Kokkos::fence();
    const auto t0 = std::chrono::steady_clock::now();
    dyn.step(s);
    Kokkos::fence();
    st.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * s.n_vertices());
  st.counters["flips_accepted_per_step"] = double(dyn.flips().accepted) / double(st.iterations());
}

const bool registered = [] {
  for (int cells : {1, 100})
    benchmark::RegisterBenchmark(("MembraneStep/rbc/double/" + std::to_string(500 * cells)).c_str(),
                                 [cells](benchmark::State& st) { bench_step(st, cells); })
        ->UseManualTime()
        ->Unit(benchmark::kMicrosecond);
  return true;
}();
}  // namespace
