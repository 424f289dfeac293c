#include "src/pipeline/membrane_relax.hpp"
#include <algorithm>
#include "src/pipeline/membrane_dynamics.hpp"
#include "src/pipeline/membrane_pipeline.hpp"

namespace mpcflow {
MembraneRelaxation membrane_relaxation(const MembraneMesh& start) {
  // the standalone step is stable up to ~0.01 b (tether stiffness ~ k_b / b^2, configs/README.md)
  return {kRelaxStepPerBond * std::min(1.0, mean_bond_length(start)), 1.0};
}

MembraneMesh relax_membrane(const MembraneMesh& start, const MembraneSection& m, double kT, uint64_t seed, int steps) {
  // on one host thread: one 500-vertex cell gains at most 1.5x from a second thread (bench/
  // RESULTS.md) and loses far more on a loaded machine (team barriers), and every backend gives
  // the same bits
#ifdef KOKKOS_ENABLE_SERIAL
  using Space = Kokkos::Serial;
#else
  using Space = Kokkos::DefaultHostExecutionSpace;
#endif
  const MembraneRelaxation r = membrane_relaxation(start);
  MembraneSection standalone = m;
  standalone.model = "fluid";  // the network is frozen afterwards, on the relaxed shape
  standalone.dt = r.dt;
  standalone.friction = r.friction;
  standalone.kT = kT;
  standalone.substeps = 1;
  const MembraneModel model = membrane_model(standalone, start, seed + (uint64_t(1) << 62));
  auto state = MembraneState<double, Space>::from_mesh(start, {m.volume});
  MembraneDynamics<double, Space> dyn(model, state);
  dyn.compute_forces(state);
  for (int step = 0; step < steps; ++step) {
    try {
      dyn.step(state);
    } catch (const MembraneInstabilityError& e) {
      throw SceneError("scene key 'membrane.relax_steps' = " + std::to_string(steps) + ": the standalone relaxation went unstable at step " +
                       std::to_string(step) + ": " + e.what());
    }
  }
  return state.to_mesh();
}
}  // namespace mpcflow
