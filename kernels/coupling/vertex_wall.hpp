#pragma once
// Membrane vertices and the capillary wall (docs/physics.md §7): a short-range repulsion keeps
// every vertex inside,
//   U(delta) = eps (r_w / delta - 1)^2   for a distance delta < r_w from the wall, 0 beyond,
//   F = -dU/delta n_in = 2 eps r_w (r_w / delta - 1) / delta^2 n_in,
// n_in the wall's inward normal. U and F are continuous at r_w (both 0 there) and U diverges at
// the wall, so no finite-energy path crosses it; with the defaults r_w = a/2 and eps = kBT,
// U = kBT at delta = a/4 and 81 kBT at a/20. The solvent sees the wall through its own
// bounce-back.
// vertex_wall_term is the per-vertex term; the membrane force pass applies it through
// VertexWall (the scene's wall, or none) in its vertex pass (kernels/membrane/cell_forces.hpp),
// and vertex_wall_force runs it alone over all vertices.
// Kernel: one thread per vertex; reads x (3 Real), adds to f (3 Real) and energy (1 Real) of
// the vertices in range only; counts vertices at or beyond the wall (delta <= 0), which the
// caller treats as an instability.
#include "kernels/walls/cylinder_wall.hpp"
#include "kernels/walls/slit_wall.hpp"
#include "kernels/common/types.hpp"

namespace mpcflow::coupling {
template <class Real> struct VertexWallParams {
  Real range = Real(0.5);    // r_w
  Real strength = Real(1);  // eps
};

// Adds the wall's force and energy on a vertex at r; false if r is at or beyond the wall.
template <class Real, class Wall>
KOKKOS_INLINE_FUNCTION bool vertex_wall_term(const Wall& wall, const VertexWallParams<Real>& p, Vec3<Real> r,
                                             Vec3<Real>& f, Real& e) {
  const Real delta = wall.depth(r);
  if (delta >= p.range) return true;
  if (delta <= Real(0)) return false;
  const Real q = p.range / delta - Real(1);
  const Real mag = Real(2) * p.strength * p.range * q / (delta * delta);
  f += mag * wall.inward_normal(r);
  e += p.strength * q * q;
  return true;
}

// The wall a membrane force pass keeps its vertices off: none, a cylinder or a slit.
template <class Real> struct VertexWall {
  enum Kind : int { none = 0, cylinder = 1, slit = 2 };
  int kind = none;
  walls::CylinderWall<Real> cyl{Real(0), Real(0), Real(0)};
  walls::SlitWall<Real> plates{Real(0), Real(0)};
  VertexWallParams<Real> p{};
  KOKKOS_INLINE_FUNCTION bool apply(Vec3<Real> r, Vec3<Real>& f, Real& e) const {
    if (kind == cylinder) return vertex_wall_term(cyl, p, r, f, e);
    if (kind == slit) return vertex_wall_term(plates, p, r, f, e);
    return true;
  }
};

template <class Real, class Wall, class Exec>
int vertex_wall_force(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& f,
                      const View1<Real, Exec>& energy, const Wall& wall, const VertexWallParams<Real>& p) {
  int outside = 0;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("coupling::vertex_wall"), Kokkos::RangePolicy<Exec>(exec, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(const int i, int& out) {
        Vec3<Real> fi = load3(f, i);
        Real ei = energy(i);
        if (!vertex_wall_term(wall, p, load3(x, i), fi, ei)) { ++out; return; }
        store3(f, i, fi);
        energy(i) = ei;
      },
      outside);
  return outside;
}
}  // namespace mpcflow::coupling
