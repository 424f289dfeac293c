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

// bins[iz * n_r + ir] = {count, sum v_r, sum v_z} for r = distance from (cx, cy) in
// [ir dr, (ir + 1) dr) and zeta = z - z_ref (nearest periodic image, in [-lz/2, lz/2)) in
// [iz dz - lz/2, (iz + 1) dz - lz/2), both clamped to the grid.
template <class Real>
std::vector<std::array<double, 3>> flow_field_reference(const Particles<Real>& p, double cx, double cy, double dr,
                                                        double dz, double lz, int n_r, int n_z, double z_ref);
}  // namespace mpcflow::reference
