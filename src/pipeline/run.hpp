#pragma once
// Runs a scene: warm-up, sampled steps, block-averaged results with error bars.
#include <functional>
#include <string>
#include <vector>
#include "src/analysis/block_average.hpp"
#include "src/pipeline/pipeline.hpp"

namespace mpcflow {
struct SeriesPoint {
  int64_t step;
  double temperature, px, py, pz, mean_vz;
};
struct ProfileRow {
  double q, density, vz, vz_error, vz_theory;
};
// Block averages of one membrane's observables; shape_class is the most frequent class.
struct MembraneResult {
  analysis::Estimate area, volume, reduced_volume, asphericity, bending_energy;
  std::string shape_class;
};
struct RunResult {
  int64_t steps = 0;  // total steps run (warm-up + sampled)
  int n_particles = 0;
  double wall_time_s = 0;
  double particle_steps_per_s = 0;
  std::vector<StageTime> stage_times;
  std::vector<SeriesPoint> series;
  std::vector<ProfileRow> profile;
  analysis::Estimate temperature, viscosity, mean_velocity, slip_velocity, centre_velocity;
  double eta_theory = 0;
  double eta_kin_theory = 0, eta_col_theory = 0;
  double mean_velocity_theory = 0;  // rho g R^2 / (8 eta_theory) (cylinder), rho g d^2 / (12 eta) (slit)
  double fit_q_max = 0;              // the Poiseuille fit uses the bins with q < fit_q_max (the bulk)
  std::vector<MembraneResult> membranes;
};

// progress(step, total, steps_per_s) is called about twice per second when set.
using Progress = std::function<void(int64_t, int64_t, double)>;
RunResult run_scene(const Scene& scene, Pipeline& pipeline, const Progress& progress = {});
}  // namespace mpcflow
