// Scene validation: every bad input is rejected with a message naming the key, the value and
// what is allowed.
#include <gtest/gtest.h>
#include <cmath>
#include "src/scene/scene.hpp"

using namespace mpcflow;

namespace {
const char* base = R"(
[run]
steps = 10
[box]
lx = 20
ly = 20
lz = 10
[solvent]
density = 10
[wall]
type = "cylinder"
radius = 8
)";

// Parses the base scene with one override and returns the error message ("" if valid).
std::string error_of(const std::string& assignment) {
  try {
    load_scene("", assignment.empty() ? std::vector<std::string>{} : std::vector<std::string>{assignment}, base);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& assignment, const std::vector<std::string>& must_contain) {
  const std::string msg = error_of(assignment);
  ASSERT_FALSE(msg.empty()) << assignment << " was accepted";
  for (const auto& s : must_contain) EXPECT_NE(msg.find(s), std::string::npos) << "message: " << msg;
}
}  // namespace

TEST(Scene, BaseIsValid) {
  EXPECT_EQ(error_of(""), "");
  const Scene s = load_scene("", {}, base);
  EXPECT_EQ(s.n_particles(), std::llround(10 * M_PI * 64 * 10));
}

TEST(Scene, RejectsUnknownKey) { expect_error("solvent.densty=3", {"solvent.densty", "not known"}); }
TEST(Scene, RejectsWrongType) { expect_error("solvent.density=\"ten\"", {"solvent.density", "\"ten\"", "number"}); }
TEST(Scene, RejectsNonPositiveDensity) { expect_error("solvent.density=0", {"solvent.density", "0", "(0, 1000]"}); }
TEST(Scene, RejectsNonPositiveTimeStep) { expect_error("solvent.dt=-0.1", {"solvent.dt", "-0.1", "(0, 10]"}); }
TEST(Scene, RejectsWallThatDoesNotFit) { expect_error("wall.radius=9.5", {"wall.radius", "9.5", "= 21"}); }
TEST(Scene, RejectsCellThatDoesNotDivideBox) { expect_error("box.cell=3", {"box.lx", "20", "multiple of box.cell = 3"}); }
TEST(Scene, RejectsBadChoice) { expect_error("wall.type=\"sphere\"", {"wall.type", "sphere", "\"cylinder\""}); }
TEST(Scene, RejectsNonIntegerSteps) { expect_error("run.steps=1.5", {"run.steps", "1.5", "integer"}); }
TEST(Scene, RejectsBadPrecision) { expect_error("run.precision=\"half\"", {"run.precision", "half", "\"float\""}); }
TEST(Scene, OverrideParsesBareWordsAsStrings) {
  EXPECT_EQ(load_scene("", {"wall.type=slit", "wall.width=12"}, base).wall.type, "slit");
  EXPECT_THROW(load_scene("", {"novalue"}, base), SceneError);
}

// Walls too thin for the fluid: was an uncaught exception from the particle placement (status 134).
TEST(Scene, RejectsWallThinnerThanACell) { expect_error("wall.radius=0.5", {"wall.radius", "0.5", "one collision cell"}); }
TEST(Scene, RejectsFluidTooSmallToPlace) {
  // R = 1 in a 20 x 20 box: the fluid is 0.79% of the box; 314 particles need >= 2.6%
  expect_error("wall.radius=1", {"wall.radius", "fills 0.785398% of the box", "needs >= 2.61", "needs >="});
}
TEST(Scene, RejectsCellsBeyondTheIndexRange) { expect_error("box.cell=1e-300", {"box.lx", "at most 2^31 - 1"}); }

// --from: keys that change the state's arrays are rejected, others (the flow) are not.
TEST(Scene, FromAnotherStateKeepsTheSystem) {
  const Scene from = load_scene("", {}, base);
  EXPECT_NO_THROW(check_same_system(from, load_scene("", {"solvent.gravity=0.01", "run.steps=50", "run.seed=3"}, base)));
  for (const char* k : {"box.lz=12", "solvent.density=5", "wall.radius=7", "run.precision=\"float\"", "wall.type=slit"}) {
    try {
      check_same_system(from, load_scene("", {k}, base));
      ADD_FAILURE() << k << " accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(k).substr(0, std::string(k).find('='))), std::string::npos) << e.what();
    }
  }
}
