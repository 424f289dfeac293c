#pragma once
// Serial reference of the solvent kernels, written from PHYSICS.md with plain loops over
// std::vector. Independent of kernels/ (it includes nothing from there), so a comparison
// catches a wrong formula as well as a wrong parallel loop.
#include <array>
#include <cstdint>
#include <vector>

namespace mpcflow::reference {
template <class Real> struct Particles {
  std::vector<std::array<Real, 3>> r, v;
};

enum class WallKind { none, cylinder, slit };
template <class Real> struct WallSpec {
  WallKind kind = WallKind::none;
  Real radius = 0, cx = 0, cy = 0;  // cylinder along z
  Real y_lo = 0, y_hi = 0;          // slit plates
};

template <class Real> struct BoxSpec {
  int nx, ny, nz;
  Real a;
};

// Streaming with gravity g along z for time h, bounce-back at the wall, periodic wrap.
// Returns the number of particles outside the wall afterwards.
template <class Real>
int stream_reference(Particles<Real>& p, const WallSpec<Real>& wall, const BoxSpec<Real>& box, Real h, Real g);

// Grid shift for a step, its cell index per particle, and the members of every cell in
// increasing particle index.
template <class Real> std::array<Real, 3> grid_shift_reference(uint64_t seed, uint32_t step, Real a);
template <class Real>
void cell_list_reference(const Particles<Real>& p, std::array<Real, 3> shift, const BoxSpec<Real>& box,
                         std::vector<int>& cell, std::vector<std::vector<int>>& members);

// Reordering into cell order: particle k of the result is particle members-in-cell-order[k].
template <class Real>
void reorder_reference(Particles<Real>& p, std::vector<int>& cell, const std::vector<std::vector<int>>& members);

struct CollisionSpec {
  double alpha;       // rotation angle
  double kT;
  bool thermostat;
  int fill;           // virtual particles fill cut cells up to this count (0: none)
  bool mirror;        // virtual particles mirror the real ones nearest the wall
  uint64_t seed;
  uint32_t step;
};
template <class Real>
void srd_collision_reference(Particles<Real>& p, const std::vector<std::vector<int>>& members,
                             std::array<Real, 3> shift, const BoxSpec<Real>& box,
                             const WallSpec<Real>& wall, const CollisionSpec& spec);
// Further members of the cells (membrane vertices, vertex_collision_reference.hpp): their
// velocities (updated in place), the members of each cell, their mass in solvent masses.
template <class Real> struct ExtraCellMembers {
  std::vector<std::array<Real, 3>>& v;
  const std::vector<std::vector<int>>& members;
  double mass;
};
// The same collision with them: mass-weighted cell means, rotated and rescaled like the solvent,
// the thermostat's Gamma shape 3(n_all - 1)/2 counting them.
template <class Real>
void srd_collision_reference(Particles<Real>& p, const std::vector<std::vector<int>>& members,
                             std::array<Real, 3> shift, const BoxSpec<Real>& box, const WallSpec<Real>& wall,
                             const CollisionSpec& spec, const ExtraCellMembers<Real>& extra);

// Twin of the adaptive chunk cut (kernels/solvent/chunk_balance.hpp): the C + 1 bounds of the
// contiguous cut of particles with the given costs where each chunk's cost first reaches k / C of
// the total (the even split the adaptive cut converges to).
std::vector<int> even_split_reference(const std::vector<double>& cost, int C);
}  // namespace mpcflow::reference
