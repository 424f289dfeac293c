#pragma once
// The timing loop shared by the benchmarks: an untimed setup, fence, time one call, fence;
// manual time; items per second from items_per_iter; the thread count as a counter.
#include <benchmark/benchmark.h>
#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

namespace mpcflow::bench {
// setup runs before every call, outside the timing: a kernel that moves the state it reads is
// timed on the same state each time (a bounce-back run over and over against one membrane step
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
template <class F> void timed_loop(benchmark::State& state, int64_t items_per_iter, F&& f) {
  timed_loop(state, items_per_iter, [] {}, f);
}
}  // namespace mpcflow::bench
