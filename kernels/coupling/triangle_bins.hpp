#pragma once
// Triangles binned into the unshifted cells of the collision grid by the bounding box they sweep
// during one step (the six positions of their vertices at the start, x0, and at the end, x1: a
// triangle whose vertices move linearly stays inside their convex hull). A particle path that
// meets the triangle lies in the box, so the bounce-back only tests the triangles of the bins its
// own path's box covers (no all-pairs search). Periodic box: each triangle is unwrapped about its
// vertex a (minimum image), so a triangle across z = 0 / Lz is one box whose bin indices wrap;
// membrane positions need not be wrapped into the box.
// Kernels (T triangles, C cells): zero (C), count (one thread per triangle, one atomic per bin it
// covers, ~8), scan (C + 1), fill (one thread per triangle, atomic cursor). The order of the
// triangles inside a bin is not fixed, and nothing depends on it: every user takes a minimum
// with a total order (time, triangle id) or a count.
#include "kernels/common/types.hpp"

namespace mpcflow::coupling {
// x - L round(x / L): the periodic image of a difference nearest zero.
template <class Real> KOKKOS_INLINE_FUNCTION Real min_image(Real x, Real L) {
  return x - L * math::floor(x / L + Real(0.5));
}
template <class Real> KOKKOS_INLINE_FUNCTION Vec3<Real> min_image(Vec3<Real> d, Vec3<Real> L) {
  return {min_image(d.x, L.x), min_image(d.y, L.y), min_image(d.z, L.z)};
}
template <class Real> KOKKOS_INLINE_FUNCTION Vec3<Real> box_of(const Grid<Real>& g) { return {g.Lx(), g.Ly(), g.Lz()}; }

// A triangle's six vertex positions (start and end of the step) as offsets from a reference
// point `o`, all in one periodic image of the box L: vertex a at the start nearest o, the
// other five nearest it.
template <class Real> struct SweptTriangle {
  Vec3<Real> a0, b0, c0, a1, b1, c1;
};
template <class TriView, class XV, class Real>
KOKKOS_INLINE_FUNCTION SweptTriangle<Real> swept_triangle(const TriView& tri, const XV& x0, const XV& x1, int t,
                                                          Vec3<Real> o, Vec3<Real> L) {
  const int ia = tri(t, 0), ib = tri(t, 1), ic = tri(t, 2);
  const Vec3<Real> A0 = load3(x0, ia);
  SweptTriangle<Real> s;
  s.a0 = min_image(A0 - o, L);
  s.b0 = s.a0 + min_image(load3(x0, ib) - A0, L);
  s.c0 = s.a0 + min_image(load3(x0, ic) - A0, L);
  s.a1 = s.a0 + min_image(load3(x1, ia) - A0, L);
  s.b1 = s.a0 + min_image(load3(x1, ib) - A0, L);
  s.c1 = s.a0 + min_image(load3(x1, ic) - A0, L);
  return s;
}

template <class Real> struct Box3 {
  Vec3<Real> lo, hi;
};
template <class Real> KOKKOS_INLINE_FUNCTION Box3<Real> bounding_box(const SweptTriangle<Real>& s) {
  const Vec3<Real> p[6] = {s.a0, s.b0, s.c0, s.a1, s.b1, s.c1};
  Box3<Real> b{p[0], p[0]};
  for (int k = 1; k < 6; ++k)
    for (int d = 0; d < 3; ++d) {
      b.lo[d] = math::min(b.lo[d], p[k][d]);
      b.hi[d] = math::max(b.hi[d], p[k][d]);
    }
  return b;
}

// Calls f(bin) for every unshifted cell that the box [lo, hi] (absolute, possibly outside
// [0, L)) overlaps, each cell once (a range is clipped to the grid's extent).
template <class Real, class F>
KOKKOS_INLINE_FUNCTION void for_each_bin(const Grid<Real>& g, Vec3<Real> lo, Vec3<Real> hi, F&& f) {
  const Real inv = Real(1) / g.a;
  int i0[3], n[3];
  const int dims[3] = {g.nx, g.ny, g.nz};
  for (int d = 0; d < 3; ++d) {
    i0[d] = int(math::floor(lo[d] * inv));
    const int span = int(math::floor(hi[d] * inv)) - i0[d] + 1;
    n[d] = span < dims[d] ? span : dims[d];
  }
  for (int kz = 0; kz < n[2]; ++kz)
    for (int ky = 0; ky < n[1]; ++ky)
      for (int kx = 0; kx < n[0]; ++kx)
        f((math::imod(i0[2] + kz, g.nz) * g.ny + math::imod(i0[1] + ky, g.ny)) * g.nx + math::imod(i0[0] + kx, g.nx));
}

// Bins plus each triangle's swept geometry in one periodic image, computed once per build:
// centre c and half extent e of its box, and its six vertex positions (a0, b0, c0, a1, b1, c1)
// as offsets from c, so a user needs one min-image of c per triangle instead of six gathers.
template <class Real, class Space> struct TriangleBins {
  using mem = typename Space::memory_space;
  View1<int, Space> offset;  // [n_cells + 1]
  View1<int, Space> member;  // triangle ids grouped by bin
  View1<int, Space> cursor;  // [n_cells] count / fill scratch
  Kokkos::View<Real* [6], Kokkos::LayoutRight, mem> bounds;  // c, e
  Kokkos::View<Real* [18], Kokkos::LayoutRight, mem> shape;  // vertex offsets from c
  Vec3<Real> L{0, 0, 0};  // the periodic box

  KOKKOS_INLINE_FUNCTION bool occupied(int c) const { return offset(c + 1) > offset(c); }
  // Whether triangle t's box meets the box of centre m, half extent h (any image); dc is then
  // the triangle's centre relative to m, in the image nearest it.
  KOKKOS_INLINE_FUNCTION bool overlaps(int t, Vec3<Real> m, Vec3<Real> h, Vec3<Real>& dc) const {
    dc = min_image(Vec3<Real>{bounds(t, 0), bounds(t, 1), bounds(t, 2)} - m, L);
    return math::fabs(dc.x) <= bounds(t, 3) + h.x && math::fabs(dc.y) <= bounds(t, 4) + h.y &&
           math::fabs(dc.z) <= bounds(t, 5) + h.z;
  }
  // The triangle's vertices as offsets from a point o, given its centre relative to o.
  KOKKOS_INLINE_FUNCTION SweptTriangle<Real> relative(int t, Vec3<Real> c_rel) const {
    auto at = [&](int k) { return c_rel + Vec3<Real>{shape(t, 3 * k), shape(t, 3 * k + 1), shape(t, 3 * k + 2)}; };
    return {at(0), at(1), at(2), at(3), at(4), at(5)};
  }
};

// Rebuilds the bins for triangles `tri` moving from x0 to x1 (both unwrapped or not) in the
// periodic box L. The bins are the cells of `grid`; a grid with nz = 1 gives columns along z
// (every z maps to the one layer), as the point-in-mesh test uses.
template <class Real, class Space, class TriView>
void bin_triangles(const Space& space, TriangleBins<Real, Space>& bins, const TriView& tri,
                   const Vec3View<Real, Space>& x0, const Vec3View<Real, Space>& x1, const Grid<Real>& grid,
                   Vec3<Real> L) {
  const int nc = grid.n_cells(), nt = int(tri.extent(0));
  if (int(bins.offset.extent(0)) != nc + 1) {
    bins.offset = View1<int, Space>("coupling::bin_offset", nc + 1);
    bins.cursor = View1<int, Space>("coupling::bin_cursor", nc);
  }
  if (int(bins.bounds.extent(0)) != nt) {
    bins.bounds = decltype(bins.bounds)("coupling::bin_bounds", nt);
    bins.shape = decltype(bins.shape)("coupling::bin_shape", nt);
  }
  bins.L = L;
  const auto cursor = bins.cursor;
  const auto offset = bins.offset;
  const auto bounds = bins.bounds;
  const auto shape = bins.shape;
  const Grid<Real> g = grid;
  Kokkos::deep_copy(space, cursor, 0);
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::bin_count"), Kokkos::RangePolicy<Space>(space, 0, nt), KOKKOS_LAMBDA(const int t) {
        const Vec3<Real> o = load3(x0, tri(t, 0));
        const SweptTriangle<Real> st = swept_triangle(tri, x0, x1, t, o, L);
        const Box3<Real> b = bounding_box(st);
        const Vec3<Real> c = Real(0.5) * (b.lo + b.hi), e = Real(0.5) * (b.hi - b.lo), cc = o + c;
        const Vec3<Real> p[6] = {st.a0, st.b0, st.c0, st.a1, st.b1, st.c1};
        for (int d = 0; d < 3; ++d) {
          bounds(t, d) = cc[d];
          bounds(t, 3 + d) = e[d];
        }
        for (int k = 0; k < 6; ++k)
          for (int d = 0; d < 3; ++d) shape(t, 3 * k + d) = p[k][d] - c[d];
        // the fill pass recomputes the bins from the stored bounds: the same arithmetic
        for_each_bin(g, cc - e, cc + e, [&](int cell) { Kokkos::atomic_increment(&cursor(cell)); });
      });
  int total = 0;
  Kokkos::parallel_scan(
      MPCFLOW_LABEL("coupling::bin_scan"), Kokkos::RangePolicy<Space>(space, 0, nc + 1),
      KOKKOS_LAMBDA(const int c, int& sum, const bool final) {
        const int k = c < nc ? cursor(c) : 0;
        if (final) {
          offset(c) = sum;
          if (c < nc) cursor(c) = sum;
        }
        sum += k;
      },
      total);
  if (int(bins.member.extent(0)) < total) bins.member = View1<int, Space>("coupling::bin_member", total + total / 4 + 16);
  const auto member = bins.member;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::bin_fill"), Kokkos::RangePolicy<Space>(space, 0, nt), KOKKOS_LAMBDA(const int t) {
        const Vec3<Real> c{bounds(t, 0), bounds(t, 1), bounds(t, 2)}, e{bounds(t, 3), bounds(t, 4), bounds(t, 5)};
        for_each_bin(g, c - e, c + e, [&](int cell) { member(Kokkos::atomic_fetch_add(&cursor(cell), 1)) = t; });
      });
}
}  // namespace mpcflow::coupling
