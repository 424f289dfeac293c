#pragma once
// Leak detector, independent of the bounce-back (docs/physics.md, membrane–solvent coupling):
// every solvent particle carries a label, -1 outside every membrane or k inside membrane k, set
// at the start by a point-in-mesh test; every check interval the particles near a membrane are
// tested again, and a particle found on the other side of its membrane is put back.
//
// Point in mesh: crossing parity of the ray from the point along +z. Triangles are binned into
// columns along z of width a/2 (triangle_bins.hpp with nz = 1), so a point tests only the few
// triangles over its column. A triangle is crossed when the point's xy lies in the triangle's xy projection and
// the triangle's plane is above it there. Watertight on shared edges: the edge functions are 2D
// cross products of the vertices relative to the point, exactly antisymmetric under swapping an
// edge's ends, and a zero is resolved by the edge's direction (lexicographic order of its ends),
// also antisymmetric: of two triangles sharing an edge that projects through the point, exactly
// one counts it (or both or neither where the edge is a silhouette: parity kept). The ray must
// meet one closed surface, so each membrane is taken in one periodic image: the point is put in
// its image nearest the membrane's centre (mean vertex position; membrane positions unwrapped)
// and every triangle in its image nearest that centre, valid while a membrane extends less than
// half the box from its centre along each axis. At most 64 membranes; nested membranes are not
// supported (the lowest id with odd parity is taken).
//
// Putting back: a particle on the wrong side is moved to the nearest point of the membrane it
// crossed (closest point on the triangles of the 27 bins around it), then a distance `push` off
// that triangle towards the side of its label; its velocity is left unchanged, so the momentum
// is untouched (only a position moves). If it still tests wrong (no triangle within a bin, or a
// corner where one triangle's normal points across another), it keeps the side found and its
// label follows: counted as not restored.
// Kernels: label (one thread per particle, reads r, writes an int); check (one thread per
// shifted collision cell: a cell next to an occupied bin tests its members; reads members, r,
// labels; writes r, label of the wrong ones; reduces the counts).
#include <cstdint>
#include "kernels/coupling/triangle_bins.hpp"
#include "kernels/solvent/cell_list.hpp"

namespace mpcflow::coupling {
// Sign of the 2D edge function of edge (u, w) seen from the origin, never 0.
template <class Real> KOKKOS_INLINE_FUNCTION bool edge_positive(Vec3<Real> u, Vec3<Real> w) {
  const Real e = u.x * w.y - u.y * w.x;
  if (e != Real(0)) return e > Real(0);
  return u.y < w.y || (u.y == w.y && u.x < w.x);
}

// Whether the ray from the origin along +z crosses the triangle (a, b, c) (offsets from the point).
template <class Real> KOKKOS_INLINE_FUNCTION bool ray_crosses(Vec3<Real> a, Vec3<Real> b, Vec3<Real> c) {
  const bool sab = edge_positive(a, b), sbc = edge_positive(b, c), sca = edge_positive(c, a);
  if (sab != sbc || sbc != sca) return false;
  const Real eab = a.x * b.y - a.y * b.x, ebc = b.x * c.y - b.y * c.x, eca = c.x * a.y - c.y * a.x;
  const Real D = eab + ebc + eca;
  if (D == Real(0)) return false;  // degenerate projection
  const Real z = (ebc * a.z + eca * b.z + eab * c.z) / D;
  return z > Real(0);
}

// Point-in-mesh test against the triangles at positions x (binned into columns).
template <class Real, class Space> struct MeshInside {
  Kokkos::View<int* [3], Kokkos::LayoutRight, typename Space::memory_space> tri;
  View1<int, Space> membrane_id;  // per vertex
  TriangleBins<Real, Space> columns;
  Grid<Real> column_grid;  // columns a/2 wide, nz = 1
  Kokkos::View<Real* [3], Kokkos::LayoutLeft, typename Space::memory_space> centre;  // per membrane

  KOKKOS_INLINE_FUNCTION int operator()(Vec3<Real> p) const {
    uint64_t parity = 0;
    const int ix = math::imod(int(math::floor(p.x / column_grid.a)), column_grid.nx);
    const int iy = math::imod(int(math::floor(p.y / column_grid.a)), column_grid.ny);
    const int c = iy * column_grid.nx + ix;
    int m_last = -1;
    Vec3<Real> cm{0, 0, 0}, pc{0, 0, 0};  // centre of membrane m_last, the point relative to it
    for (int k = columns.offset(c); k < columns.offset(c + 1); ++k) {
      const int t = columns.member(k), m = membrane_id(tri(t, 0));
      if (m != m_last) {
        cm = load3(centre, m);
        pc = min_image(p - cm, columns.L);
        m_last = m;
      }
      const Vec3<Real> tc{columns.bounds(t, 0), columns.bounds(t, 1), columns.bounds(t, 2)};
      const Vec3<Real> dc = min_image(tc - cm, columns.L) - pc;
      if (math::fabs(dc.x) > columns.bounds(t, 3) || math::fabs(dc.y) > columns.bounds(t, 4)) continue;
      const SweptTriangle<Real> s = columns.relative(t, dc);
      if (ray_crosses(s.a0, s.b0, s.c0)) parity ^= uint64_t(1) << m;
    }
    for (int m = 0; m < 64; ++m)
      if (parity & (uint64_t(1) << m)) return m;
    return -1;
  }
};

// (Re)builds `in` for the triangles at positions x in the box of `grid`: column bins and the
// membranes' centres (one work item per membrane sums its vertices in order: deterministic).
template <class Real, class Space>
void build_mesh_inside(const Space& space, MeshInside<Real, Space>& in,
                       const Kokkos::View<int* [3], Kokkos::LayoutRight, typename Space::memory_space>& tri,
                       const Vec3View<Real, Space>& x, const View1<int, Space>& membrane_id,
                       const View1<int, Space>& vertex_offset, const Grid<Real>& grid) {
  const int nm = int(vertex_offset.extent(0)) - 1;
  if (int(in.centre.extent(0)) != nm) in.centre = decltype(in.centre)("coupling::membrane_centre", nm);
  in.tri = tri;
  in.membrane_id = membrane_id;
  in.column_grid = {2 * grid.nx, 2 * grid.ny, 1, Real(0.5) * grid.a};  // a/2 wide: ~1/3 the triangles of a
  bin_triangles(space, in.columns, tri, x, x, in.column_grid, box_of(grid));
  const auto centre = in.centre;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::membrane_centre"), Kokkos::RangePolicy<Space>(space, 0, nm), KOKKOS_LAMBDA(const int m) {
        Vec3<Real> sum{0, 0, 0};
        for (int i = vertex_offset(m); i < vertex_offset(m + 1); ++i) sum += load3(x, i);
        store3(centre, m, (Real(1) / Real(vertex_offset(m + 1) - vertex_offset(m))) * sum);
      });
}

template <class Real, class Exec>
void label_particles(const Exec& exec, const Vec3View<Real, Exec>& x, const View1<int, Exec>& label,
                     const MeshInside<Real, Exec>& inside) {
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::label_particles"), Kokkos::RangePolicy<Exec>(exec, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(const int i) { label(i) = inside(load3(x, i)); });
}

// Closest point to the origin on the triangle (a, b, c) (Ericson, Real-Time Collision Detection,
// 5.1.5: the Voronoi region of a vertex, an edge or the face).
template <class Real> KOKKOS_INLINE_FUNCTION Vec3<Real> closest_on_triangle(Vec3<Real> a, Vec3<Real> b, Vec3<Real> c) {
  const Vec3<Real> ab = b - a, ac = c - a, ap = -a;
  const Real d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= Real(0) && d2 <= Real(0)) return a;
  const Vec3<Real> bp = -b;
  const Real d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= Real(0) && d4 <= d3) return b;
  const Real vc = d1 * d4 - d3 * d2;
  if (vc <= Real(0) && d1 >= Real(0) && d3 <= Real(0)) return a + (d1 / (d1 - d3)) * ab;
  const Vec3<Real> cp = -c;
  const Real d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= Real(0) && d5 <= d6) return c;
  const Real vb = d5 * d2 - d1 * d6;
  if (vb <= Real(0) && d2 >= Real(0) && d6 <= Real(0)) return a + (d2 / (d2 - d6)) * ac;
  const Real va = d3 * d6 - d5 * d4;
  if (va <= Real(0) && (d4 - d3) >= Real(0) && (d5 - d6) >= Real(0))
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const Real den = Real(1) / (va + vb + vc);
  return a + (vb * den) * ab + (vc * den) * ac;
}

struct LeakCount {
  int wrong = 0, restored = 0;
};

// Tests the particles of the shifted cells within a/2 of an occupied bin of `near` (the
// bounce-back's bins of the step, whose end positions x1 are the positions `inside` was built
// from) and puts back the wrong ones. Particles that
// leaked deeper are found when they come near the membrane again.
template <class Real, class Exec>
LeakCount check_leaks(const Exec& exec, const Vec3View<Real, Exec>& x, const View1<int, Exec>& label,
                      const solvent::CellList<Exec>& cl, Vec3<Real> shift, const Grid<Real>& grid,
                      const MeshInside<Real, Exec>& inside, const TriangleBins<Real, Exec>& near, Real push) {
  const auto offset = cl.offset;
  const auto members = cl.members;
  const Grid<Real> g = grid;
  int64_t packed = 0;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("coupling::check_leaks"), Kokkos::RangePolicy<Exec>(exec, 0, cl.n_cells()),
      KOKKOS_LAMBDA(const int c, int64_t& acc) {
        if (offset(c + 1) == offset(c)) return;
        // near: an occupied bin within a/2 of the cell (a leaked particle is within |v| h ~ 0.1 a
        // of the surface after a step)
        const Vec3<Real> lo = solvent::cell_corner(c, shift, g);
        const Vec3<Real> half{Real(0.5) * g.a, Real(0.5) * g.a, Real(0.5) * g.a};
        bool is_near = false;
        for_each_bin(g, lo - half, lo + half + half + half, [&](int b) { is_near = is_near || near.occupied(b); });
        if (!is_near) return;
        for (int j = offset(c); j < offset(c + 1); ++j) {
          const int i = members(j);
          const Vec3<Real> p = load3(x, i);
          const int side = inside(p);
          const int want = label(i);
          if (side == want) continue;
          acc += int64_t(1) << 32;
          // the membrane crossed: the one the label names, else the one it is found in
          const int m = want >= 0 ? want : side;
          Real best = Real(1e30);
          int t_best = -1;
          Vec3<Real> q_best{0, 0, 0};
          const Vec3<Real> one{g.a, g.a, g.a};
          for_each_bin(g, p - one, p + one, [&](int b) {
            for (int k = near.offset(b); k < near.offset(b + 1); ++k) {
              const int t = near.member(k);
              if (inside.membrane_id(inside.tri(t, 0)) != m) continue;
              Vec3<Real> dc;
              near.overlaps(t, p, one, dc);
              const SweptTriangle<Real> s = near.relative(t, dc);  // at x1: a1, b1, c1
              const Vec3<Real> q = closest_on_triangle(s.a1, s.b1, s.c1);
              const Real d2 = norm2(q);
              if (d2 < best || (d2 == best && t < t_best)) { best = d2; t_best = t; q_best = q; }
            }
          });
          if (t_best >= 0) {
            const SweptTriangle<Real> s = near.relative(t_best, Vec3<Real>{0, 0, 0});
            const Vec3<Real> n = cross(s.b1 - s.a1, s.c1 - s.a1);  // outward
            const Real out = want == m ? -push : push;          // into membrane m, or out of it
            const Vec3<Real> moved = p + q_best + (out / norm(n)) * n;
            if (inside(moved) == want) {
              store3(x, i, Vec3<Real>{math::wrap(moved.x, g.Lx()), math::wrap(moved.y, g.Ly()), math::wrap(moved.z, g.Lz())});
              acc += 1;
              continue;
            }
          }
          label(i) = side;  // not restored: the label follows the particle
        }
      },
      packed);
  return {int(packed >> 32), int(packed & 0xffffffff)};
}
}  // namespace mpcflow::coupling
