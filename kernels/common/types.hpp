#pragma once
// Memory layout shared by all kernels: structure of arrays. A particle set's positions and
// velocities are View<Real*[3], LayoutLeft>: one allocation holding three contiguous component
// arrays (x[0..N), y[0..N), z[0..N)), so a kernel streams each component with unit stride.
#include <Kokkos_Core.hpp>
#include <type_traits>
#include "kernels/common/vec3.hpp"

namespace mpcflow {
using ExecSpace = Kokkos::DefaultExecutionSpace;

template <class Real, class Space = ExecSpace>
using Vec3View = Kokkos::View<Real* [3], Kokkos::LayoutLeft, typename Space::memory_space>;
template <class T, class Space = ExecSpace>
using View1 = Kokkos::View<T*, typename Space::memory_space>;

// Where membrane-sized work runs (a few thousand items: the membrane engine, triangle bins,
// impulse fold, vertex cell list): serially on a host backend, where the fork and join of a
// thread team and the membrane's ~40 team barriers per step cost more than the work (and a
// whole time slice on a loaded machine, bench/RESULTS.md "Coupled step"); on the device itself
// on a GPU, so that it shares the solvent's views.
template <class Exec>
using SmallSpace = std::conditional_t<Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Exec::memory_space>::accessible,
                                      Kokkos::Serial, Exec>;

template <class V> KOKKOS_INLINE_FUNCTION auto load3(const V& v, int i) {
  using R = typename V::non_const_value_type;
  return Vec3<R>{v(i, 0), v(i, 1), v(i, 2)};
}
template <class V, class R> KOKKOS_INLINE_FUNCTION void store3(const V& v, int i, Vec3<R> a) {
  v(i, 0) = a.x; v(i, 1) = a.y; v(i, 2) = a.z;
}

// Box of nx*ny*nz cubic collision cells of size a, origin at 0; periodic in every direction
// for the cell grid (walls, where present, sit inside the box).
template <class Real> struct Grid {
  int nx, ny, nz;
  Real a;
  Real inv_a = Real(1) / a;  // for the per-particle cell index: a product, not a division
  KOKKOS_INLINE_FUNCTION int n_cells() const { return nx * ny * nz; }
  KOKKOS_INLINE_FUNCTION Real Lx() const { return a * nx; }
  KOKKOS_INLINE_FUNCTION Real Ly() const { return a * ny; }
  KOKKOS_INLINE_FUNCTION Real Lz() const { return a * nz; }
};

// Purposes that key the counter-based RNG (see rng.hpp): one stream per use, so adding a
// stage never changes the numbers another stage draws.
enum class RngPurpose : unsigned {
  init_position = 1, init_velocity = 2, grid_shift = 3, collision = 4,
  virtual_particles = 6, membrane_langevin = 7, bond_flip = 8, membrane_init = 9
};

// Labelled kernel names: profilers and Kokkos tools show "mpcflow::<stage>".
#define MPCFLOW_LABEL(name) "mpcflow::" name
}  // namespace mpcflow
