// Scene validation: every bad input is rejected with a message naming the key, the value and
// what is allowed.
#include <gtest/gtest.h>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <utility>
#include "src/pipeline/pipeline.hpp"
#include "src/scene/flow_drive.hpp"
#include "src/pipeline/membrane_relax.hpp"
#include "src/scene/membrane_start.hpp"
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

// solvent.vm_tau_over_rcap: vm = x Rcap / tau, tau = eta0 Rcap^3 / kBT, and Poiseuille
// g = 8 eta0 vm / (rho Rcap^2) combine to g = 8 x kBT / (rho Rcap^4), free of eta0: at x = 52,
// rho = 10, Rcap = 8, g = 416 / 40960 = 0.01015625 (the paper's RBC at 52). Round-off only: 1e-12.
TEST(Scene, MeanVelocitySetsGravityThroughPoiseuille) {
  const Scene s = load_scene("", {"solvent.vm_tau_over_rcap=52"}, base);
  EXPECT_NEAR(s.solvent.gravity, 8.0 * 52 / (10 * std::pow(8.0, 4)), 1e-12);
  ASSERT_TRUE(s.solvent.vm_tau_over_rcap.has_value());
  EXPECT_EQ(*s.solvent.vm_tau_over_rcap, 52.0);
  const FlowDrive d = capillary_drive(s);
  EXPECT_NEAR(d.vm_tau_over_rcap, 52.0, 1e-9);
  EXPECT_NEAR(d.transit_steps, 8 / d.vm / 0.025, 1e-6);
  EXPECT_NEAR(d.mach, 2 * d.vm / std::sqrt(5.0 / 3.0), 1e-12);
  // recorded: the summary's flow_drive block and a comment in the scene text, which a resume
  // (the checkpoint's scene text parsed again) reads back to the same gravity
  const auto j = flow_drive_json(s);
  EXPECT_EQ(j.at("source"), "solvent.vm_tau_over_rcap");
  EXPECT_EQ(j.at("vm_tau_over_Rcap_input"), 52.0);
  EXPECT_EQ(j.at("gravity"), s.solvent.gravity);
  EXPECT_NE(s.toml.find("# derived by mpcflow: solvent.gravity = 0.01015625"), std::string::npos) << s.toml;
  const Scene again = load_scene("", {}, s.toml);
  EXPECT_EQ(again.solvent.gravity, s.solvent.gravity);
  EXPECT_EQ(again.toml, s.toml);  // the text a resumed run writes into its checkpoint: the same bytes
  // a gravity-driven cylinder scene records its drive too, without the input value
  const auto jg = flow_drive_json(load_scene("", {"solvent.gravity=0.01"}, base));
  EXPECT_EQ(jg.at("source"), "solvent.gravity");
  EXPECT_FALSE(jg.contains("vm_tau_over_Rcap_input"));
}
TEST(Scene, MeanVelocityAndGravityExcludeEachOther) {
  const std::string msg = [] {
    try {
      load_scene("", {"solvent.gravity=0.01", "solvent.vm_tau_over_rcap=52"}, base);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  ASSERT_FALSE(msg.empty()) << "both keys accepted";
  for (const char* part : {"solvent.gravity", "0.01", "solvent.vm_tau_over_rcap", "52", "one of them"})
    EXPECT_NE(msg.find(part), std::string::npos) << msg;
}
TEST(Scene, MeanVelocityNeedsTheCylinder) {
  try {
    load_scene("", {"wall.type=slit", "wall.width=12", "solvent.vm_tau_over_rcap=41"}, base);
    FAIL() << "accepted in a slit";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    for (const char* part : {"solvent.vm_tau_over_rcap", "41", "\"cylinder\"", "\"slit\""}) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
  // the derived body force keeps the gravity range: x = 1e4 at Rcap = 1 would need g = 8000
  try {
    load_scene("", {"wall.radius=1", "box.lx=4", "box.ly=4", "solvent.vm_tau_over_rcap=1e4"}, base);
    FAIL() << "a body force of 8000 accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("|solvent.gravity| <= 10"), std::string::npos) << e.what();
  }
}

namespace {
// A 162-vertex vesicle (mean bond ~1 at area 140) in a capillary of radius 6: the sphere's
// volume 155.8 is ramped to 110 (V* = 0.71) over the first 600 relaxation steps.
const char* small_coupled = R"(
[run]
seed = 7
[box]
lx = 14
ly = 14
lz = 12
[solvent]
density = 5
[wall]
type = "cylinder"
radius = 6
[membrane]
vertices = 162
area = 140
volume = 110
initial_shape = "sphere"
volume_ramp_steps = 600
)";
double mesh_volume(const MembraneMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const auto &a = m.x[t[0]], &b = m.x[t[1]], &c = m.x[t[2]];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  return v;
}
}  // namespace

// membrane.relax_steps: the coupled scene's membrane first runs the standalone dynamics of a
// [membrane]-only scene (Langevin, membrane_relaxation's step and friction, RNG key run.seed +
// 2^62), bit for bit; the coupled pipeline then starts from that mesh. Checked: the relaxed
// mesh equals the standalone pipeline's after the same steps (so it is repeatable), it deflated
// from the sphere (155.8) most of the way to the target 110 (the ramp ends at step 600 of 1000;
// the soft k_V = 1 constraint leaves the small vesicle a few a^3 above its target, so only "most
// of the way" is asserted), and the coupled pipeline's vertices are its placed copy.
TEST(Scene, PreRelaxationIsTheStandaloneDynamicsBeforeTheCoupledRun) {
  const int steps = 1000;
  const Scene unrelaxed = load_scene("", {}, small_coupled);
  EXPECT_NEAR(mesh_volume(coupled_initial_mesh(unrelaxed)), 155.8, 1.5);  // the sphere mesh lies a little inside its sphere
  const Scene s = load_scene("", {"membrane.relax_steps=" + std::to_string(steps), "run.seed=0"}, small_coupled);
  const MembraneMesh start = membrane_initial_mesh(s.membrane);
  const MembraneMesh relaxed = relax_membrane(start, s.membrane, s.solvent.kT, s.run.seed, steps);
  EXPECT_LT(mesh_volume(relaxed), 110.0 + 0.25 * (155.8 - 110.0));

  std::ostringstream alone;
  alone << "[run]\nseed = " << (uint64_t(1) << 62) << "\n[membrane]\nvertices = 162\narea = 140\nvolume = 110\n"
        << "initial_shape = \"sphere\"\nvolume_ramp_steps = 600\nfriction = " << membrane_relaxation(start).friction
        << "\ndt = " << std::setprecision(17) << membrane_relaxation(start).dt << "\n";
  const Scene standalone = load_scene("", {}, alone.str());
  auto pipe = make_serial_pipeline(standalone);
  for (int step = 0; step < steps; ++step) pipe->advance(uint32_t(step));
  const std::vector<double> xv = pipe->positions_and_velocities();  // per vertex x, vx, y, vy, z, vz
  ASSERT_EQ(xv.size(), 6 * relaxed.x.size());
  for (size_t i = 0; i < relaxed.x.size(); ++i)
    for (int d = 0; d < 3; ++d) ASSERT_EQ(xv[6 * i + 2 * d], relaxed.x[i][d]) << "vertex " << i;

  const MembraneMesh placed = coupled_initial_mesh(s);
  double cz = 0;
  for (const auto& p : placed.x) cz += p[2] / placed.x.size();
  EXPECT_NEAR(cz, 6.0, 1e-9);  // on the axis at the box centre
  auto coupled = make_serial_pipeline(s);
  const std::vector<double> all = coupled->positions_and_velocities();  // solvent, then vertices
  const size_t first = all.size() - 6 * placed.x.size();
  for (size_t i = 0; i < placed.x.size(); ++i)
    for (int d = 0; d < 3; ++d) ASSERT_EQ(all[first + 6 * i + 2 * d], placed.x[i][d]) << "vertex " << i;
}
// membrane.z puts the first cell's centroid there (a cell across z = 0 keeps unwrapped
// coordinates), the train follows at lz / count; outside [0, lz) it is refused, key named.
TEST(Scene, MembraneZPlacesTheFirstCell) {
  auto centroid_z = [](const MembraneMesh& m, int k) {
    double z = 0;
    const int v0 = m.vertex_offset[k], v1 = m.vertex_offset[k + 1];
    for (int i = v0; i < v1; ++i) z += m.x[i][2] / (v1 - v0);
    return z;
  };
  for (double z : {0.5, 6.0, 11.5}) {
    const MembraneMesh m = coupled_initial_mesh(load_scene("", {"membrane.z=" + std::to_string(z)}, small_coupled));
    EXPECT_NEAR(centroid_z(m, 0), z, 1e-9);
  }
  EXPECT_NEAR(centroid_z(coupled_initial_mesh(load_scene("", {}, small_coupled)), 0), 6.0, 1e-9);
  const std::string long_box = std::string(small_coupled) + "count = 2\n";
  const MembraneMesh two = coupled_initial_mesh(load_scene("", {"box.lz=24", "membrane.z=2"}, long_box));
  EXPECT_NEAR(centroid_z(two, 1) - centroid_z(two, 0), 12.0, 1e-9);
  for (const char* bad : {"membrane.z=12", "membrane.z=-0.5"}) {
    try {
      load_scene("", {bad}, small_coupled);
      ADD_FAILURE() << bad << " accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("membrane.z"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("[0, 12)"), std::string::npos) << e.what();
    }
  }
}

// Keys of a membrane in the solvent, refused in a standalone membrane scene with the key named.
TEST(Scene, CoupledMembraneKeysOnlyInACoupledScene) {
  const std::pair<const char*, const char*> cases[] = {{"membrane.relax_steps=100", "membrane.relax_steps' = 100"},
                                                       {"membrane.tilt=10", "membrane.tilt' = 10"},
                                                       {"membrane.gravity=true", "membrane.gravity' = true"},
                                                       {"membrane.z=3", "membrane.z' = 3"}};
  for (const auto& [set, named] : cases) {
    try {
      load_scene("", {set}, "[membrane]\nvertices = 42\narea = 60\nvolume = 30\n");
      ADD_FAILURE() << set << " accepted in a standalone scene";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
    }
  }
}
