#pragma once
// Bounce-back of solvent particles on moving membrane triangles (PHYSICS.md §5; docs/physics.md,
// "Membrane–solvent coupling"). It replaces the solvent's streaming for the particles whose path
// may meet a triangle and runs inside the same pass (fused with the cell sort's count, so every
// particle is read once and binned where it really ends; nothing is re-binned afterwards).
//
// Per particle: the box of its free flight over the step (if the flight leaves the wall, the box
// its reflections can reach) is looked up in the triangle bins (triangle_bins.hpp). No occupied
// bin: the plain stream (bitwise the solvent's stream_one).
// Otherwise the step is flown in segments: over the remaining time tau the particle moves on the
// chord r + s d, d = u tau + g tau^2/2 e_z, s in [0, 1] (gravity bends the path by at most
// g tau^2/8 ~ 2e-6 a at h = 0.025: the chord and the parabola end at the same point, so they cross
// a plane equally often mod 2 and the chord cannot leak through a flat triangle); the triangles
// move linearly from their position at the segment's start to x1. The earliest event wins:
//  * the wall (exact crossing time, as the plain stream): fly there, u -> -u;
//  * a triangle (earliest crossing, moving_triangle.hpp; ties by triangle id): the particle is put
//    at the hit point, pushed a distance `push` off the plane on the side it came from (so the
//    next segment starts strictly on its side whatever the round-off), and reflected with the
//    no-slip rule u' = u + c (u_w - u), u = its velocity at the hit, u_w = sum_k w_k (x1_k - x0_k)/h
//    the triangle's velocity at the hit point (barycentric w): c = 2 (u' = 2 u_w - u) for a rigid
//    triangle, c = 2 M_eff / (m + M_eff) for the pair rule in which the point recoils
//    (BounceParams::reflection_gain). The impulse J = m (u - u') is recorded.
// then the rest of the step is flown the same way. After `max_hits` reflections in one step (a
// particle trapped in a narrow crease, bouncing between its two sides) the particle rides with
// the triangle's material point of its last contact (displacement u_w times the rest of the
// step), so it stays on its side while the crease moves (counted: `capped`); its velocity is the
// reflected one (the impulse recorded is that of the reflection). Stopping it where it was let
// the moving triangles sweep past it (docs/physics.md §7, leak causes).
//
// Momentum: the hits are recorded (atomic slot, any order) and folded afterwards in the order of
// (particle, hit number) by one work item: vertex k gets w_k J / M_v. Total linear momentum is
// conserved to round-off (sum_k w_k = 1), Serial and OpenMP are bitwise equal. Angular momentum:
// the impulse acts at P = sum w_k x_k(t_hit), so it would be conserved if applied at the hit time;
// applied to the vertex velocities at the end of the step (positions x1) it changes L by
// sum_k w_k (x1_k - x_k(t_hit)) x J, of order |J| |u_w| h per hit (the SRD collision does not
// conserve angular momentum either).
// Candidates: the triangles of the a/2 bins the segment's box covers whose padded box meets it
// and whose swept plane slab (triangle_bins.hpp) its ends do not both lie beyond: only those set
// up the cubic. Both rejects are exact bounds (pad `push`), so they change no outcome.
// Traffic per particle off the membrane: reads r, v (6 Real) and one box per membrane, writes
// r, v; near it, ~10 triangles (6 Real of box, 5 of slab) per segment, ~1 of them in full.
#include "kernels/coupling/moving_triangle.hpp"
#include "kernels/coupling/triangle_bins.hpp"
#include "kernels/solvent/stream.hpp"

namespace mpcflow::coupling {
template <class Real> struct BounceParams {
  Real mass;      // solvent particle mass m
  Real push;      // distance a reflected particle is put off the triangle's plane
  Real bary_tol;  // inside-triangle tolerance on the barycentric weights (closes the edges)
  int max_hits;   // reflections per particle and step before it is stopped
  // 1 / M_v for the pair rule (the triangle's point recoils: energy conserved), 0 for the rigid
  // rule u' = 2 u_w - u (the point as an infinitely heavy wall), reflection_gain() below
  Real inv_vertex_mass;
  // push: well above the round-off of positions ~ L in the working precision.
  static BounceParams defaults(Real m, Real inv_vertex_mass = Real(0)) {
    return {m, sizeof(Real) == 4 ? Real(1e-4) : Real(1e-9), sizeof(Real) == 4 ? Real(1e-5) : Real(1e-10), 16,
            inv_vertex_mass};
  }
  // How far beyond a triangle's swept box a path that meets it may reach in the box tests: the
  // pad of the triangles' bounds in the bins and that of the segment's box (overlap_membrane.hpp's
  // reach is widened by it).
  KOKKOS_INLINE_FUNCTION Real reach_margin() const { return Real(2) * push; }
  // c in u' = u + c (u_w - u). The impulse J = -m c (u_w - u) on the triangle goes to vertex k as
  // w_k J / M_v, so the hit point's velocity changes by -sum w_k^2 J / M_v: a point of mass
  // M_eff = M_v / sum w_k^2. The pair rule reverses the relative velocity of particle and point
  // (c = 2 M_eff / (m + M_eff)), conserving momentum and kinetic energy; the rigid rule (c = 2)
  // adds 2 m^2 |u - u_w|^2 sum w_k^2 / M_v of kinetic energy per hit (docs/physics.md §7).
  KOKKOS_INLINE_FUNCTION Real reflection_gain(const Real w[3]) const {
    return Real(2) / (Real(1) + mass * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * inv_vertex_mass);
  }
};

// The moving membrane: triangles, vertex positions at the start (x0) and end (x1) of the step,
// and the bins of the triangles' swept boxes.
template <class Real, class Space> struct MovingSurface {
  Kokkos::View<int* [3], Kokkos::LayoutRight, typename Space::memory_space> tri;
  Vec3View<Real, Space> x0, x1;
  TriangleBins<Real, Space> bins;
};

// Recorded hits: key = particle * 64 + hit number (unique, the fold order), triangle, weights,
// impulse. stats: 0 hits (all, may exceed the capacity), 1 particles hit twice or more in a step,
// 2 particles stopped after max_hits.
template <class Real, class Space> struct HitBuffer {
  using mem = typename Space::memory_space;
  View1<int64_t, Space> key;
  View1<int, Space> tri, order;
  Kokkos::View<Real* [3], Kokkos::LayoutLeft, mem> w, J;
  Kokkos::View<int[3], mem> stats;
  HitBuffer() = default;
  explicit HitBuffer(int capacity)
      : key("coupling::hit_key", capacity), tri("coupling::hit_tri", capacity), order("coupling::hit_order", capacity),
        w("coupling::hit_w", capacity), J("coupling::hit_J", capacity), stats("coupling::hit_stats") {}
  int capacity() const { return int(key.extent(0)); }
};

template <class Real, class Space, class Wall> struct MembraneBounce {
  MovingSurface<Real, Space> m;
  BounceParams<Real> p;
  HitBuffer<Real, Space> hits;

  // Whether the particle's flight over the step may come near a triangle: the box of its chord
  // r -> r + d touches an occupied bin; if the chord leaves the wall, the reflected flight
  // (speed at most |u| + |g| h) anywhere within (|u| + |g| h) h of r does.
  KOKKOS_FORCEINLINE_FUNCTION bool near(Vec3<Real> r, Vec3<Real> u, const Wall& wall, Real h, Real g) const {
    Vec3<Real> c, half;
    query_box(r, u, wall, h, g, c, half);
    return m.bins.near(c, half);
  }
  // The box (centre c, half extent) that near() looks up.
  KOKKOS_FORCEINLINE_FUNCTION static void query_box(Vec3<Real> r, Vec3<Real> u, const Wall& wall, Real h, Real g,
                                                    Vec3<Real>& c, Vec3<Real>& half) {
    const Vec3<Real> d{u.x * h, u.y * h, (u.z + Real(0.5) * g * h) * h};
    if (walls::has_wall<Wall>::value && !wall.inside(r + d)) {
      const Real reach = (norm(u) + math::fabs(g) * h) * h;
      c = r;
      half = Vec3<Real>{reach, reach, reach};
      return;
    }
    c = r + Real(0.5) * d;
    half = Vec3<Real>{Real(0.5) * math::fabs(d.x), Real(0.5) * math::fabs(d.y), Real(0.5) * math::fabs(d.z)};
  }

  // One particle's step of length h under gravity g along z, with wall and membrane.
  // (inlined into the stream's loop: most particles take the plain stream)
  KOKKOS_FORCEINLINE_FUNCTION void stream(const int i, Vec3<Real>& r, Vec3<Real>& u, const Wall& wall, Real h, Real g) const {
    if (!near(r, u, wall, h, g)) {
      solvent::stream_one(r, u, wall, h, g);
      return;
    }
    stream_near(i, r, u, wall, h, g);
  }
  // The step in segments of a particle that may meet a triangle.
  KOKKOS_INLINE_FUNCTION void stream_near(const int i, Vec3<Real>& r, Vec3<Real>& u, const Wall& wall, Real h, Real g) const {
    // `left` and the wall's tests as in solvent::stream_one, so that a particle that meets no
    // triangle takes its path bit for bit (overlap_membrane.hpp relies on it)
    Real left = h;
    int n_hit = 0, n_wall = 0;
    for (;;) {
      if (!(left > Real(0))) return;
      const Vec3<Real> d{u.x * left, u.y * left, (u.z + Real(0.5) * g * left) * left};
      Real t_wall = left + Real(1);
      if (walls::has_wall<Wall>::value && (n_wall > 0 || !wall.inside(r + d))) t_wall = wall.crossing_time(r, u, left);
      Real s_best = Real(2), w[3], f0 = Real(0);
      Vec3<Real> n{0, 0, 0};
      int t_best = -1;
      const Vec3<Real> half{Real(0.5) * math::fabs(d.x), Real(0.5) * math::fabs(d.y), Real(0.5) * math::fabs(d.z)};
      const Vec3<Real> mid = r + Real(0.5) * d;
      const Real frac = (h - left) / h;
      const Vec3<Real> margin = half + Vec3<Real>{p.push, p.push, p.push};  // round-off of the boxes
      for (int mem = 0; mem < m.bins.n_membranes; ++mem) {
        const Vec3<Real> q = m.bins.local(mem, mid);
        m.bins.for_each_bin_local(mem, q, half, [&](int c) {
          const int k1 = m.bins.offset(c + 1);  // read once: the stores below may alias it
          for (int k = m.bins.offset(c); k < k1; ++k) {
            const int t = m.bins.member(k);
            Vec3<Real> dc;
            if (!m.bins.overlaps(t, q, margin, dc)) continue;
            // the path's ends relative to the triangle's centre: -dc -+ d/2
            if (!m.bins.in_slab(t, -dc - Real(0.5) * d, Real(0.5) * d - dc, p.push)) continue;
            const SweptTriangle<Real> st = m.bins.relative(t, dc + Real(0.5) * d);
            MovingTriangle<Real> mt;
            mt.a = st.a0 + frac * (st.a1 - st.a0);
            mt.b = st.b0 + frac * (st.b1 - st.b0);
            mt.c = st.c0 + frac * (st.c1 - st.c0);
            mt.da = st.a1 - mt.a;
            mt.db = st.b1 - mt.b;
            mt.dc = st.c1 - mt.c;
            mt.d = d;
            Real s, wt[3], ft;
            Vec3<Real> nt;
            if (earliest_crossing(mt, p.bary_tol, s, wt, nt, ft) && (s < s_best || (s == s_best && t < t_best))) {
              s_best = s;
              t_best = t;
              for (int q = 0; q < 3; ++q) w[q] = wt[q];
              n = nt;
              f0 = ft;
            }
          }
        });
      }
      const Real t_hit = s_best * left;
      if (t_best < 0 || t_wall <= t_hit) {
        if (t_wall >= left) {
          solvent::fly(r, u, left, g);
          return;
        }
        solvent::fly(r, u, t_wall, g);
        u = -u;
        left -= t_wall;
        if (++n_wall == 64) return;  // as the plain stream: waits on the wall
        continue;
      }
      const SweptTriangle<Real> st = m.bins.relative(t_best, Vec3<Real>{0, 0, 0});  // differences only
      const Real inv_h = Real(1) / h;
      const Vec3<Real> uw = inv_h * (w[0] * (st.a1 - st.a0) + w[1] * (st.b1 - st.b0) + w[2] * (st.c1 - st.c0));
      const Vec3<Real> uh{u.x, u.y, u.z + g * t_hit};
      // u + c (u_w - u) written c u_w - (c - 1) u: at c = 2 exactly 2 u_w - u, the rigid rule's
      // arithmetic before the pair rule (its trajectories bit for bit)
      const Real c = p.reflection_gain(w);
      const Vec3<Real> un = c * uw - (c - Real(1)) * uh;
      const Real side = f0 > Real(0) ? p.push : -p.push;
      r = r + s_best * d + (side / norm(n)) * n;
      u = un;
      left -= t_hit;
      record(i, n_hit, t_best, w, p.mass * (uh - un));
      if (++n_hit == 2) Kokkos::atomic_increment(&hits.stats(1));
      if (n_hit == p.max_hits) {
        Kokkos::atomic_increment(&hits.stats(2));
        r = r + left * uw;
        return;
      }
    }
  }

  KOKKOS_INLINE_FUNCTION void record(int i, int k, int t, const Real w[3], Vec3<Real> J) const {
    const int slot = Kokkos::atomic_fetch_add(&hits.stats(0), 1);
    if (slot >= int(hits.key.extent(0))) return;  // overflow: counted, reported by the caller
    hits.key(slot) = int64_t(i) * 64 + k;
    hits.tri(slot) = t;
    for (int q = 0; q < 3; ++q) {
      hits.w(slot, q) = w[q];
      hits.J(slot, q) = J[q];
    }
  }
};

// The solvent stream fused with the cell count (as solvent::StreamAndBin), with the bounce-back.
template <class Real, class Wall, class Exec> struct StreamBounceAndBin {
  solvent::StreamParticle<Real, Wall, Exec> move;
  MembraneBounce<Real, Exec, Wall> bounce;
  Vec3<Real> s;
  Grid<Real> g;
  KOKKOS_FORCEINLINE_FUNCTION int operator()(const int i) const {
    Vec3<Real> r = load3(move.x, i), u = load3(move.v, i);
    bounce.stream(i, r, u, move.wall, move.p.h, move.p.g);
    return solvent::cell_of(move.store(i, r, u), s, g);
  }
};

// Streams every particle with wall and membrane and records the hits (hits.stats zeroed first).
template <class Real, class Wall, class Exec>
void stream_bounce_back(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v, const Wall& wall,
                        const solvent::StreamParams<Real>& sp, const Kokkos::View<int, typename Exec::memory_space>& escaped,
                        const MembraneBounce<Real, Exec, Wall>& mb) {
  Kokkos::deep_copy(exec, mb.hits.stats, 0);
  const solvent::StreamParticle<Real, Wall, Exec> move{x, v, wall, sp, escaped};
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::stream_bounce_back"), Kokkos::RangePolicy<Exec>(exec, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(const int i) {
        Vec3<Real> r = load3(x, i), u = load3(v, i);
        mb.stream(i, r, u, wall, sp.h, sp.g);
        move.store(i, r, u);
      });
}

// The count pass with a bounce-back stream fused into `op` (hits.stats zeroed first).
template <class Exec, class Bounce, class Op>
void count_with_bounce_back(const Exec& exec, int n, const Bounce& mb, solvent::CellList<Exec>& cl, const Op& op) {
  Kokkos::deep_copy(exec, mb.hits.stats, 0);
  solvent::count_cells(exec, n, cl, op);
}

// The same fused with the count pass of the cell sort for the grid shifted by s.
template <class Real, class Wall, class Exec>
void stream_bounce_back_and_count(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v,
                                  const Wall& wall, const solvent::StreamParams<Real>& sp,
                                  const Kokkos::View<int, typename Exec::memory_space>& escaped,
                                  const MembraneBounce<Real, Exec, Wall>& mb, Vec3<Real> s, const Grid<Real>& grid,
                                  solvent::CellList<Exec>& cl) {
  count_with_bounce_back(exec, int(x.extent(0)), mb, cl, StreamBounceAndBin<Real, Wall, Exec>{{x, v, wall, sp, escaped}, mb, s, grid});
}

// Folds the recorded impulses into the vertex velocities in (particle, hit) order: one work item
// heap-sorts the hit slots by key and adds w_k J / M_v to each vertex (about 100 hits per step
// for one RBC at h = 0.025). Runs on `run` (one item: the pipeline passes a serial space on a
// host); the hit count is the one value the host reads back. Returns the hits and those lost to
// a full buffer (the caller stops).
struct BounceTotals {
  int hits = 0, lost = 0;
};
template <class Real, class Run, class Space, class TriView, class VertexV>
BounceTotals apply_bounce_impulses(const Run& run, const HitBuffer<Real, Space>& hits, const TriView& tri,
                                   const VertexV& vertex_v, Real vertex_mass) {
  int total = 0;
  Kokkos::deep_copy(total, Kokkos::subview(hits.stats, 0));
  const int n = total < hits.capacity() ? total : hits.capacity();
  const Real inv_m = Real(1) / vertex_mass;
  const auto h = hits;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::bounce_impulses"), Kokkos::RangePolicy<Run>(run, 0, 1), KOKKOS_LAMBDA(const int) {
        for (int k = 0; k < n; ++k) h.order(k) = k;
        // heap sort of order[0, n) by key (keys are unique)
        auto sift = [&](int root, int end) {
          for (;;) {
            int child = 2 * root + 1;
            if (child >= end) return;
            if (child + 1 < end && h.key(h.order(child + 1)) > h.key(h.order(child))) ++child;
            if (h.key(h.order(root)) >= h.key(h.order(child))) return;
            const int tmp = h.order(root);
            h.order(root) = h.order(child);
            h.order(child) = tmp;
            root = child;
          }
        };
        for (int k = n / 2 - 1; k >= 0; --k) sift(k, n);
        for (int end = n - 1; end > 0; --end) {
          const int tmp = h.order(0);
          h.order(0) = h.order(end);
          h.order(end) = tmp;
          sift(0, end);
        }
        for (int k = 0; k < n; ++k) {
          const int slot = h.order(k), t = h.tri(slot);
          for (int q = 0; q < 3; ++q) {
            const int vtx = tri(t, q);
            const Real f = h.w(slot, q) * inv_m;
            for (int d = 0; d < 3; ++d) vertex_v(vtx, d) += f * h.J(slot, d);
          }
        }
      });
  run.fence();
  return {total, total - n};
}
}  // namespace mpcflow::coupling
