#include "src/scene/flow_drive.hpp"
#include <cmath>
#include <limits>
#include "src/analysis/capillary_flow.hpp"
#include "src/analysis/srd_theory.hpp"
#include "src/scene/scene_warnings.hpp"

namespace mpcflow {
namespace {
double eta0_of(const Scene& s) {
  return analysis::srd_theory(s.solvent.density, s.solvent.kT, s.solvent.dt, s.solvent.alpha_deg * M_PI / 180.0).eta;
}
double rho_of(const Scene& s) { return s.solvent.density / std::pow(s.box.cell, 3); }
}  // namespace

double gravity_for_vm_tau_over_rcap(const Scene& s, double value) {
  const double eta0 = eta0_of(s), r = s.wall.radius;
  const double vm = value * r / analysis::capillary_tau(eta0, r, s.solvent.kT);
  return analysis::gravity_for_mean_velocity(vm, rho_of(s), eta0, r);
}

FlowDrive capillary_drive(const Scene& s) {
  FlowDrive d;
  const double r = s.wall.radius;
  d.eta0 = eta0_of(s);
  d.tau = analysis::capillary_tau(d.eta0, r, s.solvent.kT);
  d.vm = analysis::poiseuille_mean_velocity(s.solvent.gravity, rho_of(s), d.eta0, r);
  d.vm_tau_over_rcap = d.vm * d.tau / r;
  d.mach = 2 * std::fabs(d.vm) / srd_sound_speed(s.solvent.kT);
  d.transit_steps = d.vm != 0 ? r / std::fabs(d.vm) / s.solvent.dt : std::numeric_limits<double>::infinity();
  return d;
}

nlohmann::json flow_drive_json(const Scene& s) {
  if (!s.solvent_enabled || s.wall.type != "cylinder") return nullptr;
  const FlowDrive d = capillary_drive(s);
  nlohmann::json j = {{"gravity", s.solvent.gravity},
                      {"source", s.solvent.vm_tau_over_rcap ? "solvent.vm_tau_over_rcap" : "solvent.gravity"},
                      {"eta0_theory", d.eta0},
                      {"tau", d.tau},
                      {"poiseuille_vm", d.vm},
                      {"poiseuille_vm_tau_over_Rcap", d.vm_tau_over_rcap},
                      {"mach_centre", d.mach}};
  if (std::isfinite(d.transit_steps)) j["transit_steps"] = d.transit_steps;
  if (s.solvent.vm_tau_over_rcap) j["vm_tau_over_Rcap_input"] = *s.solvent.vm_tau_over_rcap;
  if (s.coupled()) j["on_vertices"] = s.membrane.gravity;  // membrane.gravity
  return j;
}
}  // namespace mpcflow
