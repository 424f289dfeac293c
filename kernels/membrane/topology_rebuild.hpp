#pragma once
// Device topology of triangulated membranes, all derived from the triangle list:
//   ring:  vertex adjacency in counter-clockwise order seen from outside, kMaxRing slots per
//          vertex (deg(i) used): slot k of vertex i is neighbour ring(i, k), triangle
//          ring_tri(i, k) = (i, ring(i,k), ring(i,k+1 mod deg)) and bond ring_edge(i, k).
//          Fixed slots (not CSR) so that a bond flip patches the four rings it changes in place.
//   edges: each undirected bond once, (a, b, c, d) with triangles (a, b, c) and (b, a, d)
//          counter-clockwise, so c and d are the vertices opposite the bond; edge_tri holds
//          the two triangle ids; tri_edge(t, k) is the bond of side (corner k, corner k+1).
//
// rebuild_topology builds all of it from the triangle list (at upload; bond flips patch it in
// place, bond_flip.hpp). Deterministic for any thread count: the atomically filled
// vertex-triangle lists are only used as sets; each ring starts at its lowest triangle id and
// follows the counter-clockwise successor, and edges are numbered by an exclusive scan over
// vertices (the edges (i, j > i) of vertex i in ring order).
// Kernels and traffic (N vertices, T triangles):
//   count   one thread per triangle, 3 atomic increments
//   fill    one thread per triangle, 3 atomic fetch-adds + 3 int writes
//   order   one thread per vertex: reads its deg corner entries and their triangles (O(deg^2)
//           register work), writes deg neighbours and triangle ids
//   edges   one thread per vertex: scan of the count of neighbours j > i, then 6 ints per edge
//   ring_edge one thread per vertex: the bond ids of slots with j < i from j's ring
//   tri_edge  one thread per triangle: its three bond ids from its corners' rings
// Returns false when a ring is not a closed fan or exceeds kMaxRing (not a closed manifold).
#include "kernels/common/types.hpp"

namespace mpcflow::membrane {
// Largest coordination a ring may hold (the flip rules keep it at most max_degree < this).
constexpr int kMaxRing = 16;

template <class Space> struct MeshTopology {
  using mem = typename Space::memory_space;
  using Slots = Kokkos::View<int* [kMaxRing], Kokkos::LayoutRight, mem>;
  Kokkos::View<int* [3], Kokkos::LayoutRight, mem> triangles;
  View1<int, Space> deg;        // N
  Slots ring, ring_tri, ring_edge;  // N x kMaxRing
  Kokkos::View<int* [4], Kokkos::LayoutRight, mem> edges;
  Kokkos::View<int* [2], Kokkos::LayoutRight, mem> edge_tri;
  Kokkos::View<int* [3], Kokkos::LayoutRight, mem> tri_edge;
  View1<int, Space> corner_offset, corner_count, corner;  // rebuild scratch: N+1, N, 3T

  KOKKOS_INLINE_FUNCTION int degree(int i) const { return deg(i); }
  int n_edges() const { return int(edges.extent(0)); }
};

// Corner of triangle t that is vertex i.
template <class TV> KOKKOS_INLINE_FUNCTION int corner_of(const TV& tri, int t, int i) {
  return tri(t, 0) == i ? 0 : (tri(t, 1) == i ? 1 : 2);
}

template <class Space>
bool rebuild_topology(const Space& space, MeshTopology<Space>& topo, int n_vertices) {
  using mem = typename Space::memory_space;
  using Topo = MeshTopology<Space>;
  const int nt = int(topo.triangles.extent(0));
  if (int(topo.deg.extent(0)) != n_vertices) {
    topo.deg = View1<int, Space>("membrane::degree", n_vertices);
    topo.ring = typename Topo::Slots("membrane::ring", n_vertices);
    topo.ring_tri = typename Topo::Slots("membrane::ring_tri", n_vertices);
    topo.ring_edge = typename Topo::Slots("membrane::ring_edge", n_vertices);
    topo.edges = Kokkos::View<int* [4], Kokkos::LayoutRight, mem>("membrane::edges", 3 * nt / 2);
    topo.edge_tri = Kokkos::View<int* [2], Kokkos::LayoutRight, mem>("membrane::edge_tri", 3 * nt / 2);
    topo.tri_edge = Kokkos::View<int* [3], Kokkos::LayoutRight, mem>("membrane::tri_edge", nt);
    topo.corner_offset = View1<int, Space>("membrane::corner_offset", n_vertices + 1);
    topo.corner_count = View1<int, Space>("membrane::corner_count", n_vertices);
    topo.corner = View1<int, Space>("membrane::corner", 3 * nt);
  }
  const auto tri = topo.triangles;
  const auto deg = topo.deg;
  const auto ring = topo.ring, ring_tri = topo.ring_tri, ring_edge = topo.ring_edge;
  const auto edges = topo.edges;
  const auto edge_tri = topo.edge_tri;
  const auto tri_edge = topo.tri_edge;
  const auto offset = topo.corner_offset, count = topo.corner_count, corner = topo.corner;
  Kokkos::deep_copy(space, count, 0);

  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::topology_count"), Kokkos::RangePolicy<Space>(space, 0, nt),
                       KOKKOS_LAMBDA(int t) {
                         for (int k = 0; k < 3; ++k) Kokkos::atomic_add(&count(tri(t, k)), 1);
                       });
  Kokkos::parallel_scan(MPCFLOW_LABEL("membrane::topology_scan"), Kokkos::RangePolicy<Space>(space, 0, n_vertices + 1),
                        KOKKOS_LAMBDA(int i, int& sum, bool final) {
                          const int c = i < n_vertices ? count(i) : 0;
                          if (final) { offset(i) = sum; if (i < n_vertices) count(i) = 0; }
                          sum += c;
                        });
  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::topology_fill"), Kokkos::RangePolicy<Space>(space, 0, nt),
                       KOKKOS_LAMBDA(int t) {
                         for (int k = 0; k < 3; ++k) {
                           const int v = tri(t, k);
                           corner(offset(v) + Kokkos::atomic_fetch_add(&count(v), 1)) = 3 * t + k;
                         }
                       });
  int bad = 0;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("membrane::topology_order"), Kokkos::RangePolicy<Space>(space, 0, n_vertices),
      KOKKOS_LAMBDA(int i, int& nbad) {
        const int off = offset(i), d = offset(i + 1) - off;
        deg(i) = d;
        if (d < 3 || d > kMaxRing) { ++nbad; return; }
        int tj[kMaxRing], tk[kMaxRing], tt[kMaxRing];
        int cur = 0;
        for (int m = 0; m < d; ++m) {
          const int c = corner(off + m), t = c / 3, k = c % 3;
          tt[m] = t; tj[m] = tri(t, (k + 1) % 3); tk[m] = tri(t, (k + 2) % 3);
          if (t < tt[cur]) cur = m;
        }
        for (int m = 0; m < d; ++m) {
          ring(i, m) = tj[cur];
          ring_tri(i, m) = tt[cur];
          int next = -1;
          for (int q = 0; q < d; ++q)
            if (tj[q] == tk[cur]) next = q;
          if (next < 0 || (m + 1 < d && tj[next] == ring(i, 0))) { ++nbad; return; }
          cur = next;
        }
        if (tj[cur] != ring(i, 0)) ++nbad;  // the fan must close on its first neighbour
      },
      bad);
  if (bad) return false;
  // edge numbering: the corner offsets are reused for the per-vertex edge offsets
  Kokkos::parallel_scan(MPCFLOW_LABEL("membrane::edge_scan"), Kokkos::RangePolicy<Space>(space, 0, n_vertices + 1),
                        KOKKOS_LAMBDA(int i, int& sum, bool final) {
                          int c = 0;
                          if (i < n_vertices)
                            for (int k = 0; k < deg(i); ++k) c += ring(i, k) > i;
                          if (final) offset(i) = sum;
                          sum += c;
                        });
  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::edge_fill"), Kokkos::RangePolicy<Space>(space, 0, n_vertices),
                       KOKKOS_LAMBDA(int i) {
                         const int d = deg(i);
                         int e = offset(i);
                         for (int k = 0; k < d; ++k) {
                           const int j = ring(i, k);
                           if (j < i) continue;
                           edges(e, 0) = i;
                           edges(e, 1) = j;
                           edges(e, 2) = ring(i, (k + 1) % d);      // triangle (i, j, c)
                           edges(e, 3) = ring(i, (k + d - 1) % d);  // triangle (j, i, d)
                           edge_tri(e, 0) = ring_tri(i, k);
                           edge_tri(e, 1) = ring_tri(i, (k + d - 1) % d);
                           ring_edge(i, k) = e;
                           ++e;
                         }
                       });
  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::ring_edge"), Kokkos::RangePolicy<Space>(space, 0, n_vertices),
                       KOKKOS_LAMBDA(int i) {
                         for (int k = 0; k < deg(i); ++k) {
                           const int j = ring(i, k);
                           if (j > i) continue;
                           for (int q = 0; q < deg(j); ++q)
                             if (ring(j, q) == i) ring_edge(i, k) = ring_edge(j, q);
                         }
                       });
  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::tri_edge"), Kokkos::RangePolicy<Space>(space, 0, nt),
                       KOKKOS_LAMBDA(int t) {
                         for (int k = 0; k < 3; ++k) {
                           const int p = tri(t, k), q = tri(t, (k + 1) % 3);
                           for (int s = 0; s < deg(p); ++s)
                             if (ring(p, s) == q) tri_edge(t, k) = ring_edge(p, s);
                         }
                       });
  space.fence();
  return true;
}
}  // namespace mpcflow::membrane
