// Reference vertex wall: U = eps (r_w/delta - 1)^2 for delta < r_w, the force -dU/d(delta) along
// the inward normal (cylinder: towards the axis; slit: away from the nearer plate).
#include <cmath>
#include "src/reference/coupling_reference.hpp"
#include "src/reference/wall_reference.hpp"

namespace mpcflow::reference {
std::vector<std::array<double, 3>> vertex_wall_reference(const std::vector<std::array<double, 3>>& x,
                                                         const WallSpec<double>& wall, double range, double strength,
                                                         int& outside) {
  std::vector<std::array<double, 3>> f(x.size(), {0, 0, 0});
  outside = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double delta = wall_depth(wall, x[i]);
    if (delta >= range) continue;
    if (delta <= 0) { ++outside; continue; }
    const double dU = -2 * strength * (range / delta - 1) * range / (delta * delta);  // dU/d(delta)
    std::array<double, 3> n{0, 0, 0};
    if (wall.kind == WallKind::cylinder) {
      const double dx = x[i][0] - wall.cx, dy = x[i][1] - wall.cy, rho = std::hypot(dx, dy);
      n = {-dx / rho, -dy / rho, 0};
    } else if (wall.kind == WallKind::slit) {
      n[1] = x[i][1] - wall.y_lo < wall.y_hi - x[i][1] ? 1 : -1;
    }
    for (int d = 0; d < 3; ++d) f[i][d] = -dU * n[d];
  }
  return f;
}
}  // namespace mpcflow::reference
