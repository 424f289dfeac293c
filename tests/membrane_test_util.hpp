#pragma once
// Shared set-up of the membrane tests: distorted sphere meshes, host copies, reference meshes.
#include <cmath>
#include <vector>
#include "src/pipeline/membrane_dynamics.hpp"
#include "src/reference/membrane_reference.hpp"
#include "src/reference/random_reference.hpp"
#include "src/state/membrane_mesh.hpp"

namespace mpcflow::test {
// Long physics runs of one 500-vertex membrane use the Serial backend: at this size a kernel is
// a few microseconds of work and OpenMP fork/join dominates (bench/RESULTS.md);
// Serial and OpenMP give identical results (MembraneFlip.SerialEqualsOpenMP, kernel tests).
using PhysicsSpace = Kokkos::Serial;
// An n-vertex sphere with bonds ~ bond, every coordinate displaced uniformly in
// [-amp, amp] * bond (counter-based draws, so the same mesh on every run).
inline MembraneMesh distorted_sphere(int n, double bond, double amp, uint64_t seed) {
  const double r0 = std::sqrt(double(2 * n - 4) * std::sqrt(3.0) / 4.0 * bond * bond / (4.0 * M_PI));
  MembraneMesh m = make_sphere_mesh(n, r0);
  for (int i = 0; i < n; ++i) {
    reference::RandomStream rng(seed, 9u, 0u, uint32_t(i));
    for (int c = 0; c < 3; ++c) m.x[i][c] += amp * bond * (2.0 * rng.uniform() - 1.0);
  }
  return m;
}

inline reference::RefMesh to_ref(const MembraneMesh& m);

// The paper's membrane at rest: an n-vertex sphere with mean triangle area S0 = 0.41, V0 its
// own volume, production parameters with tether limits relative to its mean bond, and the
// thermostatted scene settings (Langevin gamma = 1, dt = 0.01, one flip sweep per step).
struct PaperSphere {
  MembraneMesh mesh;
  double v0;
  MembraneModel model;
};
inline PaperSphere paper_sphere(int n) {
  PaperSphere p;
  p.mesh = make_sphere_mesh(n, sphere_radius_for_triangle_area(n, 0.41));
  p.v0 = reference::membrane_volume_reference(to_ref(p.mesh))[0];
  p.model.bond_length = mean_bond_length(p.mesh);
  p.model.gamma = 1.0;
  p.model.dt = 0.01;
  p.model.flip_every = 1;
  return p;
}

// Soft area, bending and tether terms on a bond-1 mesh with a long tether limit, so that a good
// fraction of flips is accepted (with the production parameters nearly all are rejected at
// rest: the new diagonal of a near-equilateral quad is ~sqrt(3) b).
inline MembraneModel soft_model(double l_c1, double l_c0, uint64_t seed) {
  MembraneModel m;
  m.k_S = 20; m.kappa = 5; m.k_b = 1; m.S0 = 0.43; m.bond_length = 1.0;
  m.l_min = 0.6; m.l_c1 = l_c1; m.l_c0 = l_c0; m.l_max = 1.9; m.seed = seed;
  return m;
}

inline reference::RefMesh to_ref(const MembraneMesh& m) {
  return {m.x, m.triangles, m.vertex_offset, m.triangle_offset};
}

template <class V> std::vector<reference::Vec> to_host(const V& v) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  std::vector<reference::Vec> out(v.extent(0));
  for (size_t i = 0; i < out.size(); ++i) out[i] = {double(h(i, 0)), double(h(i, 1)), double(h(i, 2))};
  return out;
}

// Host write and read of one entry of a View that may live on a device (a rank-0 subview).
template <class V> void set_entry(const V& v, int i, int c, double value) {
  Kokkos::deep_copy(Kokkos::subview(v, i, c), typename V::non_const_value_type(value));
}
template <class V> double get_entry(const V& v, int i, int c) {
  typename V::non_const_value_type h;
  Kokkos::deep_copy(h, Kokkos::subview(v, i, c));
  return double(h);
}

template <class V> double sum_host(const V& e) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e);
  double s = 0;
  for (size_t i = 0; i < h.extent(0); ++i) s += double(h(i));
  return s;
}

// max_i |a_i - b_i| / max_i |b_i| over force vectors.
inline double max_rel_diff(const std::vector<reference::Vec>& a, const std::vector<reference::Vec>& b) {
  double num = 0, den = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    double d2 = 0, b2 = 0;
    for (int c = 0; c < 3; ++c) {
      d2 += (a[i][c] - b[i][c]) * (a[i][c] - b[i][c]);
      b2 += b[i][c] * b[i][c];
    }
    num = std::max(num, std::sqrt(d2));
    den = std::max(den, std::sqrt(b2));
  }
  return num / den;
}
}  // namespace mpcflow::test
