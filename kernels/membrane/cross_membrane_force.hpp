#pragma once
// Excluded volume between membranes (docs/physics.md §6): the vertex repulsion U_rep of
// tether_force.hpp acts between every pair of vertices of different membranes closer than
// l_c1, so cells in a train cannot pass through each other (a vertex crossing a triangle
// comes within b/sqrt(3) < l_min of a corner, where U_rep diverges). Within a membrane the
// force pass's neighbour list does the same (cell_forces.hpp).
// The league-over-membranes substeps cannot see another team's moving vertices, so this force
// is evaluated from the positions at the start of each launch of the membrane force pass or
// substeps, into an external force f_ext (and energy e_ext) that the vertex pass adds and
// holds over the launch's substeps (at most one collision step, h = 0.025, in which a vertex
// moves ~1e-3..1e-2 a, well below the range l_c1 - l_min ~ 0.2 a of the repulsion's rise).
// Along a periodic z (Lz > 0) pairs take the minimum image of the other membrane (a cell is
// shorter than Lz / 2).
// Kernels:
//   membrane_boxes:        one thread per membrane, its bounding box (6 reals).
//   cross_membrane_force:  one team per membrane m: the membranes whose box, grown by l_c1,
//                          meets m's (each thread the same short list, in index order); each
//                          vertex of m inside such a grown box scans that membrane's vertices.
//                          Writes f_ext, e_ext of every vertex of m (zero without neighbours).
// Pairs are found and summed in index order: bitwise the same on every backend and thread count;
// each pair's force is computed once on each side from the same positions (momentum balance).
#include "kernels/membrane/cell_forces.hpp"

namespace mpcflow::membrane {
constexpr int kMaxNearMembranes = 32;  // more membranes near one: the list scans all of them

template <class Real, class Space> struct CrossMembrane {
  Vec3View<Real, Space> x, f_ext;
  View1<Real, Space> e_ext;
  View1<int, Space> vertex_offset;
  Kokkos::View<Real* [6], Kokkos::LayoutRight, typename Space::memory_space> box;  // lo xyz, hi xyz
  TetherParams<Real> tether;
  Real Lz;  // 0: not periodic

  // Shift along z that brings membrane q nearest to membrane m.
  KOKKOS_INLINE_FUNCTION Real image_shift(int m, int q) const {
    if (!(Lz > Real(0))) return Real(0);
    const Real dz = Real(0.5) * (box(q, 2) + box(q, 5) - box(m, 2) - box(m, 5));
    return -Lz * math::floor(dz / Lz + Real(0.5));
  }
  // Membrane q (shifted by sz) grown by l_c1 contains r.
  KOKKOS_INLINE_FUNCTION bool near_box(int q, Real sz, Vec3<Real> r, Real grow) const {
    const Real sh[3] = {Real(0), Real(0), sz};
    for (int d = 0; d < 3; ++d)
      if (r[d] < box(q, d) + sh[d] - grow || r[d] > box(q, 3 + d) + sh[d] + grow) return false;
    return true;
  }
  KOKKOS_INLINE_FUNCTION bool boxes_meet(int m, int q, Real sz, Real grow) const {
    const Real sh[3] = {Real(0), Real(0), sz};
    for (int d = 0; d < 3; ++d)
      if (box(m, d) > box(q, 3 + d) + sh[d] + grow || box(m, 3 + d) < box(q, d) + sh[d] - grow) return false;
    return true;
  }
};

template <class Real, class Space> void cross_membrane_force(const Space& space, const CrossMembrane<Real, Space>& c) {
  const int nm = int(c.box.extent(0));
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::boxes"), Kokkos::RangePolicy<Space>(space, 0, nm), KOKKOS_LAMBDA(int m) {
        Vec3<Real> lo = load3(c.x, c.vertex_offset(m)), hi = lo;
        for (int i = c.vertex_offset(m); i < c.vertex_offset(m + 1); ++i)
          for (int d = 0; d < 3; ++d) {
            const Real v = c.x(i, d);
            lo[d] = v < lo[d] ? v : lo[d];
            hi[d] = v > hi[d] ? v : hi[d];
          }
        for (int d = 0; d < 3; ++d) { c.box(m, d) = lo[d]; c.box(m, 3 + d) = hi[d]; }
      });
  using Member = typename Kokkos::TeamPolicy<Space>::member_type;
  const int team = membrane_team_size(space, nm);
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::cross_membrane_force"), Kokkos::TeamPolicy<Space>(space, nm, team),
      KOKKOS_LAMBDA(const Member& t) {
        const int m = t.league_rank();
        const Real rc = c.tether.l_c1;
        int near[kMaxNearMembranes];
        Real shift[kMaxNearMembranes];
        int n_near = 0;
        bool all = false;  // too many near: scan every membrane
        for (int q = 0; q < nm; ++q) {
          if (q == m) continue;
          const Real sz = c.image_shift(m, q);
          if (!c.boxes_meet(m, q, sz, rc)) continue;
          if (n_near < kMaxNearMembranes) { near[n_near] = q; shift[n_near] = sz; }
          ++n_near;
        }
        if (n_near > kMaxNearMembranes) all = true;
        Kokkos::parallel_for(Kokkos::TeamThreadRange(t, c.vertex_offset(m), c.vertex_offset(m + 1)), [&](int i) {
          const Vec3<Real> xi = load3(c.x, i);
          Vec3<Real> fi{0, 0, 0};
          Real ei = 0;
          const int n_scan = all ? nm : (n_near < kMaxNearMembranes ? n_near : kMaxNearMembranes);
          for (int k = 0; k < n_scan; ++k) {
            const int q = all ? k : near[k];
            if (q == m) continue;
            const Real sz = all ? c.image_shift(m, q) : shift[k];
            if (!c.near_box(q, sz, xi, rc)) continue;
            for (int j = c.vertex_offset(q); j < c.vertex_offset(q + 1); ++j) {
              const Vec3<Real> d = xi - load3(c.x, j) - Vec3<Real>{Real(0), Real(0), sz};
              if (norm2(d) >= rc * rc) continue;
              const Real rr = norm(d);
              Real u, du;
              c.tether.repulsion(rr, u, du);
              fi -= (du / rr) * d;
              ei += Real(0.5) * u;
            }
          }
          store3(c.f_ext, i, fi);
          c.e_ext(i) = ei;
        });
      });
}
}  // namespace mpcflow::membrane
