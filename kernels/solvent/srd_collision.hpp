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
// Mirror variant (mpcflow's default, docs/physics.md §2): resting virtual particles make a cut
// cell's mean too large by about gamma a (1 - f)^2 / 2 for a shear rate gamma and inside
// fraction f, a slip of order a/6. The no-slip continuation of the flow beyond the wall is its
// antisymmetric mirror image, so
// the M - n virtual particles are the mirror images (velocity -v_i) of the M - n real particles
// nearest the wall; where there are fewer real ones, the rest are resting, thermal ones. For a
// planar wall and a linear profile this makes v_cm the cell average of the mirrored flow.
//
// Maxwell-Boltzmann scaling thermostat (Huang et al., J. Comput. Phys. 229 (2010) 168): the
// relative kinetic energy E of the real particles about their mean is rescaled to a value drawn
// from Gamma(3(n - 1)/2, kBT) (Marsaglia-Tsang sampling), per cell with n >= 2.
//
// Traffic per particle: reads members (int) and v (3 Real) twice (the second time cache-hot),
// writes v; in cut cells with mirror virtual particles also x (3 Real).
// Random numbers per cell: keyed by (seed, step, purpose, cell index); the axis and then the
// thermostat's Gamma variate come from one stream (one Philox block usually serves both).
//
// Other members (membrane vertices, kernels/coupling/vertex_collision.hpp) join through the
// Extra policy: their momentum and mass enter u and v_cm, they are rotated and scaled like the
// solvent, and the thermostat counts them (shape 3(n_all - 1)/2: the relative kinetic energy of
// n_all Maxwell-distributed particles is Gamma-distributed with 3(n_all - 1)/2 whatever their
// masses). Virtual particles fill the solvent's deficit n < M only. The default NoExtraMembers
// compiles to the solvent-only kernel, operation for operation.
#include "kernels/common/rng.hpp"
#include "kernels/common/types.hpp"
#include "kernels/solvent/cell_list.hpp"
#include "kernels/walls/no_wall.hpp"

namespace mpcflow::solvent {
template <class Real> struct CollisionParams {
  Real cos_a, sin_a;  // rotation angle alpha
  Real kT;            // thermostat and virtual-particle temperature
  int n_fill;         // M: virtual particles fill cut cells up to this count (0: none)
  bool mirror;        // virtual particles mirror the real ones near the wall (see above)
  uint64_t seed;
  uint32_t step;
};

// Rotation by alpha about the unit vector n, times a factor f: the matrix
// f [cos(alpha) I + (1 - cos(alpha)) n n^T + sin(alpha) [n]_x] (Rodrigues), built once per cell.
template <class Real> struct Mat3 {
  Real m[3][3];
  KOKKOS_INLINE_FUNCTION Vec3<Real> operator*(Vec3<Real> u) const {
    return {m[0][0] * u.x + m[0][1] * u.y + m[0][2] * u.z, m[1][0] * u.x + m[1][1] * u.y + m[1][2] * u.z,
            m[2][0] * u.x + m[2][1] * u.y + m[2][2] * u.z};
  }
};
template <class Real>
KOKKOS_INLINE_FUNCTION Mat3<Real> rotation(Vec3<Real> n, Real c, Real s, Real f) {
  const Real k = Real(1) - c;
  Mat3<Real> r;
  r.m[0][0] = f * (c + k * n.x * n.x);
  r.m[0][1] = f * (k * n.x * n.y - s * n.z);
  r.m[0][2] = f * (k * n.x * n.z + s * n.y);
  r.m[1][0] = f * (k * n.y * n.x + s * n.z);
  r.m[1][1] = f * (c + k * n.y * n.y);
  r.m[1][2] = f * (k * n.y * n.z - s * n.x);
  r.m[2][0] = f * (k * n.z * n.x - s * n.y);
  r.m[2][1] = f * (k * n.z * n.y + s * n.x);
  r.m[2][2] = f * (c + k * n.z * n.z);
  return r;
}

// Gamma(k, 1) variate, k >= 1 (Marsaglia & Tsang, ACM TOMS 26 (2000) 363). Deterministic given
// the stream; the acceptance rate is above 95% for k >= 1.5. The squeeze u < 1 - 0.0331 z^4
// accepts most draws without the two logarithms (it implies the full test).
template <class Real> KOKKOS_INLINE_FUNCTION double gamma_variate(double k, ItemRng<Real>& rng) {
  const double d = k - 1.0 / 3.0, c = 1.0 / math::sqrt(9.0 * d);
  for (;;) {
    const double z = double(rng.normal());
    const double t = 1.0 + c * z;
    if (t <= 0.0) continue;
    const double v = t * t * t;
    const double u = double(rng.uniform());
    if (u < 1.0 - 0.0331 * (z * z) * (z * z)) return d * v;
    if (math::log(u) < 0.5 * z * z + d - d * v + d * math::log(v)) return d * v;
  }
}

// No members besides the solvent.
struct NoExtraMembers {
  static constexpr bool active = false;
  KOKKOS_INLINE_FUNCTION int begin(int) const { return 0; }
  KOKKOS_INLINE_FUNCTION int end(int) const { return 0; }
  template <class Real> KOKKOS_INLINE_FUNCTION Vec3<Real> velocity(int) const { return {0, 0, 0}; }
  template <class Real> KOKKOS_INLINE_FUNCTION void set_velocity(int, Vec3<Real>) const {}
  template <class Real> KOKKOS_INLINE_FUNCTION Real mass() const { return Real(0); }
};

// One cell's collision (the kernel's work item): a copyable functor, so that a launch can hand
// out the cells as it needs (srd_collision, and the coupled pipeline's overlapped launch).
template <class Real, class Wall, bool Thermostat, class Exec, class Extra = NoExtraMembers> struct CellCollision {
  Vec3View<Real, Exec> x, v;
  Kokkos::View<int*, typename Exec::memory_space> offset, members;
  Vec3<Real> shift;
  Grid<Real> g;
  Wall wall;
  CollisionParams<Real> p;
  Extra extra;

  KOKKOS_INLINE_FUNCTION void operator()(const int c) const {
    const int b = offset(c), e = offset(c + 1), n = e - b;
    const int xb = extra.begin(c), xe = extra.end(c), n_all = n + (xe - xb);
    if (n_all == 0) return;
    Vec3<Real> sum{0, 0, 0};
    Real sum2 = Real(0);
    for (int j = b; j < e; ++j) {
      const Vec3<Real> w = load3(v, members(j));
      sum += w;
      sum2 += norm2(w);
    }
    // momentum, mass and sum of m |v|^2 of all real members (solvent mass 1)
    Vec3<Real> p_all = sum;
    Real mass = Real(n);
    if constexpr (Extra::active) {
      const Real M = extra.template mass<Real>();
      for (int j = xb; j < xe; ++j) {
        const Vec3<Real> w = extra.template velocity<Real>(j);
        p_all += M * w;
        sum2 += M * norm2(w);
        mass += M;
      }
    }
    const Vec3<Real> u = (Real(1) / mass) * p_all;
    Vec3<Real> vcm = u;
    if (walls::has_wall<Wall>::value && n < p.n_fill && wall.cuts_cell(cell_corner(c, shift, g), g.a)) {
      const int nv = p.n_fill - n;
      Vec3<Real> pv{0, 0, 0};
      int nm = 0;
      if (p.mirror && nv >= n) {
        // every member is mirrored: their images sum to -sum, no depths needed
        pv = -sum;
        nm = n;
      } else if (p.mirror) {
        // the M - n < n members nearest the wall, in order of depth (ties by index)
        Real last_d = Real(-1);
        int last_i = -1;
        for (; nm < nv && nm < n; ++nm) {
          Real best_d = Real(1e30);
          int best_i = -1;
          for (int j = b; j < e; ++j) {
            const int i = members(j);
            const Real d = wall.depth(load3(x, i));
            const bool after = d > last_d || (d == last_d && i > last_i);
            if (after && (d < best_d || (d == best_d && i < best_i))) { best_d = d; best_i = i; }
          }
          pv -= load3(v, best_i);
          last_d = best_d;
          last_i = best_i;
        }
      }
      ItemRng<Real> vr(p.seed, RngPurpose::virtual_particles, p.step, uint32_t(c));
      const Real sd = math::sqrt(Real(nv - nm) * p.kT);
      pv += Vec3<Real>{sd * vr.normal(), sd * vr.normal(), sd * vr.normal()};
      vcm = (Real(1) / (Extra::active ? mass + Real(nv) : Real(p.n_fill))) * (p_all + pv);
    }
    if (n_all == 1 && !(walls::has_wall<Wall>::value)) return;
    ItemRng<Real> rng(p.seed, RngPurpose::collision, p.step, uint32_t(c));
    const Vec3<Real> axis = rng.unit_vector();
    const Mat3<Real> rot = rotation(axis, p.cos_a, p.sin_a, Real(1));
    const Vec3<Real> u_new = vcm + rot * (u - vcm);
    Real scale = Real(1);
    if (Thermostat && n_all >= 2) {
      // relative kinetic energy about u, one pass: (sum m |v|^2 - M |u|^2) / 2
      const double e_rel = 0.5 * (double(sum2) - double(mass) * double(norm2(u)));
      const double target = p.kT * gamma_variate(1.5 * (n_all - 1), rng);
      if (e_rel > 0.0) scale = Real(math::sqrt(target / e_rel));
    }
    const Mat3<Real> m = rotation(axis, p.cos_a, p.sin_a, scale);
    for (int j = b; j < e; ++j) {
      const int i = members(j);
      store3(v, i, u_new + m * (load3(v, i) - u));
    }
    if constexpr (Extra::active)
      for (int j = xb; j < xe; ++j) extra.set_velocity(j, u_new + m * (extra.template velocity<Real>(j) - u));
  }
};

template <class Real, class Wall, bool Thermostat, class Exec, class Extra = NoExtraMembers>
void srd_collision(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v, const CellList<Exec>& cl,
                   Vec3<Real> shift, const Grid<Real>& grid, const Wall& wall,
                   const CollisionParams<Real>& params, const Extra& extra = Extra{}) {
  const CellCollision<Real, Wall, Thermostat, Exec, Extra> collide{x, v, cl.offset, cl.members, shift, grid, wall, params, extra};
  // Cells handed out in runs of 256 as threads free up (dynamic schedule; ignored on a device):
  // the cells are independent and their random numbers are keyed by cell and step, so the
  // outcome does not depend on which thread takes which; on the 2-vCPU test machine one thread
  // runs ~1.4x slower than the other (bench/RESULTS.md), and a static split waits for it.
  Kokkos::parallel_for(
      MPCFLOW_LABEL("solvent::srd_collision"),
      Kokkos::RangePolicy<Exec, Kokkos::Schedule<Kokkos::Dynamic>>(exec, 0, cl.n_cells(), Kokkos::ChunkSize(256)), collide);
}
}  // namespace mpcflow::solvent
