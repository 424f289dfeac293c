#pragma once
// Device topology of triangulated membranes, all derived from the triangle list:
//   ring:  CSR vertex adjacency in counter-clockwise order seen from outside; slot k of vertex
//          i is neighbour nb[k], and triangle ring_tri[k] = (i, nb[k], nb[k+1 mod deg]).
//   edges: each undirected bond once, (a, b, c, d) with triangles (a, b, c) and (b, a, d)
//          counter-clockwise, so c and d are the vertices opposite the bond; edge_tri holds
//          the two triangle ids. Edges of vertex i (as a < b) are [edge_offset[i], ..[i+1]).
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
}  // namespace mpcflow::membrane
