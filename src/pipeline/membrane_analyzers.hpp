#pragma once
// Analyzers of the membranes (HOOMD-blue's analyzers, LAMMPS's computes): host sums in index
// order (deterministic), read at sampling time only.
#include <array>
#include <vector>
#include "src/pipeline/membrane_forces.hpp"

namespace mpcflow {
// Potential energy of the last force evaluation (sum of the per-vertex energies).
template <class Real, class Space> double membrane_potential_energy(const MembraneState<Real, Space>& s) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.energy);
  double u = 0;
  for (int i = 0; i < int(h.extent(0)); ++i) u += double(h(i));
  return u;
}

// Bending energy of each membrane.
template <class Real, class Space>
std::vector<double> membrane_bending_energy(MembraneForces<Real, Space>& forces, const MembraneState<Real, Space>& s) {
  Vec3View<Real, Space> f("membrane::bending_f", s.n_vertices());
  View1<Real, Space> e("membrane::bending_e", s.n_vertices());
  forces.term_forces(MembraneTerm::bending, s, f, e);
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e);
  auto vo = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.vertex_offset);
  std::vector<double> out(s.n_membranes(), 0.0);
  for (int m = 0; m < s.n_membranes(); ++m)
    for (int i = vo(m); i < vo(m + 1); ++i) out[m] += double(h(i));
  return out;
}

// L_i / sigma_i per vertex (Gompper–Kroll curvature vectors, for the mean curvature).
template <class Real, class Space>
std::vector<std::array<double, 3>> membrane_curvature_vectors(MembraneForces<Real, Space>& forces,
                                                              const MembraneState<Real, Space>& s) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), forces.curvature_vectors(s));
  std::vector<std::array<double, 3>> out(s.n_vertices());
  for (int i = 0; i < s.n_vertices(); ++i) out[i] = {double(h(i, 0)), double(h(i, 1)), double(h(i, 2))};
  return out;
}
}  // namespace mpcflow
