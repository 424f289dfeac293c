#pragma once
// (In src/pipeline: it runs Kokkos kernels, and src/scene is host-only in the CUDA build.)
// The standalone pre-relaxation of a coupled scene's membrane (membrane.relax_steps): the start
// mesh runs the standalone membrane dynamics of configs/vesicle_relax.toml (Langevin thermostat,
// friction 1, step 0.01 b, bond flips, the volume ramp to membrane.volume) as a fluid vesicle,
// so that the cell enters the solvent as the relaxed discocyte; an RBC's network is then frozen
// on that shape by the coupled pipeline (membrane.network_step = 0), as rbc_relax.toml does at
// its network_step.
#include <cstdint>
#include "src/scene/membrane_section.hpp"
#include "src/state/membrane_mesh.hpp"

namespace mpcflow {
struct MembraneRelaxation {
  double dt;        // 0.01 b, b the start mesh's mean bond length in a (0.01 for N = 500, A = 407)
  double friction;  // 1 / time
};
MembraneRelaxation membrane_relaxation(const MembraneMesh& start);
// `steps` steps of the relaxation of `start` at temperature kT; the RNG key is seed + 2^62
// (outside run.seed's range, so the relaxation never repeats the run's random numbers). Throws
// SceneError naming membrane.relax_steps if the membrane goes unstable.
MembraneMesh relax_membrane(const MembraneMesh& start, const MembraneSection& m, double kT, uint64_t seed, int steps);
}  // namespace mpcflow
