// The [membrane] scene section (errors name key, value and range) and the standalone membrane
// pipeline end to end: run_scene, summary values, snapshots.
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include "src/analysis/bending_calibration.hpp"
#include "src/io/run_output.hpp"
#include "src/pipeline/run.hpp"

using namespace mpcflow;

namespace {
const std::string kScene = std::string(MPCFLOW_SOURCE_DIR) + "/configs/vesicle_relax.toml";

std::string error_of(const std::vector<std::string>& sets, const std::string& extra_toml = "") {
  try {
    if (extra_toml.empty()) load_scene(kScene, sets, "");
    else load_scene("", {}, extra_toml);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MembraneScene, ParsesTheSceneFiles) {
  for (const char* f : {"vesicle_relax.toml", "rbc_relax.toml"}) {
    const Scene s = load_scene(std::string(MPCFLOW_SOURCE_DIR) + "/configs/" + f, {}, "");
    EXPECT_TRUE(s.membrane.enabled) << f;
    EXPECT_FALSE(s.solvent_enabled) << f;
    EXPECT_EQ(s.membrane.vertices, 500);
  }
  const Scene rbc = load_scene(std::string(MPCFLOW_SOURCE_DIR) + "/configs/rbc_relax.toml", {}, "");
  // mu R0^2 / kBT = sqrt(3) k_el R0^2 with R0 = sqrt(A / 4 pi): the paper's 110 within 1%
  EXPECT_NEAR(std::sqrt(3.0) * rbc.membrane.k_el * rbc.membrane.area / (4 * M_PI), 110.0, 1.1);
}

TEST(MembraneScene, RejectsBadValuesNamingTheKey) {
  auto expect = [](const std::string& msg, const std::vector<std::string>& parts) {
    ASSERT_FALSE(msg.empty());
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << msg;
  };
  expect(error_of({"membrane.kappa=-1"}), {"membrane.kappa", "-1"});
  expect(error_of({"membrane.vertices=5"}), {"membrane.vertices", "5"});
  expect(error_of({"membrane.model=\"gel\""}), {"membrane.model", "gel", "fluid"});
  expect(error_of({"membrane.l_c1=1.2"}), {"l_min < l_c1 < l_c0 < l_max"});
  expect(error_of({"membrane.kapa=3"}), {"membrane.kapa"});
  // V* > 1: the sphere of area 407 holds 407^1.5 / (6 sqrt(pi)) = 772.09; just below it is allowed
  expect(error_of({"membrane.volume=2000"}), {"membrane.volume", "2000", "772.0", "membrane.area", "407"});
  EXPECT_EQ(error_of({"membrane.volume=772.0"}), "");
  // a wall without [solvent]: the membrane would run standalone, so the wall is refused
  expect(error_of({}, "[membrane]\nkappa = 10\n[wall]\ntype = \"cylinder\"\n"), {"wall.type", "cylinder", "[solvent]"});
  expect(error_of({"membrane.count=2"}), {"membrane.count", "2", "allowed: 1"});
  EXPECT_EQ(error_of({}), "");
}

// A short run of a 162-vertex vesicle through the same path as `mpcflow run`: the summary has
// the membrane observables near their targets (area within 2%: S0 fixes it to 1%, plus the
// short-run transient) and the snapshots are written. On Serial (make_serial_pipeline): a
// 162-vertex membrane is all fork/join overhead on OpenMP, and the backends agree (flip and
// kernel tests).
TEST(MembraneScene, PipelineRunsAndWritesOutputs) {
  const Scene s = load_scene(kScene,
                             {"membrane.vertices=162", "membrane.area=132", "membrane.volume=140", "run.warmup=200",
                              "run.steps=200", "run.sample_every=20", "run.blocks=2", "membrane.volume_ramp_steps=100",
                              "membrane.snapshot_every=100"},
                             "");
  auto pipe = make_serial_pipeline(s);
  const RunResult r = run_scene(s, *pipe);
  ASSERT_EQ(r.membranes.size(), 1u);
  EXPECT_NEAR(r.membranes[0].area.value, 132.0, 0.02 * 132.0);
  EXPECT_GT(r.membranes[0].bending_energy.value, 0.0);
  EXPECT_FALSE(r.membranes[0].shape_class.empty());
  const std::string dir = ::testing::TempDir() + "membrane_scene_run";
  io::write_run_directory(dir, s, r);
  pipe->write_outputs(dir);
  const auto j = io::summary_json(s, r);
  for (const char* k : {"area", "volume", "reduced_volume", "asphericity", "bending_energy"}) {
    EXPECT_TRUE(j["membrane"][k].contains("value")) << k;
    EXPECT_TRUE(j["membrane"][k].contains("error")) << k;
  }
  EXPECT_TRUE(j["membrane"].contains("shape_class"));
  // 162 vertices: no measured kappa_eff, only the input kappa
  EXPECT_EQ(j["membrane"]["kappa"]["value"], s.membrane.kappa);
  EXPECT_FALSE(j["membrane"]["kappa"].contains("effective"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/membrane_000000000.vtp"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/membrane_000000400.vtp"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/membrane_timeseries.csv"));
  std::filesystem::remove_all(dir);
}

// kappa_eff beside kappa only where measured (docs/physics.md §6): at N = 500 and area 407
// inside the measured kappa range, linear in kappa between the measured points; not at an
// unmeasured N, kappa or triangle area (N = 500 at area 200: bonds 0.7 a).
TEST(MembraneScene, EffectiveKappaOnlyWhereMeasured) {
  const auto at20 = analysis::measured_kappa_ratio(500, 407.0, 20.0);
  ASSERT_TRUE(at20.has_value());
  EXPECT_GT(at20->ratio, 0.5);
  EXPECT_LT(at20->ratio, 1.0);
  const auto at30 = analysis::measured_kappa_ratio(500, 407.0, 30.0);
  const auto at40 = analysis::measured_kappa_ratio(500, 407.0, 40.0);
  ASSERT_TRUE(at30 && at40);
  EXPECT_NEAR(at30->ratio, 0.5 * (at20->ratio + at40->ratio), 1e-12);
  EXPECT_FALSE(analysis::measured_kappa_ratio(500, 407.0, 80.0).has_value());
  EXPECT_FALSE(analysis::measured_kappa_ratio(501, 407.0, 20.0).has_value());
  EXPECT_FALSE(analysis::measured_kappa_ratio(500, 200.0, 20.0).has_value());
}

// Any N in range runs from the default start (oblate 0.7): N = 2000 at the default area 407
// (bonds 0.5 a) and at area 1628 (the N = 500 bond, ~1 a) for 300 steps of rbc_relax. The
// equal-area oblate map keeps the initial bonds within (l_min, l_max) = (0.67, 1.4) b at any
// N (a z-scaling put 64 bonds beyond l_max at N = 2000 and stopped the run at step 0).
TEST(MembraneScene, TwoThousandVerticesRunFromTheDefaultStart) {
  for (const auto& [area, volume] : {std::pair<const char*, const char*>{"407", "450"}, {"1628", "3600"}}) {
    const Scene s = load_scene(std::string(MPCFLOW_SOURCE_DIR) + "/configs/rbc_relax.toml",
                               {"membrane.vertices=2000", std::string("membrane.area=") + area,
                                std::string("membrane.volume=") + volume, "run.warmup=0", "run.steps=300",
                                "run.sample_every=100", "run.blocks=3", "membrane.snapshot_every=0"},
                               "");
    auto pipe = make_serial_pipeline(s);
    RunResult r;
    ASSERT_NO_THROW(r = run_scene(s, *pipe)) << "area " << area;
    ASSERT_EQ(r.membranes.size(), 1u);
    EXPECT_NEAR(r.membranes[0].area.value, std::stod(area), 0.02 * std::stod(area)) << "area " << area;
  }
}
