#pragma once
// Reference wall geometry, written from PHYSICS.md §2 independently of kernels/walls: inside test,
// time to reach the wall on a straight transverse path, whether a collision cell is cut, distance
// from the wall. One file per wall (cylinder_wall_reference.cpp, slit_wall_reference.cpp); the
// dispatch below treats WallKind::none as the periodic box without walls.
#include <array>
#include <cmath>
#include "src/reference/solvent_reference.hpp"

namespace mpcflow::reference {
template <class Real> bool cylinder_inside(const WallSpec<Real>& w, const std::array<Real, 3>& r);
template <class Real> Real cylinder_hit_time(const WallSpec<Real>& w, const std::array<Real, 3>& r, const std::array<Real, 3>& v);
template <class Real> bool cylinder_cuts_cell(const WallSpec<Real>& w, const std::array<double, 3>& lo, double a);
template <class Real> double cylinder_depth(const WallSpec<Real>& w, const std::array<Real, 3>& r);
template <class Real> bool slit_inside(const WallSpec<Real>& w, const std::array<Real, 3>& r);
template <class Real> Real slit_hit_time(const WallSpec<Real>& w, const std::array<Real, 3>& r, const std::array<Real, 3>& v);
template <class Real> bool slit_cuts_cell(const WallSpec<Real>& w, const std::array<double, 3>& lo, double a);
template <class Real> double slit_depth(const WallSpec<Real>& w, const std::array<Real, 3>& r);

template <class Real> bool wall_inside(const WallSpec<Real>& w, const std::array<Real, 3>& r) {
  if (w.kind == WallKind::cylinder) return cylinder_inside(w, r);
  if (w.kind == WallKind::slit) return slit_inside(w, r);
  return true;
}
// Earliest t >= 0 at which the straight transverse path meets the wall; infinity if never.
template <class Real> Real wall_hit_time(const WallSpec<Real>& w, const std::array<Real, 3>& r, const std::array<Real, 3>& v) {
  if (w.kind == WallKind::cylinder) return cylinder_hit_time(w, r, v);
  if (w.kind == WallKind::slit) return slit_hit_time(w, r, v);
  return Real(INFINITY);
}
template <class Real> bool wall_cuts_cell(const WallSpec<Real>& w, const std::array<double, 3>& lo, double a) {
  if (w.kind == WallKind::cylinder) return cylinder_cuts_cell(w, lo, a);
  if (w.kind == WallKind::slit) return slit_cuts_cell(w, lo, a);
  return false;
}
template <class Real> double wall_depth(const WallSpec<Real>& w, const std::array<Real, 3>& r) {
  return w.kind == WallKind::slit ? slit_depth(w, r) : cylinder_depth(w, r);
}
}  // namespace mpcflow::reference
