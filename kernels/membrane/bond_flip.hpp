#pragma once
// Parallel bond flips (PHYSICS.md §4). Bond ab with triangles (a, b, c), (b, a, d) is replaced
// by cd with triangles (a, d, c), (d, b, c) and accepted with min(1, exp(-dU/kBT)).
// Conflict-free set: every bond draws a priority from the counter-based RNG keyed by
// (seed, sweep, min(a,b), max(a,b)); a bond is proposed only if it beats every bond whose quad
// shares a vertex with its own quad. Proposed bonds thus have disjoint quads: their energy
// changes are independent (the rings, hence bending energies, of other vertices are untouched)
// except through the global volume, which each flip evaluates against the sweep's V.
// The set depends only on the seed and the mesh, so it is the same on every backend.
// Rules: deg(a), deg(b) > deg_min; deg(c), deg(d) < deg_max; cd is not already a bond; the
// new bond is shorter than the tether limit l_max; the new triangles do not fold
// (their normals have a positive dot product).
// dU = bending (vertices a, b, c, d with old and new rings) + tether attraction (new minus old
// bond; repulsion acts on all pairs and is unchanged) + area (two triangles) + volume.
// Kernels:
//   flip_winner: one thread per vertex; priorities of its 2 deg quad-incident bonds (Philox);
//                writes one int64.
//   flip_attempt: one thread per bond; reads 4 winners, the 4 rings and ~40 positions for a
//                proposed bond; writes 2 triangles on acceptance; reduces the accepted count.
// The caller rebuilds the topology afterwards (topology_rebuild.hpp).
#include <cstdint>
#include "kernels/common/rng.hpp"
#include "kernels/membrane/bending_force.hpp"
#include "kernels/membrane/tether_force.hpp"

namespace mpcflow::membrane {
template <class Real> struct FlipParams {
  uint64_t seed;
  uint32_t sweep;
  Real kBT, kappa, k_S, S0, k_V;
  TetherParams<Real> tether;
  int deg_min, deg_max;
};

// Priority of bond (u, w): first Philox word keyed by (sweep, min, max); ties broken by the pair id.
KOKKOS_INLINE_FUNCTION Philox4x32 flip_draw(uint64_t seed, uint32_t sweep, int u, int w) {
  const int lo = u < w ? u : w, hi = u < w ? w : u;
  return Philox4x32::generate(seed, uint32_t(RngPurpose::bond_flip), sweep, uint32_t(lo), uint32_t(hi));
}
KOKKOS_INLINE_FUNCTION int64_t pair_id(int u, int w, int n) {
  return u < w ? int64_t(u) * n + w : int64_t(w) * n + u;
}

// Copies vertex i's ring into nb; drops `drop` if >= 0, inserts `ins` after `after` if >= 0.
template <class Space>
KOKKOS_INLINE_FUNCTION int edited_ring(const MeshTopology<Space>& topo, int i, int drop, int after, int ins, int* nb) {
  int deg = 0;
  for (int s = topo.ring_offset(i); s < topo.ring_offset(i + 1); ++s) {
    const int j = topo.ring(s);
    if (j == drop) continue;
    nb[deg++] = j;
    if (j == after) nb[deg++] = ins;
  }
  return deg;
}

template <class Real> KOKKOS_INLINE_FUNCTION Real tri_area_energy(Vec3<Real> a, Vec3<Real> b, Vec3<Real> c, Real k_S, Real S0) {
  const Real ds = Real(0.5) * norm(cross(b - a, c - a)) - S0;
  return Real(0.5) * k_S * ds * ds;
}

struct FlipCount {
  int proposed = 0, accepted = 0;
};

template <class Real, class Space>
FlipCount bond_flip_sweep(const Space& space, MeshTopology<Space>& topo, const Vec3View<Real, Space>& x,
                          const View1<int, Space>& membrane_id, const View1<Real, Space>& volume,
                          const View1<Real, Space>& volume0, const View1<int64_t, Space>& winner,
                          FlipParams<Real> p) {
  const int n = int(x.extent(0)), ne = topo.n_edges();
  const auto t = topo;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::flip_winner"), Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int v) {
        const int off = t.ring_offset(v), deg = t.ring_offset(v + 1) - off;
        uint32_t best_w = 0;
        int64_t best_id = -1;
        auto consider = [&](int u, int w) {
          const uint32_t pw = flip_draw(p.seed, p.sweep, u, w).v[0];
          const int64_t id = pair_id(u, w, n);
          if (best_id < 0 || pw > best_w || (pw == best_w && id > best_id)) { best_w = pw; best_id = id; }
        };
        for (int k = 0; k < deg; ++k) {
          consider(v, t.ring(off + k));                             // v is an end
          consider(t.ring(off + k), t.ring(off + (k + 1) % deg));  // v is opposite
        }
        winner(v) = best_id;
      });
  // One integer sum carries both counts: proposals in the high 32 bits, acceptances in the low.
  int64_t packed = 0;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("membrane::flip_attempt"), Kokkos::RangePolicy<Space>(space, 0, ne),
      KOKKOS_LAMBDA(int e, int64_t& acc) {
        const int a = t.edges(e, 0), b = t.edges(e, 1), c = t.edges(e, 2), d = t.edges(e, 3);
        const int64_t id = pair_id(a, b, n);
        if (winner(a) != id || winner(b) != id || winner(c) != id || winner(d) != id) return;
        acc += int64_t(1) << 32;
        if (t.degree(a) <= p.deg_min || t.degree(b) <= p.deg_min || t.degree(c) >= p.deg_max ||
            t.degree(d) >= p.deg_max)
          return;
        for (int s = t.ring_offset(c); s < t.ring_offset(c + 1); ++s)
          if (t.ring(s) == d) return;
        const Vec3<Real> xa = load3(x, a), xb = load3(x, b), xc = load3(x, c), xd = load3(x, d);
        const Real l_new = norm(xc - xd);
        if (l_new >= p.tether.l_max) return;
        if (dot(cross(xd - xa, xc - xa), cross(xb - xd, xc - xd)) <= Real(0)) return;
        // bending: old and new rings of the four quad vertices
        int nb[kMaxRing];
        const int quad[4] = {a, b, c, d};
        const int drop[4] = {b, a, -1, -1}, after[4] = {-1, -1, a, b}, ins[4] = {-1, -1, d, c};
        Real du = 0;
        for (int q = 0; q < 4; ++q) {
          Vec3<Real> L;
          Real sigma;
          const int d0 = edited_ring(t, quad[q], -1, -1, -1, nb);
          const Real e0 = vertex_curvature(x, quad[q], nb, d0, L, sigma);
          const int d1 = edited_ring(t, quad[q], drop[q], after[q], ins[q], nb);
          du += Real(0.5) * p.kappa * (vertex_curvature(x, quad[q], nb, d1, L, sigma) - e0);
        }
        Real u_new, u_old, dudr;
        p.tether.attraction(l_new, u_new, dudr);
        p.tether.attraction(norm(xa - xb), u_old, dudr);
        du += u_new - u_old;
        du += tri_area_energy(xa, xd, xc, p.k_S, p.S0) + tri_area_energy(xd, xb, xc, p.k_S, p.S0) -
              tri_area_energy(xa, xb, xc, p.k_S, p.S0) - tri_area_energy(xb, xa, xd, p.k_S, p.S0);
        // volume change = signed tetrahedron (new minus old triangles, taken relative to c)
        const Real dv = -dot(xb - xc, cross(xa - xc, xd - xc)) / Real(6);
        const int m = membrane_id(a);
        du += p.k_V * (volume(m) - volume0(m)) * dv + Real(0.5) * p.k_V * dv * dv;
        const Philox4x32 r = flip_draw(p.seed, p.sweep, a, b);
        const Real u = Real((double(r.v[1]) + 0.5) * 2.3283064365386963e-10);
        if (du > Real(0) && u >= math::exp(-du / p.kBT)) return;
        const int t0 = t.edge_tri(e, 0), t1 = t.edge_tri(e, 1);
        t.triangles(t0, 0) = a; t.triangles(t0, 1) = d; t.triangles(t0, 2) = c;
        t.triangles(t1, 0) = d; t.triangles(t1, 1) = b; t.triangles(t1, 2) = c;
        ++acc;
      },
      packed);
  FlipCount out;
  out.proposed = int(packed >> 32);
  out.accepted = int(packed & 0xffffffff);
  return out;
}
}  // namespace mpcflow::membrane
