// Local area and global volume constraints by a scatter over triangles, in absolute
// coordinates: dS/dx_k = (1/2) n_hat x (x_{k+2} - x_{k+1}), dV/dx_k = (1/6) x_{k+1} x x_{k+2}.
#include <cmath>
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
namespace {
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
int membrane_of_triangle(const RefMesh& m, int t) {
  int k = 0;
  while (t >= m.triangle_offset[k + 1]) ++k;
  return k;
}
}  // namespace

std::vector<double> membrane_volume_reference(const RefMesh& m) {
  std::vector<double> v(m.triangle_offset.size() - 1, 0.0);
  for (int t = 0; t < int(m.tri.size()); ++t) {
    const Vec& a = m.x[m.tri[t][0]];
    const Vec c = cross(m.x[m.tri[t][1]], m.x[m.tri[t][2]]);
    v[membrane_of_triangle(m, t)] += (a[0] * c[0] + a[1] * c[1] + a[2] * c[2]) / 6.0;
  }
  return v;
}

RefForces area_volume_force_reference(const RefMesh& m, double k_S, double S0, double k_V,
                                      const std::vector<double>& V0) {
  const std::vector<double> V = membrane_volume_reference(m);
  RefForces out;
  out.force.assign(m.x.size(), {0, 0, 0});
  for (size_t k = 0; k < V.size(); ++k) out.energy += 0.5 * k_V * (V[k] - V0[k]) * (V[k] - V0[k]);
  for (int t = 0; t < int(m.tri.size()); ++t) {
    const auto& tr = m.tri[t];
    Vec e1, e2;
    for (int c = 0; c < 3; ++c) {
      e1[c] = m.x[tr[1]][c] - m.x[tr[0]][c];
      e2[c] = m.x[tr[2]][c] - m.x[tr[0]][c];
    }
    const Vec nrm = cross(e1, e2);
    const double two_s = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    const double ds = 0.5 * two_s - S0;
    out.energy += 0.5 * k_S * ds * ds;
    const Vec nh = {nrm[0] / two_s, nrm[1] / two_s, nrm[2] / two_s};
    const double dv = V[membrane_of_triangle(m, t)] - V0[membrane_of_triangle(m, t)];
    for (int k = 0; k < 3; ++k) {
      const Vec& x1 = m.x[tr[(k + 1) % 3]];
      const Vec& x2 = m.x[tr[(k + 2) % 3]];
      const Vec edge = {x2[0] - x1[0], x2[1] - x1[1], x2[2] - x1[2]};
      const Vec gs = cross(nh, edge), gv = cross(x1, x2);
      for (int c = 0; c < 3; ++c) out.force[tr[k]][c] -= k_S * ds * 0.5 * gs[c] + k_V * dv * gv[c] / 6.0;
    }
  }
  return out;
}
}  // namespace mpcflow::reference
