#pragma once
// Thermal observables from the cell list of the last collision, one thread per cell:
//   kBT = sum_c sum_{i in c} m |v_i - u_c|^2 / (3 sum_c (n_c - 1)),
// the kinetic temperature about each cell's mean (insensitive to the flow profile, and the
// quantity the MBS thermostat controls), plus total momentum and kinetic energy.
// Traffic per particle: members (int) and v (3 Real), read once.
#include "kernels/common/types.hpp"
#include "kernels/solvent/cell_list.hpp"

namespace mpcflow::observables {
struct ThermalSums {
  double rel2 = 0;   // sum |v - u_c|^2
  double dof = 0;    // sum (n_c - 1) over occupied cells
  double px = 0, py = 0, pz = 0;
  double ekin = 0;   // sum |v|^2 / 2
  KOKKOS_INLINE_FUNCTION void operator+=(const ThermalSums& o) {
    rel2 += o.rel2; dof += o.dof; px += o.px; py += o.py; pz += o.pz; ekin += o.ekin;
  }
  // Kokkos 3.4 joins reductions through volatile references.
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile ThermalSums& o) volatile {
    rel2 += o.rel2; dof += o.dof; px += o.px; py += o.py; pz += o.pz; ekin += o.ekin;
  }
  double temperature() const { return dof > 0 ? rel2 / (3.0 * dof) : 0.0; }
};

template <class Real, class Exec>
ThermalSums cell_temperature(const Exec& exec, const Vec3View<Real, Exec>& v, const solvent::CellList<Exec>& cl) {
  auto offset = cl.offset;
  auto members = cl.members;
  ThermalSums total;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("observables::cell_temperature"), Kokkos::RangePolicy<Exec>(exec, 0, cl.n_cells()),
      KOKKOS_LAMBDA(const int c, ThermalSums& acc) {
        const int b = offset(c), e = offset(c + 1);
        if (e == b) return;
        double sx = 0, sy = 0, sz = 0, s2 = 0;
        for (int j = b; j < e; ++j) {
          const auto u = load3(v, members(j));
          sx += u.x; sy += u.y; sz += u.z;
          s2 += double(u.x) * u.x + double(u.y) * u.y + double(u.z) * u.z;
        }
        const double n = e - b;
        acc.rel2 += s2 - (sx * sx + sy * sy + sz * sz) / n;
        acc.dof += n - 1;
        acc.px += sx; acc.py += sy; acc.pz += sz;
        acc.ekin += 0.5 * s2;
      },
      total);
  return total;
}
}  // namespace mpcflow::observables

namespace Kokkos {
template <> struct reduction_identity<mpcflow::observables::ThermalSums> {
  KOKKOS_FORCEINLINE_FUNCTION static mpcflow::observables::ThermalSums sum() { return {}; }
};
}  // namespace Kokkos
