#pragma once
// The whole-pipeline determinism check shared by the solvent and coupled tests: the same scene
// advanced on Serial and on the default backend (OpenMP here, at the test's thread count).
#include <cstdint>
#include <gtest/gtest.h>
#include "src/pipeline/pipeline.hpp"

namespace mpcflow::testing {
inline void expect_serial_equals_default(const Scene& s, uint32_t steps) {
  auto serial = make_serial_pipeline(s);
  auto parallel = make_pipeline(s);
  for (uint32_t step = 0; step < steps; ++step) {
    serial->advance(step);
    parallel->advance(step);
  }
  const auto a = serial->positions_and_velocities(), b = parallel->positions_and_velocities();
  ASSERT_EQ(a.size(), b.size());
  size_t differ = 0;
  for (size_t i = 0; i < a.size(); ++i) differ += a[i] != b[i];
  EXPECT_EQ(differ, 0u) << "of " << a.size() << " coordinates";
}
}  // namespace mpcflow::testing
