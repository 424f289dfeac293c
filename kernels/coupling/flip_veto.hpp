#pragma once
// Flip veto (PHYSICS.md §5, docs/physics.md): flipping bond ab of the quad (a, b, c, d) to cd
// moves the surface across the tetrahedron abcd at once, with no motion the bounce-back can see;
// a solvent particle inside it would change side. The flip sweep rejects every flip whose
// tetrahedron holds a solvent particle. The rule is symmetric (the reverse flip has the same
// tetrahedron), so with an impenetrable membrane the flip move keeps detailed balance.
// Search: the tetrahedron's box is looked up in the solvent's cell list of the current step
// (shifted grid, after the stream's count pass and finish_cell_list), so the particle positions
// are those the collision will see. Point in tetrahedron: the four orientation determinants of
// the point with each face have the sign of the tetrahedron's own (vertex offsets from a in one
// periodic image; the particle's image nearest a).
// Kernel: one thread per bond; reads 4 vertices, ~1-8 cells of ~10 particles; writes one int.
// The engine's flip sweep can instead call FlipVetoTest for its proposed bonds only.
#include "kernels/coupling/triangle_bins.hpp"
#include "kernels/solvent/cell_list.hpp"

namespace mpcflow::coupling {
template <class Real> KOKKOS_INLINE_FUNCTION Real orient(Vec3<Real> p, Vec3<Real> q, Vec3<Real> r, Vec3<Real> s) {
  return dot(q - p, cross(r - p, s - p));
}

// Whether p lies strictly inside the tetrahedron (a, b, c, d).
template <class Real>
KOKKOS_INLINE_FUNCTION bool in_tetrahedron(Vec3<Real> p, Vec3<Real> a, Vec3<Real> b, Vec3<Real> c, Vec3<Real> d) {
  const Real v = orient(a, b, c, d);
  if (v == Real(0)) return false;  // flat quad: no volume swept
  const Real o[4] = {orient(p, b, c, d), orient(a, p, c, d), orient(a, b, p, d), orient(a, b, c, p)};
  for (int k = 0; k < 4; ++k)
    if (o[k] == Real(0) || (o[k] > Real(0)) != (v > Real(0))) return false;
  return true;
}

// Whether the tetrahedron of quad (a, b, c, d) holds a solvent particle: callable per proposed
// flip from inside the flip sweep (a veto hook), or for every bond by mark_flip_vetoes.
template <class Real, class Exec> struct FlipVetoTest {
  Vec3View<Real, Exec> vertex_x, solvent_x;
  View1<int, Exec> offset, members;  // the solvent's cell list of the step
  Vec3<Real> shift;
  Grid<Real> g;

  KOKKOS_INLINE_FUNCTION bool operator()(int ia, int ib, int ic, int id) const {
    const Vec3<Real> L = box_of(g);
    const Vec3<Real> A = load3(vertex_x, ia);
    const Vec3<Real> a{0, 0, 0};
    const Vec3<Real> b = min_image(load3(vertex_x, ib) - A, L);
    const Vec3<Real> c = min_image(load3(vertex_x, ic) - A, L);
    const Vec3<Real> d = min_image(load3(vertex_x, id) - A, L);
    Vec3<Real> lo = a, hi = a;
    const Vec3<Real> q[3] = {b, c, d};
    for (int k = 0; k < 3; ++k)
      for (int m = 0; m < 3; ++m) {
        lo[m] = math::min(lo[m], q[k][m]);
        hi[m] = math::max(hi[m], q[k][m]);
      }
    bool hit = false;
    // shifted cell ix spans [ix a + s, (ix + 1) a + s): bins of the box moved by -s
    for_each_bin(g, A + lo - shift, A + hi - shift, [&](int cell) {
      for (int j = offset(cell); j < offset(cell + 1) && !hit; ++j) {
        const Vec3<Real> p = min_image(load3(solvent_x, members(j)) - A, L);
        if (p.x < lo.x || p.x > hi.x || p.y < lo.y || p.y > hi.y || p.z < lo.z || p.z > hi.z) continue;
        hit = in_tetrahedron(p, a, b, c, d);
      }
    });
    return hit;
  }
};

// veto(e) = 1 if the tetrahedron of bond e's quad (edges(e, 0..3) = a, b, c, d) holds a solvent
// particle, else 0. Returns the number of vetoed bonds.
template <class Real, class Exec, class EdgeView>
int mark_flip_vetoes(const Exec& exec, const EdgeView& edges, const Vec3View<Real, Exec>& vertex_x,
                     const Vec3View<Real, Exec>& solvent_x, const solvent::CellList<Exec>& cl, Vec3<Real> shift,
                     const Grid<Real>& grid, const View1<int, Exec>& veto) {
  const FlipVetoTest<Real, Exec> test{vertex_x, solvent_x, cl.offset, cl.members, shift, grid};
  int n_veto = 0;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("coupling::flip_veto"), Kokkos::RangePolicy<Exec>(exec, 0, int(edges.extent(0))),
      KOKKOS_LAMBDA(const int e, int& count) {
        const int hit = test(edges(e, 0), edges(e, 1), edges(e, 2), edges(e, 3)) ? 1 : 0;
        veto(e) = hit;
        count += hit;
      },
      n_veto);
  return n_veto;
}
}  // namespace mpcflow::coupling
