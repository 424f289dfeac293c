#include "src/analysis/bending_calibration.hpp"

#include <algorithm>
#include <iterator>

namespace mpcflow::analysis {
namespace {
struct Measured {
  int vertices;
  double kappa, ratio, error;
};
// scripts/validate_bending_rigidity.py: vesicle_relax, initial_shape = "sphere", V* = 0.99,
// S0 = 407 / 996, gamma = 1, dt = 0.01, flips every step, 4000 + 40000 steps (N = 500),
// a snapshot every 200 steps; jackknife errors over 8 blocks (bench/RESULTS.md).
constexpr Measured kTable[] = {
    {500, 10, 0.616, 0.054},
    {500, 20, 0.676, 0.052},
    {500, 40, 0.741, 0.035},
};
}  // namespace

std::optional<KappaRatio> measured_kappa_ratio(int vertices, double kappa) {
  const Measured *lo = nullptr, *hi = nullptr;
  for (const Measured& m : kTable) {
    if (m.vertices != vertices) continue;
    if (m.kappa <= kappa && (!lo || m.kappa > lo->kappa)) lo = &m;
    if (m.kappa >= kappa && (!hi || m.kappa < hi->kappa)) hi = &m;
  }
  if (!lo || !hi) return std::nullopt;
  if (lo == hi) return KappaRatio{lo->ratio, lo->error};
  const double w = (kappa - lo->kappa) / (hi->kappa - lo->kappa);
  return KappaRatio{lo->ratio + w * (hi->ratio - lo->ratio), std::max(lo->error, hi->error)};
}
}  // namespace mpcflow::analysis
