#pragma once
// The timing loop shared by the benchmarks: fence, time one call, fence; manual time; items per
// second from items_per_iter; the thread count as a counter.
#include <benchmark/benchmark.h>
#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

namespace mpcflow::bench {
template <class F> void timed_loop(benchmark::State& state, int64_t items_per_iter, F&& f) {
  for (auto _ : state) {
    Kokkos::fence();
    Kokkos::Timer t;
    f();
    Kokkos::fence();
    state.SetIterationTime(t.seconds());
  }
  state.SetItemsProcessed(state.iterations() * items_per_iter);
  state.counters["threads"] = Kokkos::DefaultExecutionSpace().concurrency();
}
}  // namespace mpcflow::bench
