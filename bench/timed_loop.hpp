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
// The same with an untimed setup before every call (a kernel that moves the state it reads,
// timed on the same state each time: a bounce-back run over and over against one membrane step
// would otherwise pile the particles up against it).
template <class S, class F> void timed_loop(benchmark::State& state, int64_t items_per_iter, S&& setup, F&& f) {
  for (auto _ : state) {
    setup();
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
