// Core-to-core round trip of one cache line: two threads, pinned to the first two CPUs the
// process may use, hand a counter back and forth. It is the price of every line one thread
// writes and another reads next, so it bounds what a team of threads on one membrane gains
// (bench/RESULTS.md: on the 2-vCPU VM it moves between ~100 ns, the vCPUs sharing a cache, and
// ~370 ns, not sharing one, and the 2-thread MembraneStep with it). Record it beside any
// multi-threaded timing. Linux only (thread affinity); skipped with fewer than two CPUs; the
// counter `pinned` is 0 if a thread could not be pinned (then both may share one core).
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>
#include <atomic>
#include <chrono>
#include <thread>

namespace {
bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
}

void BM_CoreRoundTrip(benchmark::State& state) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  int cpus[2], found = 0;
  if (sched_getaffinity(0, sizeof(allowed), &allowed) == 0)
    for (int c = 0; c < CPU_SETSIZE && found < 2; ++c)
      if (CPU_ISSET(c, &allowed)) cpus[found++] = c;
  if (found < 2) {
    state.SkipWithError("fewer than two CPUs");
    return;
  }
  constexpr long kTrips = 100000;
  alignas(64) std::atomic<long> flag{0};
  std::atomic<bool> done{false}, echo_pinned{false};
  std::thread echo([&] {
    echo_pinned = pin_to(cpus[1]);
    long next = 1;
    while (!done.load(std::memory_order_acquire)) {
      if (flag.load(std::memory_order_acquire) == next) {
        flag.store(next + 1, std::memory_order_release);
        next += 2;
      }
    }
  });
  const bool pinned = pin_to(cpus[0]);
  long v = 0;
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < kTrips; ++k) {
      flag.store(v + 1, std::memory_order_release);
      while (flag.load(std::memory_order_acquire) != v + 2) {
      }
      v += 2;
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(dt);
    seconds += dt;
  }
  done.store(true, std::memory_order_release);
  echo.join();
  pthread_setaffinity_np(pthread_self(), sizeof(allowed), &allowed);  // the later benchmarks' threads
  state.SetItemsProcessed(state.iterations() * kTrips);
  state.counters["ns_per_round_trip"] = 1e9 * seconds / double(state.iterations() * kTrips);
  state.counters["cpu_a"] = cpus[0];
  state.counters["cpu_b"] = cpus[1];
  state.counters["pinned"] = pinned && echo_pinned;
}
BENCHMARK(BM_CoreRoundTrip)->Name("CoreLatency/round_trip")->UseManualTime()->Unit(benchmark::kMicrosecond);
}  // namespace
