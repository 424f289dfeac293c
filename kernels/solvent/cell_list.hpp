#pragma once
// Random grid shift and counting sort of particles into collision cells, every step.
//   1. shift s, uniform in [0, a)^3, drawn from the counter-based RNG (Ihle & Kroll 2001);
//   2. cell index of each particle in the shifted grid, and counts per cell;
//   3. exclusive scan of the counts -> offset[n_cells + 1];
//   4. scatter particle indices -> members[N].
// Inside each cell the members are in increasing particle index on every backend, so the
// collision's sums are deterministic.
//
// Two implementations give identical output:
//  * chunked (host backends): the particles are split into C contiguous chunks (C = number of
//    threads); each chunk counts into its own row counts[c][cell] (no atomics, no false sharing),
//    the scan gives each (cell, chunk) its start, and each chunk scatters its particles in order.
//    Where the chunks are cut changes nothing in the output; with `part.adaptive` the cut
//    follows the measured cost of the count pass (chunk_balance.hpp).
//  * atomic (device backends, C would be too large): atomic counts, scan, atomic scatter, then
//    an insertion sort inside each cell (about M = 10 members).
// Traffic per particle: chunked reads r (3 Real), writes cell (int), reads cell, writes members.
#include "kernels/common/rng.hpp"
#include <chrono>
#include <cstddef>
#include <type_traits>
#include "kernels/common/types.hpp"
#include "kernels/solvent/chunk_balance.hpp"

namespace mpcflow::solvent {
template <class Real>
KOKKOS_INLINE_FUNCTION Vec3<Real> grid_shift(uint64_t seed, uint32_t step, Real a) {
  ItemRng<Real> rng(seed, RngPurpose::grid_shift, step, 0u);
  const Real sx = rng.uniform(), sy = rng.uniform(), sz = rng.uniform();
  return {sx * a, sy * a, sz * a};
}

// Cell of position r (inside the periodic box [0, L)) in the grid shifted by s: the cell
// with index ix spans [ix a + s_x, (ix + 1) a + s_x), the last one wrapping around.
template <class Real>
KOKKOS_INLINE_FUNCTION int cell_of(Vec3<Real> r, Vec3<Real> s, const Grid<Real>& g) {
  const Real inv = g.inv_a;
  int ix = int(math::floor((r.x - s.x) * inv));
  int iy = int(math::floor((r.y - s.y) * inv));
  int iz = int(math::floor((r.z - s.z) * inv));
  ix = ix < 0 ? ix + g.nx : (ix >= g.nx ? ix - g.nx : ix);
  iy = iy < 0 ? iy + g.ny : (iy >= g.ny ? iy - g.ny : iy);
  iz = iz < 0 ? iz + g.nz : (iz >= g.nz ? iz - g.nz : iz);
  return (iz * g.ny + iy) * g.nx + ix;
}

// Lower corner of cell c in the shifted grid (unwrapped; the last cell may reach past L).
template <class Real>
KOKKOS_INLINE_FUNCTION Vec3<Real> cell_corner(int c, Vec3<Real> s, const Grid<Real>& g) {
  const int ix = c % g.nx, iy = (c / g.nx) % g.ny, iz = c / (g.nx * g.ny);
  return {ix * g.a + s.x, iy * g.a + s.y, iz * g.a + s.z};
}

template <class Exec> struct CellList {
  using mem = typename Exec::memory_space;
  Kokkos::View<int*, mem> cell;     // [N] cell of each particle
  Kokkos::View<int*, mem> offset;   // [n_cells + 1] exclusive scan of counts
  Kokkos::View<int*, mem> members;  // [N] particle indices grouped by cell
  Kokkos::View<int**, Kokkos::LayoutRight, mem> counts;  // [C][n_cells] chunk counts / cursors
  int n_chunks = 1;  // 0 selects the atomic path
  ChunkPartition part;  // the chunks' cut (chunked path)

  CellList() = default;
  CellList(int n_particles, int n_cells, int chunks)
      : cell(Kokkos::view_alloc(Kokkos::WithoutInitializing, "mpcflow::cell"), n_particles),
        offset("mpcflow::cell_offset", n_cells + 1),
        members(Kokkos::view_alloc(Kokkos::WithoutInitializing, "mpcflow::cell_members"), n_particles),
        counts("mpcflow::cell_counts", chunks > 0 ? chunks : 1, n_cells),
        n_chunks(chunks),
        part(n_particles, chunks > 0 ? chunks : 1) {}
  int n_cells() const { return int(offset.extent(0)) - 1; }
};

// The host backends, where the chunked path runs.
template <class Exec>
using host_backend = std::integral_constant<bool, std::is_same<Exec, Kokkos::DefaultHostExecutionSpace>::value ||
                                                      std::is_same<Exec, Kokkos::Serial>::value>;

// Default number of chunks: one per thread on host backends, 0 (atomic path) on devices.
template <class Exec> int default_chunks() { return host_backend<Exec>::value ? Exec().concurrency() : 0; }

template <class Exec> void scan_counts(const Exec& exec, CellList<Exec>& cl) {
  const int nc = cl.n_cells(), C = int(cl.counts.extent(0));
  auto counts = cl.counts;
  auto offset = cl.offset;
  Kokkos::parallel_scan(
      MPCFLOW_LABEL("solvent::cell_scan"), Kokkos::RangePolicy<Exec>(exec, 0, nc),
      KOKKOS_LAMBDA(const int c, int& running, const bool final) {
        int total = 0;
        for (int k = 0; k < C; ++k) {
          const int n = counts(k, c);
          if (final) counts(k, c) = running + total;  // start of chunk k's members in cell c
          total += n;
        }
        if (final) offset(c) = running;
        running += total;
        if (final && c == nc - 1) offset(nc) = running;
      });
}

// Cell of a particle from its stored position: the count pass's operation when nothing else is
// fused into it.
template <class Real, class Exec> struct CellOfParticle {
  Vec3View<Real, Exec> x;
  Vec3<Real> s;
  Grid<Real> g;
  KOKKOS_FORCEINLINE_FUNCTION int operator()(const int i) const { return cell_of(load3(x, i), s, g); }
};

// Chunked count (host backends: plain lambdas, they read the host clock): each chunk zeroes
// and fills its own count row, and with an adaptive cut times its sub-blocks.
// A small operation (the solvent's stream 216 B, a cell index 88 B) is copied into the chunk's
// frame: captured, its parameters live in the closure, which the stores through the views may
// alias, so the compiler reloads them (and redoes their arithmetic) for every particle
// (`StreamCount` 1.08 -> 0.81 ms on one thread, bench/RESULTS.md). A large one (the
// bounce-back's, ~830 B) stays in the closure: copied, it ran ~10% slower (`BounceBack`).
constexpr std::size_t kChunkCopyLimit = 512;  // bytes
template <class Exec, class Op> void count_cells_chunked(const Exec& exec, const int n, CellList<Exec>& cl, const Op& op) {
  rebalance_chunks(cl.part, n);
  const int C = cl.n_chunks, nc = cl.n_cells(), S = ChunkPartition::kSub;
  const auto cell = cl.cell;
  const auto counts = cl.counts;
  const auto sub = cl.part.sub_bound;
  const auto seconds = cl.part.seconds;
  const bool timed = cl.part.adaptive && C > 1;  // one chunk: nothing to balance
  using clock = std::chrono::steady_clock;
  Kokkos::parallel_for(MPCFLOW_LABEL("solvent::cell_count"), Kokkos::RangePolicy<Exec>(exec, 0, C), [=](const int k) {
    const auto rows = [&](const Op& o) {
      for (int c = 0; c < nc; ++c) counts(k, c) = 0;
      clock::time_point last = timed ? clock::now() : clock::time_point();
      for (int j = k * S; j < (k + 1) * S; ++j) {
        for (int i = sub(j); i < sub(j + 1); ++i) {
          const int c = o(i);
          cell(i) = c;
          ++counts(k, c);
        }
        if (timed) {
          const clock::time_point now = clock::now();
          seconds(j) = std::chrono::duration<double>(now - last).count();
          last = now;
        }
      }
    };
    if constexpr (sizeof(Op) <= kChunkCopyLimit) {
      const Op local = op;
      rows(local);
    } else {
      rows(op);
    }
  });
  exec.fence();
  cl.part.timed = timed;
}

// Count pass (step 2): op(i) returns the cell of particle i. It may first move the particle (the
// stream fuses in here, so positions are read from memory once per step).
template <class Exec, class Op> void count_cells(const Exec& exec, const int n, CellList<Exec>& cl, const Op& op) {
  if constexpr (host_backend<Exec>::value) {
    if (cl.n_chunks > 0) return count_cells_chunked(exec, n, cl, op);
  }
  const int nc = cl.n_cells();
  auto cell = cl.cell;
  auto counts = cl.counts;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("solvent::cell_zero"), Kokkos::RangePolicy<Exec>(exec, 0, nc),
      KOKKOS_LAMBDA(const int c) { counts(0, c) = 0; });
  Kokkos::parallel_for(
      MPCFLOW_LABEL("solvent::cell_count_atomic"), Kokkos::RangePolicy<Exec>(exec, 0, n),
      KOKKOS_LAMBDA(const int i) {
        const int c = op(i);
        cell(i) = c;
        Kokkos::atomic_increment(&counts(0, c));
      });
}

// Steps 3 and 4 after the count pass: scan, then scatter in particle order (chunked), or atomic
// scatter and an insertion sort inside each cell (about M members) for the same order.
// Chunked scatter, on the cut of the count pass.
template <class Exec> void scatter_chunked(const Exec& exec, CellList<Exec>& cl) {
  const auto cell = cl.cell;
  const auto counts = cl.counts;
  const auto members = cl.members;
  const auto bound = cl.part.bound;
  Kokkos::parallel_for(MPCFLOW_LABEL("solvent::cell_scatter"), Kokkos::RangePolicy<Exec>(exec, 0, cl.n_chunks),
                       [=](const int k) {
                         for (int i = bound(k); i < bound(k + 1); ++i) members(counts(k, cell(i))++) = i;
                       });
}

template <class Exec> void finish_cell_list(const Exec& exec, CellList<Exec>& cl) {
  const int n = int(cl.cell.extent(0)), nc = cl.n_cells();
  auto cell = cl.cell;
  auto counts = cl.counts;
  auto members = cl.members;
  auto offset = cl.offset;
  scan_counts(exec, cl);
  if constexpr (host_backend<Exec>::value) {
    if (cl.n_chunks > 0) return scatter_chunked(exec, cl);
  }
  Kokkos::parallel_for(
      MPCFLOW_LABEL("solvent::cell_scatter_atomic"), Kokkos::RangePolicy<Exec>(exec, 0, n),
      KOKKOS_LAMBDA(const int i) { members(Kokkos::atomic_fetch_add(&counts(0, cell(i)), 1)) = i; });
  Kokkos::parallel_for(
      MPCFLOW_LABEL("solvent::cell_order"), Kokkos::RangePolicy<Exec>(exec, 0, nc),
      KOKKOS_LAMBDA(const int c) {
        for (int j = offset(c) + 1; j < offset(c + 1); ++j) {
          const int key = members(j);
          int k = j - 1;
          while (k >= offset(c) && members(k) > key) { members(k + 1) = members(k); --k; }
          members(k + 1) = key;
        }
      });
}

template <class Real, class Exec>
void build_cell_list(const Exec& exec, const Vec3View<Real, Exec>& x, Vec3<Real> s, const Grid<Real>& grid,
                     CellList<Exec>& cl) {
  count_cells(exec, int(x.extent(0)), cl, CellOfParticle<Real, Exec>{x, s, grid});
  finish_cell_list(exec, cl);
}

// Physical reordering: permute the SoA arrays into cell order (members), so the collision's
// gathers and the next sort's scatter walk memory almost sequentially. The buffers `xs`, `vs`
// receive the permuted data and are swapped with x, v by the caller. The cell list stays valid
// for the new order: members becomes the identity and cell follows the permutation (written to
// `cell_spare`, also swapped by the caller), so nothing needs re-sorting.
template <class Real, class Exec>
void reorder_by_cell(const Exec& exec, CellList<Exec>& cl, const Vec3View<Real, Exec>& x,
                     const Vec3View<Real, Exec>& v, const Vec3View<Real, Exec>& xs,
                     const Vec3View<Real, Exec>& vs, const Kokkos::View<int*, typename Exec::memory_space>& cell_spare) {
  auto members = cl.members;
  auto cell = cl.cell;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("solvent::reorder"), Kokkos::RangePolicy<Exec>(exec, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(const int k) {
        const int i = members(k);
        for (int d = 0; d < 3; ++d) { xs(k, d) = x(i, d); vs(k, d) = v(i, d); }
        cell_spare(k) = cell(i);
      });
  Kokkos::parallel_for(
      MPCFLOW_LABEL("solvent::reorder_identity"), Kokkos::RangePolicy<Exec>(exec, 0, int(x.extent(0))),
      KOKKOS_LAMBDA(const int k) { members(k) = k; });
}
}  // namespace mpcflow::solvent
