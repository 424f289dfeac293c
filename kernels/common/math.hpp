#pragma once
// Device-callable math that compiles on Kokkos 3.4 (Kokkos::Experimental::) and 4.x (Kokkos::).
#include <Kokkos_Core.hpp>

namespace mpcflow::math {
#if KOKKOS_VERSION >= 30700
namespace km = ::Kokkos;
#else
namespace km = ::Kokkos::Experimental;
#endif

template <class T> KOKKOS_INLINE_FUNCTION T sqrt(T x) { return km::sqrt(x); }
template <class T> KOKKOS_INLINE_FUNCTION T sin(T x) { return km::sin(x); }
template <class T> KOKKOS_INLINE_FUNCTION T cos(T x) { return km::cos(x); }
template <class T> KOKKOS_INLINE_FUNCTION T log(T x) { return km::log(x); }
template <class T> KOKKOS_INLINE_FUNCTION T exp(T x) { return km::exp(x); }
template <class T> KOKKOS_INLINE_FUNCTION T floor(T x) { return km::floor(x); }
template <class T> KOKKOS_INLINE_FUNCTION T fabs(T x) { return km::fabs(x); }
template <class T> KOKKOS_INLINE_FUNCTION T acos(T x) { return km::acos(x); }
template <class T> KOKKOS_INLINE_FUNCTION T atan2(T y, T x) { return km::atan2(y, x); }
template <class T> KOKKOS_INLINE_FUNCTION T min(T a, T b) { return a < b ? a : b; }
template <class T> KOKKOS_INLINE_FUNCTION T max(T a, T b) { return a < b ? b : a; }
template <class T> KOKKOS_INLINE_FUNCTION T clamp(T x, T lo, T hi) { return x < lo ? lo : (x > hi ? hi : x); }

template <class T> KOKKOS_INLINE_FUNCTION constexpr T pi() { return T(3.14159265358979323846); }

// Periodic wrap of x into [0, L): one conditional step, valid for |x| < 2L (streaming moves
// particles by far less than a box length per step).
template <class T> KOKKOS_INLINE_FUNCTION T wrap(T x, T L) {
  if (x >= L) x -= L;
  if (x < T(0)) x += L;
  return x;
}
// Integer modulo that is non-negative for negative arguments.
KOKKOS_INLINE_FUNCTION int imod(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}
}  // namespace mpcflow::math
