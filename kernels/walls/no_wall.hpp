#pragma once
// Fully periodic box: no wall. The stream kernel compiles its wall branch away for this type.
#include "kernels/common/vec3.hpp"

namespace mpcflow::walls {
template <class Real> struct NoWall {
  KOKKOS_INLINE_FUNCTION bool inside(Vec3<Real>) const { return true; }
  KOKKOS_INLINE_FUNCTION bool escaped(Vec3<Real>, Real) const { return false; }
  KOKKOS_INLINE_FUNCTION Real crossing_time(Vec3<Real>, Vec3<Real>, Real dt) const { return dt + Real(1); }
  KOKKOS_INLINE_FUNCTION Real depth(Vec3<Real>) const { return Real(1e30); }
  KOKKOS_INLINE_FUNCTION Vec3<Real> inward_normal(Vec3<Real>) const { return {0, 0, 0}; }
  KOKKOS_INLINE_FUNCTION bool cuts_cell(Vec3<Real>, Real) const { return false; }
};
template <class W> struct has_wall { static constexpr bool value = true; };
template <class R> struct has_wall<NoWall<R>> { static constexpr bool value = false; };
}  // namespace mpcflow::walls
