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
template <class Real> KOKKOS_INLINE_FUNCTION Vec3<Real> min_image(Vec3<Real> d, const Grid<Real>& g) {
  return {min_image(d.x, g.Lx()), min_image(d.y, g.Ly()), min_image(d.z, g.Lz())};
}

// A triangle's six vertex positions (start and end of the step) as offsets from a reference
// point `o`, all in one periodic image: vertex a at both times nearest o, b and c nearest a.
template <class Real> struct SweptTriangle {
  Vec3<Real> a0, b0, c0, a1, b1, c1;
};
template <class TriView, class XV, class Real>
KOKKOS_INLINE_FUNCTION SweptTriangle<Real> swept_triangle(const TriView& tri, const XV& x0, const XV& x1, int t,
                                                          Vec3<Real> o, const Grid<Real>& g) {
  const int ia = tri(t, 0), ib = tri(t, 1), ic = tri(t, 2);
  const Vec3<Real> A0 = load3(x0, ia);
  SweptTriangle<Real> s;
  s.a0 = min_image(A0 - o, g);
  s.b0 = s.a0 + min_image(load3(x0, ib) - A0, g);
  s.c0 = s.a0 + min_image(load3(x0, ic) - A0, g);
  s.a1 = s.a0 + min_image(load3(x1, ia) - A0, g);
  s.b1 = s.a0 + min_image(load3(x1, ib) - A0, g);
  s.c1 = s.a0 + min_image(load3(x1, ic) - A0, g);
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

template <class Space> struct TriangleBins {
  View1<int, Space> offset;  // [n_cells + 1]
  View1<int, Space> member;  // triangle ids grouped by bin
  View1<int, Space> cursor;  // [n_cells] count / fill scratch
  KOKKOS_INLINE_FUNCTION bool occupied(int c) const { return offset(c + 1) > offset(c); }
};

// Rebuilds the bins for triangles `tri` moving from x0 to x1 (both unwrapped or not).
template <class Real, class Space, class TriView>
void bin_triangles(const Space& space, TriangleBins<Space>& bins, const TriView& tri, const Vec3View<Real, Space>& x0,
                   const Vec3View<Real, Space>& x1, const Grid<Real>& grid) {
  const int nc = grid.n_cells(), nt = int(tri.extent(0));
  if (int(bins.offset.extent(0)) != nc + 1) {
    bins.offset = View1<int, Space>("coupling::bin_offset", nc + 1);
    bins.cursor = View1<int, Space>("coupling::bin_cursor", nc);
  }
  const auto cursor = bins.cursor;
  const auto offset = bins.offset;
  const Grid<Real> g = grid;
  Kokkos::deep_copy(space, cursor, 0);
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::bin_count"), Kokkos::RangePolicy<Space>(space, 0, nt), KOKKOS_LAMBDA(const int t) {
        const Vec3<Real> o = load3(x0, tri(t, 0));
        const Box3<Real> b = bounding_box(swept_triangle(tri, x0, x1, t, o, g));
        for_each_bin(g, o + b.lo, o + b.hi, [&](int c) { Kokkos::atomic_increment(&cursor(c)); });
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
        const Vec3<Real> o = load3(x0, tri(t, 0));
        const Box3<Real> b = bounding_box(swept_triangle(tri, x0, x1, t, o, g));
        for_each_bin(g, o + b.lo, o + b.hi, [&](int c) { member(Kokkos::atomic_fetch_add(&cursor(c), 1)) = t; });
      });
}
}  // namespace mpcflow::coupling
