#pragma once
// Velocity Verlet for membrane vertices of mass m, with an optional Langevin thermostat in the
// BAOAB splitting (Leimkuhler & Matthews, Appl. Math. Res. Express 2013):
//   B: v += (dt/2m) f;  A: x += (dt/2) v;  O: v = c1 v + sqrt((1 - c1^2) kBT/m) xi, c1 = exp(-gamma dt);
//   A: x += (dt/2) v;   forces;   B: v += (dt/2m) f.
// Without the O step (compile-time kThermostat = false) this is exactly velocity Verlet
// (the two half drifts add to x += dt v). xi: one normal per component from the counter-based
// RNG keyed by (seed, substep, vertex), so every backend draws the same noise.
// Thread mapping: one thread per vertex; traffic 9 reals read, 6 written (kick_drift), 6 read,
// 3 written (kick).
#include <cstdint>
#include "kernels/common/rng.hpp"

namespace mpcflow::membrane {
template <class Real> struct LangevinParams {
  Real dt, mass, gamma, kBT;
  uint64_t seed;
  uint32_t substep;
};

template <bool kThermostat, class Real, class Space>
void kick_drift(const Space& space, const Vec3View<Real, Space>& x, const Vec3View<Real, Space>& v,
                const Vec3View<Real, Space>& f, LangevinParams<Real> p) {
  const int n = int(x.extent(0));
  const Real half_dt = Real(0.5) * p.dt, kick = half_dt / p.mass;
  const Real c1 = kThermostat ? math::exp(-p.gamma * p.dt) : Real(1);
  const Real c2 = kThermostat ? math::sqrt((Real(1) - c1 * c1) * p.kBT / p.mass) : Real(0);
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::kick_drift"), Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        Vec3<Real> vi = load3(v, i) + kick * load3(f, i);
        Vec3<Real> xi = load3(x, i) + half_dt * vi;
        if (kThermostat) {
          ItemRng<Real> rng(p.seed, RngPurpose::membrane_langevin, p.substep, uint32_t(i));
          const Real n0 = rng.normal(), n1 = rng.normal(), n2 = rng.normal();
          vi = c1 * vi + c2 * Vec3<Real>{n0, n1, n2};
        }
        xi += half_dt * vi;
        store3(x, i, xi);
        store3(v, i, vi);
      });
}

template <class Real, class Space>
void kick(const Space& space, const Vec3View<Real, Space>& v, const Vec3View<Real, Space>& f, Real dt, Real mass) {
  const int n = int(v.extent(0));
  const Real k = Real(0.5) * dt / mass;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::kick"), Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        v(i, 0) += k * f(i, 0); v(i, 1) += k * f(i, 1); v(i, 2) += k * f(i, 2);
      });
}
}  // namespace mpcflow::membrane
