#pragma once
// Leak detector, independent of the bounce-back (docs/physics.md, membrane–solvent coupling):
// every solvent particle carries a label, -1 outside every membrane or k inside membrane k, set
// at the start by a point-in-mesh test; every check interval the particles near a membrane are
// tested again, and a particle found on the other side of its membrane is put back.
//
// Point in mesh: crossing parity of the ray from the point along z, up (+z) where the point is
// above its membrane's box centre and down (-z) below it, so the ray meets the fewer triangles of
// the two; triangles whose padded box lies wholly behind the point are skipped. Triangles are binned into
// columns along z of width a/2 (triangle_bins.hpp with nz = 1), so a point tests only the few
// triangles over its column. A triangle is crossed when the point's xy lies in the triangle's xy projection and
// the triangle's plane is above it there. Watertight on shared edges: the edge functions are 2D
// cross products of the vertices relative to the point, exactly antisymmetric under swapping an
// edge's ends, and a zero is resolved by the edge's direction (lexicographic order of its ends),
// also antisymmetric: of two triangles sharing an edge that projects through the point, exactly
// one counts it (or both or neither where the edge is a silhouette: parity kept). A point above
// or below the membrane's z extent is outside without a triangle test (most of a capillary's
// particles, which lie in the cell's column but not beside it). The ray must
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

// Whether the ray from the origin along +z (up) or -z crosses the triangle (a, b, c) (offsets
// from the point).
template <class Real> KOKKOS_INLINE_FUNCTION bool ray_crosses(Vec3<Real> a, Vec3<Real> b, Vec3<Real> c, bool up) {
  const bool sab = edge_positive(a, b), sbc = edge_positive(b, c), sca = edge_positive(c, a);
  if (sab != sbc || sbc != sca) return false;
  const Real eab = a.x * b.y - a.y * b.x, ebc = b.x * c.y - b.y * c.x, eca = c.x * a.y - c.y * a.x;
  const Real D = eab + ebc + eca;
  if (D == Real(0)) return false;  // degenerate projection
  const Real z = (ebc * a.z + eca * b.z + eab * c.z) / D;
  return up ? z > Real(0) : z < Real(0);
}

// Point-in-mesh test against the triangles at positions x (binned into per-membrane columns).
template <class Real, class Space> struct MeshInside {
  Kokkos::View<int* [3], Kokkos::LayoutRight, typename Space::memory_space> tri;
  TriangleBins<Real, Space> columns;  // a/2 wide, nz = 1

  KOKKOS_INLINE_FUNCTION int operator()(Vec3<Real> p) const {
    for (int m = 0; m < columns.n_membranes; ++m) {
      // the point relative to the membrane's box centre, in the image nearest it (the triangles'
      // centres are stored so)
      const Vec3<Real> pc = columns.local(m, p);
      // above or below every triangle: the ray crosses the closed surface an even number of times
      if (math::fabs(pc.z) > columns.grid(m).half.z) continue;
      // the ray towards the nearer end of the membrane's z extent, where fewer triangles lie; a
      // triangle wholly behind the point (its padded box) cannot be crossed
      const bool up = pc.z >= Real(0);
      bool odd = false;
      columns.for_each_bin_local(m, pc, Vec3<Real>{0, 0, 0}, [&](int c) {
        const int k1 = columns.offset(c + 1);
        for (int k = columns.offset(c); k < k1; ++k) {
          const int t = columns.member(k);
          const Vec3<Real> dc = Vec3<Real>{columns.bounds(t, 0), columns.bounds(t, 1), columns.bounds(t, 2)} - pc;
          const Real ez = columns.bounds(t, 5);
          if ((math::fabs(dc.x) > columns.bounds(t, 3)) | (math::fabs(dc.y) > columns.bounds(t, 4)) |
              (up ? dc.z + ez < Real(0) : dc.z - ez > Real(0)))
            continue;
          const SweptTriangle<Real> s = columns.relative(t, dc);
          odd = odd != ray_crosses(s.a0, s.b0, s.c0, up);
        }
      });
      if (odd) return m;
    }
    return -1;
  }
};

// (Re)builds `in` for the triangles at positions x in the box of `grid` (membrane_id per vertex,
// vertex_offset: the membranes' vertex ranges), on `run` (triangle_bins.hpp).
template <class Real, class Run, class Space>
void build_mesh_inside(const Run& run, MeshInside<Real, Space>& in,
                       const Kokkos::View<int* [3], Kokkos::LayoutRight, typename Space::memory_space>& tri,
                       const Vec3View<Real, Space>& x, const View1<int, Space>& membrane_id,
                       const View1<int, Space>& vertex_offset, const Grid<Real>& grid) {
  in.tri = tri;
  const Real pad = sizeof(Real) == 4 ? Real(1e-4) : Real(1e-9);  // round-off of the column boxes
  bin_triangles(run, in.columns, tri, x, x, membrane_id, int(vertex_offset.extent(0)) - 1, box_of(grid), Real(0.5) * grid.a,
                pad, true);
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

// Tests the particles of the shifted cells within a/2 of an occupied bin of `near` (the bins at
// the end positions x1, the positions `inside` was built from) and puts back the wrong ones.
// Only the cells over each membrane's bin box (widened by 1.5 a) are visited: the work scales
// with the membranes, not with the grid. Particles that leaked deeper are found when they come
// near the membrane again.
template <class Real, class Exec>
LeakCount check_leaks(const Exec& exec, const Vec3View<Real, Exec>& x, const View1<int, Exec>& label,
                      const solvent::CellList<Exec>& cl, Vec3<Real> shift, const Grid<Real>& grid,
                      const MeshInside<Real, Exec>& inside, const TriangleBins<Real, Exec>& near, Real push) {
  const auto offset = cl.offset;
  const auto members = cl.members;
  const Grid<Real> g = grid;
  const int dims[3] = {g.nx, g.ny, g.nz};
  LeakCount out;
  for (int mb = 0; mb < near.n_membranes; ++mb) {
    // the shifted cells over membrane mb's bin box: cell k spans [k a + s, (k + 1) a + s)
    const BinGrid<Real> G = near.grid_host(mb);
    if (G.n[0] == 0) continue;
    int k0[3], nk[3];
    for (int d = 0; d < 3; ++d) {
      const Real w = G.half[d] + Real(1.5) * g.a;
      k0[d] = int(math::floor((G.c[d] - w - shift[d]) / g.a));
      const int span = int(math::floor((G.c[d] + w - shift[d]) / g.a)) - k0[d] + 1;
      nk[d] = span < dims[d] ? span : dims[d];
    }
    int64_t packed = 0;
    Kokkos::parallel_reduce(
        MPCFLOW_LABEL("coupling::check_leaks"), Kokkos::RangePolicy<Exec>(exec, 0, nk[0] * nk[1] * nk[2]),
        KOKKOS_LAMBDA(const int q, int64_t& acc) {
          const int ix = math::imod(k0[0] + q % nk[0], g.nx), iy = math::imod(k0[1] + (q / nk[0]) % nk[1], g.ny);
          const int iz = math::imod(k0[2] + q / (nk[0] * nk[1]), g.nz);
          const int c = (iz * g.ny + iy) * g.nx + ix;
          if (offset(c + 1) == offset(c)) return;
          // near: an occupied bin within a/2 of the cell (a leaked particle is within |v| h ~ 0.1 a
          // of the surface after a step)
          const Vec3<Real> centre = solvent::cell_corner(c, shift, g) + Vec3<Real>{Real(0.5) * g.a, Real(0.5) * g.a, Real(0.5) * g.a};
          bool is_near = false;
          near.for_each_bin(mb, centre, Vec3<Real>{g.a, g.a, g.a}, [&](int b) { is_near = is_near || near.occupied(b); });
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
            const Vec3<Real> one{g.a, g.a, g.a}, pl = near.local(m, p);
            near.for_each_bin_local(m, pl, one, [&](int b) {
              for (int k = near.offset(b); k < near.offset(b + 1); ++k) {
                const int t = near.member(k);
                Vec3<Real> dc;
                near.overlaps(t, pl, one, dc);
                const SweptTriangle<Real> s = near.relative(t, dc);  // at x1: a1, b1, c1
                const Vec3<Real> qt = closest_on_triangle(s.a1, s.b1, s.c1);
                const Real d2 = norm2(qt);
                if (d2 < best || (d2 == best && t < t_best)) { best = d2; t_best = t; q_best = qt; }
              }
            });
            if (t_best >= 0) {
              const SweptTriangle<Real> s = near.relative(t_best, Vec3<Real>{0, 0, 0});
              const Vec3<Real> n = cross(s.b1 - s.a1, s.c1 - s.a1);  // outward
              const Real out_push = want == m ? -push : push;      // into membrane m, or out of it
              const Vec3<Real> moved = p + q_best + (out_push / norm(n)) * n;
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
    out.wrong += int(packed >> 32);
    out.restored += int(packed & 0xffffffff);
  }
  return out;
}
}  // namespace mpcflow::coupling
