#pragma once
// The step loop's view of a simulation: a list of stages assembled once from the scene, each
// a kernel (or a few) on the chosen execution space, timed separately.
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>
#include "src/analysis/membrane_shape.hpp"
#include "src/io/checkpoint.hpp"
#include "src/scene/scene.hpp"

namespace mpcflow {
// A run that went unstable: the message says what, where and when.
struct InstabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StageTime {
  std::string name;
  double seconds = 0;  // total over all calls (estimated from a subset where timing is sampled)
  int64_t calls = 0;
};

// Shape and bending energy of one membrane at one sampling step.
struct MembraneSample {
  MembraneShape shape;
  double bending_energy = 0;
};

// The (r, zeta) bins of the vesicle-frame flow field (the paper's Fig. 5): dr = Rcap / 16 (its
// r / Rcap = 0.03125 ... 0.96875), dz = box.cell, zeta over the box length.
struct FieldGrid {
  int n_r = 0, n_z = 0;
  double dr = 0, dz = 0, lz = 0;
  int size() const { return n_r * n_z; }
};
inline FieldGrid field_grid(const Scene& s) {
  const double dz = s.box.cell;
  return {16, int(std::lround(s.box.lz / dz)), s.wall.radius / 16, dz, s.box.lz};
}

// Observables of one sampling step.
struct Sample {
  double temperature = 0;
  std::array<double, 3> momentum{0, 0, 0};
  double kinetic_energy = 0;
  double mean_vz = 0;
  std::vector<std::array<double, 2>> profile;  // per bin {count, sum v_z}
  std::vector<MembraneSample> membranes;
  // Further observables by name ("capillary.vves", "membrane.0.lmax"), block-averaged by the
  // run loop, and classes by name ("membrane.0.shape_class"): the same names in the same order
  // at every sample.
  std::vector<std::pair<std::string, double>> scalars;
  std::vector<std::pair<std::string, std::string>> labels;
  // The flow field in membrane 0's frame (field_grid bins, row iz * n_r + ir): solvent
  // {count, sum v_r, sum v_z} and the membrane's vertices the same way; empty without one.
  std::vector<std::array<double, 3>> field, field_membrane;
};

class Pipeline {
 public:
  virtual ~Pipeline() = default;
  virtual void advance(uint32_t step) = 0;  // one MPC step
  virtual Sample sample() = 0;              // observables of the current state
  // Checks a pipeline defers to synchronisation points (on devices: particles through the wall);
  // throws InstabilityError. The run loop calls it after the last step.
  virtual void check_state(int64_t /*step*/) {}
  // Counters since the start of the run, by name (the coupled scene's "bounces", "leaks", ...).
  virtual std::vector<std::pair<std::string, int64_t>> counters() const { return {}; }
  virtual int n_particles() const = 0;
  virtual const std::vector<StageTime>& stage_times() const = 0;
  virtual std::vector<double> positions_and_velocities() const = 0;  // host copy, for tests
  // Files a pipeline writes itself into the run directory (membrane snapshots).
  virtual void write_outputs(const std::string& /*dir*/) const {}
  // Checkpoints (docs/checkpoint.md): every array the trajectory depends on, by name. With
  // `resume`, load also restores what the pipeline records for its own outputs (a resumed run
  // rewrites them whole); without it (a run started from another run's state) those start anew.
  // The run loop's accumulators are saved by RunLoop.
  virtual void save_state(io::CheckpointWriter& w) const = 0;
  virtual void load_state(const io::CheckpointReader& r, bool resume) = 0;
};

// Builds the pipeline for the scene on the default execution space (OpenMP here, CUDA in a
// CUDA build), or on Serial.
std::unique_ptr<Pipeline> make_pipeline(const Scene& scene);
std::unique_ptr<Pipeline> make_serial_pipeline(const Scene& scene);
}  // namespace mpcflow
