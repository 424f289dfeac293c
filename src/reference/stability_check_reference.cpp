#include <cmath>
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
int stability_check_reference(const RefMesh& m, const std::vector<Vec>& v, const std::vector<Vec>& f, double dt,
                              double max_step, double l_min, double l_max) {
  const int n = int(m.x.size());
  std::vector<char> bad(n, 0);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(m.x[i][c]) || !std::isfinite(v[i][c]) || !std::isfinite(f[i][c])) bad[i] = 1;
    if (std::sqrt(v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]) * dt > max_step) bad[i] = 1;
  }
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      double r2 = 0;
      for (int c = 0; c < 3; ++c) r2 += (m.x[a][c] - m.x[b][c]) * (m.x[a][c] - m.x[b][c]);
      if (std::sqrt(r2) <= l_min || std::sqrt(r2) >= l_max) bad[a] = bad[b] = 1;
    }
  for (int i = 0; i < n; ++i)
    if (bad[i]) return i;
  return n;
}
}  // namespace mpcflow::reference
