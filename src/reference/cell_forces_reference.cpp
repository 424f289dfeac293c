// Reference of the membrane force pass (kernels/membrane/cell_forces.hpp): the sum of the term
// references (tether and intra-membrane excluded volume, bending, area/volume, springs), the
// repulsion between membranes (held as an external force by the kernel, here at the same
// positions), the vertex wall and the body force, each written from docs/physics.md on its own.
#include <cstddef>
#include <vector>
#include "src/reference/coupling_reference.hpp"
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
RefForces cell_forces_reference(const RefMesh& m, const RefModel& p) {
  RefForces out;
  out.force.assign(m.x.size(), {0, 0, 0});
  std::vector<RefForces> terms = {tether_force_reference(m, p.tether), bending_force_reference(m, p.kappa),
                                  area_volume_force_reference(m, p.k_S, p.S0, p.k_V, p.V0),
                                  spring_network_force_reference(m.x, p.springs, p.k_el)};
  if (p.cross) terms.push_back(cross_membrane_force_reference(m, p.tether, p.box_z));
  if (p.wall.kind != WallKind::none) {
    int outside = 0;
    terms.push_back({0.0, vertex_wall_reference(m.x, p.wall, p.wall_range, p.wall_strength, outside)});
  }
  for (const auto& t : terms) {
    out.energy += t.energy;
    for (size_t i = 0; i < m.x.size(); ++i)
      for (int c = 0; c < 3; ++c) out.force[i][c] += t.force[i][c];
  }
  for (auto& f : out.force) f[2] += p.body_force;
  return out;
}
}  // namespace mpcflow::reference
