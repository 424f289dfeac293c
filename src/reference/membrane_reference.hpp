#pragma once
// Serial reference of the membrane kernels, written from PHYSICS.md §4 with plain loops over
// triangles and vertex pairs (no rings, no cells, nothing from kernels/), double precision.
// Every function takes only positions and the triangle list (plus parameters) and derives any
// adjacency it needs itself.
#include <array>
#include <cstdint>
#include <vector>

namespace mpcflow::reference {
using Vec = std::array<double, 3>;
using Tri = std::array<int, 3>;

struct RefMesh {
  std::vector<Vec> x;
  std::vector<Tri> tri;
  std::vector<int> vertex_offset, triangle_offset;  // membrane ranges
};
struct RefForces {
  double energy = 0;
  std::vector<Vec> force;
};
struct RefTether {
  double k_b, l_min, l_c1, l_c0, l_max;  // absolute lengths
  double b = 1;                          // length unit: U = k_b f(r / b)
};
// Bond (a < b) with c, d such that (a, b, c) and (b, a, d) are triangles.
struct RefEdge {
  int a, b, c, d, t0, t1;
};

std::vector<RefEdge> topology_rebuild_reference(const RefMesh& m);
RefForces tether_force_reference(const RefMesh& m, const RefTether& p);
RefForces bending_force_reference(const RefMesh& m, double kappa);
std::vector<double> membrane_volume_reference(const RefMesh& m);
RefForces area_volume_force_reference(const RefMesh& m, double k_S, double S0, double k_V,
                                      const std::vector<double>& V0);
RefForces spring_network_force_reference(const std::vector<Vec>& x, const std::vector<std::array<int, 2>>& springs,
                                         double k_el);

struct RefFlipParams {
  uint64_t seed;
  uint32_t sweep;
  double kBT, kappa, k_S, S0, k_V;
  RefTether tether;
  int deg_min, deg_max;
  std::vector<double> V0;
};
// One sweep; proposals decided against the mesh at the start of the sweep, dU from the full
// energy (bending + tether + area + volume) of the mesh with and without that one flip.
int bond_flip_reference(RefMesh& m, const RefFlipParams& p);

// BAOAB first half (kick, drift, optional Ornstein–Uhlenbeck, drift) on positions/velocities.
void kick_drift_reference(std::vector<Vec>& x, std::vector<Vec>& v, const std::vector<Vec>& f, double dt,
                          double mass, double gamma, double kBT, uint64_t seed, uint32_t substep);

// Lowest vertex that is non-finite, moves more than max_step, or has a bond outside
// (l_min, l_max); x.size() if none.
int stability_check_reference(const RefMesh& m, const std::vector<Vec>& v, const std::vector<Vec>& f, double dt,
                              double max_step, double l_min, double l_max);
// For each vertex, the other vertices in its own and the 26 neighbouring cells of size h, in
// increasing index (the candidates of the excluded-volume search, kernels/membrane/vertex_cells.hpp).
std::vector<std::vector<int>> vertex_cell_neighbours_reference(const std::vector<std::array<double, 3>>& x, double h);
}  // namespace mpcflow::reference
