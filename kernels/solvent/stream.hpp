#pragma once
// Streaming step of SRD with a constant body force g along z (PHYSICS.md §1):
//   r <- r + v h + g h^2/2 e_z,  v <- v + g h e_z,
// integrated exactly. With a wall, a particle whose path leaves the fluid domain is moved to
// the crossing point, its velocity at contact reversed (no-slip bounce-back, Lamura et al.
// 2001) and streamed for the rest of the step; repeated while it hits again.
// Thread mapping: one thread per particle. Traffic: reads r, v (6 Real), writes r, v.
// Counts the particles found outside the wall afterwards (must be 0). In the step the stream
// runs fused with the cell sort's count pass (stream_and_count).
#include "kernels/common/types.hpp"
#include "kernels/solvent/cell_list.hpp"
#include "kernels/walls/no_wall.hpp"

namespace mpcflow::solvent {
template <class Real> struct StreamParams {
  Real h;        // time step
  Real g;        // body force per mass along z
  Real Lx, Ly, Lz;  // periodic box
};

// Free flight of length t under gravity along z.
template <class Real>
KOKKOS_INLINE_FUNCTION void fly(Vec3<Real>& r, Vec3<Real>& v, Real t, Real g) {
  r.x += v.x * t;
  r.y += v.y * t;
  r.z += (v.z + Real(0.5) * g * t) * t;
  v.z += g * t;
}

template <class Real, class Wall>
KOKKOS_INLINE_FUNCTION void stream_one(Vec3<Real>& r, Vec3<Real>& v, const Wall& wall, Real h, Real g) {
  if constexpr (!walls::has_wall<Wall>::value) {
    fly(r, v, h, g);
  } else {
    Vec3<Real> r1 = r, v1 = v;
    fly(r1, v1, h, g);
    if (wall.inside(r1)) { r = r1; v = v1; return; }
    // A fast particle on a short chord near the wall can bounce many times in one step. After
    // max_bounces it stays at its last contact point (on the wall, velocity reversed) for the
    // rest of the step: confinement is exact, only that particle's step is truncated.
    constexpr int max_bounces = 64;
    Real left = h;
    for (int bounce = 0; bounce < max_bounces; ++bounce) {
      const Real t = wall.crossing_time(r, v, left);
      if (t >= left) {
        fly(r, v, left, g);
        return;
      }
      fly(r, v, t, g);
      v = -v;
      left -= t;
    }
  }
}

// One particle's step: stream, wrap into the box, store. A particle found outside the wall
// afterwards (beyond a round-off band of the working precision) increments `escaped`, a counter
// in device memory that the caller reads when it synchronises anyway (rare: atomics are free).
template <class Real, class Wall, class Exec> struct StreamParticle {
  Vec3View<Real, Exec> x, v;
  Wall wall;
  StreamParams<Real> p;
  Kokkos::View<int, typename Exec::memory_space> escaped;
  Real band = sizeof(Real) == 4 ? Real(1e-5) : Real(1e-12);

  KOKKOS_FORCEINLINE_FUNCTION Vec3<Real> operator()(const int i) const {
    Vec3<Real> r = load3(x, i), u = load3(v, i);
    stream_one(r, u, wall, p.h, p.g);
    return store(i, r, u);
  }
  // The end of a particle's step (also for streams that move it by other rules, e.g. the
  // membrane bounce-back): escape count, periodic wrap, store; returns the wrapped position.
  KOKKOS_FORCEINLINE_FUNCTION Vec3<Real> store(const int i, Vec3<Real> r, Vec3<Real> u) const {
    if (wall.escaped(r, band)) Kokkos::atomic_increment(&escaped());
    r.x = math::wrap(r.x, p.Lx);
    r.y = math::wrap(r.y, p.Ly);
    r.z = math::wrap(r.z, p.Lz);
    store3(x, i, r);
    store3(v, i, u);
    return r;
  }
};

// The step's streaming fused with the count pass of the cell sort (cell_list.hpp, step 2): the
// new position is binned while in registers, so the sort does not read x again.
template <class Real, class Wall, class Exec> struct StreamAndBin {
  StreamParticle<Real, Wall, Exec> move;
  Vec3<Real> s;
  Grid<Real> g;
  KOKKOS_FORCEINLINE_FUNCTION int operator()(const int i) const { return cell_of(move(i), s, g); }
};

// Streams every particle; adds the number that escaped the wall to `escaped`.
template <class Real, class Wall, class Exec>
void stream(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v, const Wall& wall,
            const StreamParams<Real>& p, const Kokkos::View<int, typename Exec::memory_space>& escaped) {
  const StreamParticle<Real, Wall, Exec> move{x, v, wall, p, escaped};
  Kokkos::parallel_for(
      MPCFLOW_LABEL("solvent::stream"), Kokkos::RangePolicy<Exec>(exec, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(const int i) { move(i); });
}

// The same, and the count pass for the grid shifted by s; the caller finishes the cell list
// with finish_cell_list.
template <class Real, class Wall, class Exec>
void stream_and_count(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v,
                      const Wall& wall, const StreamParams<Real>& p, const Kokkos::View<int, typename Exec::memory_space>& escaped,
                      Vec3<Real> s, const Grid<Real>& grid, CellList<Exec>& cl) {
  count_cells(exec, int(x.extent(0)), cl, StreamAndBin<Real, Wall, Exec>{{x, v, wall, p, escaped}, s, grid});
}
}  // namespace mpcflow::solvent
