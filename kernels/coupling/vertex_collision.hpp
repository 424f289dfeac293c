#pragma once
// Membrane vertices in the SRD collision (PHYSICS.md §5): each step the vertices are sorted into
// the cells of the shifted grid (the solvent's counting sort on the vertex positions, wrapped
// into the box first: membrane positions are not wrapped), and srd_collision takes them as
// extra members of mass M_v (in units of the solvent mass): mass-weighted mean, the same
// rotation and thermostat factor, the thermostat's shape counting them (srd_collision.hpp).
// Kernels: the cell list's (count with atomics over N_v vertices, scan over the cells, scatter,
// order inside the cells), then the collision itself. Traffic per vertex: 3 Real read (sort),
// 3 Real read and written (collision).
#include "kernels/solvent/cell_list.hpp"
#include "kernels/solvent/srd_collision.hpp"

namespace mpcflow::coupling {
// Cell of an unwrapped position in the grid shifted by s.
template <class Real, class XV> struct VertexCellOf {
  XV x;
  Vec3<Real> s;
  Grid<Real> g;
  KOKKOS_INLINE_FUNCTION int operator()(const int i) const {
    const Vec3<Real> r = load3(x, i);
    const Vec3<Real> w{r.x - g.Lx() * math::floor(r.x / g.Lx()), r.y - g.Ly() * math::floor(r.y / g.Ly()),
                       r.z - g.Lz() * math::floor(r.z / g.Lz())};
    return solvent::cell_of(w, s, g);
  }
};

// The vertices' cell list for the grid shifted by s (members in increasing vertex index), built
// on `exec` (the pipeline passes a serial space on a host; x may live in any space it can read).
template <class Real, class Exec, class XV>
void build_vertex_cell_list(const Exec& exec, const XV& x, Vec3<Real> s, const Grid<Real>& grid,
                            solvent::CellList<Exec>& cl) {
  solvent::count_cells(exec, int(x.extent(0)), cl, VertexCellOf<Real, XV>{x, s, grid});
  solvent::finish_cell_list(exec, cl);
}

// The Extra policy of srd_collision for vertices of mass `mass` with the cell list `cl`.
template <class Real, class Exec> struct VertexMembers {
  static constexpr bool active = true;
  Vec3View<Real, Exec> v;
  View1<int, Exec> offset, members;
  Real m;
  template <class ListSpace>
  VertexMembers(const Vec3View<Real, Exec>& vel, const solvent::CellList<ListSpace>& cl, Real vertex_mass)
      : v(vel), offset(cl.offset), members(cl.members), m(vertex_mass) {}
  KOKKOS_INLINE_FUNCTION int begin(int c) const { return offset(c); }
  KOKKOS_INLINE_FUNCTION int end(int c) const { return offset(c + 1); }
  template <class R> KOKKOS_INLINE_FUNCTION Vec3<R> velocity(int j) const { return load3(v, members(j)); }
  template <class R> KOKKOS_INLINE_FUNCTION void set_velocity(int j, Vec3<R> w) const { store3(v, members(j), w); }
  template <class R> KOKKOS_INLINE_FUNCTION R mass() const { return m; }
};
}  // namespace mpcflow::coupling
