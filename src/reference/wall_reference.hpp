#pragma once
// Reference wall geometry, written from PHYSICS.md §2 independently of kernels/walls: inside test,
// time to reach the wall on a straight transverse path, whether a collision cell is cut, distance
// from the wall. One file per wall (cylinder_, slit_, no_wall_reference.cpp, the last for the
// periodic box without walls), each defining the four functions below for its prefix.
#include <array>
#include <cmath>
#include "src/reference/solvent_reference.hpp"

namespace mpcflow::reference {
#define MPCFLOW_WALL_REFERENCE_FUNCTIONS(prefix, R, X)                                                    \
  X bool prefix##_inside(const WallSpec<R>& w, const std::array<R, 3>& r);                            \
  X R prefix##_hit_time(const WallSpec<R>& w, const std::array<R, 3>& r, const std::array<R, 3>& v);  \
  X bool prefix##_cuts_cell(const WallSpec<R>& w, const std::array<double, 3>& lo, double a);         \
  X double prefix##_depth(const WallSpec<R>& w, const std::array<R, 3>& r);
// Declarations here; each wall's file instantiates its four for float and double.
#define MPCFLOW_DECLARE_WALL_REFERENCE(prefix) MPCFLOW_WALL_REFERENCE_FUNCTIONS(prefix, Real, template <class Real>)
#define MPCFLOW_INSTANTIATE_WALL_REFERENCE(prefix)               \
  MPCFLOW_WALL_REFERENCE_FUNCTIONS(prefix, float, template)      \
  MPCFLOW_WALL_REFERENCE_FUNCTIONS(prefix, double, template)
MPCFLOW_DECLARE_WALL_REFERENCE(cylinder)
MPCFLOW_DECLARE_WALL_REFERENCE(slit)
MPCFLOW_DECLARE_WALL_REFERENCE(no_wall)

template <class Real> bool wall_inside(const WallSpec<Real>& w, const std::array<Real, 3>& r) {
  if (w.kind == WallKind::cylinder) return cylinder_inside(w, r);
  if (w.kind == WallKind::slit) return slit_inside(w, r);
  return no_wall_inside(w, r);
}
// Earliest t >= 0 at which the straight transverse path meets the wall; infinity if never.
template <class Real> Real wall_hit_time(const WallSpec<Real>& w, const std::array<Real, 3>& r, const std::array<Real, 3>& v) {
  if (w.kind == WallKind::cylinder) return cylinder_hit_time(w, r, v);
  if (w.kind == WallKind::slit) return slit_hit_time(w, r, v);
  return no_wall_hit_time(w, r, v);
}
template <class Real> bool wall_cuts_cell(const WallSpec<Real>& w, const std::array<double, 3>& lo, double a) {
  if (w.kind == WallKind::cylinder) return cylinder_cuts_cell(w, lo, a);
  if (w.kind == WallKind::slit) return slit_cuts_cell(w, lo, a);
  return no_wall_cuts_cell(w, lo, a);
}
template <class Real> double wall_depth(const WallSpec<Real>& w, const std::array<Real, 3>& r) {
  if (w.kind == WallKind::cylinder) return cylinder_depth(w, r);
  if (w.kind == WallKind::slit) return slit_depth(w, r);
  return no_wall_depth(w, r);
}
}  // namespace mpcflow::reference
