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
  std::vector<int> membrane;                  // per triangle
};
struct BounceSpec {
  double h, g;         // step, gravity along z
  double mass;         // solvent particle mass
  double vertex_mass;  // M_v
  double push;         // distance a reflected particle is put off the plane
  double bary_tol;     // inside-triangle tolerance
  int max_hits;
  bool recoil;  // the pair rule (the hit point recoils with mass M_v / sum w^2), else u' = 2 u_w - u
  // A particle counts as ambiguous (the kernel, in other arithmetic, may legitimately decide
  // otherwise) when one of its candidate roots lies within `ambiguity` of another root, of the
  // segment's ends or of the wall time, or a barycentric weight at a root within it of the edge.
  double ambiguity;
};
struct BounceCount {
  int hits = 0, multi = 0, capped = 0;
  std::vector<char> ambiguous;  // per particle
};
// Streams every particle for h with the wall and the moving triangles (earliest crossing per
// triangle from moving_triangle_reference: the cubic in time in closed form), no-slip
// reflection u' = 2 u_w - u (or the pair rule, BounceSpec::recoil), impulse m (u - u') to the
// vertices' velocities by barycentric weight in particle order; periodic wrap.
template <class Real>
BounceCount bounce_back_reference(Particles<Real>& p, const WallSpec<Real>& wall, const BoxSpec<Real>& box,
                                  const SurfaceSpec& surface, std::vector<std::array<double, 3>>& vertex_v,
                                  const BounceSpec& spec);

// Label of each point for the surface at x1: the lowest membrane whose winding number (sum of
// the triangles' solid angles, Van Oosterom & Strackee 1983, over 4 pi; triangles unwrapped to
// the image nearest the point) exceeds 1/2, else -1.
template <class Real>
std::vector<int> label_reference(const std::vector<std::array<Real, 3>>& r, const SurfaceSpec& surface,
                                 const BoxSpec<Real>& box);
struct LeakCountReference {
  int wrong = 0, restored = 0;
};
// Every particle whose winding-number label differs from `label` is moved to the nearest point
// of the membrane it crossed (brute force over that membrane's triangles: the plane's foot if it
// is inside the triangle, else the nearest point of its edges), then `push` along that
// triangle's normal towards its label's side; if it then tests right it is restored, else its
// label becomes the side found. Velocities are not touched.
template <class Real>
LeakCountReference check_leaks_reference(Particles<Real>& p, std::vector<int>& label, const SurfaceSpec& surface,
                                         const BoxSpec<Real>& box, double push);

// For each quad (a, b, c, d) of vertex positions x (periodic box), 1 if a solvent particle lies
// inside its tetrahedron (barycentric coordinates from Cramer's rule all positive), else 0:
// every particle against every quad.
template <class Real>
std::vector<int> flip_veto_reference(const std::vector<std::array<int, 4>>& quads, const std::vector<std::array<double, 3>>& x,
                                     const std::vector<std::array<Real, 3>>& solvent, const BoxSpec<Real>& box);

// Repulsive wall for membrane vertices: U(delta) = strength (range/delta - 1)^2 for a distance
// delta < range from the wall, force along the inward wall normal. Returns the forces; `outside`
// counts vertices at or beyond the wall.
std::vector<std::array<double, 3>> vertex_wall_reference(const std::vector<std::array<double, 3>>& x,
                                                         const WallSpec<double>& wall, double range, double strength,
                                                         int& outside);
// Which particles the overlapped stream leaves to its second phase (overlap_membrane.hpp): those
// whose path box (the box the bounce-back's near test looks up) meets some membrane's reach, the
// box of its vertices at x0 (vertex ranges vertex_offset) widened by max_move + margin, in
// any periodic image. In double; a particle within `tie` of a reach face is flagged ambiguous.
struct ReachClass {
  std::vector<char> in_reach, ambiguous;
};
template <class Real>
ReachClass reach_reference(const Particles<Real>& p, const WallSpec<Real>& wall, const BoxSpec<Real>& box,
                           const SurfaceSpec& surface, const std::vector<int>& vertex_offset, double max_move,
                           double margin, double h, double g, double tie);
}  // namespace mpcflow::reference
