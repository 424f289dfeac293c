// Reference flow profile: count and sum of v_z in bins of the transverse coordinate.
#include <cmath>
#include "src/reference/observables_reference.hpp"

namespace mpcflow::reference {
template <class Real>
std::vector<std::array<double, 2>> flow_profile_reference(const Particles<Real>& p, bool radial, double cx,
                                                          double cy, double dq, int n_bins) {
  std::vector<std::array<double, 2>> bins(n_bins, {0.0, 0.0});
  for (size_t i = 0; i < p.r.size(); ++i) {
    const double q = radial ? std::hypot(double(p.r[i][0]) - cx, double(p.r[i][1]) - cy) : double(p.r[i][1]);
    const int k = std::min(std::max(int(q / dq), 0), n_bins - 1);
    bins[k][0] += 1;
    bins[k][1] += p.v[i][2];
  }
  return bins;
}

template std::vector<std::array<double, 2>> flow_profile_reference<float>(const Particles<float>&, bool, double, double, double, int);
template std::vector<std::array<double, 2>> flow_profile_reference<double>(const Particles<double>&, bool, double, double, double, int);
}  // namespace mpcflow::reference
