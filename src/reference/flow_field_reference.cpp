// Reference axisymmetric flow field in the frame of z_ref: count, sum v_r, sum v_z per (r, zeta) bin.
#include <algorithm>
#include <cmath>
#include "src/reference/observables_reference.hpp"

namespace mpcflow::reference {
template <class Real>
std::vector<std::array<double, 3>> flow_field_reference(const Particles<Real>& p, double cx, double cy, double dr,
                                                        double dz, double lz, int n_r, int n_z, double z_ref) {
  std::vector<std::array<double, 3>> bins(size_t(n_r) * n_z, {0.0, 0.0, 0.0});
  for (size_t i = 0; i < p.r.size(); ++i) {
    const double dx = double(p.r[i][0]) - cx, dy = double(p.r[i][1]) - cy, r = std::hypot(dx, dy);
    const double zeta = std::remainder(double(p.r[i][2]) - z_ref, lz);  // nearest image, |zeta| <= lz/2
    const int ir = std::clamp(int(r / dr), 0, n_r - 1);
    const int iz = std::clamp(int(std::floor((zeta + lz / 2) / dz)), 0, n_z - 1);
    auto& b = bins[size_t(iz) * n_r + ir];
    b[0] += 1;
    b[1] += r > 0 ? (dx * double(p.v[i][0]) + dy * double(p.v[i][1])) / r : 0.0;
    b[2] += double(p.v[i][2]);
  }
  return bins;
}

template std::vector<std::array<double, 3>> flow_field_reference<float>(const Particles<float>&, double, double, double,
                                                                        double, double, int, int, double);
template std::vector<std::array<double, 3>> flow_field_reference<double>(const Particles<double>&, double, double, double,
                                                                         double, double, int, int, double);
}  // namespace mpcflow::reference
