// mpcflow: command-line front end. Exit statuses: see exit_table below (also in --help and README).
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>
#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>
#include "default_scene.hpp"
#include "src/analysis/srd_theory.hpp"
#include "src/io/run_output.hpp"
#include "src/pipeline/openmp_defaults.hpp"
#include "src/pipeline/run.hpp"
#include "src/pipeline/run_checkpoint.hpp"
#include "src/scene/flow_drive.hpp"
#include "src/scene/memory_estimate.hpp"
#include "src/scene/scene.hpp"
#include "src/scene/scene_warnings.hpp"

namespace {
enum Exit { success = 0, internal_error = 1, bad_input = 2, unstable = 3, io_error = 4, interrupted = 5 };
const char* exit_table =
    "Exit status:\n"
    "  0  success\n"
    "  1  internal error (a bug: please report it with the message)\n"
    "  2  bad input: command line, missing or invalid scene file, key out of range, scene too large for the\n"
    "     memory, --out not empty, a checkpoint that is missing, truncated, corrupted or of another system;\n"
    "     nothing was run\n"
    "  3  the run went unstable (diagnosis printed); DIR/checkpoint keeps the last good state\n"
    "  4  I/O error: the run directory or a file in it could not be written\n"
    "  5  interrupted by SIGINT or SIGTERM: the current step finished, DIR/checkpoint and the outputs so far\n"
    "     were written; continue with `mpcflow run --resume DIR`";

volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int sig) { stop_signal = sig; }
// SIGINT/SIGTERM end the run after the current step; a second one (the handler resets itself)
// kills the process as usual.
void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// On a terminal one line, rewritten in place ('\r' first); in a log, a whole line per call.
void print_progress(int64_t step, int64_t total, double rate, bool in_place) {
  const double eta = rate > 0 ? (total - step) / rate : 0;
  std::fprintf(stderr, "%s[mpcflow] step %lld/%lld (%3.0f%%)  %.0f steps/s  ETA %.0f s%s", in_place ? "\r" : "",
               (long long)step, (long long)total, 100.0 * step / total, rate, eta, in_place ? "   " : "\n");
  std::fflush(stderr);
}
// The progress of a run: in place on a terminal; into a log (stderr not a terminal) a line
// every `every` seconds, so a batch job's log shows where it is and when it ends (0: never).
mpcflow::Progress run_progress(bool quiet, bool tty, double every) {
  if (quiet) return {};
  if (tty) return [](int64_t step, int64_t total, double rate) { print_progress(step, total, rate, true); };
  if (!(every > 0)) return {};
  return [every, next = every, start = std::chrono::steady_clock::now()](int64_t step, int64_t total, double rate) mutable {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (t < next && step < total) return;
    next = t + every;
    print_progress(step, total, rate, false);
  };
}

struct RunOptions {
  std::string scene, out = "runs/out", resume, from, steps;
  std::vector<std::string> sets;
  bool quiet = false, overwrite = false;
  double progress_every = 60;  // seconds between progress lines when stderr is not a terminal
};

int fail(int status, const std::string& what) {
  std::cerr << "mpcflow: " << what << "\n";
  return status;
}

// The capillary's drive in the paper's units (flow_drive.hpp); "" without a driven cylinder.
std::string flow_line(const mpcflow::Scene& scene) {
  if (!scene.solvent_enabled || scene.wall.type != "cylinder" || scene.solvent.gravity == 0) return "";
  const auto d = mpcflow::capillary_drive(scene);
  std::ostringstream o;
  o << "flow: solvent.gravity = " << scene.solvent.gravity << ", Poiseuille vm = " << d.vm << " (vm tau/Rcap = " << d.vm_tau_over_rcap
    << "), Mach of 2 vm = " << d.mach << ", transit Rcap/vm = " << std::llround(d.transit_steps) << " steps";
  return o.str();
}

void describe(const mpcflow::Scene& scene, const std::string& how) {
  const auto th = mpcflow::analysis::srd_theory(scene.solvent.density, scene.solvent.kT, scene.solvent.dt,
                                                scene.solvent.alpha_deg * M_PI / 180.0);
  std::cerr << "[mpcflow] " << how << "scene '" << scene.run.name << "': ";
  if (scene.membrane.enabled)
    std::cerr << "membrane of " << scene.membrane.vertices << " vertices (" << scene.membrane.model << "), ";
  else
    std::cerr << scene.n_particles() << " particles, ";
  std::cerr << scene.run.warmup << " + " << scene.run.steps << " steps, " << scene.run.precision << ", "
            << Kokkos::DefaultExecutionSpace::name() << " x" << Kokkos::DefaultExecutionSpace().concurrency();
  if (!scene.membrane.enabled) std::cerr << "; SRD theory eta = " << th.eta;
  std::cerr << "\n";
  if (const std::string f = flow_line(scene); !f.empty()) std::cerr << "[mpcflow] " << f << "\n";
  if (scene.coupled() && scene.membrane.relax_steps > 0)
    std::cerr << "[mpcflow] membrane: " << scene.membrane.relax_steps
              << " steps of standalone relaxation (membrane.relax_steps) before the solvent is added\n";
}

// The scene to run and, for --resume/--from, the checkpoint it continues; nullopt after a
// message when the input is bad.
struct Start {
  mpcflow::Scene scene;
  std::optional<mpcflow::io::CheckpointReader> checkpoint;
  bool resume = false;
};

Start load_start(RunOptions& o) {
  using namespace mpcflow;
  Start st;
  if (!o.steps.empty()) o.sets.push_back("run.steps=" + o.steps);  // range-checked with the scene
  if (!o.resume.empty()) {
    if (!o.scene.empty() || !o.sets.empty() || !o.from.empty())
      throw SceneError("--resume DIR continues a run as it was: give no SCENE, --set, --steps or --from (to change keys, "
                       "start a new run with SCENE --from DIR --out NEW --set ...)");
    std::string note;
    st.checkpoint.emplace(read_run_checkpoint(o.resume, &note));
    if (!note.empty()) std::cerr << "[mpcflow] " << note << "\n";
    st.scene = checkpoint_scene(*st.checkpoint);
    st.resume = true;
    o.out = o.resume;
    return st;
  }
  st.scene = load_scene(o.scene, o.sets, default_scene_text());
  if (!o.from.empty()) {
    std::string note;
    st.checkpoint.emplace(read_run_checkpoint(o.from, &note));
    if (!note.empty()) std::cerr << "[mpcflow] " << note << "\n";
    check_same_system(checkpoint_scene(*st.checkpoint), st.scene);
  }
  return st;
}

int run_command(RunOptions o) {
  using namespace mpcflow;
  Start st;
  try {
    st = load_start(o);
    check_memory(st.scene, Kokkos::DefaultHostExecutionSpace().concurrency(), machine_memory_bytes());
  } catch (const SceneError& e) {
    return fail(bad_input, std::string("invalid scene: ") + e.what());
  } catch (const io::CheckpointError& e) {
    return fail(bad_input, std::string("cannot continue from the checkpoint: ") + e.what());
  }
  const Scene& scene = st.scene;
  // the scene the pipeline is built from: a checkpoint's state replaces the membranes' start
  const Scene built = st.checkpoint ? pipeline_scene(scene, *st.checkpoint) : scene;
  try {
    if (st.resume) io::probe_run_directory(o.out);
    else io::prepare_run_directory(o.out, o.overwrite);
  } catch (const io::RunDirectoryInUse& e) {
    return fail(bad_input, e.what());
  } catch (const std::exception& e) {
    return fail(io_error, e.what());
  }
  if (!o.quiet) {
    describe(built, st.resume ? "resuming " : "");
    for (const auto& w : scene_warnings(scene)) std::cerr << "[mpcflow] warning (" << w.id << "): " << w.message << "\n";
  }

  std::unique_ptr<Pipeline> pipeline;
  std::unique_ptr<RunLoop> loop;
  try {
    pipeline = make_pipeline(built);
    int64_t origin = 0;
    if (st.checkpoint && !st.resume) origin = checkpoint_step(*st.checkpoint);
    loop = std::make_unique<RunLoop>(scene, *pipeline, origin);
    if (st.checkpoint) pipeline->load_state(*st.checkpoint, st.resume);
    if (st.resume) loop->load(*st.checkpoint);
  } catch (const io::CheckpointError& e) {
    return fail(bad_input, std::string("cannot continue from the checkpoint: ") + e.what());
  } catch (const std::exception& e) {
    return fail(bad_input, std::string("cannot set up the scene: ") + e.what());
  }
  if (!o.quiet && st.resume) std::cerr << "[mpcflow] continuing at step " << loop->steps_done() << " of " << loop->total_steps() << "\n";

  install_stop_handlers();
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  int64_t last_checkpoint = st.resume ? checkpoint_step(*st.checkpoint) : -1;
  auto checkpoint = [&] {
    pipeline->check_state(loop->origin() + loop->steps_done() - 1);  // never save a state that failed
    write_run_checkpoint(o.out, scene, *loop, *pipeline);
    last_checkpoint = loop->origin() + loop->steps_done();
  };
  bool complete = false;
  try {
    complete = loop->run(
        [&](int64_t done) {
          if (stop_signal) return true;
          if (scene.run.checkpoint_every > 0 && done % scene.run.checkpoint_every == 0) checkpoint();
          return false;
        },
        run_progress(o.quiet, tty, o.progress_every));
    if (tty) std::fprintf(stderr, "\n");
    checkpoint();
  } catch (const InstabilityError& e) {
    std::cerr << "\nmpcflow: run stopped, unstable: " << e.what() << "\n";
    if (last_checkpoint >= 0) std::cerr << "(the last good state, step " << last_checkpoint << ", is in " << o.out << "/checkpoint)\n";
    else std::cerr << "(no checkpoint had been written: run.checkpoint_every = " << scene.run.checkpoint_every << ")\n";
    return unstable;
  } catch (const std::exception& e) {
    return fail(io_error, e.what());
  }
  const RunResult result = loop->result();
  try {
    io::write_run_directory(o.out, scene, result);
    pipeline->write_outputs(o.out);
  } catch (const std::exception& e) {
    return fail(io_error, e.what());
  }
  if (!complete) {
    std::cerr << "\nmpcflow: interrupted by signal " << int(stop_signal) << " after step " << loop->steps_done() << " of "
              << loop->total_steps() << "; checkpoint and outputs so far in " << o.out << "/; continue with: mpcflow run --resume "
              << o.out << "\n";
    return interrupted;
  }
  if (!o.quiet) {
    std::cerr << "[mpcflow] " << result.wall_time_s << " s, " << result.particle_steps_per_s
              << " particle-steps/s; T = " << result.temperature.value << " +- " << result.temperature.error;
    if (scene.flow())
      std::cerr << "; eta = " << result.viscosity.value << " +- " << result.viscosity.error << " (theory "
                << result.eta_theory << "), slip/centre = " << result.slip_velocity.value / result.centre_velocity.value;
    std::cerr << "\n";
    for (size_t m = 0; m < result.membranes.size(); ++m) {
      const MembraneResult& x = result.membranes[m];
      std::cerr << "[mpcflow] membrane " << m << ": shape class " << x.shape_class << " (most frequent over the sampled steps";
      if (x.mean_axisymmetry)
        std::cerr << ", the mean shape " << (x.mean_axisymmetry->axisymmetric ? "axisymmetric" : "not axisymmetric")
                  << ": mean rim tilt " << x.mean_axisymmetry->tilt << " +- " << x.mean_axisymmetry->tilt_error
                  << " deg, limit " << x.mean_axisymmetry->limit << "; cross-section ellipticity "
                  << x.mean_axisymmetry->ellipticity << ", limit " << x.mean_axisymmetry->ellipticity_limit
                  << ")";
      else
        std::cerr << ")";
      if (x.class_by_block.size() > 1) {
        const ClassWindow& w = x.class_by_block.back();
        double f = 0;
        for (const auto& [name, v] : w.fractions)
          if (name == w.shape_class) f = v;
        std::cerr << ", last block (steps " << w.first_step << "-" << w.last_step << ") " << w.shape_class << " " << f;
      }
      std::cerr << ", reduced volume " << x.reduced_volume.value << "\n";
    }
    std::cerr << "[mpcflow] results in " << o.out << "/\n";
  }
  return success;
}

int check_command(const std::string& scene_path, const std::vector<std::string>& sets) {
  using namespace mpcflow;
  try {
    const Scene s = load_scene(scene_path, sets, default_scene_text());
    check_memory(s, Kokkos::DefaultHostExecutionSpace().concurrency(), machine_memory_bytes());
    const auto th = analysis::srd_theory(s.solvent.density, s.solvent.kT, s.solvent.dt, s.solvent.alpha_deg * M_PI / 180.0);
    std::cout << "scene '" << s.run.name << "' is valid: " << s.n_particles() << " particles, "
              << int64_t(s.box.nx()) * s.box.ny() * s.box.nz() << " cells; eta = " << th.eta << " (kin " << th.eta_kin
              << ", col " << th.eta_col << "), D = " << th.diffusion << "\n";
    if (const std::string f = flow_line(s); !f.empty()) std::cout << f << "\n";
    for (const auto& w : scene_warnings(s)) std::cout << "warning (" << w.id << "): " << w.message << "\n";
    return success;
  } catch (const SceneError& e) {
    return fail(bad_input, std::string("invalid scene: ") + e.what());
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
  app.footer(exit_table);
  app.require_subcommand(1);

  RunOptions o;
  auto* run = app.add_subcommand("run", "Run a scene into the run directory DIR: scene.toml, summary.json, timeseries.csv,\n"
                                        "profile.csv, checkpoint (every run.checkpoint_every steps, at the end and on SIGINT/SIGTERM).\n"
                                        "Without SCENE, runs the default scene (configs/rbc_capillary_default.toml: a red blood cell in\n"
                                        "the capillary, a few minutes on 2 cores).");
  run->add_option("scene", o.scene, "scene file (TOML)")->check(CLI::ExistingFile);
  run->add_option("--out,-o", o.out, "run directory: must not exist or be empty (see --overwrite)")->type_name("DIR")->capture_default_str();
  run->add_flag("--overwrite", o.overwrite, "write into a non-empty --out, replacing files of the same names");
  run->add_option("--set,-s", o.sets, "override a scene key, e.g. --set solvent.gravity=0.01 (repeatable)");
  run->add_option("--steps", o.steps, "sampled steps (overrides run.steps)")->type_name("N");
  run->add_option("--resume", o.resume, "continue the run in DIR from DIR/checkpoint to the end of its scene (same result, bit for bit)")
      ->type_name("DIR");
  run->add_option("--from", o.from, "start from the state in DIR/checkpoint of another run, with SCENE and --set (keys that change "
                                    "the system's size or topology are rejected); writes to --out")
      ->type_name("DIR");
  run->add_flag("--quiet,-q", o.quiet, "no progress or summary on stderr");
  run->add_option("--progress-every", o.progress_every,
                  "seconds between progress lines (step, steps/s, ETA) when stderr is not a terminal, e.g. a batch "
                  "job's log; 0: none (on a terminal the line is rewritten in place)")
      ->type_name("SECONDS")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();

  std::string scene;
  std::vector<std::string> sets;
  auto* check = app.add_subcommand("check", "Validate a scene (with overrides) and print its size, SRD theory values and warnings.");
  check->add_option("scene", scene, "scene file (TOML)")->check(CLI::ExistingFile);
  check->add_option("--set,-s", sets, "override a scene key (repeatable)");

  double density = 10, dt = 0.025, alpha = 90, kT = 1;
  auto* theory = app.add_subcommand("theory", "Print SRD transport coefficients (Kikuchi et al. 2003) for given parameters.");
  theory->add_option("--density", density, "particles per cell M")->capture_default_str();
  theory->add_option("--dt", dt, "time step h")->capture_default_str();
  theory->add_option("--alpha", alpha, "rotation angle, degrees")->capture_default_str();
  theory->add_option("--kT", kT, "temperature")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message and the usage hint
    return bad_input;
  }
  try {
    if (*run) return run_command(o);
    if (*check) return check_command(scene, sets);
    const auto th = mpcflow::analysis::srd_theory(density, kT, dt, alpha * M_PI / 180.0);
    std::cout << "eta = " << th.eta << "  (eta_kin = " << th.eta_kin << ", eta_col = " << th.eta_col << ")\nD = " << th.diffusion << "\n";
    return success;
  } catch (const std::exception& e) {
    return fail(internal_error, std::string("internal error: ") + e.what());
  }
}
