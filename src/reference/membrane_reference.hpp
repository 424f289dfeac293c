#pragma once
// Serial reference of the membrane kernels, written from PHYSICS.md §4 with plain loops over
// triangles and vertex pairs (no rings, no cells, nothing from kernels/), double precision.
// Every function takes only positions and the triangle list (plus parameters) and derives any
// adjacency it needs itself.
#include <array>
#include <cstdint>
#include <vector>
#include "src/reference/solvent_reference.hpp"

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
// U_rep(r) and dU_rep/dr (zero beyond l_c1).
double tether_repulsion_reference(double r, const RefTether& p, double& du);
// U_rep between vertices of different membranes (minimum image along z when Lz > 0).
RefForces cross_membrane_force_reference(const RefMesh& m, const RefTether& p, double Lz);
RefForces bending_force_reference(const RefMesh& m, double kappa);
std::vector<double> membrane_volume_reference(const RefMesh& m);
// membrane_team.hpp: threads per membrane (device: a block of 128), and per membrane the sum of
// its triangles' terms per block of 8 triangles, then over the blocks (float and double).
int membrane_team_size_reference(bool device, int concurrency, int n_membranes);
template <class Real>
std::vector<Real> blocked_triangle_sums_reference(const std::vector<Real>& terms, const std::vector<int>& triangle_offset);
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
// energy (bending + tether + area + volume) of the mesh with and without that one flip. A flip
// that leaves sigma_i <= 0 at one of its four vertices, or whose dU is not finite, is rejected.
int bond_flip_reference(RefMesh& m, const RefFlipParams& p);

// BAOAB first half (kick, drift, optional Ornstein–Uhlenbeck, drift) on positions/velocities.
void kick_drift_reference(std::vector<Vec>& x, std::vector<Vec>& v, const std::vector<Vec>& f, double dt,
                          double mass, double gamma, double kBT, uint64_t seed, uint32_t substep);

// Lowest vertex that is non-finite, moves more than max_step, or has a bond outside
// (l_min, l_max); x.size() if none.
int stability_check_reference(const RefMesh& m, const std::vector<Vec>& v, const std::vector<Vec>& f, double dt,
                              double max_step, double l_min, double l_max);
// For each vertex, the other vertices of its own membrane closer than cutoff, in increasing
// index (the excluded-volume neighbour list, kernels/membrane/cell_forces.hpp).
std::vector<std::vector<int>> neighbour_list_reference(const RefMesh& m, double cutoff);
// sigma_i = (1/4) sum_j w_ij r_ij^2 of every vertex (the Gompper–Kroll vertex area).
std::vector<double> vertex_sigma_reference(const RefMesh& m);
// The membrane force pass: the tether, bending and area/volume references, the springs if
// given, the repulsion between membranes if cross, the vertex wall if wall.kind is not none, the
// body force.
struct RefModel {
  RefTether tether;
  double kappa, k_S, S0, k_V, k_el;
  std::vector<double> V0;
  std::vector<std::array<int, 2>> springs;
  bool cross = false;
  double box_z = 0;
  WallSpec<double> wall{};
  double wall_range = 0.5, wall_strength = 1;
  double body_force = 0;  // m g along z on every vertex, no energy
};
RefForces cell_forces_reference(const RefMesh& m, const RefModel& p);
// n closed velocity Verlet substeps (gamma = 0): v += (dt/2m) f(x); x += dt v; v += (dt/2m) f(x),
// f = cell_forces_reference.
void membrane_substeps_reference(RefMesh& m, std::vector<Vec>& v, const RefModel& p, double dt, double mass, int n);
}  // namespace mpcflow::reference
