#pragma once
// Solvent launches with the membranes' serial work beside them (host backends with two or more
// threads; bench/RESULTS.md, issue 9). A cell's membrane work (~500 vertices) is too small to
// share between threads, so it runs on one thread (Kokkos::Serial) while, in a plain sequence
// of launches, the others wait. Two solvent stages do not need all of it:
//
// The stream. Fused into one pass (membrane_bounce_back.hpp) it needs the triangles' end-of-step
// positions x1 and their bins for every particle, so the substeps and the bins' build ran
// before it. But ~95% of the particles are far from every membrane, and which ones can be told
// from the start-of-step positions x0:
//  reach    per membrane a grid of cells (side `cell`) over the box of its vertices at x0, a cell
//           set where some triangle's box at x0, widened by `max_move` (the most a vertex may
//           move along an axis in one collision step: checked after the substeps, reach_excess;
//           a larger move stops the run) and by `margin` (the pads of the bounce-back's box
//           tests), meets it: every triangle's padded swept box lies inside the set cells;
//  phase 1  work items handed out dynamically: item 0 is the side task (the substeps, the bins,
//           the vertices' cells), the others blocks of particles. A particle whose query box
//           (MembraneBounce::query_box: it holds every segment the bounce-back flies) covers no
//           set cell can meet no triangle: it takes the plain stream, which is the fused pass's
//           path bit for bit (stream_near flies a particle that meets no triangle as stream_one
//           does), and its cell is stored; the others are marked (cell -1). The thread that
//           takes the side task joins the streaming when it is done;
//  phase 2  the chunked count (cell_list.hpp) over all particles, in which a marked particle is
//           streamed with the bounce-back and the bins the side task built.
// Cells, positions, velocities and hits are those of stream_bounce_back_and_count bit for bit
// (tests/coupling_bounce_back_test.cpp), on any thread count. A grid, not the box of the
// vertices (before 2026-12-25), because the box of a disc across the capillary is a slab through
// it: in a real run of configs/rbc_capillary.toml the box (widened as then by a bin) held 21.8k
// particles per step, the grid holds 7.6k (bench/RESULTS.md); a tilted or bell-shaped cell, or a
// train of them, gains more.
// Traffic: phase 1 reads r, v and writes them (far) or a mark; phase 2 reads the cells again
// (4 B per particle) and r, v of the marked ones.
//
// The collision. The flip sweep and the closing forces (the side task) change the vertices'
// velocities (the closing half kick) and nothing the solvent-only cells read: phase 1 collides
// every cell without a vertex beside the side task, phase 2 the cells that hold vertices. Each
// cell's outcome depends on its members and its random numbers only (srd_collision.hpp), so
// the result is srd_collision's bit for bit.
#include <algorithm>
#include <exception>
#include "kernels/coupling/membrane_bounce_back.hpp"
#include "kernels/solvent/cell_list.hpp"
#include "kernels/solvent/srd_collision.hpp"

namespace mpcflow::coupling {
template <class Real> struct ReachBox {
  Vec3<Real> c, ext;  // centre of box(x0), half extent of the grid: box(x0) / 2 + (dilation + 1) cells
  int n[3];           // grid cells per axis
  int words, base;    // 64-bit words per row of n[0] cells, the membrane's first word
};

// The reach (see above): per membrane a grid of cubic cells of side C, one bit per cell, rows of
// n[0] cells in 64-bit words. The cells that a triangle's box at x0 meets are set, then the set is
// dilated by `dilation` = r cells along each axis, r C >= max_move + margin: a cell meeting a box
// widened by w <= r C lies within r cells of one meeting the box, so every cell the widened box
// meets is set; a set cell lies within r C of a triangle's box, and a box covering one within
// (r + 1) C. For one RBC marking the boxes and dilating takes 40 us at C = 0.3 a; marking the
// widened boxes (~40 read-modify-writes per triangle, chained on shared words) took 82 us at
// C = 0.5 a (bench/RESULTS.md).
template <class Real, class Space> struct MembraneReach {
  Kokkos::View<ReachBox<Real>*, typename Space::memory_space> box;
  Kokkos::View<uint64_t*, typename Space::memory_space> bits, scratch;
  Vec3View<Real, Space> local;  // the vertices relative to their membrane's box centre (the build's)
  Kokkos::View<int, typename Space::memory_space> total{"coupling::reach_words"};
  Vec3<Real> L{0, 0, 0}, inv_L{0, 0, 0};
  Real cell = 1, inv_cell = 1, max_move = 0;
  int dilation = 1, n = 0;
  // Whether the box of centre p, half extent h (any image) covers a set cell of some membrane.
  KOKKOS_FORCEINLINE_FUNCTION bool meets(Vec3<Real> p, Vec3<Real> h) const {
    for (int m = 0; m < n; ++m) {
      const ReachBox<Real>& B = box(m);
      Vec3<Real> q;
      bool in = true;
      for (int d = 2; d >= 0 && in; --d) {  // z first: along the capillary most particles miss there
        const Real x = p[d] - B.c[d];
        q[d] = x - L[d] * math::floor(x * inv_L[d] + Real(0.5));
        in = math::fabs(q[d]) <= B.ext[d] + h[d];
      }
      if (in && any_set(B, q, h)) return true;
    }
    return false;
  }
  // Whether the box of centre q (relative to B.c), half extent h, which meets the grid, covers a
  // set cell.
  KOKKOS_FORCEINLINE_FUNCTION bool any_set(const ReachBox<Real>& B, Vec3<Real> q, Vec3<Real> h) const {
    int k0[3], k1[3];
    cells(B, q - h, q + h, k0, k1);
    for (int kz = k0[2]; kz <= k1[2]; ++kz)
      for (int ky = k0[1]; ky <= k1[1]; ++ky) {
        const int row = B.base + (kz * B.n[1] + ky) * B.words;
        for (int w = k0[0] >> 6; w <= k1[0] >> 6; ++w)
          if (bits(row + w) & span_bits(w, k0[0], k1[0])) return true;
      }
    return false;
  }
  // The cells [k0, k1] per axis that the box [lo, hi] (relative to B.c) meets, clipped to the grid.
  KOKKOS_FORCEINLINE_FUNCTION void cells(const ReachBox<Real>& B, Vec3<Real> lo, Vec3<Real> hi, int k0[3], int k1[3]) const {
    for (int d = 0; d < 3; ++d) {
      const Real a = (lo[d] + B.ext[d]) * inv_cell, b = (hi[d] + B.ext[d]) * inv_cell;
      k0[d] = a > Real(0) ? int(a) : 0;
      k1[d] = b < Real(B.n[d] - 1) ? (b > Real(0) ? int(b) : 0) : B.n[d] - 1;
    }
  }
  // The bits of cells [k0, k1] in word w of a row.
  KOKKOS_FORCEINLINE_FUNCTION static uint64_t span_bits(int w, int k0, int k1) {
    const int a = k0 > 64 * w ? k0 - 64 * w : 0, b = k1 < 64 * w + 63 ? k1 - 64 * w : 63;
    return (~uint64_t(0) >> (63 - b)) & (~uint64_t(0) << a);
  }
};

// dst = src dilated by r rows along the axis whose rows lie `stride` words apart, `extent` of
// them, for the `words` words from `base`.
template <class V>
KOKKOS_INLINE_FUNCTION void dilate_axis(const V& src, const V& dst, int base, int words, int stride, int extent, int r) {
  for (int k = 0; k < words; ++k) {
    const int c = (k / stride) % extent;
    uint64_t out = 0;
    for (int j = c - r > 0 ? c - r : 0; j <= c + r && j < extent; ++j) out |= src(base + k + (j - c) * stride);
    dst(base + k) = out;
  }
}

// The reach of each membrane from the vertex positions x0 and the triangles (a membrane's
// coordinates are continuous: its box is in one image), on `run`, one work item per pass (the
// pipeline passes a serial space: ~1000 triangles and ~1300 words per membrane). membrane_id:
// per vertex; margin: the bounce-back's pads; cell: the grid's side wanted, made
// (max_move + margin) / r for the nearest whole r >= 1.
template <class Real, class Run, class Space, class XV, class IV, class TriView>
void build_reach(const Run& run, MembraneReach<Real, Space>& reach, const XV& x0, const TriView& tri, const IV& membrane_id,
                 const IV& vertex_offset, Vec3<Real> L, Real max_move, Real margin, Real cell) {
  const int nm = int(vertex_offset.extent(0)) - 1, nt = int(tri.extent(0));
  if (int(reach.box.extent(0)) != nm) reach.box = decltype(reach.box)("coupling::reach", nm);
  const Real w = max_move + margin;
  reach.L = L;
  reach.inv_L = {Real(1) / L.x, Real(1) / L.y, Real(1) / L.z};
  reach.max_move = max_move;
  reach.dilation = std::clamp(int(w / cell + Real(0.5)), 1, 8);
  reach.cell = w / Real(reach.dilation) * Real(1 + 1e-6);  // r C >= w despite the round-off
  reach.inv_cell = Real(1) / reach.cell;
  reach.n = nm;
  const MembraneReach<Real, Space> R = reach;
  const auto box = reach.box;
  const auto total = reach.total;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::reach_boxes"), Kokkos::RangePolicy<Run>(run, 0, 1), KOKKOS_LAMBDA(const int) {
        int base = 0;
        for (int m = 0; m < nm; ++m) {
          const int v0 = vertex_offset(m), v1 = vertex_offset(m + 1);
          Vec3<Real> lo = load3(x0, v0), hi = lo;
          for (int i = v0 + 1; i < v1; ++i)
            for (int d = 0; d < 3; ++d) {
              lo[d] = math::min(lo[d], x0(i, d));
              hi[d] = math::max(hi[d], x0(i, d));
            }
          ReachBox<Real> B;
          B.c = Real(0.5) * (lo + hi);
          for (int d = 0; d < 3; ++d) {
            B.ext[d] = Real(0.5) * (hi[d] - lo[d]) + Real(R.dilation + 1) * R.cell;
            B.n[d] = 1 + int(Real(2) * B.ext[d] * R.inv_cell);
          }
          B.words = (B.n[0] + 63) / 64;
          B.base = base;
          base += B.words * B.n[1] * B.n[2];
          box(m) = B;
        }
        total() = base;
      });
  int words = 0;
  Kokkos::deep_copy(words, total);
  if (int(reach.bits.extent(0)) < words) {
    reach.bits = decltype(reach.bits)("coupling::reach_bits", words + words / 4);
    reach.scratch = decltype(reach.scratch)("coupling::reach_scratch", words + words / 4);
  }
  const auto bits = reach.bits;
  const auto scratch = reach.scratch;
  const int r = reach.dilation;
  if (int(reach.local.extent(0)) != int(x0.extent(0))) reach.local = decltype(reach.local)("coupling::reach_local", x0.extent(0));
  const auto local = reach.local;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::reach_mark"), Kokkos::RangePolicy<Run>(run, 0, 1), KOKKOS_LAMBDA(const int) {
        for (int k = 0; k < words; ++k) scratch(k) = 0;
        for (int m = 0; m < nm; ++m) {
          const Vec3<Real> c = box(m).c;
          for (int i = vertex_offset(m); i < vertex_offset(m + 1); ++i) store3(local, i, min_image(load3(x0, i) - c, R.L, R.inv_L));
        }
        for (int t = 0; t < nt; ++t) {
          const ReachBox<Real>& B = box(membrane_id(tri(t, 0)));
          Vec3<Real> lo = load3(local, tri(t, 0)), hi = lo;
          for (int k = 1; k < 3; ++k) {
            const Vec3<Real> q = load3(local, tri(t, k));
            for (int d = 0; d < 3; ++d) {
              lo[d] = math::min(lo[d], q[d]);
              hi[d] = math::max(hi[d], q[d]);
            }
          }
          int k0[3], k1[3];
          R.cells(B, lo, hi, k0, k1);
          for (int wd = k0[0] >> 6; wd <= k1[0] >> 6; ++wd) {
            const uint64_t mask = R.span_bits(wd, k0[0], k1[0]);
            for (int kz = k0[2]; kz <= k1[2]; ++kz)
              for (int ky = k0[1]; ky <= k1[1]; ++ky) scratch(B.base + (kz * B.n[1] + ky) * B.words + wd) |= mask;
          }
        }
      });
  // the dilation: along x (bits of a row, carried across its words) scratch -> bits, along y
  // bits -> scratch, along z scratch -> bits
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::reach_dilate"), Kokkos::RangePolicy<Run>(run, 0, 1), KOKKOS_LAMBDA(const int) {
        for (int m = 0; m < nm; ++m) {
          const ReachBox<Real>& B = box(m);
          const int W = B.words, rows = B.n[1] * B.n[2];
          for (int row = 0; row < rows; ++row)
            for (int wd = 0; wd < W; ++wd) {
              const int k = B.base + row * W + wd;
              const uint64_t in = scratch(k), below = wd > 0 ? scratch(k - 1) : 0, above = wd + 1 < W ? scratch(k + 1) : 0;
              uint64_t out = in;
              for (int s = 1; s <= r; ++s) out |= (in << s) | (below >> (64 - s)) | (in >> s) | (above << (64 - s));
              bits(k) = out;
            }
          dilate_axis(bits, scratch, B.base, W * rows, W, B.n[1], r);
          dilate_axis(scratch, bits, B.base, W * rows, W * B.n[1], B.n[2], r);
        }
      });
}

// How far a vertex moved along an axis from x0 to x1 beyond max_move, at most (0 if none did):
// the reach's premise, checked after the substeps.
template <class Real, class Run, class Space, class XV>
Real reach_excess(const Run& run, const MembraneReach<Real, Space>& reach, const XV& x0, const XV& x1) {
  const Real max_move = reach.max_move;
  Real worst = 0;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("coupling::reach_excess"), Kokkos::RangePolicy<Run>(run, 0, int(x1.extent(0))),
      KOKKOS_LAMBDA(const int i, Real& w) {
        for (int d = 0; d < 3; ++d) {
          const Real out = math::fabs(x1(i, d) - x0(i, d)) - max_move;
          w = out > w ? out : w;
        }
      },
      Kokkos::Max<Real>(worst));
  return worst > Real(0) ? worst : Real(0);
}

// `side` on one thread beside work(0 .. n-1), the items handed out dynamically one at a time
// (the thread that takes `side` joins the items when it is done); an exception of `side` is
// rethrown after the launch. `side` launches on Kokkos::Serial only: a launch on the team from
// inside the team's own launch would nest (and wait forever on OpenMP).
template <class Exec, class Side, class Work>
void run_beside(const Exec& exec, const char* label, int n, Side&& side, const Work& work) {
  static_assert(solvent::host_backend<Exec>::value, "run_beside: a host backend's side task");
  std::exception_ptr failure;
  Kokkos::parallel_for(label, Kokkos::RangePolicy<Exec, Kokkos::Schedule<Kokkos::Dynamic>>(exec, 0, n + 1, Kokkos::ChunkSize(1)),
                       [&](const int item) {
                         if (item > 0) return work(item - 1);
                         try {
                           side();
                         } catch (...) {
                           failure = std::current_exception();
                         }
                       });
  if (failure) std::rethrow_exception(failure);
}

// Phase 1 (host backends): `side` on one thread (run_beside), beside the plain stream of the
// particles that miss every reach (their cells stored), the others marked with cell -1.
template <class Real, class Wall, class Exec, class Side>
void stream_far_beside(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v, const Wall& wall,
                       const solvent::StreamParams<Real>& sp, const Kokkos::View<int, typename Exec::memory_space>& escaped,
                       const MembraneReach<Real, Exec>& reach, Vec3<Real> s, const Grid<Real>& grid,
                       solvent::CellList<Exec>& cl, Side&& side) {
  constexpr int kBlock = 2048;  // particles per work item: ~10 us, ~80 items per thread
  const int n = int(x.extent(0));
  const solvent::StreamParticle<Real, Wall, Exec> move{x, v, wall, sp, escaped};
  using Bounce = MembraneBounce<Real, Exec, Wall>;
  run_beside(exec, MPCFLOW_LABEL("coupling::stream_far"), (n + kBlock - 1) / kBlock, side, [&](const int block) {
    // local copies: the captures are references, which the stores below might alias, so the
    // compiler would reload them (and redo 1 / a) for every particle
    const auto M = move;
    const auto R = reach;
    const auto C = cl.cell;
    const Vec3<Real> S = s;
    const Grid<Real> G = grid;
    const int b = block * kBlock, e = b + kBlock < n ? b + kBlock : n;
    for (int i = b; i < e; ++i) {
      Vec3<Real> r = load3(M.x, i), u = load3(M.v, i), c, half;
      Bounce::query_box(r, u, M.wall, M.p.h, M.p.g, c, half);
      if (R.meets(c, half)) {
        C(i) = -1;
        continue;
      }
      solvent::stream_one(r, u, M.wall, M.p.h, M.p.g);
      C(i) = solvent::cell_of(M.store(i, r, u), S, G);
    }
  });
}

// Phase 2's operation in the count pass: a marked particle streamed with the bounce-back, every
// particle's cell returned for the count.
template <class Real, class Wall, class Exec> struct StreamMarkedAndBin {
  solvent::StreamParticle<Real, Wall, Exec> move;
  MembraneBounce<Real, Exec, Wall> bounce;
  Kokkos::View<int*, typename Exec::memory_space> cell;
  Vec3<Real> s;
  Grid<Real> g;
  KOKKOS_FORCEINLINE_FUNCTION int operator()(const int i) const {
    const int c = cell(i);
    return c >= 0 ? c : stream_marked(i);
  }
  // Out of line: inlined, the bounce-back's registers crowded the loop over all particles, whose
  // counter and view pointers were spilled and reloaded for every one (perf annotate). The
  // segmented stream without near()'s look-up first: ~70% of the marked particles are near and
  // would look up the same bins twice, and for one that meets no triangle it is the plain
  // stream bit for bit (3-6% of phase 2, bench/RESULTS.md).
  KOKKOS_FUNCTION __attribute__((noinline)) int stream_marked(const int i) const {
    Vec3<Real> r = load3(move.x, i), u = load3(move.v, i);
    bounce.stream_near(i, r, u, move.wall, move.p.h, move.p.g);
    return solvent::cell_of(move.store(i, r, u), s, g);
  }
};

// Phase 2: the marked particles' bounce-back stream fused with the count of all (hits.stats
// zeroed first), on the bins in mb.
template <class Real, class Wall, class Exec>
void stream_marked_and_count(const Exec& exec, const Vec3View<Real, Exec>& x, const Vec3View<Real, Exec>& v,
                             const Wall& wall, const solvent::StreamParams<Real>& sp,
                             const Kokkos::View<int, typename Exec::memory_space>& escaped,
                             const MembraneBounce<Real, Exec, Wall>& mb, Vec3<Real> s, const Grid<Real>& grid,
                             solvent::CellList<Exec>& cl) {
  count_with_bounce_back(exec, int(x.extent(0)), mb, cl,
                         StreamMarkedAndBin<Real, Wall, Exec>{{x, v, wall, sp, escaped}, mb, cl.cell, s, grid});
}

// The cells that hold members of the vertex cell list `cl` (built by build_vertex_cell_list;
// its members are grouped by cell in increasing order), in increasing order, into `out` (grown
// as needed); returns their number. Host memory only.
template <class Small, class Space>
int occupied_cells(const solvent::CellList<Small>& cl, Kokkos::View<int*, typename Space::memory_space>& out) {
  static_assert(Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Small::memory_space>::accessible &&
                    Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible,
                "occupied_cells: host memory");
  const int n = int(cl.members.extent(0));
  if (int(out.extent(0)) < n) out = Kokkos::View<int*, typename Space::memory_space>("coupling::occupied_cells", n);
  int k = 0;
  for (int j = 0; j < n; ++j) {
    const int c = cl.cell(cl.members(j));
    if (k == 0 || out(k - 1) != c) out(k++) = c;
  }
  return k;
}

// srd_collision's work (`collide`, whose Extra members are the vertices) with `side` on one
// thread (run_beside): phase 1 the cells without vertices beside it, phase 2 the n_occupied
// cells listed in `occupied`.
template <class Exec, class Collide, class Side>
void srd_collision_beside(const Exec& exec, const Collide& collide, int n_cells,
                          const Kokkos::View<int*, typename Exec::memory_space>& occupied, int n_occupied, Side&& side) {
  constexpr int kBlock = 256;  // cells per work item, as srd_collision's dynamic chunks
  run_beside(exec, MPCFLOW_LABEL("coupling::collision_beside"), (n_cells + kBlock - 1) / kBlock, side,
             [&](const int block) {
               const int b = block * kBlock, e = b + kBlock < n_cells ? b + kBlock : n_cells;
               for (int c = b; c < e; ++c)
                 if (collide.extra.begin(c) == collide.extra.end(c)) collide(c);
             });
  Kokkos::parallel_for(MPCFLOW_LABEL("coupling::collision_vertex_cells"), Kokkos::RangePolicy<Exec>(exec, 0, n_occupied),
                       [=](const int k) { collide(occupied(k)); });
}
}  // namespace mpcflow::coupling
