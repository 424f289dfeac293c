#include "src/scene/scene.hpp"
#include <algorithm>
#include <fstream>
#include <cmath>
#include <sstream>
#include "src/io/membrane_vtp.hpp"
#include "src/scene/flow_drive.hpp"
#include "src/scene/membrane_start.hpp"
#include "src/scene/scene_warnings.hpp"
#include "src/scene/toml_reader.hpp"

namespace mpcflow {
namespace {
std::string num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

void check_divides(const std::string& key, double length, double cell) {
  const double n = length / cell;
  if (!(n < double(int64_t(1) << 31)))
    throw SceneError("scene key '" + key + "' = " + num(length) + ": " + num(n) + " cells of box.cell = " + num(cell) +
                     " along it; at most 2^31 - 1 allowed");
  if (std::fabs(n - std::round(n)) > 1e-9 * n || std::round(n) < 1)
    throw SceneError("scene key '" + key + "' = " + num(length) + ": must be a positive multiple of box.cell = " +
                     num(cell));
}
// initialize_solvent places each particle by rejection in the box, giving up after 1000 tries;
// the fluid's share f of the box must make a failure among N particles negligible:
// N (1 - f)^1000 < 1e-9.
void check_placement(const Scene& s) {
  const double f = s.fluid_volume() / (s.box.lx * s.box.ly * s.box.lz);
  const double need = 1 - std::pow(1e-9 / double(s.n_particles()), 1e-3);
  if (f < need) {
    const std::string key = s.wall.type == "cylinder" ? "wall.radius" : "wall.width";
    throw SceneError("scene key '" + key + "' = " + num(s.wall.type == "cylinder" ? s.wall.radius : s.wall.width) + ": the fluid fills " +
                     num(100 * f) + "% of the box; placing " + std::to_string(s.n_particles()) + " particles needs >= " +
                     num(100 * need) + "% (shrink box.lx, box.ly or widen the channel)");
  }
}
// The stream wraps a position into the box with one conditional step (math::wrap), valid for a
// displacement below one box length: a particle at 10 thermal speeds (a probability ~1e-21 per
// particle and step) plus the Poiseuille centre velocity must move less than half the shortest
// box length per step.
void check_stream_displacement(const Scene& s) {
  const double l_min = std::min({s.box.lx, s.box.ly, s.box.lz});
  const double v_fast = 10 * std::sqrt(s.solvent.kT) + expected_centre_velocity(s);
  const double step = (v_fast + std::fabs(s.solvent.gravity) * s.solvent.dt) * s.solvent.dt;
  if (step > l_min / 2) {
    const double g = std::fabs(s.solvent.gravity);  // largest dt with (v_fast + g dt) dt = l_min / 2
    const double dt_max = g > 0 ? (std::sqrt(v_fast * v_fast + 2 * g * l_min) - v_fast) / (2 * g) : l_min / 2 / v_fast;
    throw SceneError("scene key 'solvent.dt' = " + num(s.solvent.dt) + ": a particle at 10 thermal speeds plus the flow moves " + num(step) +
                     " a per step, more than half the shortest box length (" + num(l_min) +
                     "); streaming wraps positions once per step: allowed is solvent.dt <= " + num(dt_max) +
                     " here (or a larger box, or a lower solvent.kT)");
  }
}
}  // namespace

void check_same_system(const Scene& from, const Scene& to) {
  auto same = [](const std::string& key, const auto& a, const auto& b) {
    if (a == b) return;
    std::ostringstream o;
    o << "scene key '" << key << "' = " << b << " differs from the state's " << a
      << ": a run started --from another run's state may not change the system's size or topology";
    throw SceneError(o.str());
  };
  same("box.lx", from.box.lx, to.box.lx);
  same("box.ly", from.box.ly, to.box.ly);
  same("box.lz", from.box.lz, to.box.lz);
  same("box.cell", from.box.cell, to.box.cell);
  same("run.precision", from.run.precision, to.run.precision);
  same("[solvent] section present", from.solvent_enabled, to.solvent_enabled);
  same("[membrane] section present", from.membrane.enabled, to.membrane.enabled);
  if (from.solvent_enabled) {
    same("solvent.density", from.solvent.density, to.solvent.density);
    same("wall.type", from.wall.type, to.wall.type);
    if (from.wall.type == "cylinder") same("wall.radius", from.wall.radius, to.wall.radius);
    if (from.wall.type == "slit") same("wall.width", from.wall.width, to.wall.width);
  }
  if (from.membrane.enabled) {
    same("membrane.vertices", from.membrane.vertices, to.membrane.vertices);
    same("membrane.model", from.membrane.model, to.membrane.model);
    // the target volume and area live in the state (ramped volume0, S0 of the mesh): a change
    // would be ignored, so it is refused
    same("membrane.area", from.membrane.area, to.membrane.area);
    same("membrane.volume", from.membrane.volume, to.membrane.volume);
  }
}

double Scene::fluid_volume() const {
  if (wall.type == "cylinder") return M_PI * wall.radius * wall.radius * box.lz;
  if (wall.type == "slit") return wall.width * box.lx * box.lz;
  return box.lx * box.ly * box.lz;
}

int64_t Scene::n_particles() const {
  return int64_t(std::llround(solvent.density * fluid_volume() / std::pow(box.cell, 3)));
}

// solvent.vm_tau_over_rcap: the flow as the paper's mean velocity in units of Rcap / tau, turned
// into solvent.gravity through Poiseuille flow of the empty cylinder (flow_drive.hpp); the value
// and the derived gravity are echoed at the end of the scene's TOML text (scene.toml).
static void parse_mean_velocity(TomlReader& in, Scene& s) {
  const double x = in.real("solvent.vm_tau_over_rcap", 0, Range::closed(-1e4, 1e4));
  if (in.has("solvent.gravity"))
    throw SceneError("scene keys 'solvent.gravity' = " + num(s.solvent.gravity) + " and 'solvent.vm_tau_over_rcap' = " + num(x) +
                     " are both given; each sets the flow: allowed is one of them");
  if (s.wall.type != "cylinder")
    throw SceneError("scene key 'solvent.vm_tau_over_rcap' = " + num(x) + ": the mean velocity in units of Rcap / tau needs wall.type = "
                     "\"cylinder\" (is \"" + s.wall.type + "\"); allowed: solvent.gravity for this wall");
  const double g = gravity_for_vm_tau_over_rcap(s, x);
  if (!(std::fabs(g) <= 10))
    throw SceneError("scene key 'solvent.vm_tau_over_rcap' = " + num(x) + ": gives solvent.gravity = " + num(g) +
                     "; allowed: a value that gives |solvent.gravity| <= 10");
  s.solvent.vm_tau_over_rcap = x;
  s.solvent.gravity = g;
  std::ostringstream echo;
  echo.precision(10);
  echo << "\n# derived by mpcflow: solvent.gravity = " << g << " from solvent.vm_tau_over_rcap = " << x
       << " (Poiseuille, eta0 = " << capillary_drive(s).eta0 << ")\n";
  s.toml += echo.str();
}

// A coupled scene (membrane in the solvent): the membrane's integration follows the solvent's
// collision step h (membrane.dt does not apply) and has no Langevin friction (the collisions are
// its heat bath). Default substeps (coupled_substeps, once the start mesh is known): see below.
static void check_coupled_membrane(TomlReader& in, Scene& s) {
  for (const char* key : {"membrane.dt", "membrane.friction", "membrane.kT"})
    if (in.has(key))
      throw SceneError(std::string("scene key '") + key + "': not used in a coupled scene (membrane and solvent: step "
                       "solvent.dt, heat bath the collisions at solvent.kT); allowed: leave it out");
  s.membrane.z = in.real("membrane.z", s.box.lz / (2 * s.membrane.count), Range{0.0, s.box.lz, false, true});
  if (!in.has("membrane.substeps")) s.membrane.substeps = 0;  // coupled_substeps(s) in load_scene
  s.membrane.dt = s.solvent.dt;
  s.membrane.friction = 0;
  s.membrane.kT = s.solvent.kT;
}

Scene parse_scene(const toml::table& table) {
  TomlReader in(table);
  Scene s;
  std::ostringstream text;
  text << table;
  s.toml = text.str();
  auto& r = s.run;
  r.name = in.text("run.name", r.name);
  r.seed = uint64_t(in.integer("run.seed", 1, 0, int64_t(1) << 62));
  r.steps = in.integer("run.steps", r.steps, 1, int64_t(1) << 40);
  r.warmup = in.integer("run.warmup", r.warmup, 0, int64_t(1) << 40);
  r.sample_every = int(in.integer("run.sample_every", r.sample_every, 1, 1000000));
  r.reorder_every = int(in.integer("run.reorder_every", r.reorder_every, 0, 1000000));
  r.blocks = int(in.integer("run.blocks", r.blocks, 2, 1000));
  r.sync_every = int(in.integer("run.sync_every", r.sync_every, 0, 100000));
  r.checkpoint_every = in.integer("run.checkpoint_every", r.checkpoint_every, 0, int64_t(1) << 40);
  r.precision = in.choice("run.precision", r.precision, {"double", "float"});
  r.leak_trace = in.boolean("run.leak_trace", r.leak_trace);

  auto& b = s.box;
  b.cell = in.real("box.cell", b.cell, Range::positive());
  b.lx = in.real("box.lx", b.lx, Range::positive());
  b.ly = in.real("box.ly", b.ly, Range::positive());
  b.lz = in.real("box.lz", b.lz, Range::positive());
  check_divides("box.lx", b.lx, b.cell);
  check_divides("box.ly", b.ly, b.cell);
  check_divides("box.lz", b.lz, b.cell);
  if (int64_t(b.nx()) * b.ny() * b.nz() >= (int64_t(1) << 31))
    throw SceneError("box: " + std::to_string(int64_t(b.nx()) * b.ny() * b.nz()) + " cells; at most 2^31 - 1 allowed");

  auto& v = s.solvent;
  v.density = in.real("solvent.density", v.density, Range{0.0, 1000.0, true, false});
  v.kT = in.real("solvent.kT", v.kT, Range::positive());
  v.dt = in.real("solvent.dt", v.dt, Range{0.0, 10.0, true, false});
  v.alpha_deg = in.real("solvent.alpha", v.alpha_deg, Range{0.0, 180.0, true, false});
  v.thermostat = in.choice("solvent.thermostat", v.thermostat, {"mbs", "none"});
  v.gravity = in.real("solvent.gravity", v.gravity, Range::closed(-10.0, 10.0));

  auto& w = s.wall;
  w.type = in.choice("wall.type", w.type, {"none", "cylinder", "slit"});
  w.radius = in.real("wall.radius", w.radius, Range::positive());
  w.width = in.real("wall.width", w.width, Range::positive());
  w.virtual_particles = in.choice("wall.virtual_particles", w.virtual_particles, {"mirror", "fill", "none"});
  // The grid shift moves cells by up to one cell size; a cell must never hold fluid from both
  // sides of the periodic image of the wall, so the box keeps a margin of two cells.
  if ((w.type == "cylinder" && w.radius < b.cell) || (w.type == "slit" && w.width < b.cell)) {
    const std::string key = w.type == "cylinder" ? "wall.radius" : "wall.width";
    throw SceneError("scene key '" + key + "' = " + num(w.type == "cylinder" ? w.radius : w.width) +
                     ": the fluid must span at least one collision cell, box.cell = " + num(b.cell));
  }
  if (w.type == "cylinder") {
    const double need = 2 * w.radius + 2 * b.cell;
    if (b.lx < need || b.ly < need)
      throw SceneError("scene key 'wall.radius' = " + num(w.radius) + ": the cylinder needs box.lx and box.ly >= 2 radius + 2 box.cell = " +
                       num(need) + " (box is " + num(b.lx) + " x " + num(b.ly) + ")");
  } else if (w.type == "slit") {
    const double need = w.width + 2 * b.cell;
    if (b.ly < need)
      throw SceneError("scene key 'wall.width' = " + num(w.width) + ": the slit needs box.ly >= width + 2 box.cell = " + num(need) +
                       " (box.ly is " + num(b.ly) + ")");
  }
  if (in.has("solvent.vm_tau_over_rcap")) parse_mean_velocity(in, s);
  s.output.profile_bin = in.real("output.profile_bin", s.output.profile_bin, Range{0.0, 100.0, true, false});
  // one bin per profile_bin across the radius (cylinder) or the box's y (slit, bulk)
  const double span = w.type == "cylinder" ? w.radius : b.ly, bins = span / s.output.profile_bin;
  if (bins > 1e6)
    throw SceneError("scene key 'output.profile_bin' = " + num(s.output.profile_bin) + ": " + num(bins) + " profile bins across " +
                     num(span) + "; at most 1e6 allowed");
  parse_membrane_section(in, s.membrane);
  s.solvent_enabled = !s.membrane.enabled || in.has_section("solvent");
  if (s.membrane.enabled && !s.solvent_enabled && s.flow())
    throw SceneError("scene key 'wall.type' = \"" + w.type + "\": a [membrane] without [solvent] runs standalone; allowed: "
                     "\"none\", or add a [solvent] section for a membrane in the flowing solvent");
  if (s.coupled()) check_coupled_membrane(in, s);
  else if (s.membrane.enabled && s.membrane.count != 1)
    throw SceneError("scene key 'membrane.count' = " + std::to_string(s.membrane.count) +
                     ": a standalone membrane scene holds one membrane; allowed: 1 (more in a coupled scene)");
  else if (s.membrane.enabled && s.membrane.relax_steps != 0)
    throw SceneError("scene key 'membrane.relax_steps' = " + std::to_string(s.membrane.relax_steps) +
                     ": a standalone membrane scene is itself the relaxation; allowed: 0 (relax_steps is for a membrane in a [solvent])");
  else if (s.membrane.enabled && s.membrane.tilt != 0)
    throw SceneError("scene key 'membrane.tilt' = " + num(s.membrane.tilt) +
                     ": a standalone membrane is not placed in a capillary; allowed: 0 (tilt is for a membrane in a [solvent])");
  else if (s.membrane.enabled && in.has("membrane.z"))
    throw SceneError("scene key 'membrane.z' = " + num(in.real("membrane.z", 0, Range::closed(-1e300, 1e300))) +
                     ": a standalone membrane is not placed in a capillary; allowed: leave it out (z is for a membrane in a [solvent])");
  else if (s.membrane.enabled && s.membrane.gravity)
    throw SceneError("scene key 'membrane.gravity' = true: a standalone membrane has no solvent.gravity to feel; allowed: "
                     "false (gravity on the vertices is for a membrane in a [solvent])");
  in.reject_unknown_keys();
  if (s.solvent_enabled && (s.n_particles() < 2 || s.n_particles() >= (int64_t(1) << 31))) {
    throw SceneError("scene: " + std::to_string(s.n_particles()) + " solvent particles (solvent.density x fluid volume); allowed is 2 to 2^31 - 1");
  }
  if (s.solvent_enabled) {
    check_placement(s);
    check_stream_displacement(s);
  }
  return s;
}

// membrane.initial_mesh: relative to the scene file's directory if the file is there, else to
// the working directory; read once here so that a bad file fails before the run.
static void resolve_initial_mesh(MembraneSection& m, const std::string& scene_path) {
  const std::string given = m.initial_mesh;
  std::string chosen = given;
  if (!given.empty() && given[0] != '/' && !scene_path.empty()) {
    const size_t slash = scene_path.find_last_of('/');
    const std::string beside = (slash == std::string::npos ? std::string(".") : scene_path.substr(0, slash)) + "/" + given;
    if (std::ifstream(beside).good()) chosen = beside;
  }
  MembraneMesh mesh;
  try {
    mesh = read_membrane_vtp(chosen);
  } catch (const std::exception& e) {
    throw SceneError("scene key 'membrane.initial_mesh' = \"" + given + "\": " + e.what() +
                     "; allowed: a closed-mesh .vtp written by mpcflow (membrane_*.vtp), relative to the scene file or the working directory");
  }
  if (mesh.n_membranes() != 1)
    throw SceneError("scene key 'membrane.initial_mesh' = \"" + given + "\": the file holds " + std::to_string(mesh.n_membranes()) +
                     " membranes; allowed: one (membrane.count makes copies)");
  m.initial_mesh = chosen;
  m.vertices = mesh.n_vertices();
}

// The coupled default: h / n_sub <= kSubstepPerBond min(1, b), b the nominal bond length (3 at
// h = 0.025 and N = 500, as the engine benchmark runs; 6 at N = 2000).
static int coupled_substeps(const Scene& s) {
  return int(std::ceil(s.solvent.dt / (kSubstepPerBond * std::min(1.0, nominal_bond_length(s.membrane))) - 1e-9));
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides, const std::string& fallback_text) {
  toml::table t;
  try {
    t = path.empty() ? toml::parse(std::string_view(fallback_text), std::string_view("default scene")) : toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << (path.empty() ? std::string("default scene") : path) << ": " << e.description() << " at line "
        << e.source().begin.line;
    throw SceneError(msg.str());
  }
  for (const auto& o : overrides) apply_override(t, o);
  Scene s = parse_scene(t);
  if (!s.membrane.initial_mesh.empty()) resolve_initial_mesh(s.membrane, path);
  if (s.coupled() && s.membrane.substeps == 0) s.membrane.substeps = coupled_substeps(s);
  if (s.coupled()) check_coupled_start(s);  // throws if the membranes do not fit
  return s;
}
}  // namespace mpcflow
