// Reference for the periodic box without walls (kernels/walls/no_wall.hpp): every point is
// inside, no path meets a wall, no cell is cut, and the distance to the wall is unbounded.
#include "src/reference/wall_reference.hpp"

namespace mpcflow::reference {
template <class Real> bool no_wall_inside(const WallSpec<Real>&, const std::array<Real, 3>&) { return true; }

template <class Real> Real no_wall_hit_time(const WallSpec<Real>&, const std::array<Real, 3>&, const std::array<Real, 3>&) {
  return Real(INFINITY);
}

template <class Real> bool no_wall_cuts_cell(const WallSpec<Real>&, const std::array<double, 3>&, double) { return false; }

template <class Real> double no_wall_depth(const WallSpec<Real>&, const std::array<Real, 3>&) { return INFINITY; }

MPCFLOW_INSTANTIATE_WALL_REFERENCE(no_wall)
}  // namespace mpcflow::reference
