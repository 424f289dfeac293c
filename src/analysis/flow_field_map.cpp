#include "src/analysis/flow_field_map.hpp"

#include <cmath>
#include <stdexcept>

namespace mpcflow::analysis {
FlowFieldMap flow_field_map(const std::vector<std::array<double, 3>>& sums, int n_r, int n_z, double dr, double dz,
                            double lz, double n_samples, double v_frame) {
  if (sums.size() != size_t(n_r) * size_t(n_z)) throw std::invalid_argument("flow_field_map: sums are not n_r x n_z bins");
  FlowFieldMap m{n_r, n_z, dr, dz, lz, {}, {}, {}};
  for (int iz = 0; iz < n_z; ++iz)
    for (int ir = 0; ir < n_r; ++ir) {
      const auto& s = sums[size_t(iz) * n_r + ir];
      const double vol = M_PI * dr * dr * (2 * ir + 1) * dz;  // pi ((ir+1)^2 - ir^2) dr^2 dz
      m.density.push_back(n_samples > 0 ? s[0] / (n_samples * vol) : 0.0);
      m.v_r.push_back(s[0] > 0 ? s[1] / s[0] : 0.0);
      m.v_z.push_back(s[0] > 0 ? s[2] / s[0] - v_frame : 0.0);
    }
  return m;
}
}  // namespace mpcflow::analysis
