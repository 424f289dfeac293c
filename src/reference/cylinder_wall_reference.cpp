// Reference cylinder wall (radius R about the axis (cx, cy), along z): crossing time from the
// quadratic |r_perp + v_perp t| = R^2, larger root, written without cancellation; a cell is cut
// when the nearest point of its xy square is inside and the farthest outside.
#include <algorithm>
#include "src/reference/wall_reference.hpp"

namespace mpcflow::reference {
template <class Real> bool cylinder_inside(const WallSpec<Real>& w, const std::array<Real, 3>& r) {
  return (r[0] - w.cx) * (r[0] - w.cx) + (r[1] - w.cy) * (r[1] - w.cy) < w.radius * w.radius;
}

template <class Real> Real cylinder_hit_time(const WallSpec<Real>& w, const std::array<Real, 3>& r, const std::array<Real, 3>& v) {
  const Real px = r[0] - w.cx, py = r[1] - w.cy;
  const Real qa = v[0] * v[0] + v[1] * v[1];
  if (qa == 0) return Real(INFINITY);
  const Real qb = 2 * (px * v[0] + py * v[1]);
  const Real qc = px * px + py * py - w.radius * w.radius;
  const Real root = std::sqrt(std::max(qb * qb - 4 * qa * qc, Real(0)));
  const Real t = qb > 0 ? (-2 * qc) / (qb + root) : (root - qb) / (2 * qa);
  return std::max(t, Real(0));
}

template <class Real> bool cylinder_cuts_cell(const WallSpec<Real>& w, const std::array<double, 3>& lo, double a) {
  double near2 = 0, far2 = 0;
  const double centre[2] = {w.cx, w.cy};
  for (int d = 0; d < 2; ++d) {
    const double lo_d = lo[d] - centre[d], hi_d = lo_d + a;
    const double nearest = lo_d > 0 ? lo_d : (hi_d < 0 ? hi_d : 0.0);
    const double farthest = std::max(std::fabs(lo_d), std::fabs(hi_d));
    near2 += nearest * nearest;
    far2 += farthest * farthest;
  }
  const double R2 = double(w.radius) * w.radius;
  return near2 < R2 && far2 > R2;
}

template <class Real> double cylinder_depth(const WallSpec<Real>& w, const std::array<Real, 3>& r) {
  return w.radius - std::sqrt((r[0] - w.cx) * (r[0] - w.cx) + (r[1] - w.cy) * (r[1] - w.cy));
}

MPCFLOW_INSTANTIATE_WALL_REFERENCE(cylinder)
}  // namespace mpcflow::reference
