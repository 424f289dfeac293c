#pragma once
// The paper's capillary observables (Noguchi & Gompper, PNAS 102 (2005) 14159; docs/physics.md
// "Capillary flow"), in units a = m = kBT = 1:
//   tau = eta0 Rcap^3 / kBT                               the unit of time of the flow velocities
//   v0  = rho g Rcap^2 / (8 eta0)                         mean velocity of the empty capillary
//   vm  = (1 - HT) vsol + HT vves                         mean fluid velocity
//   HT/HD = vm / vves                                     hematocrit ratio
//   dP_ves = 8 eta0 (v0 - vm) Lz / Rcap^2                 extra pressure drop per vesicle
// vsol: mean axial velocity of the solvent outside the vesicles, vves: the vesicles' centre-of-
// mass velocity, HT = N_ves V / (pi Rcap^2 Lz) the tube hematocrit, rho the fluid mass density.
// Host-only (no Kokkos): the run loop hands it the sampled series.
#include <vector>
#include "src/analysis/block_average.hpp"

namespace mpcflow::analysis {
double capillary_tau(double eta0, double rcap, double kT);
double poiseuille_mean_velocity(double g, double rho, double eta0, double rcap);
// The body force that drives the empty capillary at mean velocity v0 (inverse of the above).
double gravity_for_mean_velocity(double v0, double rho, double eta0, double rcap);

struct CapillaryGeometry {
  double rcap, lz, eta0, kT;
  double v0;  // mean velocity of the empty capillary at the run's body force
  double ht;  // tube hematocrit
};
struct CapillaryFlow {
  Estimate vm, vves, vsol, v0, ht_over_hd, dp_over_vm, vm_tau_over_rcap;
  double ht = 0;  // the geometry's tube hematocrit
};
// Block averages (n_blocks) of the per-sample series vves[k], vsol[k]; the ratios are taken
// per block, so their errors include the correlation of numerator and denominator.
CapillaryFlow capillary_flow(const std::vector<double>& vves, const std::vector<double>& vsol,
                             const CapillaryGeometry& geom, int n_blocks);

// The axial-train ("stacked coins") model the paper compares with (its Fig. 6; Secomb): a rigid
// core of radius beta Rcap gives HT/HD = (1 + beta^2)/2 and eta_app = eta0 / (1 - beta^4).
struct AxialTrain {
  double ht_over_hd, eta_app_over_eta0;
};
AxialTrain axial_train(double beta);
}  // namespace mpcflow::analysis
