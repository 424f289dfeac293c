#pragma once
// Serial twin of kernels/coupling/triangle_bins.hpp: per-membrane bins of the triangles' swept
// boxes, built with plain loops over std::vector in the kernel's arithmetic (same operations in
// the same order, so the geometry is bitwise the kernel's and the bins' contents equal), written
// from docs/physics.md §7 independently of kernels/.
#include <array>
#include <vector>

namespace mpcflow::reference {
template <class Real> struct TriangleBinsReference {
  struct MembraneGrid {
    std::array<Real, 3> c{}, half{};  // centre of the bin box, half its extent
    Real inv_b = 1;                   // 1 / bin side
    std::array<int, 3> n{};           // bins per axis (n[2] = 1 for columns)
    int base = 0;                     // index of the membrane's first bin
  };
  std::vector<MembraneGrid> grid;            // per membrane
  std::vector<std::vector<int>> bins;        // triangles of each bin, ascending
  std::vector<int> tri_membrane;             // per triangle
  std::vector<std::array<Real, 6>> bounds;   // box centre relative to the membrane's grid c, half extent + pad
  std::vector<std::array<Real, 18>> shape;   // a0, b0, c0, a1, b1, c1 as offsets from the box centre
  std::vector<std::array<Real, 5>> plane;    // unit normal at x1, slab lo, hi
};

// Triangle t's six vertex positions in one image (vertex a at the start as the origin, the rest
// nearest it), their box padded by pad, its plane slab; each membrane's box (union of its
// triangles' boxes, relative to its first triangle's) cut into bins of side `bin`, grown by 1.25
// while that takes more than 32 bins per triangle + 64; columns: one bin along z. A triangle is in
// every bin its padded box overlaps (the box looked up in the image nearest the membrane's box).
// Throws std::runtime_error if a membrane's box is not shorter than the periodic box L.
template <class Real>
TriangleBinsReference<Real> triangle_bins_reference(const std::vector<std::array<int, 3>>& tri,
                                                    const std::vector<std::array<Real, 3>>& x0,
                                                    const std::vector<std::array<Real, 3>>& x1,
                                                    const std::vector<int>& membrane_id, int n_membranes,
                                                    std::array<Real, 3> L, Real bin, Real pad, bool columns);
}  // namespace mpcflow::reference
