#pragma once
// Solvent launches with the membranes' serial work beside them (host backends with two or more
// threads; bench/RESULTS.md, issue 9). A cell's membrane work (~500 vertices) is too small to
// share between threads, so it runs on one thread (Kokkos::Serial) while, in a plain sequence
// of launches, the others wait. Two solvent stages do not need all of it:
//
// The stream. Fused into one pass (membrane_bounce_back.hpp) it needs the triangles' end-of-step
// positions x1 and their bins for every particle, so the substeps and the bins' build ran
// before it. But ~90% of the particles are far from every membrane, and which ones can be told
// from the start-of-step positions x0:
//  reach    per membrane the box of its vertices at x0 widened by `max_move`, the most a vertex
//           may move in one collision step (checked after the substeps, reach_excess: a larger
//           move stops the run), and by `margin` (BounceParams::reach_margin): every
//           triangle's padded swept box lies inside it;
//  phase 1  work items handed out dynamically: item 0 is the side task (the substeps, the bins,
//           the vertices' cells), the others blocks of particles. A particle whose query box
//           (MembraneBounce::query_box: it holds every segment the bounce-back flies) misses
//           every reach can meet no triangle: it takes the plain stream, which is the fused pass's
//           path bit for bit (stream_near flies a particle that meets no triangle as stream_one
//           does), and its cell is stored; the others are marked (cell -1). The thread that
//           takes the side task joins the streaming when it is done;
//  phase 2  the chunked count (cell_list.hpp) over all particles, in which a marked particle is
//           streamed with the bounce-back and the bins the side task built.
// Cells, positions, velocities and hits are those of stream_bounce_back_and_count bit for bit
// (tests/coupling_bounce_back_test.cpp), on any thread count. A grid of cells about the
// triangles instead of the box (a disc's box is a slab through the capillary: 20k particles per
// step where the shell holds 7.6k) was tried and not kept: its test cost ~30 ns per particle in
// the box, more than phase 2 saved (bench/RESULTS.md).
// Traffic: phase 1 reads r, v and writes them (far) or a mark; phase 2 reads the cells again
// (4 B per particle) and r, v of the marked ones.
//
// The collision. The flip sweep and the closing forces (the side task) change the vertices'
// velocities (the closing half kick) and nothing the solvent-only cells read: phase 1 collides
// every cell without a vertex beside the side task, phase 2 the cells that hold vertices. Each
// cell's outcome depends on its members and its random numbers only (srd_collision.hpp), so
// the result is srd_collision's bit for bit.
#include <exception>
#include "kernels/coupling/membrane_bounce_back.hpp"
#include "kernels/solvent/cell_list.hpp"
#include "kernels/solvent/srd_collision.hpp"

namespace mpcflow::coupling {
template <class Real> struct ReachBox {
  Vec3<Real> c, inner;  // centre, half extent of box(x0) + max_move
};

template <class Real, class Space> struct MembraneReach {
  Kokkos::View<ReachBox<Real>*, typename Space::memory_space> box;
  Vec3<Real> L{0, 0, 0}, inv_L{0, 0, 0};
  Real margin = 0;  // BounceParams::reach_margin(), beyond inner
  int n = 0;
  // Whether the box of centre p, half extent h (any image) meets some membrane's reach.
  KOKKOS_FORCEINLINE_FUNCTION bool meets(Vec3<Real> p, Vec3<Real> h) const {
    for (int m = 0; m < n; ++m) {
      const ReachBox<Real>& B = box(m);
      bool in = true;
      for (int d = 2; d >= 0 && in; --d) {  // z first: along the capillary most particles miss there
        const Real x = p[d] - B.c[d];
        in = math::fabs(x - L[d] * math::floor(x * inv_L[d] + Real(0.5))) <= B.inner[d] + margin + h[d];
      }
      if (in) return true;
    }
    return false;
  }
};

// The reach of each membrane from the vertex positions x0 (a membrane's coordinates are
// continuous: its box is in one image), on `run` (one work item per membrane).
template <class Real, class Run, class Space, class XV, class IV>
void build_reach(const Run& run, MembraneReach<Real, Space>& reach, const XV& x0, const IV& vertex_offset, Vec3<Real> L,
                 Real max_move, Real margin) {
  const int nm = int(vertex_offset.extent(0)) - 1;
  if (int(reach.box.extent(0)) != nm) reach.box = decltype(reach.box)("coupling::reach", nm);
  reach.L = L;
  reach.inv_L = {Real(1) / L.x, Real(1) / L.y, Real(1) / L.z};
  reach.margin = margin;
  reach.n = nm;
  const auto box = reach.box;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("coupling::reach"), Kokkos::RangePolicy<Run>(run, 0, nm), KOKKOS_LAMBDA(const int m) {
        const int v0 = vertex_offset(m), v1 = vertex_offset(m + 1);
        Vec3<Real> lo = load3(x0, v0), hi = lo;
        for (int i = v0 + 1; i < v1; ++i)
          for (int d = 0; d < 3; ++d) {
            lo[d] = math::min(lo[d], x0(i, d));
            hi[d] = math::max(hi[d], x0(i, d));
          }
        ReachBox<Real> B;
        B.c = Real(0.5) * (lo + hi);
        for (int d = 0; d < 3; ++d) B.inner[d] = Real(0.5) * (hi[d] - lo[d]) + max_move;
        box(m) = B;
      });
}

// How far the vertices at x1 lie outside box(x0) + max_move, at most (0 if none does): the
// reach's premise, checked after the substeps.
template <class Real, class Run, class Space, class XV, class IV>
Real reach_excess(const Run& run, const MembraneReach<Real, Space>& reach, const XV& x1, const IV& membrane_id) {
  const auto box = reach.box;
  Real worst = 0;
  Kokkos::parallel_reduce(
      MPCFLOW_LABEL("coupling::reach_excess"), Kokkos::RangePolicy<Run>(run, 0, int(x1.extent(0))),
      KOKKOS_LAMBDA(const int i, Real& w) {
        const ReachBox<Real>& B = box(membrane_id(i));
        for (int d = 0; d < 3; ++d) {
          const Real out = math::fabs(x1(i, d) - B.c[d]) - B.inner[d];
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
  // counter and view pointers were spilled and reloaded for every one (perf annotate).
  KOKKOS_FUNCTION __attribute__((noinline)) int stream_marked(const int i) const {
    Vec3<Real> r = load3(move.x, i), u = load3(move.v, i);
    bounce.stream(i, r, u, move.wall, move.p.h, move.p.g);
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
