#pragma once
// Viscosity and wall slip from a time-averaged Poiseuille profile. The profile is fitted by
// v(q) = c0 + c2 q^2 (least squares weighted by each bin's particle count), q the distance from
// the channel centre (radius in a cylinder, y - y_centre in a slit). With body force g and
// mass density rho:
//   cylinder  v = rho g (R^2 - r^2) / (4 eta)   ->  eta = -rho g / (4 c2)
//   slit      v = rho g (d^2/4 - q^2) / (2 eta) ->  eta = -rho g / (2 c2)
// The slip velocity is the fitted profile at the wall, c0 + c2 q_wall^2; the centre velocity c0.
#include <vector>

namespace mpcflow::analysis {
struct ProfileBin {
  double q;        // bin centre (distance from the channel centre)
  double count;    // particles (summed over samples)
  double vz_sum;   // sum of v_z (summed over samples)
};
struct PoiseuilleFit {
  double eta, slip, centre, mean_velocity;
};
// geometry_factor: 4 for a cylinder, 2 for a slit; q_wall: R or d/2; q_max: bins with centre
// q <= q_max enter the fit.
PoiseuilleFit fit_poiseuille(const std::vector<ProfileBin>& bins, double rho_g, double geometry_factor,
                             double q_wall, double q_max);
}  // namespace mpcflow::analysis
