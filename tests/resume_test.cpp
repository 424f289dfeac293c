// Exact restart: a run stopped at any step (in the warm-up, inside a block, mid volume ramp),
// saved to a checkpoint and continued by a new pipeline -- on the other backend -- ends with
// the same bytes as the run never stopped: final checkpoint (state arrays and accumulators),
// summary.json (less timing), timeseries.csv, profile.csv and the membrane outputs.
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include "src/io/run_output.hpp"
#include "src/pipeline/run_checkpoint.hpp"
#include "tiny_scenes.hpp"

using namespace mpcflow;
namespace fs = std::filesystem;

namespace {
// warm-up 12 + 30 sampled steps in 3 blocks of 10, a sample every 4, reordering every 5
const std::vector<std::string> solvent_run = {"run.seed=5", "run.warmup=12", "run.steps=30", "run.sample_every=4",
                                              "run.blocks=3", "run.reorder_every=5"};
// warm-up 6 + 16 steps, the volume ramp over 10 steps, flips every step, snapshots every 5
const std::vector<std::string> membrane_run = {"run.seed=9", "run.warmup=6", "run.steps=16", "run.sample_every=2",
                                               "run.blocks=2", "membrane.snapshot_every=5"};
// warm-up 6 + 24 steps in 2 blocks, a sample every 3, snapshots every 5, leak checks every 4,
// reordering every 7
const std::vector<std::string> coupled_run = {"run.seed=13", "run.warmup=6", "run.steps=24", "run.sample_every=3",
                                              "run.blocks=2", "run.sync_every=4", "run.reorder_every=7",
                                              "membrane.snapshot_every=5"};
Scene scene(const char* text, std::vector<std::string> sets, const std::vector<std::string>& more = {}) {
  sets.insert(sets.end(), more.begin(), more.end());
  return load_scene("", sets, text);
}

using Maker = std::unique_ptr<Pipeline> (*)(const Scene&);

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Everything a finished run leaves, timing removed; files by name.
std::map<std::string, std::string> outcome(const Scene& s, const RunLoop& loop, const Pipeline& p, const std::string& tag) {
  const fs::path dir = fs::path(testing::TempDir()) / ("mpcflow_resume_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const RunResult r = loop.result();
  io::write_run_directory(dir.string(), s, r);
  p.write_outputs(dir.string());
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename().string()] = slurp(e.path());
  auto j = io::summary_json(s, r);
  for (const char* k : {"wall_time_s", "particle_steps_per_s", "stage_time_s", "execution_space", "threads"}) j.erase(k);
  files["summary.json"] = j.dump(2);
  files["checkpoint"] = run_checkpoint(s, loop, p).bytes();
  fs::remove_all(dir);
  return files;
}

std::map<std::string, std::string> uninterrupted(const Scene& s, Maker make) {
  auto p = make(s);
  RunLoop loop(s, *p);
  EXPECT_TRUE(loop.run());
  return outcome(s, loop, *p, "whole");
}

// Stops after `stop_at` steps on `first`, continues from the checkpoint's bytes on `second`
// (built from pipeline_scene, as mpcflow run does, if `as_cli`); returns the outcome and (in
// `state`) the final positions and velocities.
// The checkpoint's bytes after the first `steps` steps of s on `make`'s pipeline.
std::string checkpoint_after(const Scene& s, int64_t steps, Maker make) {
  auto p = make(s);
  RunLoop loop(s, *p);
  EXPECT_FALSE(loop.run([&](int64_t done) { return done == steps; }));
  EXPECT_EQ(loop.steps_done(), steps);
  return run_checkpoint(s, loop, *p).bytes();
}

std::map<std::string, std::string> resumed(const Scene& s, int64_t stop_at, Maker first, Maker second,
                                           std::vector<double>* state = nullptr, bool as_cli = false) {
  const std::string bytes = checkpoint_after(s, stop_at, first);
  const io::CheckpointReader r(bytes, "test checkpoint");
  const Scene s2 = checkpoint_scene(r);
  auto p = second(as_cli ? pipeline_scene(s2, r) : s2);
  RunLoop loop(s2, *p);
  p->load_state(r, true);
  loop.load(r);
  EXPECT_TRUE(loop.run());
  if (state) *state = p->positions_and_velocities();
  return outcome(s2, loop, *p, "resumed");
}

void expect_same(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b, int64_t at) {
  ASSERT_EQ(a.size(), b.size()) << "resumed at " << at << ": different files";
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs after resuming at step " << at;
  }
}

// Same backend: every file bit for bit, on Serial and on OpenMP. Across backends the trajectory
// is the same bit for bit, but the observables' parallel reductions (temperature, momentum) sum
// in another order, so there the final state arrays are compared.
void check_resume(const Scene& s, const std::vector<int64_t>& stops) {
  for (Maker make : {make_serial_pipeline, make_pipeline}) {
    const auto whole = uninterrupted(s, make);
    for (int64_t k : stops) expect_same(whole, resumed(s, k, make, make), k);
  }
  auto p = make_pipeline(s);
  RunLoop loop(s, *p);
  loop.run();
  std::vector<double> a, b;
  resumed(s, stops.front(), make_pipeline, make_serial_pipeline, &a);
  resumed(s, stops.back(), make_serial_pipeline, make_pipeline, &b);
  EXPECT_TRUE(a == p->positions_and_velocities()) << "OpenMP -> Serial at step " << stops.front();
  EXPECT_TRUE(b == p->positions_and_velocities()) << "Serial -> OpenMP at step " << stops.back();
}
}  // namespace

// stops in the warm-up, at its end, inside block 1 between samples, on a sample step, in the last block
TEST(Resume, SolventIsBitIdentical) { check_resume(scene(test::tiny_capillary, solvent_run), {1, 5, 12, 23, 24, 37}); }
TEST(Resume, SolventFloatIsBitIdentical) {
  check_resume(scene(test::tiny_capillary, solvent_run, {"run.precision=\"float\""}), {7, 29});
}
// stops mid-ramp in the warm-up, after a snapshot, inside a block
TEST(Resume, MembraneIsBitIdentical) { check_resume(scene(test::tiny_vesicle, membrane_run), {3, 5, 9, 15}); }
// RBC: the network is frozen at step 8; stops before and after
TEST(Resume, RbcNetworkIsBitIdentical) {
  check_resume(scene(test::tiny_vesicle, membrane_run, {"membrane.model=\"rbc\"", "membrane.network_step=8"}), {4, 12});
}
// solvent + vesicle in the capillary: stops in the warm-up, after a snapshot, on a sample step,
// in the last block; coupled_timeseries.csv, the snapshots, the flow field and summary.json's
// capillary, leaks and membrane objects included
TEST(Resume, CoupledIsBitIdentical) {
  const Scene s = scene(test::tiny_coupled, coupled_run);
  const auto whole = uninterrupted(s, make_pipeline);
  for (const char* f : {"coupled_timeseries.csv", "flow_field.vti", "flow_field.csv", "membrane_000000010.vtp",
                        "membrane_000000030.vtp"})
    EXPECT_TRUE(whole.count(f)) << f;
  EXPECT_NE(whole.at("summary.json").find("\"capillary\""), std::string::npos);
  check_resume(s, {3, 10, 15, 25});
}

// A coupled run started from another run's state takes the new scene's network stiffness, as it
// takes kappa (membrane.k_el is a model key; the checkpoint's value once overrode it silently);
// a resumed run keeps its own.
TEST(Resume, CoupledContinuationTakesTheNewSpringConstant) {
  const std::vector<std::string> rbc = {"membrane.model=\"rbc\"", "membrane.network_step=0"};
  std::vector<std::string> first = rbc, second = rbc;
  first.push_back("membrane.k_el=1");
  second.push_back("membrane.k_el=2");
  const std::string bytes = checkpoint_after(scene(test::tiny_coupled, coupled_run, first), 9, make_pipeline);
  const io::CheckpointReader r(bytes, "test checkpoint");
  ASSERT_EQ(r.scalar<double>("membrane.k_el"), 1.0);
  for (const bool resume : {false, true}) {
    const Scene s2 = resume ? checkpoint_scene(r) : scene(test::tiny_coupled, coupled_run, second);
    auto p = make_pipeline(pipeline_scene(s2, r));
    RunLoop loop(s2, *p);
    p->load_state(r, resume);
    if (resume) loop.load(r);
    const io::CheckpointReader after(run_checkpoint(s2, loop, *p).bytes(), "after loading");
    EXPECT_EQ(after.scalar<double>("membrane.k_el"), resume ? 1.0 : 2.0) << (resume ? "resumed" : "from");
  }
}

// A continued coupled run leaves out the membranes' pre-relaxation (pipeline_scene: the
// checkpoint carries the model's bond length, the state replaces the relaxed start) and still
// ends with the bytes of the run never stopped. The relaxation is real: the pipelines built
// with and without it start from different membranes.
TEST(Resume, CoupledContinuationSkipsThePreRelaxation) {
  const Scene s = scene(test::tiny_coupled, coupled_run, {"membrane.relax_steps=40"});
  const std::string bytes = checkpoint_after(s, 9, make_pipeline);
  const io::CheckpointReader r(bytes, "test checkpoint");
  ASSERT_TRUE(r.has("membrane.bond_length"));
  EXPECT_EQ(pipeline_scene(s, r).membrane.relax_steps, 0);
  EXPECT_FALSE(make_pipeline(s)->positions_and_velocities() == make_pipeline(pipeline_scene(s, r))->positions_and_velocities());
  const auto whole = uninterrupted(s, make_pipeline);
  for (int64_t k : {9, 20}) expect_same(whole, resumed(s, k, make_pipeline, make_pipeline, nullptr, true), k);
}
