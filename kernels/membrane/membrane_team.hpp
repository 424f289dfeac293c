#pragma once
// The team of one membrane in the league-over-membranes kernels (force pass, substeps, flip sweep).
#include "kernels/common/types.hpp"

namespace mpcflow::membrane {
// Threads per membrane: on a CPU the threads shared out over the membranes (one cell on two
// threads: a team of two; a hundred cells: one thread each); on a device a block per membrane.
// Results do not depend on it (gathers in a fixed order, the volume summed alike by every thread).
template <class Space> int membrane_team_size(const Space& space, int n_membranes) {
  if (!Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible) return 128;
  const int t = space.concurrency() / (n_membranes > 0 ? n_membranes : 1);
  return t < 1 ? 1 : t;
}

// Triangles of a membrane in fixed blocks of kSumBlock, a block to a thread: the triangle and
// corner passes share them out alike (a thread reads back its own records), and a sum over the
// triangles that must not depend on the team size (the volume) is taken per block, in triangle
// order, by the block's owner, then over the blocks in order by every thread. Summing all per-
// triangle terms instead made each thread pull the other's ~60 freshly written lines per force
// evaluation from the other core. Partials of membrane m from index block_start(T0, m) (T0 its
// first triangle; the ranges do not overlap), in an array of sum_blocks(T, n_membranes).
constexpr int kSumBlock = 8;
KOKKOS_INLINE_FUNCTION int block_start(int t0, int m) { return t0 / kSumBlock + m; }
inline int sum_blocks(int n_triangles, int n_membranes) { return n_triangles / kSumBlock + n_membranes + 1; }

// f(t) for t in [t0, t1), by blocks; partial(block_start + b) = sum of f over block b.
template <class Member, class PartialView, class F>
KOKKOS_INLINE_FUNCTION void triangle_blocks(const Member& team, int m, int t0, int t1, const PartialView& partial,
                                            const F& f) {
  using Real = typename PartialView::non_const_value_type;
  const int nb = (t1 - t0 + kSumBlock - 1) / kSumBlock, b0 = block_start(t0, m);
  Kokkos::parallel_for(Kokkos::TeamThreadRange(team, 0, nb), [&](int b) {
    const int e = t0 + (b + 1) * kSumBlock < t1 ? t0 + (b + 1) * kSumBlock : t1;
    Real sum = 0;
    for (int t = t0 + b * kSumBlock; t < e; ++t) sum += f(t);
    partial(b0 + b) = sum;
  });
}
// f(t) for t in [t0, t1) on the threads that triangle_blocks gives them to.
template <class Member, class F>
KOKKOS_INLINE_FUNCTION void for_triangle_blocks(const Member& team, int t0, int t1, const F& f) {
  const int nb = (t1 - t0 + kSumBlock - 1) / kSumBlock;
  Kokkos::parallel_for(Kokkos::TeamThreadRange(team, 0, nb), [&](int b) {
    const int e = t0 + (b + 1) * kSumBlock < t1 ? t0 + (b + 1) * kSumBlock : t1;
    for (int t = t0 + b * kSumBlock; t < e; ++t) f(t);
  });
}
// The total of membrane m's partials (after a barrier that follows triangle_blocks).
template <class PartialView>
KOKKOS_INLINE_FUNCTION typename PartialView::non_const_value_type block_total(const PartialView& partial, int m, int t0,
                                                                             int t1) {
  const int nb = (t1 - t0 + kSumBlock - 1) / kSumBlock, b0 = block_start(t0, m);
  typename PartialView::non_const_value_type sum = 0;
  for (int b = 0; b < nb; ++b) sum += partial(b0 + b);
  return sum;
}
}  // namespace mpcflow::membrane
