#pragma once
// Warnings for scenes that are valid but stiff or extreme (configs/README.md, "Warnings"):
// the run goes ahead, and each warning is printed and listed in summary.json with its numbers.
#include <map>
#include <string>
#include <vector>
#include "src/scene/scene.hpp"

namespace mpcflow {
struct SceneWarning {
  std::string id;       // mach, warmup, block_errors, membrane_substep
  std::string message;  // what, the numbers, and what to change
  std::map<std::string, double> values;
};

// Sound speed of the SRD fluid (ideal gas, gamma = 5/3): c = sqrt(5 kT / 3 m).
double srd_sound_speed(double kT);
// Decay time of the slowest viscous mode of the channel: R^2 rho / (j01^2 eta) in a cylinder
// (j01 = 2.405, the first zero of J0), d^2 rho / (pi^2 eta) in a slit; 0 without a wall.
double slowest_viscous_time(const Scene& s);
// |Poiseuille centre velocity| of SRD theory: rho g R^2 / (4 eta) (cylinder), rho g d^2 / (8 eta)
// (slit); 0 without a wall.
double expected_centre_velocity(const Scene& s);

std::vector<SceneWarning> scene_warnings(const Scene& s);
}  // namespace mpcflow
