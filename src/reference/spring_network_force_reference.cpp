#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
RefForces spring_network_force_reference(const std::vector<Vec>& x, const std::vector<std::array<int, 2>>& springs,
                                         double k_el) {
  RefForces out;
  out.force.assign(x.size(), {0, 0, 0});
  for (const auto& s : springs)
    for (int c = 0; c < 3; ++c) {
      const double d = x[s[0]][c] - x[s[1]][c];
      out.energy += 0.5 * k_el * d * d;
      out.force[s[0]][c] -= k_el * d;
      out.force[s[1]][c] += k_el * d;
    }
  return out;
}
}  // namespace mpcflow::reference
