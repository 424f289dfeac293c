#pragma once
// Transport coefficients of 3D SRD with random grid shift (Kikuchi et al., J. Chem. Phys. 119
// (2003) 6388; Tüzel, Ihle & Kroll; table in Gompper et al., Adv. Polym. Sci. 221 (2009) 1),
// M = mean particles per cell, X = M - 1 + exp(-M) (Poisson-averaged occupancy factor).
namespace mpcflow::analysis {
struct SrdTheory {
  double eta_kin, eta_col, eta, diffusion;
};
// density: particles per cell M; h: time step; alpha in radians; units a = m = 1.
SrdTheory srd_theory(double density, double kT, double h, double alpha);
}  // namespace mpcflow::analysis
