// Reference slit (plates y = y_lo, y = y_hi): time to the plate ahead along v_y; a cell is cut
// when a plate lies strictly inside its y range; depth is the distance to the nearer plate.
#include <algorithm>
#include "src/reference/wall_reference.hpp"

namespace mpcflow::reference {
template <class Real> bool slit_inside(const WallSpec<Real>& w, const std::array<Real, 3>& r) {
  return r[1] > w.y_lo && r[1] < w.y_hi;
}

template <class Real> Real slit_hit_time(const WallSpec<Real>& w, const std::array<Real, 3>& r, const std::array<Real, 3>& v) {
  if (v[1] > 0) return std::max((w.y_hi - r[1]) / v[1], Real(0));
  if (v[1] < 0) return std::max((w.y_lo - r[1]) / v[1], Real(0));
  return Real(INFINITY);
}

template <class Real> bool slit_cuts_cell(const WallSpec<Real>& w, const std::array<double, 3>& lo, double a) {
  return (lo[1] < w.y_lo && lo[1] + a > w.y_lo) || (lo[1] < w.y_hi && lo[1] + a > w.y_hi);
}

template <class Real> double slit_depth(const WallSpec<Real>& w, const std::array<Real, 3>& r) {
  return std::min(r[1] - w.y_lo, w.y_hi - r[1]);
}

MPCFLOW_INSTANTIATE_WALL_REFERENCE(slit)
}  // namespace mpcflow::reference
