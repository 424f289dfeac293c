#pragma once
// Planar slit: two parallel plates at y = y_lo and y = y_hi (normal y), periodic in x and z.
// Gravity acts along z, parallel to the plates, so the wall-normal motion is linear in time.
#include "kernels/common/vec3.hpp"

namespace mpcflow::walls {
template <class Real> struct SlitWall {
  Real y_lo, y_hi;

  KOKKOS_INLINE_FUNCTION bool inside(Vec3<Real> r) const { return r.y > y_lo && r.y < y_hi; }
  KOKKOS_INLINE_FUNCTION bool escaped(Vec3<Real> r, Real rel_band) const {
    const Real band = rel_band * (math::fabs(y_lo) + math::fabs(y_hi));
    return r.y < y_lo - band || r.y > y_hi + band;
  }
  KOKKOS_INLINE_FUNCTION Real crossing_time(Vec3<Real> r, Vec3<Real> v, Real dt) const {
    if (v.y > Real(0)) return math::max((y_hi - r.y) / v.y, Real(0));
    if (v.y < Real(0)) return math::max((y_lo - r.y) / v.y, Real(0));
    return dt + Real(1);
  }
  KOKKOS_INLINE_FUNCTION Real depth(Vec3<Real> r) const { return math::min(r.y - y_lo, y_hi - r.y); }
  // Unit normal into the fluid at the nearer plate.
  KOKKOS_INLINE_FUNCTION Vec3<Real> inward_normal(Vec3<Real> r) const {
    return {Real(0), r.y - y_lo < y_hi - r.y ? Real(1) : Real(-1), Real(0)};
  }
  KOKKOS_INLINE_FUNCTION bool cuts_cell(Vec3<Real> lo, Real a) const {
    const Real y1 = lo.y + a;
    return (lo.y < y_lo && y1 > y_lo) || (lo.y < y_hi && y1 > y_hi);
  }
};
}  // namespace mpcflow::walls
