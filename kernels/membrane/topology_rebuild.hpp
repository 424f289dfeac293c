#pragma once
// Device topology of triangulated membranes, all derived from the triangle list:
//   ring:  CSR vertex adjacency in counter-clockwise order seen from outside; slot k of vertex
//          i is neighbour nb[k], and triangle ring_tri[k] = (i, nb[k], nb[k+1 mod deg]).
//   edges: each undirected bond once, (a, b, c, d) with triangles (a, b, c) and (b, a, d)
//          counter-clockwise, so c and d are the vertices opposite the bond; edge_tri holds
//          the two triangle ids. Edges of vertex i (as a < b) are [edge_offset[i], ..[i+1]).
//
// rebuild_topology rebuilds the ring adjacency and the edge list from the triangle list,
// after bond flips. Deterministic for any thread count: the atomically filled vertex-triangle
// lists are only used as sets; each ring starts at its lowest triangle id and follows the
// counter-clockwise successor, and edges are numbered by an exclusive scan over vertices.
// Kernels and traffic (N vertices, T triangles):
//   count   one thread per triangle, 3 atomic increments
//   fill    one thread per triangle, 3 atomic fetch-adds + 3 int writes
//   order   one thread per vertex: reads its deg corner entries and their triangles (O(deg^2)
//           register work), writes deg neighbours and triangle ids
//   edges   one thread per vertex: scan of the count of neighbours j > i, then 6 ints per edge
// Returns false when a ring is not a closed fan or exceeds kMaxRing (not a closed manifold).
#include "kernels/common/types.hpp"

namespace mpcflow::membrane {
// Largest coordination a ring may hold (the flip rules keep it at most max_degree <= this).
constexpr int kMaxRing = 16;

template <class Space> struct MeshTopology {
  using mem = typename Space::memory_space;
  Kokkos::View<int* [3], Kokkos::LayoutRight, mem> triangles;
  View1<int, Space> ring_offset, ring, ring_tri;  // N+1, 3T, 3T
  Kokkos::View<int* [4], Kokkos::LayoutRight, mem> edges;
  Kokkos::View<int* [2], Kokkos::LayoutRight, mem> edge_tri;
  View1<int, Space> edge_offset;  // N+1
  View1<int, Space> corner_count, corner;  // rebuild scratch: N+1, 3T

  KOKKOS_INLINE_FUNCTION int degree(int i) const { return ring_offset(i + 1) - ring_offset(i); }
  int n_edges() const { return int(edges.extent(0)); }
};

template <class Space>
bool rebuild_topology(const Space& space, MeshTopology<Space>& topo, int n_vertices) {
  using mem = typename Space::memory_space;
  const int nt = int(topo.triangles.extent(0));
  if (int(topo.ring_offset.extent(0)) != n_vertices + 1) {
    topo.ring_offset = View1<int, Space>("membrane::ring_offset", n_vertices + 1);
    topo.edge_offset = View1<int, Space>("membrane::edge_offset", n_vertices + 1);
    topo.ring = View1<int, Space>("membrane::ring", 3 * nt);
    topo.ring_tri = View1<int, Space>("membrane::ring_tri", 3 * nt);
    topo.edges = Kokkos::View<int* [4], Kokkos::LayoutRight, mem>("membrane::edges", 3 * nt / 2);
    topo.edge_tri = Kokkos::View<int* [2], Kokkos::LayoutRight, mem>("membrane::edge_tri", 3 * nt / 2);
    topo.corner_count = View1<int, Space>("membrane::corner_count", n_vertices + 1);
    topo.corner = View1<int, Space>("membrane::corner", 3 * nt);
  }
  const auto tri = topo.triangles;
  const auto ring_offset = topo.ring_offset, ring = topo.ring, ring_tri = topo.ring_tri;
  const auto edge_offset = topo.edge_offset;
  const auto edges = topo.edges;
  const auto edge_tri = topo.edge_tri;
  const auto count = topo.corner_count, corner = topo.corner;
  Kokkos::deep_copy(space, count, 0);

  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::topology_count"), Kokkos::RangePolicy<Space>(space, 0, nt),
                       KOKKOS_LAMBDA(int t) {
                         for (int k = 0; k < 3; ++k) Kokkos::atomic_add(&count(tri(t, k)), 1);
                       });
  Kokkos::parallel_scan(MPCFLOW_LABEL("membrane::topology_scan"), Kokkos::RangePolicy<Space>(space, 0, n_vertices + 1),
                        KOKKOS_LAMBDA(int i, int& sum, bool final) {
                          const int c = i < n_vertices ? count(i) : 0;
                          if (final) { ring_offset(i) = sum; count(i) = 0; }
                          sum += c;
                        });
  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::topology_fill"), Kokkos::RangePolicy<Space>(space, 0, nt),
                       KOKKOS_LAMBDA(int t) {
                         for (int k = 0; k < 3; ++k) {
                           const int v = tri(t, k);
                           corner(ring_offset(v) + Kokkos::atomic_fetch_add(&count(v), 1)) = 3 * t + k;
                         }
                       });
  int bad = 0;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("membrane::topology_order"), Kokkos::RangePolicy<Space>(space, 0, n_vertices),
      KOKKOS_LAMBDA(int i, int& nbad) {
        const int off = ring_offset(i), deg = ring_offset(i + 1) - off;
        if (deg < 3 || deg > kMaxRing) { ++nbad; return; }
        int tj[kMaxRing], tk[kMaxRing], tt[kMaxRing];
        int cur = 0;
        for (int m = 0; m < deg; ++m) {
          const int c = corner(off + m), t = c / 3, k = c % 3;
          tt[m] = t; tj[m] = tri(t, (k + 1) % 3); tk[m] = tri(t, (k + 2) % 3);
          if (t < tt[cur]) cur = m;
        }
        for (int m = 0; m < deg; ++m) {
          ring(off + m) = tj[cur];
          ring_tri(off + m) = tt[cur];
          int next = -1;
          for (int q = 0; q < deg; ++q)
            if (tj[q] == tk[cur]) next = q;
          if (next < 0 || (m + 1 < deg && tj[next] == ring(off))) { ++nbad; return; }
          cur = next;
        }
        if (tj[cur] != ring(off)) ++nbad;  // the fan must close on its first neighbour
      },
      bad);
  if (bad) return false;
  Kokkos::parallel_scan(MPCFLOW_LABEL("membrane::edge_scan"), Kokkos::RangePolicy<Space>(space, 0, n_vertices + 1),
                        KOKKOS_LAMBDA(int i, int& sum, bool final) {
                          int c = 0;
                          if (i < n_vertices)
                            for (int s = ring_offset(i); s < ring_offset(i + 1); ++s) c += ring(s) > i;
                          if (final) edge_offset(i) = sum;
                          sum += c;
                        });
  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::edge_fill"), Kokkos::RangePolicy<Space>(space, 0, n_vertices),
                       KOKKOS_LAMBDA(int i) {
                         const int off = ring_offset(i), deg = ring_offset(i + 1) - off;
                         int e = edge_offset(i);
                         for (int k = 0; k < deg; ++k) {
                           const int j = ring(off + k);
                           if (j < i) continue;
                           edges(e, 0) = i;
                           edges(e, 1) = j;
                           edges(e, 2) = ring(off + (k + 1) % deg);        // triangle (i, j, c)
                           edges(e, 3) = ring(off + (k + deg - 1) % deg);  // triangle (j, i, d)
                           edge_tri(e, 0) = ring_tri(off + k);
                           edge_tri(e, 1) = ring_tri(off + (k + deg - 1) % deg);
                           ++e;
                         }
                       });
  space.fence();
  return true;
}
}  // namespace mpcflow::membrane
