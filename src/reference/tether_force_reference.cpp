#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
// Potentials of docs/physics.md §6 as functions of r/b, and their derivatives in r.
double tether_repulsion_reference(double r, const RefTether& p, double& du) {
  du = 0;
  if (r >= p.l_c1) return 0;
  const double u = p.k_b * p.b * std::exp(p.b / (r - p.l_c1)) / (r - p.l_min);
  du = u * (-p.b / ((r - p.l_c1) * (r - p.l_c1)) - 1.0 / (r - p.l_min));
  return u;
}
namespace {
double u_att(double r, const RefTether& p, double& du) {
  du = 0;
  if (r <= p.l_c0) return 0;
  const double u = p.k_b * p.b * std::exp(p.b / (p.l_c0 - r)) / (p.l_max - r);
  du = u * (p.b / ((p.l_c0 - r) * (p.l_c0 - r)) + 1.0 / (p.l_max - r));
  return u;
}
}  // namespace

RefForces tether_force_reference(const RefMesh& m, const RefTether& p) {
  const int n = int(m.x.size());
  std::set<std::pair<int, int>> bonds;
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k) bonds.insert(std::minmax(t[k], t[(k + 1) % 3]));
  RefForces out;
  out.force.assign(n, {0, 0, 0});
  // pairs within one membrane (other membranes: cross_membrane_force_reference)
  std::vector<int> membrane(n, 0);
  for (size_t k = 0; k + 1 < m.vertex_offset.size(); ++k)
    for (int i = m.vertex_offset[k]; i < m.vertex_offset[k + 1]; ++i) membrane[i] = int(k);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (membrane[i] != membrane[j]) continue;
      Vec d;
      for (int c = 0; c < 3; ++c) d[c] = m.x[i][c] - m.x[j][c];
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      double du_r, du_a;
      out.energy += tether_repulsion_reference(r, p, du_r);
      if (bonds.count({i, j})) out.energy += u_att(r, p, du_a);
      else du_a = 0;
      for (int c = 0; c < 3; ++c) {
        const double fc = -(du_r + du_a) * d[c] / r;
        out.force[i][c] += fc;
        out.force[j][c] -= fc;
      }
    }
  return out;
}
}  // namespace mpcflow::reference
