// Benchmark driver: Kokkos before Google Benchmark, so --kokkos-* flags are consumed first.
#include <benchmark/benchmark.h>
#include <Kokkos_Core.hpp>
#include "src/pipeline/openmp_defaults.hpp"

int main(int argc, char** argv) {
  mpcflow::set_openmp_defaults();
  Kokkos::ScopeGuard kokkos(argc, argv);
  ::benchmark::Initialize(&argc, argv);
  if (::benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ::benchmark::RunSpecifiedBenchmarks();
  ::benchmark::Shutdown();
  return 0;
}
