#pragma once
// Cylindrical capillary wall: radius R about the axis x = cx, y = cy, parallel to z.
// Gravity acts along z, parallel to the wall, so the motion normal to the wall is linear in
// time and the crossing time is the root of a quadratic (Lamura et al., EPL 56 (2001) 319).
#include "kernels/common/vec3.hpp"

namespace mpcflow::walls {
template <class Real> struct CylinderWall {
  Real R, cx, cy;

  KOKKOS_INLINE_FUNCTION bool inside(Vec3<Real> r) const {
    const Real dx = r.x - cx, dy = r.y - cy;
    return dx * dx + dy * dy < R * R;
  }
  // Outside by more than round-off: a particle that went through the wall. The band is
  // relative, a few ulps of R^2 in the working precision.
  KOKKOS_INLINE_FUNCTION bool escaped(Vec3<Real> r, Real rel_band) const {
    const Real dx = r.x - cx, dy = r.y - cy;
    return dx * dx + dy * dy > R * R * (Real(1) + rel_band);
  }
  // Time t in (0, dt] at which a particle at r (inside) moving with transverse velocity v
  // reaches the wall; returns a value > dt if it does not. Uses the stable quadratic root.
  KOKKOS_INLINE_FUNCTION Real crossing_time(Vec3<Real> r, Vec3<Real> v, Real dt) const {
    const Real dx = r.x - cx, dy = r.y - cy;
    const Real A = v.x * v.x + v.y * v.y;
    const Real B = dx * v.x + dy * v.y;  // half the linear coefficient
    const Real C = dx * dx + dy * dy - R * R;  // < 0 inside (or ~0 on the wall)
    if (A <= Real(0)) return dt + Real(1);
    // Outward root of A t^2 + 2 B t + C = 0 with C <= 0: t = (-B + sqrt(B^2 - A C)) / A.
    const Real disc = math::sqrt(math::max(B * B - A * C, Real(0)));
    const Real t = B > Real(0) ? -C / (B + disc) : (disc - B) / A;
    return math::max(t, Real(0));
  }
  // Distance of an inside point from the wall.
  KOKKOS_INLINE_FUNCTION Real depth(Vec3<Real> r) const {
    const Real dx = r.x - cx, dy = r.y - cy;
    return R - math::sqrt(dx * dx + dy * dy);
  }
  // Unit normal into the fluid at the wall point nearest r (towards the axis; r off the axis).
  KOKKOS_INLINE_FUNCTION Vec3<Real> inward_normal(Vec3<Real> r) const {
    const Real dx = r.x - cx, dy = r.y - cy, rho = math::sqrt(dx * dx + dy * dy);
    return {-dx / rho, -dy / rho, Real(0)};
  }
  // A collision cell [lo, lo + a)^3 is cut by the wall if the circle crosses its xy rectangle:
  // nearest point of the rectangle inside and farthest corner outside.
  KOKKOS_INLINE_FUNCTION bool cuts_cell(Vec3<Real> lo, Real a) const {
    const Real x0 = lo.x - cx, x1 = x0 + a, y0 = lo.y - cy, y1 = y0 + a;
    const Real nx = math::clamp(Real(0), x0, x1), ny = math::clamp(Real(0), y0, y1);
    const Real fx = math::max(math::fabs(x0), math::fabs(x1)), fy = math::max(math::fabs(y0), math::fabs(y1));
    return nx * nx + ny * ny < R * R && fx * fx + fy * fy > R * R;
  }
};
}  // namespace mpcflow::walls
