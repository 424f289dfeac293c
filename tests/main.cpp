// Test driver: Kokkos is initialised once for the whole suite (Serial and OpenMP both).
#include <gtest/gtest.h>
#include <Kokkos_Core.hpp>
#include "src/pipeline/openmp_defaults.hpp"

int main(int argc, char** argv) {
  mpcflow::set_openmp_defaults();
  ::testing::InitGoogleTest(&argc, argv);
  Kokkos::ScopeGuard kokkos(argc, argv);
  return RUN_ALL_TESTS();
}
