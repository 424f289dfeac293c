#pragma once
// Where the chunked cell sort (cell_list.hpp) cuts the particle range on host backends. Any
// contiguous cut gives the same cell list (inside each cell the members stay in particle order),
// so the cut is free to follow the work. In a scene with a membrane it has to: the particles are
// kept in cell order (z-major), so the few thousand particles whose stream takes the
// bounce-back's near path (~40x the cost of a plain stream) sit in one index range, and with
// equal halves one thread carried them while the other waited (a real RBC run at 2 threads:
// 2.5 against 0.9 ms per step for the two chunks; bench/RESULTS.md).
// With `adaptive`, the count pass times S sub-blocks of every chunk (host clock, two reads per
// sub-block) and the next count moves each cut halfway towards where the measured cost, linear
// inside each sub-block, splits evenly. Halfway: the time of one step includes the OS's noise,
// and a full move on a single measurement overshoots; the cost region moves with the membrane
// by ~vm h per step, far slower than the cut converges (a few steps). Each chunk keeps at least
// 1/(4C) of the particles, so the scatter (uniform cost per particle, same cut) stays within
// 2x of balanced. Host only: on a device the cell sort is atomic and has no chunks.
// Serial twin: reference::even_split_reference (src/reference/chunk_balance_reference.cpp), the
// exact even split of known per-particle costs that the cut converges to.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <Kokkos_Core.hpp>

namespace mpcflow::solvent {
struct ChunkPartition {
  static constexpr int kSub = 16;  // timed sub-blocks per chunk
  Kokkos::View<int*, Kokkos::HostSpace> bound;         // [C + 1]: chunk k is [bound(k), bound(k + 1))
  Kokkos::View<double*, Kokkos::HostSpace> seconds;    // [C kSub]: time of each sub-block, last count
  Kokkos::View<int*, Kokkos::HostSpace> sub_bound;     // [C kSub + 1]: the sub-blocks timed
  bool adaptive = false;
  bool timed = false;  // seconds hold a measurement of the current cut

  ChunkPartition() = default;
  ChunkPartition(int n, int C)
      : bound("mpcflow::chunk_bound", C + 1), seconds("mpcflow::chunk_seconds", C * kSub),
        sub_bound("mpcflow::chunk_sub_bound", C * kSub + 1) {
    equal(n);
  }
  int chunks() const { return int(bound.extent(0)) - 1; }
  void equal(int n) {
    const int C = chunks();
    for (int k = 0; k <= C; ++k) bound(k) = int(int64_t(n) * k / C);
    cut_sub_blocks();
  }
  // The sub-blocks of the current cut (sub-block j of chunk k is entry k kSub + j); the times of
  // the last count no longer describe them.
  void cut_sub_blocks() {
    const int C = chunks();
    for (int k = 0; k < C; ++k)
      for (int j = 0; j < kSub; ++j) sub_bound(k * kSub + j) = bound(k) + int(int64_t(bound(k + 1) - bound(k)) * j / kSub);
    sub_bound(C * kSub) = bound(C);
    timed = false;
  }
};

// Moves the cuts halfway towards the even split of the measured cost (see above); n particles.
inline void rebalance_chunks(ChunkPartition& p, int n) {
  const int C = p.chunks(), S = C * ChunkPartition::kSub;
  if (p.bound(C) != n) return p.equal(n);
  if (!p.adaptive || !p.timed || C < 2 || n < 8 * C) return;
  double total = 0;
  for (int j = 0; j < S; ++j) total += p.seconds(j);
  if (!(total > 0)) return;
  // in place: cut k's move reads its own old position and the sub-blocks, which stay as timed
  double cum = 0;
  int j = 0;
  for (int k = 1; k < C; ++k) {
    const double target = total * k / C;
    while (j < S - 1 && cum + p.seconds(j) < target) cum += p.seconds(j++);
    const double frac = p.seconds(j) > 0 ? (target - cum) / p.seconds(j) : 0.0;
    const double at = p.sub_bound(j) + frac * (p.sub_bound(j + 1) - p.sub_bound(j));
    p.bound(k) = int(std::lround(0.5 * (p.bound(k) + at)));
  }
  const int least = std::max(1, n / (4 * C));
  for (int k = 1; k < C; ++k) p.bound(k) = std::max(p.bound(k), p.bound(k - 1) + least);
  for (int k = C - 1; k >= 1; --k) p.bound(k) = std::min(p.bound(k), p.bound(k + 1) - least);
  p.cut_sub_blocks();
}
}  // namespace mpcflow::solvent
