// mpcflow: command-line front end. Exit codes: 0 success, 1 usage, 2 invalid scene,
// 3 unstable run (diagnosis printed, no results written), 4 I/O failure.
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <CLI/CLI.hpp>
#include <cstring>
#include <Kokkos_Core.hpp>
#include "default_scene.hpp"
#include "src/analysis/srd_theory.hpp"
#include "src/io/run_output.hpp"
#include "src/pipeline/openmp_defaults.hpp"
#include "src/pipeline/run.hpp"
#include "src/scene/scene.hpp"

namespace {
void print_progress(int64_t step, int64_t total, double rate) {
  const double eta = rate > 0 ? (total - step) / rate : 0;
  std::fprintf(stderr, "\r[mpcflow] step %lld/%lld (%3.0f%%)  %.0f steps/s  ETA %.0f s   ", (long long)step,
               (long long)total, 100.0 * step / total, rate, eta);
  std::fflush(stderr);
}

int run_command(const std::string& scene_path, const std::string& out, std::vector<std::string> sets,
                int64_t steps, bool quiet) {
  using namespace mpcflow;
  if (steps > 0) sets.push_back("run.steps=" + std::to_string(steps));
  Scene scene;
  try {
    scene = load_scene(scene_path, sets, default_scene_text());
  } catch (const SceneError& e) {
    std::cerr << "mpcflow: invalid scene: " << e.what() << "\n";
    return 2;
  }
  const auto th = analysis::srd_theory(scene.solvent.density, scene.solvent.kT, scene.solvent.dt,
                                       scene.solvent.alpha_deg * M_PI / 180.0);
  if (!quiet && scene.membrane.enabled)
    std::cerr << "[mpcflow] scene '" << scene.run.name << "': membrane of " << scene.membrane.vertices << " vertices ("
              << scene.membrane.model << "), " << scene.run.warmup << " + " << scene.run.steps << " steps, "
              << scene.run.precision << ", " << Kokkos::DefaultExecutionSpace::name() << " x"
              << Kokkos::DefaultExecutionSpace().concurrency() << "\n";
  else if (!quiet)
    std::cerr << "[mpcflow] scene '" << scene.run.name << "': " << scene.n_particles() << " particles, "
              << scene.run.warmup << " + " << scene.run.steps << " steps, " << scene.run.precision << ", "
              << Kokkos::DefaultExecutionSpace::name() << " x" << Kokkos::DefaultExecutionSpace().concurrency()
              << "; SRD theory eta = " << th.eta << "\n";
  RunResult result;
  std::unique_ptr<Pipeline> pipeline;
  try {
    pipeline = make_pipeline(scene);
    const bool tty = !quiet && isatty(STDERR_FILENO);
    result = run_scene(scene, *pipeline, tty ? Progress(print_progress) : Progress());
    if (tty) std::fprintf(stderr, "\n");
  } catch (const InstabilityError& e) {
    std::cerr << "\nmpcflow: run stopped, unstable: " << e.what() << "\n(no results written)\n";
    return 3;
  }
  try {
    io::write_run_directory(out, scene, result);
    pipeline->write_outputs(out);
  } catch (const std::exception& e) {
    std::cerr << "mpcflow: " << e.what() << "\n";
    return 4;
  }
  if (!quiet) {
    std::cerr << "[mpcflow] " << result.wall_time_s << " s, " << result.particle_steps_per_s
              << " particle-steps/s; T = " << result.temperature.value << " +- " << result.temperature.error;
    if (scene.flow())
      std::cerr << "; eta = " << result.viscosity.value << " +- " << result.viscosity.error << " (theory "
                << result.eta_theory << "), slip/centre = " << result.slip_velocity.value / result.centre_velocity.value;
    std::cerr << "\n[mpcflow] results in " << out << "/\n";
  }
  return 0;
}

int check_command(const std::string& scene_path, const std::vector<std::string>& sets) {
  using namespace mpcflow;
  try {
    const Scene s = load_scene(scene_path, sets, default_scene_text());
    const auto th = analysis::srd_theory(s.solvent.density, s.solvent.kT, s.solvent.dt, s.solvent.alpha_deg * M_PI / 180.0);
    std::cout << "scene '" << s.run.name << "' is valid: " << s.n_particles() << " particles, "
              << s.box.nx() * s.box.ny() * s.box.nz() << " cells; eta = " << th.eta << " (kin " << th.eta_kin
              << ", col " << th.eta_col << "), D = " << th.diffusion << "\n";
    return 0;
  } catch (const SceneError& e) {
    std::cerr << "mpcflow: invalid scene: " << e.what() << "\n";
    return 2;
  }
}
}  // namespace

int main(int argc, char** argv) {
  mpcflow::set_openmp_defaults();
  // Kokkos reads an unprefixed --help as its own and prints its option list; it ignores -h, which
  // CLI11 takes as the same request. Kokkos' own help stays available as --kokkos-help.
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") == 0) argv[i] = const_cast<char*>("-h");
  Kokkos::ScopeGuard kokkos(argc, argv);
  CLI::App app{
      "mpcflow: multiparticle collision dynamics (SRD) of solvent, vesicles and red blood cells in capillary flow.\n"
      "Units: cell size a = solvent mass m = kBT = 1. Scene keys are documented in configs/README.md.\n"
      "Kokkos options (--kokkos-threads=N, ...; --kokkos-help lists them) are accepted before the command."};
  app.require_subcommand(1);

  std::string scene, out = "runs/out";
  std::vector<std::string> sets;
  int64_t steps = 0;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "Run a scene and write DIR/{scene.toml,summary.json,timeseries.csv,profile.csv}.\n"
                                        "Without SCENE, runs the default scene (configs/poiseuille_cylinder.toml).");
  run->add_option("scene", scene, "scene file (TOML)")->check(CLI::ExistingFile);
  run->add_option("--out,-o", out, "run directory to write (created; existing files replaced)")->capture_default_str();
  run->add_option("--set,-s", sets, "override a scene key, e.g. --set solvent.gravity=0.01 (repeatable)");
  run->add_option("--steps", steps, "sampled steps (overrides run.steps)")->check(CLI::PositiveNumber);
  run->add_flag("--quiet,-q", quiet, "no progress or summary on stderr");

  auto* check = app.add_subcommand("check", "Validate a scene (with overrides) and print its size and SRD theory values.");
  check->add_option("scene", scene, "scene file (TOML)")->check(CLI::ExistingFile);
  check->add_option("--set,-s", sets, "override a scene key (repeatable)");

  double density = 10, dt = 0.025, alpha = 90, kT = 1;
  auto* theory = app.add_subcommand("theory", "Print SRD transport coefficients (Kikuchi et al. 2003) for given parameters.");
  theory->add_option("--density", density, "particles per cell M")->capture_default_str();
  theory->add_option("--dt", dt, "time step h")->capture_default_str();
  theory->add_option("--alpha", alpha, "rotation angle, degrees")->capture_default_str();
  theory->add_option("--kT", kT, "temperature")->capture_default_str();

  CLI11_PARSE(app, argc, argv);
  if (*run) return run_command(scene, out, sets, steps, quiet);
  if (*check) return check_command(scene, sets);
  const auto th = mpcflow::analysis::srd_theory(density, kT, dt, alpha * M_PI / 180.0);
  std::cout << "eta = " << th.eta << "  (eta_kin = " << th.eta_kin << ", eta_col = " << th.eta_col << ")\nD = " << th.diffusion << "\n";
  return 0;
}
