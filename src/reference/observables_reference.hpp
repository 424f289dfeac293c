#pragma once
// Reference observables (plain loops), independent of kernels/observables.
#include <array>
#include <vector>
#include "src/reference/solvent_reference.hpp"

namespace mpcflow::reference {
struct ThermalReference {
  double temperature = 0;
  std::array<double, 3> momentum{0, 0, 0};
  double kinetic_energy = 0;
};
template <class Real>
ThermalReference cell_temperature_reference(const Particles<Real>& p, const std::vector<std::vector<int>>& members);

// bins[k] = {count, sum v_z} for transverse coordinate q in [k dq, (k + 1) dq) (clamped).
template <class Real>
std::vector<std::array<double, 2>> flow_profile_reference(const Particles<Real>& p, bool radial, double cx,
                                                          double cy, double dq, int n_bins);
}  // namespace mpcflow::reference
