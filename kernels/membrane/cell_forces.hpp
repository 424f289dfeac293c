#pragma once
// All force terms of one membrane in one team (docs/physics.md §6), for the league-over-membranes
// kernels of membrane_substeps.hpp: the work of a cell stays in one team (on a CPU one or a few
// threads, its ~60 KB of state in their cache), so many cells cost linearly and a cell pays
// no fork/join per term. Four passes, each a loop over triangles or a gather over vertices (no
// atomics, fixed order: bitwise the same on every backend, thread count and team size),
// separated by the only four team barriers of a force evaluation:
//   triangle  per triangle once: normal n = (r1 - r0) x (r2 - r0) (|n| = 2S for all three
//             corners), the three cotangents cot_k = (u.w)/|n| and their gradients with respect
//             to the two other corners, the area factor k_S (S - S0) / (2|n|), (k_S/2)(S - S0)^2,
//             and the signed volume r0.(r1 x r2) relative to the membrane's first vertex, summed
//             per block of 8 triangles (the triangle and corner passes share out the same blocks).
//   vertex    per vertex, over its ring: L_i = sum_j w_ij (r_i - r_j), sigma_i = (1/4) sum_j
//             w_ij r_ij^2 from the stored cotangents, A_i = kappa L_i / sigma_i,
//             B_i = kappa |L_i|^2 / (2 sigma_i^2) (bending_force.hpp); tether attraction and the
//             bond-length check (ring), repulsion (list; other membranes' from f_ext,
//             cross_membrane_force.hpp), springs, the vertex wall
//             (kernels/coupling/vertex_wall.hpp), the body force m g z^ (membrane.gravity; no
//             energy, z being periodic): a partial force and energy. A team
//             max-reduction of the displacements since the list was built (which is the pass's
//             barrier) says whether the list still holds; if not, the list is rebuilt and the
//             pass repeated (every few substeps).
//   corner    per triangle once: the bending force on each corner from the three angles of this
//             triangle (chain rule through the stored cotangent gradients, bending_force.hpp)
//             plus the area force -k_S (S - S0) dS/dr; 9 reals.
//   gather    V_m = (1/6) sum over the triangle pass's per-block partials in block order (every
//             thread the same sum: no barrier; a thread reads one partial per 8 triangles, not
//             the other thread's per-triangle terms, membrane_team.hpp), then per vertex: its partial force + its corners' forces + the volume force
//             -k_V (V - V0) dV/dr; writes f and e. With a kick, the closing half kick
//             v += (dt/2m) f and the stability check (stability_check.hpp), whose lowest
//             failing vertex per membrane is kept as 8 * (vertex - first vertex) + reason; and
//             with a next substep, that substep's kick and drift (langevin_verlet.hpp) on the
//             vertex's own x, v (the gather reads no other vertex's position).
// Excluded-volume list: all pairs of the membrane closer than l_c1 + skin, rebuilt when
// 2 max_i |(x_i - xl_i) - (x_0 - xl_0)| > skin (xl = positions at the last build, vertex 0 the
// membrane's first: a common translation never triggers a rebuild). Build: the vertices sorted
// along the axis of the largest extent (insertion sort from the previous order, nearly
// linear), then each vertex scans its sorted neighbourhood while the axis distance is below the
// cutoff (sweep and prune).
// Each term can be switched off (a bit mask), so one term alone gives the forces the
// diagnosis and the tests need.
#include "kernels/coupling/vertex_wall.hpp"
#include "kernels/membrane/bending_force.hpp"
#include "kernels/membrane/langevin_verlet.hpp"
#include "kernels/membrane/membrane_team.hpp"
#include "kernels/membrane/spring_network_force.hpp"
#include "kernels/membrane/stability_check.hpp"
#include "kernels/membrane/tether_force.hpp"

namespace mpcflow::membrane {
enum TermBit : unsigned {
  kTetherBit = 1, kBendingBit = 2, kAreaVolumeBit = 4, kSpringsBit = 8, kWallBit = 16, kBodyForceBit = 32
};
constexpr int kTriData = 35;   // per triangle: see the slots below
constexpr int kMaxList = 64;   // list entries per vertex: more cannot fit within l_c1 + skin
                               // at mutual distances > l_min (a packing bound)
constexpr int kStable = 2147483647;  // unstable(m) of a membrane with no failing vertex
// (an enum, not constexpr ints: View indices are taken by reference, which device code cannot
// bind to a host constant)
namespace slot {
enum : int { cot = 0, g_next = 3, g_prev = 12, normal = 21, area_coef = 24, area_e = 25, force = 26 };
}

template <class Real> struct CellForceParams {
  TetherParams<Real> tether;
  Real kappa, k_S, S0, k_V, k_el;
  Real skin;
  unsigned terms;
  coupling::VertexWall<Real> wall;
  bool cross = false;  // add the other membranes' repulsion f_ext, e_ext (cross_membrane_force.hpp)
  Real body_force = 0;  // m g along z on every vertex (kBodyForceBit); no energy: z is periodic
};

template <class Real, class Space> struct CellForceScratch {
  using mem = typename Space::memory_space;
  Kokkos::View<Real* [kTriData], Kokkos::LayoutRight, mem> tri;
  Vec3View<Real, Space> A, x_list, f_vertex, f_ext;       // f_vertex, e_vertex: the vertex pass's share
  View1<Real, Space> B, e_vertex, e_ext;                  // f_ext, e_ext: from other membranes
  View1<Real, Space> volume_block;                        // sums of r0.(r1 x r2) per block (membrane_team.hpp)
  Kokkos::View<int* [kMaxList], Kokkos::LayoutRight, mem> list;
  View1<int, Space> list_n, order;                        // order: vertices sorted along the sweep axis
  View1<Real, Space> key;                                 // their coordinate on that axis
  View1<int, Space> list_valid, list_overflow, unstable;  // per membrane
  CellForceScratch() = default;
  CellForceScratch(int n_vertices, int n_triangles, int n_membranes)
      : tri("membrane::tri_data", n_triangles), A("membrane::bending_A", n_vertices),
        x_list("membrane::x_list", n_vertices), f_vertex("membrane::f_vertex", n_vertices),
        f_ext("membrane::f_ext", n_vertices), B("membrane::bending_B", n_vertices),
        e_vertex("membrane::e_vertex", n_vertices), e_ext("membrane::e_ext", n_vertices),
        volume_block("membrane::volume_block", sum_blocks(n_triangles, n_membranes)),
        list("membrane::list", n_vertices), list_n("membrane::list_n", n_vertices),
        order("membrane::list_order", n_vertices), key("membrane::list_key", n_vertices),
        list_valid("membrane::list_valid", n_membranes), list_overflow("membrane::list_overflow", n_membranes),
        unstable("membrane::unstable", n_membranes) {}
};

// What a force evaluation does after the forces: kick > 0 closes the substep (v += kick f,
// stability check with dt, max_step); drift (with kick) also runs the next substep's kick and
// drift with lp, ou (kThermostat: BAOAB's O step).
template <class Real> struct SubstepClose {
  Real kick = 0, dt = 0, max_step = 0;
  const LangevinParams<Real>* drift = nullptr;
  const OuCoefficients<Real>* ou = nullptr;
};

// The force terms of one membrane; a copyable functor (Views and parameters) whose passes a
// team runs for membrane m. f and e are the outputs (the state's, or scratch for one term).
template <class Real, class Space> struct CellForces {
  using mem = typename Space::memory_space;
  Vec3View<Real, Space> x, v, f;
  View1<Real, Space> e;
  View1<int, Space> vertex_offset, triangle_offset;
  View1<Real, Space> volume, volume0;
  MeshTopology<Space> topo;
  SpringNetwork<Space> springs;
  CellForceScratch<Real, Space> s;
  CellForceParams<Real> p;

  KOKKOS_INLINE_FUNCTION void report(int m, int i, int why) const {
    if (why != int(Instability::none)) Kokkos::atomic_fetch_min(&s.unstable(m), 8 * (i - vertex_offset(m)) + why);
  }

  template <class Member> KOKKOS_INLINE_FUNCTION void build_list(const Member& team, int m) const {
    const int v0 = vertex_offset(m), v1 = vertex_offset(m + 1);
    const Real rc = p.tether.l_c1 + p.skin;
    Kokkos::single(Kokkos::PerTeam(team), [&]() {
      Vec3<Real> lo = load3(x, v0), hi = lo;
      for (int i = v0; i < v1; ++i)
        for (int d = 0; d < 3; ++d) {
          const Real c = x(i, d);
          lo[d] = c < lo[d] ? c : lo[d];
          hi[d] = c > hi[d] ? c : hi[d];
        }
      const Vec3<Real> ext = hi - lo;
      const int ax = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
      if (!s.list_valid(m))
        for (int i = v0; i < v1; ++i) s.order(i) = i;
      // insertion sort by (key, id) from the previous order
      for (int q = v0; q < v1; ++q) {
        const int id = s.order(q);
        const Real k = x(id, ax);
        int r = q - 1;
        for (; r >= v0 && (s.key(r) > k || (s.key(r) == k && s.order(r) > id)); --r) {
          s.order(r + 1) = s.order(r);
          s.key(r + 1) = s.key(r);
        }
        s.order(r + 1) = id;
        s.key(r + 1) = k;
      }
    });
    team.team_barrier();
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, v0, v1), [&](int q) {
      const int i = s.order(q);
      const Vec3<Real> xi = load3(x, i);
      const Real ki = s.key(q);
      int n = 0;
      auto take = [&](int r) {
        const int j = s.order(r);
        if (norm2(xi - load3(x, j)) >= rc * rc) return;
        if (n < kMaxList) s.list(i, n) = j;
        ++n;
      };
      for (int r = q - 1; r >= v0 && ki - s.key(r) < rc; --r) take(r);
      for (int r = q + 1; r < v1 && s.key(r) - ki < rc; ++r) take(r);
      if (n > kMaxList) { Kokkos::atomic_fetch_max(&s.list_overflow(m), n); n = kMaxList; }
      s.list_n(i) = n;
      store3(s.x_list, i, xi);
    });
    team.team_barrier();
    Kokkos::single(Kokkos::PerTeam(team), [&]() { s.list_valid(m) = 1; });
  }

  // The vertex pass of vertex i (see the top); report: flag bad bonds and the wall.
  KOKKOS_INLINE_FUNCTION void vertex_terms(int m, int i, bool report_bad) const {
    const auto tri = topo.triangles;
    const bool bend = p.terms & kBendingBit, teth = p.terms & kTetherBit;
    const int deg = topo.deg(i);
    const Vec3<Real> xi = load3(x, i);
    Vec3<Real> fi{0, 0, 0}, L{0, 0, 0};
    Real ei = 0, sigma = 0;
    int why = int(Instability::none);
    if (bend || teth) {
      int t_prev = topo.ring_tri(i, deg - 1);
      for (int k = 0; k < deg; ++k) {
        const Vec3<Real> d = xi - load3(x, topo.ring(i, k));
        if (bend) {
          // cot at the corner opposite bond (i, j) in triangle k (i, j, next) and k-1 (i, prev, j)
          const int t = topo.ring_tri(i, k);
          const Real c1 = s.tri(t, slot::cot + (corner_of(tri, t, i) + 2) % 3);
          const Real c2 = s.tri(t_prev, slot::cot + (corner_of(tri, t_prev, i) + 1) % 3);
          const Real w = Real(0.5) * (c1 + c2);
          L += w * d;
          sigma += Real(0.25) * w * norm2(d);
          t_prev = t;
        }
        const Real rr = norm(d);
        if (teth) {
          Real u, du;
          p.tether.attraction(rr, u, du);
          fi -= (du / rr) * d;
          ei += Real(0.5) * u;
        }
        if (why == int(Instability::none) && rr <= p.tether.l_min) why = int(Instability::bond_short);
        if (why == int(Instability::none) && rr >= p.tether.l_max) why = int(Instability::bond_long);
      }
      if (bend) {
        const Real l2s = norm2(L) / sigma;
        store3(s.A, i, (p.kappa / sigma) * L);
        s.B(i) = Real(0.5) * p.kappa * l2s / sigma;
        ei += Real(0.5) * p.kappa * l2s;
      }
    }
    if (teth)
      for (int q = 0; q < s.list_n(i); ++q) {
        const Vec3<Real> d = xi - load3(x, s.list(i, q));
        if (norm2(d) >= p.tether.l_c1 * p.tether.l_c1) continue;  // beyond the repulsion
        const Real rr = norm(d);
        Real u, du;
        p.tether.repulsion(rr, u, du);
        fi -= (du / rr) * d;
        ei += Real(0.5) * u;
      }
    if (teth && p.cross) {
      fi += load3(s.f_ext, i);
      ei += s.e_ext(i);
    }
    if (p.terms & kSpringsBit) spring_gather(springs, x, i, p.k_el, fi, ei);
    if ((p.terms & kWallBit) && !p.wall.apply(xi, fi, ei)) why = int(Instability::beyond_wall);
    if (p.terms & kBodyForceBit) fi.z += p.body_force;
    store3(s.f_vertex, i, fi);
    s.e_vertex(i) = ei;
    if (report_bad) report(m, i, why);
  }

  template <class Member> KOKKOS_INLINE_FUNCTION void vertex_pass(const Member& team, int m, bool report_bad) const {
    const int v0 = vertex_offset(m), v1 = vertex_offset(m + 1);
    if (!(p.terms & kTetherBit)) {
      Kokkos::parallel_for(Kokkos::TeamThreadRange(team, v0, v1), [&](int i) { vertex_terms(m, i, report_bad); });
      team.team_barrier();
      return;
    }
    // the list check rides on the pass: its reduction is the pass's barrier
    const bool valid = s.list_valid(m);
    const Vec3<Real> d0 = load3(x, v0) - load3(s.x_list, v0);
    Real worst = 0;
    Kokkos::parallel_reduce(
        Kokkos::TeamThreadRange(team, v0, v1),
        [&](int i, Real& w) {
          const Real d2 = norm2(load3(x, i) - load3(s.x_list, i) - d0);
          if (d2 > w) w = d2;
          vertex_terms(m, i, report_bad);
        },
        Kokkos::Max<Real>(worst));
    if (valid && Real(4) * worst <= p.skin * p.skin) return;
    build_list(team, m);
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, v0, v1), [&](int i) { vertex_terms(m, i, report_bad); });
    team.team_barrier();
  }

  template <class Member> KOKKOS_INLINE_FUNCTION void triangle_pass(const Member& team, int m) const {
    const auto tri = topo.triangles;
    const Vec3<Real> o = load3(x, vertex_offset(m));
    triangle_blocks(team, m, triangle_offset(m), triangle_offset(m + 1), s.volume_block, [&](int t) {
      const Vec3<Real> r[3] = {load3(x, tri(t, 0)), load3(x, tri(t, 1)), load3(x, tri(t, 2))};
      const Vec3<Real> n = cross(r[1] - r[0], r[2] - r[0]);
      const Real two_s = norm(n), ic = Real(1) / two_s, ic3 = ic * ic * ic;
      for (int k = 0; k < 3; ++k) {
        const Vec3<Real> u = r[(k + 1) % 3] - r[k], w = r[(k + 2) % 3] - r[k];
        const Real d = dot(u, w), uu = norm2(u), ww = norm2(w), dc3 = d * ic3;
        const Vec3<Real> gn = ic * w - dc3 * (ww * u - d * w), gp = ic * u - dc3 * (uu * w - d * u);
        s.tri(t, slot::cot + k) = d * ic;
        s.tri(t, slot::g_next + 3 * k) = gn.x; s.tri(t, slot::g_next + 3 * k + 1) = gn.y; s.tri(t, slot::g_next + 3 * k + 2) = gn.z;
        s.tri(t, slot::g_prev + 3 * k) = gp.x; s.tri(t, slot::g_prev + 3 * k + 1) = gp.y; s.tri(t, slot::g_prev + 3 * k + 2) = gp.z;
      }
      const Real ds = Real(0.5) * two_s - p.S0;
      s.tri(t, slot::normal) = n.x; s.tri(t, slot::normal + 1) = n.y; s.tri(t, slot::normal + 2) = n.z;
      s.tri(t, slot::area_coef) = p.k_S * ds * Real(0.5) * ic;
      s.tri(t, slot::area_e) = Real(0.5) * p.k_S * ds * ds;
      return dot(r[0] - o, cross(r[1] - o, r[2] - o));
    });
  }

  template <class Member> KOKKOS_INLINE_FUNCTION void corner_pass(const Member& team, int m) const {
    const auto tri = topo.triangles;
    const bool bend = p.terms & kBendingBit, area = p.terms & kAreaVolumeBit;
    auto g_of = [](Vec3<Real> xp, Vec3<Real> xq, Vec3<Real> Ap, Vec3<Real> Aq, Real Bp, Real Bq) {
      const Vec3<Real> d = xp - xq;
      return Real(0.5) * dot(Ap - Aq, d) - Real(0.125) * (Bp + Bq) * norm2(d);
    };
    for_triangle_blocks(team, triangle_offset(m), triangle_offset(m + 1), [&](int t) {
      const int id[3] = {tri(t, 0), tri(t, 1), tri(t, 2)};
      const Vec3<Real> r[3] = {load3(x, id[0]), load3(x, id[1]), load3(x, id[2])};
      auto g3 = [&](int base) { return Vec3<Real>{s.tri(t, base), s.tri(t, base + 1), s.tri(t, base + 2)}; };
      Vec3<Real> A[3], fc[3];
      Real B[3], g[3];  // g[k]: of the bond opposite corner k
      if (bend) {
        for (int k = 0; k < 3; ++k) { A[k] = load3(s.A, id[k]); B[k] = s.B(id[k]); }
        for (int k = 0; k < 3; ++k) {
          const int a = (k + 1) % 3, b = (k + 2) % 3;
          g[k] = g_of(r[a], r[b], A[a], A[b], B[a], B[b]);
        }
      }
      const Vec3<Real> n = g3(slot::normal);
      for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;  // corner k = i, then a, b counter-clockwise
        Vec3<Real> grad{0, 0, 0};
        if (bend) {
          // angle at i, opposite bond ab: i enters only through the cotangent
          grad -= g[k] * (g3(slot::g_next + 3 * k) + g3(slot::g_prev + 3 * k));
          // angle at a (i is its previous corner), opposite bond ib
          grad += g[a] * g3(slot::g_prev + 3 * a) +
                  s.tri(t, slot::cot + a) * (Real(0.5) * (A[k] - A[b]) - Real(0.25) * (B[k] + B[b]) * (r[k] - r[b]));
          // angle at b (i is its next corner), opposite bond ia
          grad += g[b] * g3(slot::g_next + 3 * b) +
                  s.tri(t, slot::cot + b) * (Real(0.5) * (A[k] - A[a]) - Real(0.25) * (B[k] + B[a]) * (r[k] - r[a]));
        }
        fc[k] = Vec3<Real>{-grad.x, -grad.y, -grad.z};
        if (area) fc[k] -= s.tri(t, slot::area_coef) * cross(r[a] - r[b], n);
      }
      for (int k = 0; k < 3; ++k) {
        s.tri(t, slot::force + 3 * k) = fc[k].x;
        s.tri(t, slot::force + 3 * k + 1) = fc[k].y;
        s.tri(t, slot::force + 3 * k + 2) = fc[k].z;
      }
    });
  }

  template <bool kThermostat, class Member>
  KOKKOS_INLINE_FUNCTION void gather_pass(const Member& team, int m, const SubstepClose<Real>& close) const {
    const auto tri = topo.triangles;
    const bool bend = p.terms & kBendingBit, area = p.terms & kAreaVolumeBit;
    const int v0 = vertex_offset(m);
    Real dv = 0;
    if (area) {
      // every thread the same sum of the blocks' partials
      const Real vm = block_total(s.volume_block, m, triangle_offset(m), triangle_offset(m + 1)) / Real(6);
      Kokkos::single(Kokkos::PerTeam(team), [&]() { volume(m) = vm; });
      dv = vm - volume0(m);
    }
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, v0, vertex_offset(m + 1)), [&](int i) {
      const int deg = topo.deg(i);
      Vec3<Real> fi = load3(s.f_vertex, i), gv{0, 0, 0};
      Real ei = s.e_vertex(i);
      if (area && i == v0) ei += Real(0.5) * p.k_V * dv * dv;
      if (bend || area)
        for (int k = 0; k < deg; ++k) {
          const int t = topo.ring_tri(i, k);
          const int r = corner_of(tri, t, i);
          fi += Vec3<Real>{s.tri(t, slot::force + 3 * r), s.tri(t, slot::force + 3 * r + 1),
                           s.tri(t, slot::force + 3 * r + 2)};
          if (area) {
            ei += s.tri(t, slot::area_e) / Real(3);
            gv += Vec3<Real>{s.tri(t, slot::normal), s.tri(t, slot::normal + 1), s.tri(t, slot::normal + 2)};
          }
        }
      if (area) fi -= (p.k_V * dv / Real(6)) * gv;
      store3(f, i, fi);
      e(i) = ei;
      if (close.kick > Real(0)) {
        Vec3<Real> xi = load3(x, i), vi = load3(v, i) + close.kick * fi;
        int why = int(Instability::none);
        if (!finite(norm2(xi)) || !finite(norm2(vi)) || !finite(norm2(fi))) why = int(Instability::not_finite);
        else if (norm(vi) * close.dt > close.max_step) why = int(Instability::large_step);
        report(m, i, why);
        if (close.drift && why == int(Instability::none)) {
          kick_drift_values<kThermostat>(xi, vi, fi, *close.drift, *close.ou, i);
          store3(x, i, xi);
        }
        store3(v, i, vi);
      }
    });
    team.team_barrier();
  }

  // All passes; close as in gather_pass.
  template <bool kThermostat = false, class Member>
  KOKKOS_INLINE_FUNCTION void compute(const Member& team, int m, const SubstepClose<Real>& close = {}) const {
    const bool tri_terms = p.terms & (kBendingBit | kAreaVolumeBit);
    if (tri_terms) {
      triangle_pass(team, m);
      team.team_barrier();
    }
    vertex_pass(team, m, close.kick > Real(0));
    if (tri_terms) {
      corner_pass(team, m);
      team.team_barrier();
    }
    gather_pass<kThermostat>(team, m, close);
  }
};

// Forces and energies of every membrane into c.f, c.e (volumes into c.volume).
template <class Real, class Space> void cell_forces(const Space& space, const CellForces<Real, Space>& c) {
  const int nm = int(c.volume.extent(0));
  using Member = typename Kokkos::TeamPolicy<Space>::member_type;
  Kokkos::parallel_for(MPCFLOW_LABEL("membrane::cell_forces"),
                       Kokkos::TeamPolicy<Space>(space, nm, membrane_team_size(space, nm)),
                       KOKKOS_LAMBDA(const Member& team) { c.compute(team, team.league_rank()); });
}
}  // namespace mpcflow::membrane
