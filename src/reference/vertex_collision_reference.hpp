#pragma once
// Serial twin of kernels/coupling/vertex_collision.hpp: membrane vertices (mass M_v) joining the
// SRD collision cells, plain loops over std::vector, independent of kernels/.
#include "src/reference/solvent_reference.hpp"

namespace mpcflow::reference {
// The vertices' cells in the grid shifted by `shift`: each position wrapped into the box first
// (r - L floor(r / L) in Real, L = a n: membrane positions are not wrapped), then the solvent's
// cell_list_reference (members of each cell in vertex order).
template <class Real>
void vertex_cell_list_reference(const std::vector<std::array<Real, 3>>& x, std::array<Real, 3> shift,
                                const BoxSpec<Real>& box, std::vector<int>& cell, std::vector<std::vector<int>>& members);

// The SRD collision (srd_collision_reference) with the vertices as further members of mass
// vertex_mass: mass-weighted cell means over solvent, vertices and virtual particles, vertices
// rotated and rescaled like the solvent, the thermostat's Gamma shape 3(n_all - 1)/2.
template <class Real>
void vertex_collision_reference(Particles<Real>& p, const std::vector<std::vector<int>>& members,
                                std::array<Real, 3> shift, const BoxSpec<Real>& box, const WallSpec<Real>& wall,
                                const CollisionSpec& spec, Particles<Real>& vertices, double vertex_mass);
}  // namespace mpcflow::reference
