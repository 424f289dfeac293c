#include "src/analysis/poiseuille_fit.hpp"
#include <Eigen/Dense>

namespace mpcflow::analysis {
PoiseuilleFit fit_poiseuille(const std::vector<ProfileBin>& bins, double rho_g, double geometry_factor,
                             double q_wall, double q_max) {
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  double n_all = 0, v_all = 0;
  for (const auto& bin : bins) {
    n_all += bin.count;
    v_all += bin.vz_sum;
    if (bin.count <= 0 || bin.q > q_max) continue;
    const double w = bin.count, v = bin.vz_sum / bin.count, x = bin.q * bin.q;
    A(0, 0) += w; A(0, 1) += w * x; A(1, 1) += w * x * x;
    b(0) += w * v; b(1) += w * x * v;
  }
  A(1, 0) = A(0, 1);
  const Eigen::Vector2d c = A.ldlt().solve(b);
  PoiseuilleFit f;
  f.centre = c(0);
  f.eta = -rho_g / (geometry_factor * c(1));
  f.slip = c(0) + c(1) * q_wall * q_wall;
  f.mean_velocity = n_all > 0 ? v_all / n_all : 0.0;
  return f;
}
}  // namespace mpcflow::analysis
