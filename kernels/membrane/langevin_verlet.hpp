#pragma once
// Velocity Verlet for membrane vertices of mass m, with an optional Langevin thermostat in the
// BAOAB splitting (Leimkuhler & Matthews, Appl. Math. Res. Express 2013):
//   B: v += (dt/2m) f;  A: x += (dt/2) v;  O: v = c1 v + sqrt((1 - c1^2) kBT/m) xi, c1 = exp(-gamma dt);
//   A: x += (dt/2) v;   forces;   B: v += (dt/2m) f.
// Without the O step (compile-time kThermostat = false) this is exactly velocity Verlet
// (the two half drifts add to x += dt v) and draws no random numbers. xi: one normal per
// component from the counter-based RNG keyed by (seed, substep, vertex), so every backend draws
// the same noise. kick_drift_vertex is the first half (B A O A) of one vertex, used by the
// membrane substeps kernel (membrane_substeps.hpp, cell_forces.hpp) and by kick_drift.
// Thread mapping (kick_drift): one thread per vertex; traffic 9 reals read, 6 written.
#include <cmath>
#include <cstdint>
#include "kernels/common/rng.hpp"

namespace mpcflow::membrane {
template <class Real> struct LangevinParams {
  Real dt, mass, gamma, kBT;
  uint64_t seed;
  uint32_t substep;
};

// The O step's c1 = exp(-gamma dt) and c2 = sqrt((1 - c1^2) kBT / m), once per launch.
template <class Real> struct OuCoefficients {
  Real c1, c2;
  explicit OuCoefficients(const LangevinParams<Real>& p)
      : c1(std::exp(-p.gamma * p.dt)), c2(std::sqrt((Real(1) - c1 * c1) * p.kBT / p.mass)) {}
};

// B A O A of vertex i on values in registers (the membrane force pass fuses it into its
// closing kick, cell_forces.hpp).
template <bool kThermostat, class Real>
KOKKOS_INLINE_FUNCTION void kick_drift_values(Vec3<Real>& xi, Vec3<Real>& vi, Vec3<Real> fi, const LangevinParams<Real>& p,
                                              const OuCoefficients<Real>& ou, int i) {
  const Real half_dt = Real(0.5) * p.dt, kick = half_dt / p.mass;
  vi = vi + kick * fi;
  xi = xi + half_dt * vi;
  if (kThermostat) {
    ItemRng<Real> rng(p.seed, RngPurpose::membrane_langevin, p.substep, uint32_t(i));
    const Real n0 = rng.normal(), n1 = rng.normal(), n2 = rng.normal();
    vi = ou.c1 * vi + ou.c2 * Vec3<Real>{n0, n1, n2};
  }
  xi += half_dt * vi;
}
template <bool kThermostat, class Real, class V>
KOKKOS_INLINE_FUNCTION void kick_drift_vertex(const V& x, const V& v, const V& f, const LangevinParams<Real>& p,
                                              const OuCoefficients<Real>& ou, int i) {
  Vec3<Real> xi = load3(x, i), vi = load3(v, i);
  kick_drift_values<kThermostat>(xi, vi, load3(f, i), p, ou, i);
  store3(x, i, xi);
  store3(v, i, vi);
}

template <bool kThermostat, class Real, class Space>
void kick_drift(const Space& space, const Vec3View<Real, Space>& x, const Vec3View<Real, Space>& v,
                const Vec3View<Real, Space>& f, LangevinParams<Real> p) {
  const OuCoefficients<Real> ou(p);
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::kick_drift"), Kokkos::RangePolicy<Space>(space, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(int i) { kick_drift_vertex<kThermostat>(x, v, f, p, ou, i); });
}
}  // namespace mpcflow::membrane
