#pragma once
// Solvent particles in structure-of-arrays form, the cell list of the current step, and the
// buffers of the periodic reordering.
#include <stdexcept>
#include "kernels/common/rng.hpp"
#include "kernels/common/types.hpp"
#include "kernels/solvent/cell_list.hpp"

namespace mpcflow {
template <class Real, class Exec> struct SolventState {
  Vec3View<Real, Exec> x, v, x_spare, v_spare;
  solvent::CellList<Exec> cells;
  Kokkos::View<int*, typename Exec::memory_space> cell_spare;

  SolventState(int n, int n_cells)
      : x("mpcflow::solvent_x", n), v("mpcflow::solvent_v", n), x_spare("mpcflow::solvent_x2", n),
        v_spare("mpcflow::solvent_v2", n), cells(n, n_cells, solvent::default_chunks<Exec>()),
        cell_spare("mpcflow::cell2", n) {}
  int size() const { return int(x.extent(0)); }
  // Particles into cell order (solvent::reorder_by_cell), then the permuted arrays take over.
  template <class E> void reorder(const E& exec) {
    solvent::reorder_by_cell(exec, cells, x, v, x_spare, v_spare, cell_spare);
    std::swap(x, x_spare);
    std::swap(v, v_spare);
    std::swap(cells.cell, cell_spare);
  }
};

// Uniform positions inside the fluid domain (rejection sampling against `inside`, counter-based
// so that every backend starts from the same state) and Maxwell–Boltzmann velocities at kT with
// the total momentum removed. Runs once, on the host.
template <class Real, class Exec, class Inside>
void initialize_solvent(SolventState<Real, Exec>& s, Vec3<Real> box, Real kT, uint64_t seed, const Inside& inside) {
  auto hx = Kokkos::create_mirror_view(s.x);
  auto hv = Kokkos::create_mirror_view(s.v);
  const int n = s.size();
  double p[3] = {0, 0, 0};
  const Real sd = math::sqrt(kT);
  for (int i = 0; i < n; ++i) {
    ItemRng<Real> rx(seed, RngPurpose::init_position, 0u, uint32_t(i));
    Vec3<Real> r;
    int tries = 0;
    do {
      r = {rx.uniform() * box.x, rx.uniform() * box.y, rx.uniform() * box.z};
      if (++tries > 1000) throw std::runtime_error("initialize_solvent: the fluid domain is too small to place particles");
    } while (!inside(r));
    ItemRng<Real> rv(seed, RngPurpose::init_velocity, 0u, uint32_t(i));
    for (int d = 0; d < 3; ++d) {
      hx(i, d) = r[d];
      hv(i, d) = sd * rv.normal();
      p[d] += hv(i, d);
    }
  }
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) hv(i, d) -= Real(p[d] / n);
  Kokkos::deep_copy(s.x, hx);
  Kokkos::deep_copy(s.v, hv);
}
}  // namespace mpcflow
