// Gravity-driven Poiseuille flow against SRD theory (short runs; the long, precise ones are in
// scripts/validate_viscosity.py). Theory: eta = eta_kin + eta_col (Kikuchi et al. 2003), profile
// v(q) = rho g (q_w^2 - q^2) / (k eta) with k = 4 (cylinder) or 2 (slit), no slip at the wall.
#include <gtest/gtest.h>
#include <cmath>
#include "src/pipeline/run.hpp"
#include "src/scene/scene.hpp"

using namespace mpcflow;

namespace {
RunResult run(const std::string& toml_text, const std::vector<std::string>& overrides = {}) {
  const Scene s = load_scene("", overrides, toml_text);
  auto p = make_pipeline(s);
  return run_scene(s, *p);
}

// The paper's capillary radius R = 8 in a shorter tube (L = 20, 40,000 particles); g = 0.03 gives
// v_max = 0.24 (Mach 0.19), enough signal for a 1% viscosity in 6000 steps.
const char* cylinder = R"(
[run]
seed = 3
warmup = 1500
steps = 6000
[box]
lx = 18
ly = 18
lz = 20
[solvent]
density = 10
dt = 0.025
alpha = 90
gravity = 0.03
[wall]
type = "cylinder"
radius = 8
)";

const char* slit = R"(
[run]
seed = 4
warmup = 2500
steps = 12000
[box]
lx = 12
ly = 18
lz = 12
[solvent]
density = 10
dt = 0.025
alpha = 90
gravity = 0.015
[wall]
type = "slit"
width = 16
)";

// Tolerances: the issue's 3% on eta. The statistical error of these runs is 0.8–1.2% (checked:
// the block error must itself be below 1.5%, so a pass is not luck), and the discretization
// bias of the fit over 16 bins is below 0.5%. Slip below 2% of the centre velocity; the
// profile must be parabolic: every bin within 4 of its standard errors plus 3% of v_max (the
// viscosity tolerance, which scales the whole curve) of the theory curve.
void expect_poiseuille(const RunResult& r, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_LT(r.viscosity.error / r.viscosity.value, 0.015);
  EXPECT_NEAR(r.viscosity.value / r.eta_theory, 1.0, 0.03) << "eta = " << r.viscosity.value << " +- "
                                                             << r.viscosity.error << ", theory " << r.eta_theory;
  EXPECT_LT(std::fabs(r.slip_velocity.value / r.centre_velocity.value), 0.02)
      << "slip " << r.slip_velocity.value << " centre " << r.centre_velocity.value;
  EXPECT_NEAR(r.temperature.value, 1.0, 0.01);
  double vmax = 0;
  for (const auto& b : r.profile) vmax = std::max(vmax, b.vz_theory);
  for (const auto& b : r.profile) {
    if (b.vz_theory <= 0) continue;
    EXPECT_NEAR(b.vz, b.vz_theory, 4 * b.vz_error + 0.03 * vmax) << "bin at q = " << b.q;
  }
}
}  // namespace

TEST(PhysicsPoiseuille, CylinderDefaultParameters) { expect_poiseuille(run(cylinder), "cylinder, alpha 90, h 0.025, M 10"); }

TEST(PhysicsPoiseuille, SlitDefaultParameters) { expect_poiseuille(run(slit), "slit, alpha 90, h 0.025, M 10"); }

// A second parameter set: alpha = 130 deg, h = 0.1, M = 5 -> eta = 3.96 (eta_kin = 0.30); g chosen
// for a centre velocity of 0.22, as in the default set.
TEST(PhysicsPoiseuille, CylinderOtherParameters) {
  expect_poiseuille(run(cylinder, {"solvent.alpha=130", "solvent.dt=0.1", "solvent.density=5", "solvent.gravity=0.011",
                                   "run.warmup=1500", "run.steps=16000"}),
                    "cylinder, alpha 130, h 0.1, M 5");
}

// The virtual particles matter: eta_col / eta = 99.5% here, so without them the cells at the
// wall barely feel it and the flow slips (a 45% slip was measured in a plain trial); the plain
// Lamura fill with resting virtual particles still slips by several percent, the mirror fill
// does not (CylinderDefaultParameters).
TEST(PhysicsPoiseuille, VirtualParticlesRemoveSlip) {
  const auto none = run(cylinder, {"wall.virtual_particles=\"none\"", "run.steps=3000"});
  const auto fill = run(cylinder, {"wall.virtual_particles=\"fill\"", "run.steps=3000"});
  const double slip_none = none.slip_velocity.value / none.centre_velocity.value;
  const double slip_fill = fill.slip_velocity.value / fill.centre_velocity.value;
  EXPECT_GT(slip_none, 0.2) << "slip without virtual particles";
  EXPECT_GT(slip_fill, 0.025) << "slip with resting virtual particles";
  EXPECT_LT(slip_fill, 0.08);
}

// With the MBS thermostat the temperature stays at kBT in strongly driven flow (viscous heating
// rate rho g^2 R^2 / (8 eta) per volume, large at g = 0.05); the time average over 3000 steps
// must be within 1%. Without thermostat the same flow heats measurably (here mostly by the mirror
// images of the wall, which heat even a fluid at rest, docs/physics.md §2).
TEST(PhysicsPoiseuille, ThermostatHoldsTemperatureInDrivenFlow) {
  const auto on = run(cylinder, {"solvent.gravity=0.05", "run.warmup=500", "run.steps=3000"});
  EXPECT_NEAR(on.temperature.value, 1.0, 0.01);
  for (const auto& p : on.series) EXPECT_NEAR(p.temperature, 1.0, 0.03) << "step " << p.step;
  const auto off = run(cylinder, {"solvent.gravity=0.05", "solvent.thermostat=\"none\"", "run.warmup=500", "run.steps=3000"});
  EXPECT_GT(off.temperature.value, 1.02);
}
