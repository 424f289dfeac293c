// STREAM-like triad a = b + s c over 3 x 2^24 doubles (384 MiB, far beyond the caches): the
// machine's sustainable memory bandwidth, which bounds every streaming kernel. Reported as
// bytes/s (24 bytes per element: two loads, one store; write-allocate traffic not counted, as
// in STREAM).
#include <benchmark/benchmark.h>
#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

namespace {
void BM_StreamTriad(benchmark::State& state) {
  using Exec = Kokkos::DefaultExecutionSpace;
  const int n = 1 << 24;
  Kokkos::View<double*, Exec::memory_space> a("a", n), b("b", n), c("c", n);
  Kokkos::deep_copy(b, 1.0);
  Kokkos::deep_copy(c, 2.0);
  const double s = 3.0;
  for (auto _ : state) {
    Kokkos::fence();
    Kokkos::Timer t;
    Kokkos::parallel_for("mpcflow::bench::triad", Kokkos::RangePolicy<Exec>(0, n),
                         KOKKOS_LAMBDA(const int i) { a(i) = b(i) + s * c(i); });
    Kokkos::fence();
    state.SetIterationTime(t.seconds());
  }
  state.SetBytesProcessed(state.iterations() * int64_t(n) * 24);
  state.SetItemsProcessed(state.iterations() * int64_t(n));
  state.counters["threads"] = Exec().concurrency();
}
BENCHMARK(BM_StreamTriad)->Name("MemoryBandwidth/triad/double/16777216")->UseManualTime();
}  // namespace
