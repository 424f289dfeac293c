#pragma once
// SRD collision (PHYSICS.md §1), one thread per cell:
//   v_i <- u' + s R(n, alpha) (v_i - u),
// with u the mean of the cell's real particles, v_cm the mean including wall virtual particles,
// u' = v_cm + R (u - v_cm) the real particles' mean after the rotation, R the rotation by
// alpha about a random unit axis n (Rodrigues), and s the thermostat factor (1 without).
// Without thermostat and virtual particles this is v_cm + R (v_i - v_cm): the cell's momentum
// and kinetic energy are conserved exactly.
//
// Virtual particles (Lamura et al. 2001): a cell cut by the wall with n < M real particles gets
// M - n virtual particles at rest, of which only the total momentum matters: a Gaussian vector of
// variance (M - n) m kBT per component. They enter v_cm; only real particles are updated.
//
// Maxwell-Boltzmann scaling thermostat (Huang et al., J. Comput. Phys. 229 (2010) 168): the
// relative kinetic energy E of the real particles about their mean is rescaled to a value drawn
// from Gamma(3(n - 1)/2, kBT) (Marsaglia-Tsang sampling), per cell with n >= 2.
//
// Traffic per particle: reads members (int), v (3 Real) twice (cache-hot), writes v.
// Random numbers per cell: keyed by (seed, step, purpose, cell index).
#include "kernels/common/rng.hpp"
#include "kernels/common/types.hpp"
#include "kernels/solvent/cell_list.hpp"
#include "kernels/walls/no_wall.hpp"

namespace mpcflow::solvent {
template <class Real> struct CollisionParams {
  Real cos_a, sin_a;  // rotation angle alpha
  Real kT;            // thermostat and virtual-particle temperature
  int n_fill;         // M: virtual particles fill cut cells up to this count (0: none)
  uint64_t seed;
  uint32_t step;
};

// Rodrigues rotation of u by alpha about the unit vector n.
template <class Real>
KOKKOS_INLINE_FUNCTION Vec3<Real> rotate(Vec3<Real> u, Vec3<Real> n, Real c, Real s) {
  return c * u + ((Real(1) - c) * dot(n, u)) * n + s * cross(n, u);
}

// Gamma(k, 1) variate, k >= 1 (Marsaglia & Tsang, ACM TOMS 26 (2000) 363). Deterministic given
// the stream; the acceptance rate is above 95% for k >= 1.5.
template <class Real> KOKKOS_INLINE_FUNCTION double gamma_variate(double k, ItemRng<Real>& rng) {
  const double d = k - 1.0 / 3.0, c = 1.0 / math::sqrt(9.0 * d);
  for (;;) {
    const double z = double(rng.normal());
    const double t = 1.0 + c * z;
    if (t <= 0.0) continue;
    const double v = t * t * t;
    const double u = double(rng.uniform());
    if (math::log(u) < 0.5 * z * z + d - d * v + d * math::log(v)) return d * v;
  }
}

template <class Real, class Wall, bool Thermostat, class Exec>
void srd_collision(const Exec& exec, const Vec3View<Real, Exec>& v, const CellList<Exec>& cl,
                   Vec3<Real> shift, const Grid<Real>& grid, const Wall& wall,
                   const CollisionParams<Real>& params) {
  auto offset = cl.offset;
  auto members = cl.members;
  const CollisionParams<Real> p = params;
  const Grid<Real> g = grid;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("solvent::srd_collision"), Kokkos::RangePolicy<Exec>(exec, 0, cl.n_cells()),
      KOKKOS_LAMBDA(const int c) {
        const int b = offset(c), e = offset(c + 1), n = e - b;
        if (n == 0) return;
        Vec3<Real> sum{0, 0, 0};
        for (int j = b; j < e; ++j) sum += load3(v, members(j));
        const Vec3<Real> u = (Real(1) / Real(n)) * sum;
        Vec3<Real> vcm = u;
        if (walls::has_wall<Wall>::value && n < p.n_fill && wall.cuts_cell(cell_corner(c, shift, g), g.a)) {
          const int nv = p.n_fill - n;
          ItemRng<Real> vr(p.seed, RngPurpose::virtual_particles, p.step, uint32_t(c));
          const Real sd = math::sqrt(Real(nv) * p.kT);
          const Vec3<Real> pv{sd * vr.normal(), sd * vr.normal(), sd * vr.normal()};
          vcm = (Real(1) / Real(p.n_fill)) * (sum + pv);
        }
        if (n == 1 && !(walls::has_wall<Wall>::value)) return;
        ItemRng<Real> rng(p.seed, RngPurpose::rotation_axis, p.step, uint32_t(c));
        const Vec3<Real> axis = rng.unit_vector();
        const Vec3<Real> u_new = vcm + rotate(u - vcm, axis, p.cos_a, p.sin_a);
        Real scale = Real(1);
        if (Thermostat && n >= 2) {
          Real e_rel = Real(0);
          for (int j = b; j < e; ++j) e_rel += norm2(load3(v, members(j)) - u);
          e_rel *= Real(0.5);
          ItemRng<Real> tr(p.seed, RngPurpose::thermostat, p.step, uint32_t(c));
          const double target = p.kT * gamma_variate(1.5 * (n - 1), tr);
          if (e_rel > Real(0)) scale = Real(math::sqrt(target / double(e_rel)));
        }
        for (int j = b; j < e; ++j) {
          const int i = members(j);
          store3(v, i, u_new + scale * rotate(load3(v, i) - u, axis, p.cos_a, p.sin_a));
        }
      });
}
}  // namespace mpcflow::solvent
