// Reference vertex cell list and collision with vertices (docs/physics.md §7, "Vertices in the
// collision"): the wrap and the cell sort of positions, then srd_collision_reference's cell loop
// with the vertices as further members.
#include "src/reference/vertex_collision_reference.hpp"
#include <cmath>

namespace mpcflow::reference {
template <class Real>
void vertex_cell_list_reference(const std::vector<std::array<Real, 3>>& x, std::array<Real, 3> shift,
                                const BoxSpec<Real>& box, std::vector<int>& cell, std::vector<std::vector<int>>& members) {
  const Real L[3] = {box.a * box.nx, box.a * box.ny, box.a * box.nz};
  Particles<Real> wrapped;
  wrapped.r = x;
  for (auto& r : wrapped.r)
    for (int d = 0; d < 3; ++d) r[d] = r[d] - L[d] * std::floor(r[d] / L[d]);
  cell_list_reference(wrapped, shift, box, cell, members);
}

template <class Real>
void vertex_collision_reference(Particles<Real>& p, const std::vector<std::vector<int>>& members,
                                std::array<Real, 3> shift, const BoxSpec<Real>& box, const WallSpec<Real>& wall,
                                const CollisionSpec& spec, Particles<Real>& vertices, double vertex_mass) {
  std::vector<int> cell;
  std::vector<std::vector<int>> vmembers;
  vertex_cell_list_reference(vertices.r, shift, box, cell, vmembers);
  srd_collision_reference(p, members, shift, box, wall, spec, ExtraCellMembers<Real>{vertices.v, vmembers, vertex_mass});
}

#define MPCFLOW_INSTANTIATE(R)                                                                                        \
  template void vertex_cell_list_reference<R>(const std::vector<std::array<R, 3>>&, std::array<R, 3>, const BoxSpec<R>&, \
                                              std::vector<int>&, std::vector<std::vector<int>>&);                      \
  template void vertex_collision_reference<R>(Particles<R>&, const std::vector<std::vector<int>>&, std::array<R, 3>,   \
                                              const BoxSpec<R>&, const WallSpec<R>&, const CollisionSpec&,             \
                                              Particles<R>&, double);
MPCFLOW_INSTANTIATE(float)
MPCFLOW_INSTANTIATE(double)
#undef MPCFLOW_INSTANTIATE
}  // namespace mpcflow::reference
