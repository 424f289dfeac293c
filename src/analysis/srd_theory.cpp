#include "src/analysis/srd_theory.hpp"
#include <cmath>

namespace mpcflow::analysis {
SrdTheory srd_theory(double M, double kT, double h, double alpha) {
  const double X = M - 1.0 + std::exp(-M);
  const double c = std::cos(alpha), c2 = std::cos(2.0 * alpha);
  SrdTheory t;
  t.eta_kin = M * kT * h * (5.0 * M / (X * (4.0 - 2.0 * c - 2.0 * c2)) - 0.5);
  t.eta_col = X * (1.0 - c) / (18.0 * h);
  t.eta = t.eta_kin + t.eta_col;
  t.diffusion = 0.5 * kT * h * (3.0 * M / (X * (1.0 - c)) - 1.0);
  return t;
}
}  // namespace mpcflow::analysis
