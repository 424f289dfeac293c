#pragma once
// Parallel bond flips (docs/physics.md §6). Bond ab with triangles (a, b, c), (b, a, d) is
// replaced by cd with triangles (a, d, c), (d, b, c) and accepted with min(1, exp(-dU/kBT)).
// Conflict-free set: every bond has one priority per sweep, the first Philox word keyed by
// (seed, sweep, min(a,b), max(a,b)) (ties by the pair id); a bond is proposed only if it beats
// every bond whose quad shares a vertex with its own quad. Proposed bonds thus have disjoint
// quads: their energy changes are independent (the rings, hence bending energies, of other
// vertices are untouched) except through the global volume, which each flip evaluates against
// the sweep's V, and each accepted flip patches its own four rings and five edges in place.
// The set depends only on the seed and the mesh, so it is the same on every backend.
// Rules: deg(a), deg(b) > deg_min; deg(c), deg(d) < deg_max; cd is not already a bond; the
// new bond is shorter than the tether limit l_max; the new triangles do not fold (their
// normals have a positive dot product); sigma_i > 0 on the new rings of a, b, c, d (the
// bending energy |L|^2/sigma is meaningless otherwise); a finite dU (a NaN dU fails
// "dU <= 0 or u < exp(-dU)" and is rejected); and the pipeline's veto (e.g. a solvent particle
// inside the tetrahedron abcd, which the flip would move through the membrane).
// dU = bending (vertices a, b, c, d with old and new rings) + tether attraction (new minus old
// bond; repulsion acts on all pairs and is unchanged) + area (two triangles) + volume.
// Kernel: one launch, a league over membranes with one team per membrane (as the force pass,
// cell_forces.hpp; on a CPU one thread per cell, or a few for fewer cells than threads), in three
// passes separated by two team barriers (as five launches and a count reset, each paid ~4.5 us of
// fork and join at 2 threads beside ~30 us of work for a 500-vertex cell, bench/RESULTS.md):
//   priority: per bond one Philox block, writes one uint32; per triangle its volume term
//             (9 reals read), summed per block of 8 triangles and after the barrier over the
//             blocks by every thread (V the same for any team size, membrane_team.hpp);
//   winner:   per vertex the priorities of its 2 deg quad-incident bonds (ring_edge, tri_edge);
//             writes one int64;
//   attempt:  per bond; reads 4 winners, the 4 rings and ~40 positions for a proposed bond; on
//             acceptance writes 2 triangles, 4 rings, 5 edges, and marks the membrane's forces
//             stale; counts into its membrane's 4 ints (atomics), summed on the host.
// A membrane's bonds are the contiguous range [3 T0/2, 3 T1/2) of its triangles [T0, T1): bonds
// are numbered by vertex (topology_rebuild.hpp), a closed surface has 3T/2 of them, and a flip
// keeps a bond's id.
#include <cstdint>
#include <type_traits>
#include <utility>
#include "kernels/common/rng.hpp"
#include "kernels/membrane/bending_force.hpp"
#include "kernels/membrane/membrane_team.hpp"
#include "kernels/membrane/tether_force.hpp"

namespace mpcflow::membrane {
template <class Real> struct FlipParams {
  uint64_t seed;
  uint32_t sweep;
  Real kBT, kappa, k_S, S0, k_V;
  TetherParams<Real> tether;
  int deg_min, deg_max;
};

// The draw of bond (u, w): word 0 its priority, word 1 its Metropolis uniform.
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
  for (int k = 0; k < topo.deg(i); ++k) {
    const int j = topo.ring(i, k);
    if (j == drop) continue;
    nb[deg++] = j;
    if (j == after) nb[deg++] = ins;
  }
  return deg;
}
template <class Space> KOKKOS_INLINE_FUNCTION int ring_slot(const MeshTopology<Space>& topo, int i, int j) {
  for (int k = 0; k < topo.deg(i); ++k)
    if (topo.ring(i, k) == j) return k;
  return -1;
}
// Ring edits of a flip: remove slot k of vertex i, or insert (j, tri, edge) after slot k.
template <class Space> KOKKOS_INLINE_FUNCTION void ring_remove(const MeshTopology<Space>& topo, int i, int k) {
  const int d = topo.deg(i);
  for (int q = k; q + 1 < d; ++q) {
    topo.ring(i, q) = topo.ring(i, q + 1);
    topo.ring_tri(i, q) = topo.ring_tri(i, q + 1);
    topo.ring_edge(i, q) = topo.ring_edge(i, q + 1);
  }
  topo.deg(i) = d - 1;
}
template <class Space>
KOKKOS_INLINE_FUNCTION void ring_insert(const MeshTopology<Space>& topo, int i, int k, int j, int tri, int edge) {
  const int d = topo.deg(i);
  for (int q = d; q > k + 1; --q) {
    topo.ring(i, q) = topo.ring(i, q - 1);
    topo.ring_tri(i, q) = topo.ring_tri(i, q - 1);
    topo.ring_edge(i, q) = topo.ring_edge(i, q - 1);
  }
  topo.ring(i, k + 1) = j;
  topo.ring_tri(i, k + 1) = tri;
  topo.ring_edge(i, k + 1) = edge;
  topo.deg(i) = d + 1;
}
// Edge e now borders triangle tri through its directed side from -> to, opposite vertex opp.
template <class Space>
KOKKOS_INLINE_FUNCTION void set_edge_side(const MeshTopology<Space>& topo, int e, int from, int opp, int tri) {
  const int side = topo.edges(e, 0) == from ? 0 : 1;
  topo.edges(e, 2 + side) = opp;
  topo.edge_tri(e, side) = tri;
}

template <class Real> KOKKOS_INLINE_FUNCTION Real tri_area_energy(Vec3<Real> a, Vec3<Real> b, Vec3<Real> c, Real k_S, Real S0) {
  const Real ds = Real(0.5) * norm(cross(b - a, c - a)) - S0;
  return Real(0.5) * k_S * ds * ds;
}

struct FlipCount {  // 64-bit: a run's totals pass 2^31 proposals after ~4e7 sweeps
  int64_t proposed = 0, accepted = 0, rejected_sigma = 0, rejected_nonfinite = 0;
  FlipCount& operator+=(const FlipCount& c) {
    proposed += c.proposed;
    accepted += c.accepted;
    rejected_sigma += c.rejected_sigma;
    rejected_nonfinite += c.rejected_nonfinite;
    return *this;
  }
};
// No veto: every flip the energy accepts is made.
struct NoFlipVeto {
  KOKKOS_INLINE_FUNCTION bool operator()(int /*edge*/, int /*a*/, int /*b*/, int /*c*/, int /*d*/) const { return false; }
};
// A per-edge mask: mask(e) != 0 vetoes flipping edge e this sweep.
template <class Space> struct EdgeMaskVeto {
  View1<const int, Space> mask;
  KOKKOS_INLINE_FUNCTION bool operator()(int e, int, int, int, int) const { return mask(e) != 0; }
};

// A veto is called as veto(edge, a, b, c, d) or, if it takes four ints, veto(a, b, c, d).
template <class V> struct VetoTakesEdge {
  template <class U> static auto test(int) -> decltype(std::declval<const U&>()(0, 0, 0, 0, 0), std::true_type());
  template <class> static std::false_type test(...);
  static constexpr bool value = decltype(test<V>(0))::value;
};
template <class V> KOKKOS_INLINE_FUNCTION bool flip_vetoed(const V& veto, int e, int a, int b, int c, int d) {
  if constexpr (VetoTakesEdge<V>::value) return veto(e, a, b, c, d);
  else return veto(a, b, c, d);
}

template <class Real, class Space> struct FlipScratch {
  View1<uint32_t, Space> priority;  // per edge
  View1<int64_t, Space> winner;     // per vertex
  View1<Real, Space> volume_block;  // per block of triangles: 6 x their signed tetrahedra with the first vertex
  Kokkos::View<int* [4], Kokkos::LayoutRight, typename Space::memory_space> count;  // per membrane
  FlipScratch() = default;
  FlipScratch(int n_vertices, int n_edges, int n_triangles, int n_membranes)
      : priority("membrane::flip_priority", n_edges), winner("membrane::flip_winner", n_vertices),
        volume_block("membrane::flip_volume_block", sum_blocks(n_triangles, n_membranes)), count("membrane::flip_count", n_membranes) {}
};

// The largest (priority, pair id) over the bonds of vertex v's quads: the bonds v ends and the
// sides opposite v; a branch-free maximum, the comparisons being coin flips.
template <class Space>
KOKKOS_INLINE_FUNCTION int64_t flip_winner(const MeshTopology<Space>& t, const View1<uint32_t, Space>& prio, int v,
                                           int n) {
  const int deg = t.deg(v);
  uint32_t best_w = 0;
  int64_t best_id = -1;
  auto consider = [&](int u, int w, int e) {
    const uint32_t pw = prio(e);
    const int64_t id = pair_id(u, w, n);
    const bool better = (pw > best_w) | ((pw == best_w) & (id > best_id));
    best_w = better ? pw : best_w;
    best_id = better ? id : best_id;
  };
  for (int k = 0; k < deg; ++k) {
    const int u = t.ring(v, k), w = t.ring(v, (k + 1) % deg), tr = t.ring_tri(v, k);
    consider(v, u, t.ring_edge(v, k));                                         // v is an end
    consider(u, w, t.tri_edge(tr, (corner_of(t.triangles, tr, v) + 1) % 3));  // v is opposite
  }
  return best_id;
}

enum class FlipOutcome { not_proposed, refused, rejected_sigma, rejected_nonfinite, accepted };

// The attempt of bond e in a sweep whose membrane volume is V (winners current): the rules,
// dU, Metropolis, the veto, and on acceptance the in-place patch of the topology.
template <class Real, class Space, class Veto>
KOKKOS_INLINE_FUNCTION FlipOutcome flip_attempt(const MeshTopology<Space>& t, const Vec3View<Real, Space>& x,
                                                const View1<int64_t, Space>& winner, int e, int n, Real V, Real V0,
                                                const FlipParams<Real>& p, const Veto& veto) {
  // the ends first: they never change in this sweep, and a bond bordering a proposed quad
  // loses at one of them, so it does not read the fields that flip is rewriting
  const int a = t.edges(e, 0), b = t.edges(e, 1);
  const int64_t id = pair_id(a, b, n);
  if (winner(a) != id || winner(b) != id) return FlipOutcome::not_proposed;
  const int c = t.edges(e, 2), d = t.edges(e, 3);
  if (winner(c) != id || winner(d) != id) return FlipOutcome::not_proposed;
  if (t.deg(a) <= p.deg_min || t.deg(b) <= p.deg_min || t.deg(c) >= p.deg_max || t.deg(d) >= p.deg_max)
    return FlipOutcome::refused;
  if (ring_slot(t, c, d) >= 0) return FlipOutcome::refused;
  const Vec3<Real> xa = load3(x, a), xb = load3(x, b), xc = load3(x, c), xd = load3(x, d);
  const Real l_new = norm(xc - xd);
  if (l_new >= p.tether.l_max) return FlipOutcome::refused;
  if (dot(cross(xd - xa, xc - xa), cross(xb - xd, xc - xd)) <= Real(0)) return FlipOutcome::refused;
  // bending: old and new rings of the four quad vertices
  int nb[kMaxRing];
  const int quad[4] = {a, b, c, d};
  const int drop[4] = {b, a, -1, -1}, after[4] = {-1, -1, a, b}, ins[4] = {-1, -1, d, c};
  Real du = 0;
  for (int q = 0; q < 4; ++q) {
    Vec3<Real> L;
    Real sigma;
    const int d0 = edited_ring(t, quad[q], -1, -1, -1, nb);
    const Real u0 = vertex_curvature(x, quad[q], nb, d0, L, sigma);
    const int d1 = edited_ring(t, quad[q], drop[q], after[q], ins[q], nb);
    const Real u1 = vertex_curvature(x, quad[q], nb, d1, L, sigma);
    if (!(sigma > Real(0))) return FlipOutcome::rejected_sigma;
    du += Real(0.5) * p.kappa * (u1 - u0);
  }
  Real u_new, u_old, dudr;
  p.tether.attraction(l_new, u_new, dudr);
  p.tether.attraction(norm(xa - xb), u_old, dudr);
  du += u_new - u_old;
  du += tri_area_energy(xa, xd, xc, p.k_S, p.S0) + tri_area_energy(xd, xb, xc, p.k_S, p.S0) -
        tri_area_energy(xa, xb, xc, p.k_S, p.S0) - tri_area_energy(xb, xa, xd, p.k_S, p.S0);
  // volume change = signed tetrahedron (new minus old triangles, taken relative to c)
  const Real dv = -dot(xb - xc, cross(xa - xc, xd - xc)) / Real(6);
  du += p.k_V * (V - V0) * dv + Real(0.5) * p.k_V * dv * dv;
  if (!finite(du)) return FlipOutcome::rejected_nonfinite;
  const Philox4x32 r = flip_draw(p.seed, p.sweep, a, b);
  const Real u = Real((double(r.v[1]) + 0.5) * 2.3283064365386963e-10);
  if (!(du <= Real(0) || u < math::exp(-du / p.kBT))) return FlipOutcome::refused;
  if (flip_vetoed(veto, e, a, b, c, d)) return FlipOutcome::refused;
  // patch: triangles t0 = (a, d, c), t1 = (d, b, c); rings; the bond itself and its four
  // neighbours (their sides facing the quad)
  const int t0 = t.edge_tri(e, 0), t1 = t.edge_tri(e, 1);
  t.triangles(t0, 0) = a; t.triangles(t0, 1) = d; t.triangles(t0, 2) = c;
  t.triangles(t1, 0) = d; t.triangles(t1, 1) = b; t.triangles(t1, 2) = c;
  const int sa_c = ring_slot(t, a, c), sa_d = ring_slot(t, a, d), sb_c = ring_slot(t, b, c), sb_d = ring_slot(t, b, d);
  const int e_ac = t.ring_edge(a, sa_c), e_ad = t.ring_edge(a, sa_d);
  const int e_bc = t.ring_edge(b, sb_c), e_bd = t.ring_edge(b, sb_d);
  t.ring_tri(a, sa_d) = t0;
  ring_remove(t, a, ring_slot(t, a, b));
  t.ring_tri(b, sb_c) = t1;
  ring_remove(t, b, ring_slot(t, b, a));
  ring_insert(t, c, ring_slot(t, c, a), d, t1, e);
  ring_insert(t, d, ring_slot(t, d, b), c, t0, e);
  set_edge_side(t, e_ad, a, c, t0);
  set_edge_side(t, e_ac, c, d, t0);
  set_edge_side(t, e_bd, d, c, t1);
  set_edge_side(t, e_bc, b, d, t1);
  t.tri_edge(t0, 0) = e_ad; t.tri_edge(t0, 1) = e; t.tri_edge(t0, 2) = e_ac;
  t.tri_edge(t1, 0) = e_bd; t.tri_edge(t1, 1) = e_bc; t.tri_edge(t1, 2) = e;
  const bool c_lo = c < d;
  t.edges(e, 0) = c_lo ? c : d; t.edges(e, 1) = c_lo ? d : c;
  t.edges(e, 2) = c_lo ? b : a; t.edges(e, 3) = c_lo ? a : b;
  t.edge_tri(e, 0) = c_lo ? t1 : t0; t.edge_tri(e, 1) = c_lo ? t0 : t1;
  return FlipOutcome::accepted;
}

// One sweep of membrane m by `team`: the three passes and their two team barriers (above);
// adds its counts to count(m, 0..3) and leaves V in volume(m). The body of bond_flip_sweep's
// launch, and of flip_sweeps_and_close's (membrane_substeps.hpp), which runs it before the
// step's closing force pass in the same launch.
template <class Real, class Space, class Veto> struct FlipSweepTeam {
  MeshTopology<Space> t;
  Vec3View<Real, Space> x;
  View1<int, Space> vertex_offset, triangle_offset;
  View1<Real, Space> volume, volume0;
  View1<int, Space> stale;
  FlipScratch<Real, Space> fs;
  Veto veto;

  int n_membranes() const { return int(volume.extent(0)); }
  template <class Member> KOKKOS_INLINE_FUNCTION void zero_counts(const Member& team, int m) const {
    Kokkos::single(Kokkos::PerTeam(team), [&]() {
      for (int k = 0; k < 4; ++k) fs.count(m, k) = 0;
    });
  }
  template <class Member> KOKKOS_INLINE_FUNCTION void operator()(const Member& team, int m, const FlipParams<Real>& p) const {
    const int n = int(x.extent(0)), t0 = triangle_offset(m), t1 = triangle_offset(m + 1);
    const auto& prio = fs.priority;
    const auto& winner = fs.winner;
    const auto& count = fs.count;
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, 3 * t0 / 2, 3 * t1 / 2), [&](int e) {
      prio(e) = flip_draw(p.seed, p.sweep, t.edges(e, 0), t.edges(e, 1)).v[0];
    });
    const Vec3<Real> o = load3(x, t.triangles(t0, 0));
    triangle_blocks(team, m, t0, t1, fs.volume_block, [&](int tr) {
      return dot(load3(x, t.triangles(tr, 0)) - o, cross(load3(x, t.triangles(tr, 1)) - o, load3(x, t.triangles(tr, 2)) - o));
    });
    team.team_barrier();
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, vertex_offset(m), vertex_offset(m + 1)),
                         [&](int v) { winner(v) = flip_winner(t, prio, v, n); });
    // every thread sums the blocks' partials in order: V does not depend on the team
    const Real V = block_total(fs.volume_block, m, t0, t1) / Real(6);
    const Real V0 = volume0(m);
    team.team_barrier();
    Kokkos::parallel_for(Kokkos::TeamThreadRange(team, 3 * t0 / 2, 3 * t1 / 2), [&](int e) {
      const FlipOutcome r = flip_attempt(t, x, winner, e, n, V, V0, p, veto);
      if (r != FlipOutcome::not_proposed) Kokkos::atomic_add(&count(m, 0), 1);
      if (r == FlipOutcome::accepted) Kokkos::atomic_add(&count(m, 1), 1);
      if (r == FlipOutcome::rejected_sigma) Kokkos::atomic_add(&count(m, 2), 1);
      if (r == FlipOutcome::rejected_nonfinite) Kokkos::atomic_add(&count(m, 3), 1);
    });
    team.team_barrier();
    Kokkos::single(Kokkos::PerTeam(team), [&]() {
      volume(m) = V;
      if (count(m, 1) > 0) stale(m) = 1;
    });
  }
  // The counts of all membranes summed (host; a fence on a device).
  FlipCount counts() const {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), fs.count);
    FlipCount out;
    for (int m = 0; m < n_membranes(); ++m) {
      out.proposed += h(m, 0); out.accepted += h(m, 1); out.rejected_sigma += h(m, 2); out.rejected_nonfinite += h(m, 3);
    }
    return out;
  }
};

// One sweep over all membranes; volume(m) receives each membrane's V at x.
template <class Real, class Space, class Veto = NoFlipVeto>
FlipCount bond_flip_sweep(const Space& space, const FlipSweepTeam<Real, Space, Veto>& sweep, FlipParams<Real> p) {
  using Member = typename Kokkos::TeamPolicy<Space>::member_type;
  const int nm = sweep.n_membranes();
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::flip_sweep"), Kokkos::TeamPolicy<Space>(space, nm, membrane_team_size(space, nm)),
      KOKKOS_LAMBDA(const Member& team) {
        const int m = team.league_rank();
        sweep.zero_counts(team, m);
        sweep(team, m, p);
      });
  return sweep.counts();
}
}  // namespace mpcflow::membrane
