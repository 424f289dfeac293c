#pragma once
// The solvent's part of a Sample (shared by the solvent and the coupled pipeline): temperature
// from the velocities relative to the cell means, kinetic energy, momentum, mean v_z, the flow
// profile's bins.
#include "kernels/observables/cell_temperature.hpp"
#include "kernels/observables/flow_profile.hpp"
#include "src/pipeline/pipeline.hpp"
#include "src/state/solvent_state.hpp"

namespace mpcflow {
template <class Real, class Exec, class Bins>
void sample_solvent(const SolventState<Real, Exec>& state, const observables::ProfileGeometry<Real>& geom, const Bins& bins,
                    Sample& out) {
  const Exec exec;
  const auto t = observables::cell_temperature(exec, state.v, state.cells);
  Kokkos::deep_copy(bins, 0.0);
  observables::flow_profile(exec, state.x, state.v, geom, bins);
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins);
  out.temperature = t.temperature();
  out.momentum = {t.px, t.py, t.pz};
  out.kinetic_energy = t.ekin;
  out.mean_vz = t.pz / state.size();
  out.profile.resize(h.extent(0));
  for (size_t k = 0; k < h.extent(0); ++k) out.profile[k] = {h(k, 0), h(k, 1)};
}
}  // namespace mpcflow
