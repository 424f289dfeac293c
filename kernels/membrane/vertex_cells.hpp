#pragma once
// Spatial hash of membrane vertices for the excluded-volume search: cubic cells of size h
// (>= the repulsion cutoff), cell (ix, iy, iz) -> bucket hash(ix, iy, iz) & (M - 1) with M a
// power of two >= 2N. No bounding box is needed, and a hash collision only adds candidates
// that the distance test rejects. Members of a bucket are sorted by vertex id, so the force
// sums over them are in a fixed order on every backend.
// Kernels (N vertices, M buckets): count (one thread per vertex, 1 atomic), scan over M,
// fill (one thread per vertex, 1 atomic fetch-add, 1 int write), sort (one thread per bucket,
// insertion sort of its few members).
#include "kernels/common/types.hpp"

namespace mpcflow::membrane {
template <class Real, class Space> struct VertexCells {
  View1<int, Space> offset, member, cursor;
  Real h = Real(1);
  int mask = 0;

  KOKKOS_INLINE_FUNCTION int cell_coord(Real x) const { return int(math::floor(x / h)); }
  KOKKOS_INLINE_FUNCTION int bucket(int ix, int iy, int iz) const {
    const unsigned k = unsigned(ix) * 73856093u ^ unsigned(iy) * 19349663u ^ unsigned(iz) * 83492791u;
    return int(k & unsigned(mask));
  }
};

template <class Real, class Space>
void build_vertex_cells(const Space& space, VertexCells<Real, Space>& cells, const Vec3View<Real, Space>& x, Real h) {
  const int n = int(x.extent(0));
  int m = 2;
  while (m < 2 * n) m *= 2;
  if (int(cells.offset.extent(0)) != m + 1) {
    cells.offset = View1<int, Space>("membrane::cell_offset", m + 1);
    cells.cursor = View1<int, Space>("membrane::cell_cursor", m);
  }
  if (int(cells.member.extent(0)) != n) cells.member = View1<int, Space>("membrane::cell_member", n);
  cells.h = h;
  cells.mask = m - 1;
  const auto c = cells;
  Kokkos::deep_copy(space, c.cursor, 0);
  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::cells_count"), Kokkos::RangePolicy<Space>(space, 0, n),
                       KOKKOS_LAMBDA(int i) {
                         const int b = c.bucket(c.cell_coord(x(i, 0)), c.cell_coord(x(i, 1)), c.cell_coord(x(i, 2)));
                         Kokkos::atomic_add(&c.cursor(b), 1);
                       });
  Kokkos::parallel_scan(MPCFLOW_LABEL("membrane::cells_scan"), Kokkos::RangePolicy<Space>(space, 0, m + 1),
                        KOKKOS_LAMBDA(int b, int& sum, bool final) {
                          const int k = b < m ? c.cursor(b) : 0;
                          if (final) { c.offset(b) = sum; if (b < m) c.cursor(b) = 0; }
                          sum += k;
                        });
  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::cells_fill"), Kokkos::RangePolicy<Space>(space, 0, n),
                       KOKKOS_LAMBDA(int i) {
                         const int b = c.bucket(c.cell_coord(x(i, 0)), c.cell_coord(x(i, 1)), c.cell_coord(x(i, 2)));
                         c.member(c.offset(b) + Kokkos::atomic_fetch_add(&c.cursor(b), 1)) = i;
                       });
  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::cells_sort"), Kokkos::RangePolicy<Space>(space, 0, m),
                       KOKKOS_LAMBDA(int b) {
                         for (int s = c.offset(b) + 1; s < c.offset(b + 1); ++s) {
                           const int v = c.member(s);
                           int q = s - 1;
                           for (; q >= c.offset(b) && c.member(q) > v; --q) c.member(q + 1) = c.member(q);
                           c.member(q + 1) = v;
                         }
                       });
}

// Calls f(j) for every vertex j != i in the 27 cells around x_i, each once: a bucket may hold
// vertices of other cells (hash collisions) and may be reached from two of the 27 cells, so a
// member is taken only when its own cell is the cell being visited.
template <class Real, class Space, class XV, class F>
KOKKOS_INLINE_FUNCTION void for_each_nearby(const VertexCells<Real, Space>& c, const XV& x, Vec3<Real> xi, int i,
                                            F&& f) {
  const int cx = c.cell_coord(xi.x), cy = c.cell_coord(xi.y), cz = c.cell_coord(xi.z);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const int b = c.bucket(cx + dx, cy + dy, cz + dz);
        for (int s = c.offset(b); s < c.offset(b + 1); ++s) {
          const int j = c.member(s);
          if (j == i || c.cell_coord(x(j, 0)) != cx + dx || c.cell_coord(x(j, 1)) != cy + dy ||
              c.cell_coord(x(j, 2)) != cz + dz)
            continue;
          f(j);
        }
      }
}
}  // namespace mpcflow::membrane
