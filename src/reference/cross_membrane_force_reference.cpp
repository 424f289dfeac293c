// Reference excluded volume between membranes: U_rep (docs/physics.md §6) between every pair of
// vertices of different membranes closer than l_c1, all pairs, minimum image along a periodic z
// of length Lz (0: none).
#include <cmath>
#include <cstddef>
#include <vector>
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
RefForces cross_membrane_force_reference(const RefMesh& m, const RefTether& p, double Lz) {
  const int n = int(m.x.size());
  std::vector<int> membrane(n, 0);
  for (size_t k = 0; k + 1 < m.vertex_offset.size(); ++k)
    for (int i = m.vertex_offset[k]; i < m.vertex_offset[k + 1]; ++i) membrane[i] = int(k);
  RefForces out;
  out.force.assign(n, {0, 0, 0});
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (membrane[i] == membrane[j]) continue;
      Vec d;
      for (int c = 0; c < 3; ++c) d[c] = m.x[i][c] - m.x[j][c];
      if (Lz > 0) d[2] -= Lz * std::round(d[2] / Lz);
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      double du = 0;
      out.energy += tether_repulsion_reference(r, p, du);
      for (int c = 0; c < 3; ++c) {
        out.force[i][c] -= du * d[c] / r;
        out.force[j][c] += du * d[c] / r;
      }
    }
  return out;
}
}  // namespace mpcflow::reference
