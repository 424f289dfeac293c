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
RefForces membrane_force_reference(const RefMesh& m, const RefModel& p) {
  RefForces out;
  out.force.assign(m.x.size(), {0, 0, 0});
  const RefForces terms[] = {tether_force_reference(m, p.tether), bending_force_reference(m, p.kappa),
                             area_volume_force_reference(m, p.k_S, p.S0, p.k_V, p.V0),
                             spring_network_force_reference(m.x, p.springs, p.k_el)};
  for (const auto& t : terms) {
    out.energy += t.energy;
    for (size_t i = 0; i < m.x.size(); ++i)
      for (int c = 0; c < 3; ++c) out.force[i][c] += t.force[i][c];
  }
  return out;
}

void velocity_verlet_substep_reference(RefMesh& m, std::vector<Vec>& v, const RefModel& p, double dt, double mass) {
  const RefForces f0 = membrane_force_reference(m, p);
  kick_drift_reference(m.x, v, f0.force, dt, mass, 0.0, 1.0, 0, 0);
  const RefForces f1 = membrane_force_reference(m, p);
  for (size_t i = 0; i < m.x.size(); ++i)
    for (int c = 0; c < 3; ++c) v[i][c] += 0.5 * dt * f1.force[i][c] / mass;
}
}  // namespace mpcflow::reference
