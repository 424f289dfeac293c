#pragma once
// Small 3-vector for kernel-local arithmetic (registers, not memory layout).
#include "kernels/common/math.hpp"

namespace mpcflow {
template <class Real> struct Vec3 {
  Real x, y, z;
  KOKKOS_INLINE_FUNCTION Real& operator[](int d) { return d == 0 ? x : (d == 1 ? y : z); }
  KOKKOS_INLINE_FUNCTION Real operator[](int d) const { return d == 0 ? x : (d == 1 ? y : z); }
};
template <class R> KOKKOS_INLINE_FUNCTION Vec3<R> operator+(Vec3<R> a, Vec3<R> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class R> KOKKOS_INLINE_FUNCTION Vec3<R> operator-(Vec3<R> a, Vec3<R> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class R> KOKKOS_INLINE_FUNCTION Vec3<R> operator-(Vec3<R> a) { return {-a.x, -a.y, -a.z}; }
template <class R> KOKKOS_INLINE_FUNCTION Vec3<R> operator*(R s, Vec3<R> a) { return {s * a.x, s * a.y, s * a.z}; }
template <class R> KOKKOS_INLINE_FUNCTION Vec3<R> operator*(Vec3<R> a, R s) { return {s * a.x, s * a.y, s * a.z}; }
template <class R> KOKKOS_INLINE_FUNCTION Vec3<R>& operator+=(Vec3<R>& a, Vec3<R> b) { a.x += b.x; a.y += b.y; a.z += b.z; return a; }
template <class R> KOKKOS_INLINE_FUNCTION Vec3<R>& operator-=(Vec3<R>& a, Vec3<R> b) { a.x -= b.x; a.y -= b.y; a.z -= b.z; return a; }
template <class R> KOKKOS_INLINE_FUNCTION R dot(Vec3<R> a, Vec3<R> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class R> KOKKOS_INLINE_FUNCTION Vec3<R> cross(Vec3<R> a, Vec3<R> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class R> KOKKOS_INLINE_FUNCTION R norm2(Vec3<R> a) { return dot(a, a); }
template <class R> KOKKOS_INLINE_FUNCTION R norm(Vec3<R> a) { return math::sqrt(dot(a, a)); }
}  // namespace mpcflow
