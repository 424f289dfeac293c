#include "src/analysis/capillary_flow.hpp"

#include <stdexcept>

namespace mpcflow::analysis {
double capillary_tau(double eta0, double rcap, double kT) { return eta0 * rcap * rcap * rcap / kT; }
double poiseuille_mean_velocity(double g, double rho, double eta0, double rcap) { return rho * g * rcap * rcap / (8 * eta0); }
double gravity_for_mean_velocity(double v0, double rho, double eta0, double rcap) { return 8 * eta0 * v0 / (rho * rcap * rcap); }

CapillaryFlow capillary_flow(const std::vector<double>& vves, const std::vector<double>& vsol,
                             const CapillaryGeometry& g, int n_blocks) {
  if (vves.size() != vsol.size()) throw std::invalid_argument("capillary_flow: vves and vsol differ in length");
  const size_t n = vves.size();
  std::vector<double> vm(n);
  for (size_t k = 0; k < n; ++k) vm[k] = (1 - g.ht) * vsol[k] + g.ht * vves[k];
  auto dp_over_vm = [&](double m) { return 8 * g.eta0 * (g.v0 - m) * g.lz / (g.rcap * g.rcap * m); };
  // The ratios of each block's means (blocks as in block_average) give the errors; the values
  // are the ratios of the whole run's means.
  std::vector<double> ratio_b, dp_b;
  const size_t per = n_blocks > 0 ? n / size_t(n_blocks) : 0;
  for (size_t b = 0; per > 0 && b < size_t(n_blocks); ++b) {
    double m = 0, v = 0;
    for (size_t k = b * per; k < (b + 1) * per; ++k) { m += vm[k]; v += vves[k]; }
    ratio_b.push_back(m / v);
    dp_b.push_back(dp_over_vm(m / double(per)));
  }
  CapillaryFlow out;
  out.vm = block_average(vm, n_blocks);
  out.vves = block_average(vves, n_blocks);
  out.vsol = block_average(vsol, n_blocks);
  out.v0 = {g.v0, 0.0};
  out.ht = g.ht;
  out.ht_over_hd = {out.vm.value / out.vves.value, mean_and_error(ratio_b).error};
  out.dp_over_vm = {dp_over_vm(out.vm.value), mean_and_error(dp_b).error};
  const double t = capillary_tau(g.eta0, g.rcap, g.kT) / g.rcap;
  out.vm_tau_over_rcap = {out.vm.value * t, out.vm.error * t};
  return out;
}

AxialTrain axial_train(double beta) {
  const double b2 = beta * beta;
  return {(1 + b2) / 2, 1 / (1 - b2 * b2)};
}
}  // namespace mpcflow::analysis
