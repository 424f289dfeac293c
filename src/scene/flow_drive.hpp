#pragma once
// The body force of a capillary scene and what it means in the paper's units (Noguchi & Gompper,
// PNAS 102 (2005) 14159): the flow is set either as solvent.gravity or as the mean velocity
// vm tau / Rcap, tau = eta0 Rcap^3 / kBT, converted through Poiseuille flow of the empty
// capillary: g = 8 eta0 vm / (rho Rcap^2) (docs/physics.md "Capillary flow"); eta0 is the SRD
// theory viscosity of the solvent's parameters (the paper's 20.1 at M = 10, h = 0.025, 90 deg).
#include <nlohmann/json.hpp>
#include "src/scene/scene.hpp"

namespace mpcflow {
struct FlowDrive {
  double eta0;           // SRD theory viscosity
  double tau;            // eta0 Rcap^3 / kBT
  double vm;             // Poiseuille mean velocity of the empty capillary at solvent.gravity
  double vm_tau_over_rcap;
  double mach;           // of the centre velocity 2 vm against the sound speed sqrt(5 kBT / 3)
  double transit_steps;  // Rcap / vm in collision steps (infinite without flow)
};
// The body force for a mean velocity vm = value Rcap / tau in the cylinder of scene s (its
// wall.radius and solvent parameters; gravity itself is not read).
double gravity_for_vm_tau_over_rcap(const Scene& s, double value);
// The drive of a cylinder scene at its solvent.gravity.
FlowDrive capillary_drive(const Scene& s);
// summary.json "flow_drive": the body force, where it came from (and the input value), and the
// derived capillary quantities; null for a scene without a cylinder.
nlohmann::json flow_drive_json(const Scene& s);
}  // namespace mpcflow
