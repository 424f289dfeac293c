// Reference thermal observables: the temperature about each cell's mean, written as a
// two-pass sum (mean first, then squared deviations), unlike the kernel's one-pass form.
#include "src/reference/observables_reference.hpp"

namespace mpcflow::reference {
template <class Real>
ThermalReference cell_temperature_reference(const Particles<Real>& p, const std::vector<std::vector<int>>& members) {
  ThermalReference t;
  double dev2 = 0, dof = 0;
  for (const auto& list : members) {
    if (list.empty()) continue;
    double mean[3] = {0, 0, 0};
    for (int i : list)
      for (int d = 0; d < 3; ++d) mean[d] += p.v[i][d];
    for (int d = 0; d < 3; ++d) {
      t.momentum[d] += mean[d];
      mean[d] /= double(list.size());
    }
    for (int i : list)
      for (int d = 0; d < 3; ++d) {
        dev2 += (p.v[i][d] - mean[d]) * (p.v[i][d] - mean[d]);
        t.kinetic_energy += 0.5 * double(p.v[i][d]) * p.v[i][d];
      }
    dof += double(list.size()) - 1;
  }
  t.temperature = dof > 0 ? dev2 / (3 * dof) : 0.0;
  return t;
}

template ThermalReference cell_temperature_reference<float>(const Particles<float>&, const std::vector<std::vector<int>>&);
template ThermalReference cell_temperature_reference<double>(const Particles<double>&, const std::vector<std::vector<int>>&);
}  // namespace mpcflow::reference
