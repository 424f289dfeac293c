#pragma once
// The time-averaged axisymmetric flow field in the vesicle's frame (the paper's Fig. 5), from
// the sums that kernels/observables/flow_field.hpp accumulates over the samples: per (r, zeta)
// bin the number density (count per sample over the annulus volume pi (r1^2 - r0^2) dz), the
// mean radial velocity and the mean axial velocity minus the frame velocity.
#include <array>
#include <vector>

namespace mpcflow::analysis {
struct FlowFieldMap {
  int n_r = 0, n_z = 0;
  double dr = 0, dz = 0, lz = 0;  // zeta runs over [-lz/2, -lz/2 + n_z dz)
  std::vector<double> density, v_r, v_z;  // row iz * n_r + ir; velocities 0 in empty bins
};
// sums[k] = {count, sum v_r, sum v_z} accumulated over n_samples samples.
FlowFieldMap flow_field_map(const std::vector<std::array<double, 3>>& sums, int n_r, int n_z, double dr, double dz,
                            double lz, double n_samples, double v_frame);
}  // namespace mpcflow::analysis
