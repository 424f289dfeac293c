#pragma once
// Earliest crossing of a straight particle path with a moving triangle (PHYSICS.md §5).
// Over a segment s in [0, 1] the particle is at s d (offsets from its start) and the vertices at
// a(s) = a + s da etc. (linear motion). The particle lies in the triangle's plane when
//   f(s) = (s d - a(s)) . [(b(s) - a(s)) x (c(s) - a(s))] = c0 + c1 s + c2 s^2 + c3 s^3 = 0.
// Robust root search: the critical points of f (roots of the quadratic f', stable formula,
// linear when the leading coefficient vanishes) split [0, 1] into at most three intervals on
// which f is monotone; an interval whose ends have opposite signs holds exactly one root, found
// by Newton steps kept inside a shrinking bracket (bisection when a step leaves it). No closed
// form, so no cancellation in Cardano's formula and no special case when c3 or c2 vanish: a
// degenerate cubic is just a flatter monotone piece. A root counts when f changes sign across it
// (f(0) = 0 is the particle starting on the plane: not a crossing) and the hit point lies in the
// triangle (barycentric coordinates >= -tol).
#include "kernels/common/vec3.hpp"

namespace mpcflow::coupling {
template <class Real> struct Cubic {
  Real c0, c1, c2, c3;
  KOKKOS_INLINE_FUNCTION Real operator()(Real s) const { return ((c3 * s + c2) * s + c1) * s + c0; }
  KOKKOS_INLINE_FUNCTION Real slope(Real s) const { return (Real(3) * c3 * s + Real(2) * c2) * s + c1; }
};

// The triangle at segment parameter s and the particle's offset from its vertex a.
template <class Real> struct MovingTriangle {
  Vec3<Real> a, b, c;     // vertices at s = 0 (relative to the particle's start)
  Vec3<Real> da, db, dc;  // their displacements over the segment
  Vec3<Real> d;           // the particle's displacement over the segment

  KOKKOS_INLINE_FUNCTION Cubic<Real> cubic() const {
    const Vec3<Real> q0 = -a, dq = d - da;  // particle minus vertex a
    const Vec3<Real> e1 = b - a, e2 = c - a, de1 = db - da, de2 = dc - da;
    const Vec3<Real> n0 = cross(e1, e2), n1 = cross(e1, de2) + cross(de1, e2), n2 = cross(de1, de2);
    return {dot(q0, n0), dot(q0, n1) + dot(dq, n0), dot(q0, n2) + dot(dq, n1), dot(dq, n2)};
  }
  // Barycentric weights (wa, wb, wc) of the particle's point at s projected on the triangle, and
  // the triangle's normal (b - a) x (c - a) there (outward for a counter-clockwise triangle).
  KOKKOS_INLINE_FUNCTION void barycentric(Real s, Real w[3], Vec3<Real>& n) const {
    const Vec3<Real> as = a + s * da;
    const Vec3<Real> e1 = b + s * db - as, e2 = c + s * dc - as, q = s * d - as;
    n = cross(e1, e2);
    const Real inv = Real(1) / norm2(n);
    w[1] = dot(cross(q, e2), n) * inv;
    w[2] = dot(cross(e1, q), n) * inv;
    w[0] = Real(1) - w[1] - w[2];
  }
};

// Roots of the quadratic q2 s^2 + q1 s + q0 in (0, 1), ascending; returns how many.
template <class Real> KOKKOS_INLINE_FUNCTION int roots_in_unit(Real q2, Real q1, Real q0, Real r[2]) {
  int n = 0;
  Real x0, x1;
  if (q2 == Real(0)) {
    if (q1 == Real(0)) return 0;
    x0 = x1 = -q0 / q1;
    if (x0 > Real(0) && x0 < Real(1)) r[n++] = x0;
    return n;
  }
  const Real disc = q1 * q1 - Real(4) * q2 * q0;
  if (disc < Real(0)) return 0;
  const Real q = Real(-0.5) * (q1 + (q1 < Real(0) ? -math::sqrt(disc) : math::sqrt(disc)));
  x0 = q / q2;
  x1 = q != Real(0) ? q0 / q : x0;
  if (x1 < x0) { const Real t = x0; x0 = x1; x1 = t; }
  if (x0 > Real(0) && x0 < Real(1)) r[n++] = x0;
  if (x1 > Real(0) && x1 < Real(1) && x1 != x0) r[n++] = x1;
  return n;
}

// The one root of f in [lo, hi], f monotone there with f(lo) and f(hi) of opposite signs (or
// f(hi) = 0): Newton inside the bracket, bisection when a step leaves it.
template <class Real> KOKKOS_INLINE_FUNCTION Real bracketed_root(const Cubic<Real>& f, Real lo, Real hi, Real flo) {
  const bool rising = flo < Real(0);
  const Real eps = sizeof(Real) == 4 ? Real(5e-7) : Real(1e-15);  // a few ulps
  Real s = Real(0.5) * (lo + hi);
  for (int it = 0; it < 60; ++it) {
    const Real fs = f(s);
    if (fs == Real(0)) return s;
    if ((fs < Real(0)) == rising) lo = s; else hi = s;
    const Real slope = f.slope(s);
    Real next = slope != Real(0) ? s - fs / slope : lo;
    if (!(next > lo && next < hi)) next = Real(0.5) * (lo + hi);
    if (next == s || hi - lo <= eps * hi) return next;
    s = next;
  }
  return s;
}

// Earliest s in (0, 1] at which the particle crosses the triangle; returns false if none.
// On success w holds the barycentric weights and n the normal at the hit, and f0 has the sign
// of the side the particle came from: that of f just before the root (the value at the start
// of its monotone piece), not f(0), which differs when the path first crossed the plane outside
// the triangle (a particle grazing a triangle whose plane tilts; docs/physics.md §7, leak causes).
template <class Real>
KOKKOS_INLINE_FUNCTION bool earliest_crossing(const MovingTriangle<Real>& tri, Real bary_tol, Real& s_hit, Real w[3],
                                              Vec3<Real>& n, Real& f0) {
  const Cubic<Real> f = tri.cubic();
  if (f.c0 == Real(0)) return false;
  Real br[4];
  br[0] = Real(0);
  const int nc = roots_in_unit(Real(3) * f.c3, Real(2) * f.c2, f.c1, br + 1);
  br[nc + 1] = Real(1);
  Real flo = f.c0;
  for (int k = 0; k <= nc; ++k) {
    const Real lo = br[k], hi = br[k + 1];
    const Real fhi = f(hi);
    if (flo != Real(0) && (fhi == Real(0) || (fhi < Real(0)) != (flo < Real(0)))) {
      const Real s = fhi == Real(0) ? hi : bracketed_root(f, lo, hi, flo);
      tri.barycentric(s, w, n);
      if (w[0] >= -bary_tol && w[1] >= -bary_tol && w[2] >= -bary_tol) {
        s_hit = s;
        f0 = flo;
        return true;
      }
    }
    flo = fhi;
  }
  return false;
}
}  // namespace mpcflow::coupling
