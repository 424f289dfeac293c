#include <cmath>
#include "src/reference/membrane_reference.hpp"
#include "src/reference/random_reference.hpp"

namespace mpcflow::reference {
void kick_drift_reference(std::vector<Vec>& x, std::vector<Vec>& v, const std::vector<Vec>& f, double dt,
                          double mass, double gamma, double kBT, uint64_t seed, uint32_t substep) {
  constexpr unsigned kPurposeLangevin = 7;  // RngPurpose::membrane_langevin
  const double c1 = std::exp(-gamma * dt), c2 = std::sqrt((1 - c1 * c1) * kBT / mass);
  for (size_t i = 0; i < x.size(); ++i) {
    RandomStream rng(seed, kPurposeLangevin, substep, uint32_t(i));
    double xi[3];
    if (gamma > 0)
      for (double& r : xi) r = rng.normal();
    for (int c = 0; c < 3; ++c) {
      v[i][c] += 0.5 * dt * f[i][c] / mass;
      x[i][c] += 0.5 * dt * v[i][c];
      if (gamma > 0) v[i][c] = c1 * v[i][c] + c2 * xi[c];
      x[i][c] += 0.5 * dt * v[i][c];
    }
  }
}
}  // namespace mpcflow::reference
