#pragma once
// Triangles binned by the bounding box they sweep during one step (the six positions of their
// vertices at the start, x0, and at the end, x1: a triangle whose vertices move linearly stays
// inside their convex hull). A particle path that meets the triangle lies in the box, so the
// bounce-back only tests the triangles of the bins its own path's box covers (no all-pairs
// search).
// The bins are local to each membrane: a box of n0 x n1 x n2 bins of side b (nominally a/2)
// around the union of its triangles' boxes, so the build and the bins' memory scale with the
// membrane, not with the collision grid (no O(n_cells) pass per step), and a particle far from
// every membrane is rejected by one box test per membrane without touching a bin. A membrane's
// coordinates are continuous (a membrane is never cut by the periodic boundary; it need not lie
// in the box); a point is looked up in its image nearest the
// bin box's centre, unambiguous while the box extends less than half the periodic box along each
// axis (checked at the build: a larger membrane stops the run). Column bins (nz = 1, z ignored)
// serve the point-in-mesh test.
// Per triangle the build also keeps its plane at x1 (unit normal) and the slab of that normal's
// offsets that its six swept vertex positions span: the moving triangle never leaves the slab,
// so a path whose ends are both on one side of the slab (beyond a pad) cannot meet it; two dot
// products reject most candidates before the crossing cubic (moving_triangle.hpp).
// Kernels (T triangles, B bins of all membranes): geometry (one thread per triangle), boxes (one
// work item for all membranes, in triangle order: deterministic), zero (B), count (one thread
// per triangle, one increment per bin it covers, ~20; atomic unless run serially), scan (B + 1),
// fill (one thread per triangle, cursor as the count). The order of the triangles inside a bin is not fixed, and nothing depends on
// it: every user takes a minimum with a total order (time, triangle id) or a count or a parity.
#include <stdexcept>
#include <string>
#include <type_traits>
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
// The same with the box's inverse precomputed (a product instead of a division): bitwise the
// same result except where x / L + 1/2 is within an ulp of an integer (|x| = L/2, either image).
template <class Real> KOKKOS_INLINE_FUNCTION Vec3<Real> min_image(Vec3<Real> d, Vec3<Real> L, Vec3<Real> inv_L) {
  return {d.x - L.x * math::floor(d.x * inv_L.x + Real(0.5)), d.y - L.y * math::floor(d.y * inv_L.y + Real(0.5)),
          d.z - L.z * math::floor(d.z * inv_L.z + Real(0.5))};
}

// A triangle's six vertex positions (start and end of the step) as offsets from a reference
// point `o`, all in one periodic image of the box L (inv_L = 1 / L: products, not 18 divisions
// per triangle): vertex a at the start nearest o, the other five nearest it.
template <class Real> struct SweptTriangle {
  Vec3<Real> a0, b0, c0, a1, b1, c1;
};
template <class TriView, class XV, class Real>
KOKKOS_INLINE_FUNCTION SweptTriangle<Real> swept_triangle(const TriView& tri, const XV& x0, const XV& x1, int t,
                                                          Vec3<Real> o, Vec3<Real> L, Vec3<Real> inv_L) {
  const int ia = tri(t, 0), ib = tri(t, 1), ic = tri(t, 2);
  const Vec3<Real> A0 = load3(x0, ia);
  SweptTriangle<Real> s;
  s.a0 = min_image(A0 - o, L, inv_L);
  s.b0 = s.a0 + min_image(load3(x0, ib) - A0, L, inv_L);
  s.c0 = s.a0 + min_image(load3(x0, ic) - A0, L, inv_L);
  s.a1 = s.a0 + min_image(load3(x1, ia) - A0, L, inv_L);
  s.b1 = s.a0 + min_image(load3(x1, ib) - A0, L, inv_L);
  s.c1 = s.a0 + min_image(load3(x1, ic) - A0, L, inv_L);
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

// One membrane's bin box: centre c (in the membrane's image), half extent (n b / 2), bins of
// side 1 / inv_b, n[0..2] bins per axis (n[2] = 1 for columns, whose half[2] is then the half z
// extent of the triangles' boxes), the first bin's index base.
template <class Real> struct BinGrid {
  Vec3<Real> c, half;
  Real inv_b;
  int n[3];
  int base;
};

// Bins plus each triangle's swept geometry in one periodic image, computed once per build:
// centre c of its box relative to its membrane's bin-box centre (a user takes one min-image of
// its point per membrane, local(), and none per triangle), half extent e, its six vertex
// positions (a0, b0, c0, a1, b1, c1) as offsets from c, and its plane slab.
template <class Real, class Space> struct TriangleBins {
  using mem = typename Space::memory_space;
  Kokkos::View<BinGrid<Real>*, mem> grid;    // per membrane
  typename Kokkos::View<BinGrid<Real>*, mem>::HostMirror grid_host;
  View1<int, Space> offset;  // [bins + 1]
  View1<int, Space> member;  // triangle ids grouped by bin
  View1<int, Space> cursor;  // [bins] count / fill scratch
  View1<int, Space> tri_membrane;                            // per triangle
  Kokkos::View<Real* [6], Kokkos::LayoutRight, mem> bounds;  // c (local), e
  Kokkos::View<Real* [18], Kokkos::LayoutRight, mem> shape;  // vertex offsets from c
  Kokkos::View<Real* [5], Kokkos::LayoutRight, mem> plane;   // unit normal at x1, slab lo, hi (offsets from c)
  Kokkos::View<int, mem> total{"coupling::bin_total"};
  Vec3<Real> L{0, 0, 0}, inv_L{0, 0, 0};  // the periodic box
  int n_membranes = 0;
  bool columns = false;

  KOKKOS_INLINE_FUNCTION bool occupied(int b) const { return offset(b + 1) > offset(b); }
  // Point p (any image) relative to membrane m's bin-box centre, in the image nearest it.
  KOKKOS_FORCEINLINE_FUNCTION Vec3<Real> local(int m, Vec3<Real> p) const { return min_image(p - grid(m).c, L, inv_L); }
  // Calls f(bin) for every bin of membrane m that the box of centre p, half extent h (any
  // image) overlaps; columns: the z extent is ignored.
  template <class F> KOKKOS_INLINE_FUNCTION void for_each_bin(int m, Vec3<Real> p, Vec3<Real> h, F&& f) const {
    for_each_bin_local(m, local(m, p), h, f);
  }
  // The same for a centre q relative to the bin-box centre (local()).
  template <class F> KOKKOS_INLINE_FUNCTION void for_each_bin_local(int m, Vec3<Real> q, Vec3<Real> h, F&& f) const {
    const BinGrid<Real>& G = grid(m);
    const Vec3<Real> rel = q + G.half;
    int k0[3], k1[3];
    const int dims = columns ? 2 : 3;
    for (int d = 0; d < dims; ++d) {
      const Real lo = (rel[d] - h[d]) * G.inv_b, hi = (rel[d] + h[d]) * G.inv_b;
      if (hi < Real(0) || lo >= Real(G.n[d])) return;
      k0[d] = lo > Real(0) ? int(lo) : 0;
      k1[d] = hi < Real(G.n[d] - 1) ? int(hi) : G.n[d] - 1;
    }
    if (columns) k0[2] = k1[2] = 0;
    for (int kz = k0[2]; kz <= k1[2]; ++kz)
      for (int ky = k0[1]; ky <= k1[1]; ++ky)
        for (int kx = k0[0]; kx <= k1[0]; ++kx) f(G.base + (kz * G.n[1] + ky) * G.n[0] + kx);
  }
  // Whether the box of centre p, half extent h meets membrane m's bin box (z first: along the
  // capillary most particles are rejected there).
  KOKKOS_FORCEINLINE_FUNCTION bool meets_box(int m, Vec3<Real> p, Vec3<Real> h) const {
    const BinGrid<Real>& G = grid(m);
    for (int d = columns ? 1 : 2; d >= 0; --d) {
      const Real x = p[d] - G.c[d];
      if (math::fabs(x - L[d] * math::floor(x * inv_L[d] + Real(0.5))) > G.half[d] + h[d]) return false;
    }
    return true;
  }
  // Whether the box of centre p, half extent h touches an occupied bin of any membrane.
  KOKKOS_FORCEINLINE_FUNCTION bool near(Vec3<Real> p, Vec3<Real> h) const {
    bool any = false;
    for (int m = 0; m < n_membranes && !any; ++m)
      if (meets_box(m, p, h)) for_each_bin(m, p, h, [&](int b) { any = any || occupied(b); });
    return any;
  }
  // Whether triangle t's box meets the box of centre q (relative to the bin-box centre of t's
  // membrane, local()), half extent h; dc is then the triangle's centre relative to q. One
  // branch for the three axes: about one candidate in five passes, so a branch per axis mispredicts.
  KOKKOS_FORCEINLINE_FUNCTION bool overlaps(int t, Vec3<Real> q, Vec3<Real> h, Vec3<Real>& dc) const {
    dc = Vec3<Real>{bounds(t, 0), bounds(t, 1), bounds(t, 2)} - q;
    return (math::fabs(dc.x) <= bounds(t, 3) + h.x) & (math::fabs(dc.y) <= bounds(t, 4) + h.y) &
           (math::fabs(dc.z) <= bounds(t, 5) + h.z);
  }
  // Whether the segment from p to q (offsets from triangle t's centre) may meet the triangle's
  // swept slab widened by pad on each side.
  KOKKOS_INLINE_FUNCTION bool in_slab(int t, Vec3<Real> p, Vec3<Real> q, Real pad) const {
    const Vec3<Real> n{plane(t, 0), plane(t, 1), plane(t, 2)};
    const Real ep = dot(n, p), eq = dot(n, q);
    return !((ep < plane(t, 3) - pad && eq < plane(t, 3) - pad) || (ep > plane(t, 4) + pad && eq > plane(t, 4) + pad));
  }
  // The triangle's vertices as offsets from a point o, given its centre relative to o.
  KOKKOS_INLINE_FUNCTION SweptTriangle<Real> relative(int t, Vec3<Real> c_rel) const {
    auto at = [&](int k) { return c_rel + Vec3<Real>{shape(t, 3 * k), shape(t, 3 * k + 1), shape(t, 3 * k + 2)}; };
    return {at(0), at(1), at(2), at(3), at(4), at(5)};
  }
};

// Rebuilds the bins for triangles `tri` moving from x0 to x1 (both unwrapped or not) in the
// periodic box L: bins of side `bin` (enlarged for a membrane whose box would need more than
// 32 bins per triangle), each triangle's box padded by `pad` (the round-off of the boxes), column
// bins if `columns`. membrane_id: per vertex, n_membranes of them (at most 64). Runs on `run`, an
// execution space that can access Space's memory (the pipeline passes a serial one on a host:
// a few thousand items do not pay for a fork and join). The number of bins and entries is read
// back by the host (a fence on a device).
template <class Real, class Run, class Space, class TriView>
void bin_triangles(const Run& run, TriangleBins<Real, Space>& bins, const TriView& tri, const Vec3View<Real, Space>& x0,
                   const Vec3View<Real, Space>& x1, const View1<int, Space>& membrane_id, int n_membranes, Vec3<Real> L,
                   Real bin, Real pad, bool columns) {
  using mem = typename Space::memory_space;
  static_assert(Kokkos::SpaceAccessibility<Run, mem>::accessible, "bin_triangles: the run space cannot access the bins");
  const int nt = int(tri.extent(0)), nm = n_membranes;
  if (nm > 64) throw std::runtime_error("bin_triangles: " + std::to_string(nm) + " membranes, at most 64 supported");
  if (int(bins.bounds.extent(0)) != nt) {
    bins.bounds = decltype(bins.bounds)("coupling::bin_bounds", nt);
    bins.shape = decltype(bins.shape)("coupling::bin_shape", nt);
    bins.plane = decltype(bins.plane)("coupling::bin_plane", nt);
    bins.tri_membrane = View1<int, Space>("coupling::bin_tri_membrane", nt);
  }
  if (int(bins.grid.extent(0)) != nm) {
    bins.grid = decltype(bins.grid)("coupling::bin_grid", nm);
    bins.grid_host = Kokkos::create_mirror_view(bins.grid);
  }
  bins.L = L;
  bins.inv_L = {Real(1) / L.x, Real(1) / L.y, Real(1) / L.z};
  bins.n_membranes = nm;
  bins.columns = columns;
  const auto bounds = bins.bounds;
  const auto shape = bins.shape;
  const auto plane = bins.plane;
  const auto tmem = bins.tri_membrane;
  const auto grid = bins.grid;
  const auto total = bins.total;
  const Vec3<Real> inv_L = bins.inv_L;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::bin_geometry"), Kokkos::RangePolicy<Run>(run, 0, nt), KOKKOS_LAMBDA(const int t) {
        const Vec3<Real> o = load3(x0, tri(t, 0));
        const SweptTriangle<Real> st = swept_triangle(tri, x0, x1, t, o, L, inv_L);
        const Box3<Real> b = bounding_box(st);
        const Vec3<Real> c = Real(0.5) * (b.lo + b.hi), e = Real(0.5) * (b.hi - b.lo), cc = o + c;
        const Vec3<Real> p[6] = {st.a0, st.b0, st.c0, st.a1, st.b1, st.c1};
        for (int d = 0; d < 3; ++d) {
          bounds(t, d) = cc[d];
          bounds(t, 3 + d) = e[d] + pad;
        }
        for (int k = 0; k < 6; ++k)
          for (int d = 0; d < 3; ++d) shape(t, 3 * k + d) = p[k][d] - c[d];
        Vec3<Real> n = cross(st.b1 - st.a1, st.c1 - st.a1);
        const Real len = norm(n);
        Real lo = Real(-1e30), hi = Real(1e30);  // a degenerate triangle: never rejected
        if (len > Real(0)) {
          n = (Real(1) / len) * n;
          lo = hi = dot(n, p[0] - c);
          for (int k = 1; k < 6; ++k) {
            const Real s = dot(n, p[k] - c);
            lo = math::min(lo, s);
            hi = math::max(hi, s);
          }
        }
        plane(t, 0) = n.x;
        plane(t, 1) = n.y;
        plane(t, 2) = n.z;
        plane(t, 3) = lo;
        plane(t, 4) = hi;
        tmem(t) = membrane_id(tri(t, 0));
      });
  // each membrane's box: the union of its triangles' boxes (a membrane's coordinates are
  // continuous, so its triangles' boxes are in one image; relative to its first triangle's)
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::bin_boxes"), Kokkos::RangePolicy<Run>(run, 0, 1), KOKKOS_LAMBDA(const int) {
        constexpr int kMax = 64;
        Vec3<Real> ref[kMax], lo[kMax], hi[kMax];
        int count[kMax];
        for (int m = 0; m < nm && m < kMax; ++m) count[m] = 0;
        for (int t = 0; t < nt; ++t) {
          const int m = tmem(t);
          const Vec3<Real> cc{bounds(t, 0), bounds(t, 1), bounds(t, 2)}, e{bounds(t, 3), bounds(t, 4), bounds(t, 5)};
          if (count[m]++ == 0) {
            ref[m] = cc;
            lo[m] = -e;
            hi[m] = e;
            continue;
          }
          const Vec3<Real> r = cc - ref[m];
          for (int d = 0; d < 3; ++d) {
            lo[m][d] = math::min(lo[m][d], r[d] - e[d]);
            hi[m][d] = math::max(hi[m][d], r[d] + e[d]);
          }
        }
        int base = 0;
        for (int m = 0; m < nm; ++m) {
          BinGrid<Real> G;
          G.base = base;
          if (count[m] == 0) {
            G.c = G.half = Vec3<Real>{0, 0, 0};
            G.inv_b = Real(1);
            G.n[0] = G.n[1] = G.n[2] = 0;
            grid(m) = G;
            continue;
          }
          Real b = bin;
          const Vec3<Real> ext = hi[m] - lo[m];
          for (;;) {
            for (int d = 0; d < 3; ++d) G.n[d] = 1 + int(ext[d] / b);
            if (columns) G.n[2] = 1;
            if (double(G.n[0]) * G.n[1] * G.n[2] <= 32.0 * count[m] + 64) break;
            b *= Real(1.25);
          }
          G.inv_b = Real(1) / b;
          for (int d = 0; d < 3; ++d) G.half[d] = Real(0.5) * b * Real(G.n[d]);
          if (columns) G.half[2] = Real(0.5) * ext[2];  // columns: the membrane's z extent (see BinGrid)
          G.c = ref[m] + Real(0.5) * (lo[m] + hi[m]);
          grid(m) = G;
          base += G.n[0] * G.n[1] * G.n[2];
        }
        total() = base;
      });
  Kokkos::deep_copy(bins.grid_host, grid);
  int n_bins = 0;
  Kokkos::deep_copy(n_bins, total);
  for (int m = 0; m < nm; ++m)
    for (int d = 0; d < (columns ? 2 : 3); ++d)
      if (2 * bins.grid_host(m).half[d] >= L[d])
        throw std::runtime_error("membrane " + std::to_string(m) + " spans " + std::to_string(2 * double(bins.grid_host(m).half[d])) +
                                 " along axis " + std::to_string(d) + ", not less than the periodic box (" +
                                 std::to_string(double(L[d])) + "): make the box larger than twice the cell");
  if (int(bins.offset.extent(0)) < n_bins + 1) {
    bins.offset = View1<int, Space>("coupling::bin_offset", n_bins + n_bins / 4 + 1);
    bins.cursor = View1<int, Space>("coupling::bin_cursor", n_bins + n_bins / 4 + 1);
  }
  const auto cursor = bins.cursor;
  const auto offset = bins.offset;
  const TriangleBins<Real, Space> B = bins;
  // On Serial (one thread) no atomics are needed. nvcc's extended lambdas cannot first-capture a
  // variable inside an if constexpr: the condition names a type, the views are bound before it.
  using OneThread = std::is_same<Run, Kokkos::Serial>;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::bin_zero"), Kokkos::RangePolicy<Run>(run, 0, n_bins), KOKKOS_LAMBDA(const int k) { cursor(k) = 0; });
  // count: the centres made local first (a membrane's coordinates are continuous and its box
  // is shorter than half the periodic box, so this difference is the min-image one bit for bit)
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::bin_count"), Kokkos::RangePolicy<Run>(run, 0, nt), KOKKOS_LAMBDA(const int t) {
        const Vec3<Real> gc = grid(tmem(t)).c;
        for (int d = 0; d < 3; ++d) bounds(t, d) -= gc[d];
        const Vec3<Real> c{bounds(t, 0), bounds(t, 1), bounds(t, 2)}, e{bounds(t, 3), bounds(t, 4), bounds(t, 5)};
        B.for_each_bin_local(tmem(t), c, e, [&](int k) {
          int& n = cursor(k);
          if constexpr (OneThread::value) ++n;
          else Kokkos::atomic_increment(&n);
        });
      });
  int entries = 0;
  Kokkos::parallel_scan(
      MPCFLOW_LABEL("coupling::bin_scan"), Kokkos::RangePolicy<Run>(run, 0, n_bins + 1),
      KOKKOS_LAMBDA(const int k, int& sum, const bool final) {
        const int n = k < n_bins ? cursor(k) : 0;
        if (final) {
          offset(k) = sum;
          if (k < n_bins) cursor(k) = sum;
        }
        sum += n;
      },
      entries);
  if (int(bins.member.extent(0)) < entries) bins.member = View1<int, Space>("coupling::bin_member", entries + entries / 4 + 16);
  const auto member = bins.member;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::bin_fill"), Kokkos::RangePolicy<Run>(run, 0, nt), KOKKOS_LAMBDA(const int t) {
        const Vec3<Real> c{bounds(t, 0), bounds(t, 1), bounds(t, 2)}, e{bounds(t, 3), bounds(t, 4), bounds(t, 5)};
        B.for_each_bin_local(tmem(t), c, e, [&](int k) {
          int& next = cursor(k);
          int at;
          if constexpr (OneThread::value) at = next++;
          else at = Kokkos::atomic_fetch_add(&next, 1);
          member(at) = t;
        });
      });
}
}  // namespace mpcflow::coupling
