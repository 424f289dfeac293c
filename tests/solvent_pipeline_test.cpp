// The whole solvent step, Serial against OpenMP: the same seed gives the same trajectory,
// bitwise, at any thread count (this binary runs at 1 and 2 OpenMP threads under ctest).
#include <gtest/gtest.h>
#include "src/pipeline/pipeline.hpp"
#include "src/scene/scene.hpp"
#include "tests/pipeline_determinism.hpp"

using namespace mpcflow;

namespace {
Scene small_scene(const std::string& wall, const std::string& precision) {
  const std::string t = (R"(
[run]
seed = 77
reorder_every = 7
[box]
lx = 12
ly = 12
lz = 8
[solvent]
density = 10
dt = 0.1
gravity = 0.05
[wall]
radius = 5
width = 9
)");
  return load_scene("", {"wall.type=" + wall, "run.precision=" + precision}, t);
}
}  // namespace

class SolventStepDeterminism : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(SolventStepDeterminism, SerialEqualsOpenMP) {
  const auto [wall, precision] = GetParam();
  const Scene s = small_scene(wall, precision);
  mpcflow::testing::expect_serial_equals_default(s, 40);
}

INSTANTIATE_TEST_SUITE_P(AllGeometries, SolventStepDeterminism,
                         ::testing::Combine(::testing::Values("cylinder", "slit", "none"),
                                            ::testing::Values("double", "float")));

// run.sync_every only changes how often the step loop fences (stage timing, escape checks): the
// trajectory is the same, every stage counts all its calls, and the sampled ones give it a time.
TEST(SolventStepSync, SampledTimingLeavesTrajectoryAlone) {
  const Scene every = load_scene("", {"run.sync_every=1"}, "[box]\nlx = 12\nly = 12\nlz = 8\n[wall]\ntype = \"cylinder\"\nradius = 5\n");
  Scene sampled = every;
  sampled.run.sync_every = 7;
  auto a = make_pipeline(every), b = make_pipeline(sampled);
  for (uint32_t step = 0; step < 30; ++step) {
    a->advance(step);
    b->advance(step);
  }
  EXPECT_EQ(a->positions_and_velocities(), b->positions_and_velocities());
  for (int k = 0; k < 3; ++k) {  // stream_count, cell_sort, collision
    EXPECT_EQ(b->stage_times()[k].calls, 30) << b->stage_times()[k].name;
    EXPECT_GT(b->stage_times()[k].seconds, 0.0) << b->stage_times()[k].name;
  }
}
