#include "src/analysis/bending_calibration.hpp"

#include <algorithm>
#include <cmath>

namespace mpcflow::analysis {
namespace {
struct Measured {
  int vertices;
  double kappa, ratio, error;
};
// scripts/validate_bending_rigidity.py: vesicle_relax, initial_shape = "sphere", V* = 0.99,
// S0 = 407 / 996, gamma = 1, dt = 0.01, flips every step, 4000 + 40000 steps (N = 500) or
// 4000 + 30000 (N = 2000), a snapshot every 200 steps; jackknife errors over 8 blocks
// (bench/RESULTS.md, docs/physics.md §6).
constexpr double kMeasuredS0 = 407.0 / 996.0;
constexpr Measured kTable[] = {
    {500, 10, 0.616, 0.054},  {500, 20, 0.676, 0.052}, {500, 40, 0.741, 0.035},
    {2000, 10, 0.788, 0.183}, {2000, 20, 0.889, 0.156}, {2000, 40, 0.891, 0.066},
};
}  // namespace

std::optional<KappaRatio> measured_kappa_ratio(int vertices, double area, double kappa) {
  if (std::fabs(area / (2 * vertices - 4) / kMeasuredS0 - 1) > 0.05) return std::nullopt;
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
