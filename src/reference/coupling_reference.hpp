#pragma once
// Serial reference of the membrane–solvent coupling kernels (kernels/coupling/), written from
// PHYSICS.md §5 with plain loops over all particle–triangle pairs (no bins, no cells) in double
// precision, independent of kernels/.
#include <array>
#include <vector>
#include "src/reference/solvent_reference.hpp"

namespace mpcflow::reference {
struct SurfaceSpec {
  std::vector<std::array<int, 3>> tri;       // counter-clockwise seen from outside
  std::vector<std::array<double, 3>> x0, x1;  // vertex positions at the start and end of the step
};
struct BounceSpec {
  double h, g;         // step, gravity along z
  double mass;         // solvent particle mass
  double vertex_mass;  // M_v
  double push;         // distance a reflected particle is put off the plane
  double bary_tol;     // inside-triangle tolerance
  int max_hits;
  // A particle counts as ambiguous (the kernel, in other arithmetic, may legitimately decide
  // otherwise) when one of its candidate roots lies within `ambiguity` of another root, of the
  // segment's ends or of the wall time, or a barycentric weight at a root within it of the edge.
  double ambiguity;
};
struct BounceCount {
  int hits = 0, multi = 0, capped = 0;
  std::vector<char> ambiguous;  // per particle
};
// Streams every particle for h with the wall and the moving triangles (earliest crossing: the
// cubic in time solved in closed form, as uDeviceX does, roots polished by Newton steps), no-slip
// reflection u' = 2 u_w - u, impulse m (u - u') to the vertices' velocities by barycentric weight
// in particle order; periodic wrap.
template <class Real>
BounceCount bounce_back_reference(Particles<Real>& p, const WallSpec<Real>& wall, const BoxSpec<Real>& box,
                                  const SurfaceSpec& surface, std::vector<std::array<double, 3>>& vertex_v,
                                  const BounceSpec& spec);
}  // namespace mpcflow::reference
