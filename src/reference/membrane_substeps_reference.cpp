// Reference of the membrane substeps kernel (kernels/membrane/membrane_substeps.hpp) at
// gamma = 0: n closed velocity Verlet substeps v += (dt/2m) f(x); x += dt v; v += (dt/2m) f(x),
// f = cell_forces_reference, except that the repulsion between membranes (p.cross) is taken at
// the positions of the start and held over the n substeps, as the kernel's one launch does.
#include <cstddef>
#include <vector>
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
void membrane_substeps_reference(RefMesh& m, std::vector<Vec>& v, const RefModel& p, double dt, double mass, int n) {
  const RefForces held = p.cross ? cross_membrane_force_reference(m, p.tether, p.box_z) : RefForces{};
  RefModel own = p;
  own.cross = false;
  auto forces = [&]() {
    RefForces f = cell_forces_reference(m, own);
    for (size_t i = 0; i < held.force.size(); ++i)
      for (int c = 0; c < 3; ++c) f.force[i][c] += held.force[i][c];
    return f;
  };
  RefForces f = forces();
  for (int k = 0; k < n; ++k) {
    kick_drift_reference(m.x, v, f.force, dt, mass, 0.0, 1.0, 0, 0);
    f = forces();
    for (size_t i = 0; i < m.x.size(); ++i)
      for (int c = 0; c < 3; ++c) v[i][c] += 0.5 * dt * f.force[i][c] / mass;
  }
}
}  // namespace mpcflow::reference
