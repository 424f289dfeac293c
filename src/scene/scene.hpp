#pragma once
// A scene: the validated description of one run. Parsed from TOML (configs/README.md documents
// every key with unit, default and allowed range); anything invalid is a SceneError before a
// single file is written.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>
#include <stdexcept>
#include "src/scene/membrane_section.hpp"

namespace mpcflow {
struct RunSection {
  std::string name = "scene";
  uint64_t seed = 1;
  int64_t steps = 10000;     // sampled steps (after warm-up)
  int64_t warmup = 2000;     // steps before sampling starts
  int sample_every = 10;
  int reorder_every = 20;    // physical reordering of the SoA arrays into cell order (0: never)
  int blocks = 10;           // block averages for error bars
  int sync_every = 0;        // stage timing and escape checks every n steps (0: 1 on host, 16 on a GPU)
  int64_t checkpoint_every = 10000;  // DIR/checkpoint every n steps (0: only at the end and on a signal)
  std::string precision = "double";
  bool leak_trace = false;   // debug: leak check every step, leaked particles traced (leak_trace.hpp)
};
struct BoxSection {
  double lx = 18, ly = 18, lz = 80;  // box lengths (multiples of the cell size)
  double cell = 1.0;                 // collision cell size a
  int nx() const { return int(lx / cell + 0.5); }
  int ny() const { return int(ly / cell + 0.5); }
  int nz() const { return int(lz / cell + 0.5); }
};
struct SolventSection {
  double density = 10;   // mean particles per cell M
  double kT = 1.0;
  double dt = 0.025;     // collision time step h
  double alpha_deg = 90;
  std::string thermostat = "mbs";  // "mbs" | "none"
  double gravity = 0.0;  // body force per mass along z (derived when vm_tau_over_rcap is given)
  std::optional<double> vm_tau_over_rcap;  // the flow as the paper's mean velocity (flow_drive.hpp)
};
struct WallSection {
  std::string type = "none";  // "none" | "cylinder" | "slit"
  double radius = 8;          // cylinder, axis at the box centre
  double width = 16;          // slit, plates symmetric about the box centre in y
  std::string virtual_particles = "mirror";  // "mirror" | "fill" | "none"
};
struct OutputSection {
  double profile_bin = 0.5;  // width of the profile bins
};

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Scene {
  RunSection run;
  BoxSection box;
  SolventSection solvent;
  WallSection wall;
  OutputSection output;
  MembraneSection membrane;
  bool solvent_enabled = true;  // false for a membrane scene without a [solvent] section
  std::string toml;  // the scene as run (file + overrides) as TOML text, copied into the run directory

  bool flow() const { return wall.type != "none"; }
  bool coupled() const { return membrane.enabled && solvent_enabled; }  // a membrane in the solvent
  double fluid_volume() const;
  int64_t n_particles() const;
};

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides, const std::string& fallback_text);
// A run started from another run's state (`--from`) may change any key but those that fix the
// number, type or arrangement of the state's arrays; throws SceneError naming the first.
void check_same_system(const Scene& from, const Scene& to);
}  // namespace mpcflow
