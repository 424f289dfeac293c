// A run that goes unstable stops with a diagnosis naming what and when, instead of writing
// garbage: run_scene checks every sample.
#include <gtest/gtest.h>
#include <cmath>
#include <filesystem>
#include "src/pipeline/run.hpp"
#include "src/pipeline/run_checkpoint.hpp"
#include "src/scene/scene.hpp"

using namespace mpcflow;

namespace {
// A pipeline whose observables go bad at a chosen step.
class FailingPipeline final : public Pipeline {
 public:
  FailingPipeline(uint32_t bad_step, double bad_temperature) : bad_step_(bad_step), bad_t_(bad_temperature) {}
  void advance(uint32_t step) override { step_ = step; }
  Sample sample() override {
    Sample s;
    s.temperature = step_ >= bad_step_ ? bad_t_ : 1.0;
    return s;
  }
  int n_particles() const override { return 1; }
  const std::vector<StageTime>& stage_times() const override { return times_; }
  std::vector<double> positions_and_velocities() const override { return {}; }
  void save_state(io::CheckpointWriter& w) const override {
    w.put_scalar("failing.step", step_);
    w.put_scalar("failing.temperature", step_ >= bad_step_ ? bad_t_ : 1.0);
  }
  void load_state(const io::CheckpointReader& r, bool) override { step_ = r.scalar<uint32_t>("failing.step"); }

 private:
  uint32_t bad_step_, step_ = 0;
  double bad_t_;
  std::vector<StageTime> times_;
};

Scene bulk() {
  return load_scene("", {}, "[run]\nwarmup = 0\nsteps = 100\nsample_every = 10\n[box]\nlx = 4\nly = 4\nlz = 4\n");
}

std::string failure_of(FailingPipeline p) {
  try {
    run_scene(bulk(), p);
  } catch (const InstabilityError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(RunStability, NanIsReportedWithStep) {
  const auto msg = failure_of(FailingPipeline(40, std::nan("")));
  EXPECT_NE(msg.find("step 40"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
}

TEST(RunStability, EnergyBlowUpIsReported) {
  const auto msg = failure_of(FailingPipeline(70, 3.0));  // thermostat on: limit 2 kT
  EXPECT_NE(msg.find("step 70"), std::string::npos) << msg;
  EXPECT_NE(msg.find("blow-up"), std::string::npos) << msg;
}

TEST(RunStability, HealthyRunPasses) { EXPECT_EQ(failure_of(FailingPipeline(1000, 5.0)), ""); }

// A NaN that no sample has met yet (step 45, samples every 10) is caught when the checkpoint is
// written: InstabilityError, and the last good checkpoint (step 10) stays.
TEST(RunStability, NanStateIsNeverCheckpointed) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(testing::TempDir()) / "mpcflow_nan_checkpoint";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Scene s = bulk();
  FailingPipeline p(45, std::nan(""));
  RunLoop loop(s, p);
  loop.run([](int64_t done) { return done == 10; });
  write_run_checkpoint(dir.string(), s, loop, p);
  loop.run([](int64_t done) { return done == 46; });
  try {
    write_run_checkpoint(dir.string(), s, loop, p);
    ADD_FAILURE() << "a NaN state was checkpointed";
  } catch (const InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("failing.temperature"), std::string::npos) << e.what();
  }
  EXPECT_EQ(checkpoint_step(io::CheckpointReader::open((dir / "checkpoint").string())), 10);
  fs::remove_all(dir);
}
