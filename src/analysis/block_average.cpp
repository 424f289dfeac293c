#include "src/analysis/block_average.hpp"
#include <cmath>

namespace mpcflow::analysis {
Estimate mean_and_error(const std::vector<double>& b) {
  Estimate e;
  const size_t n = b.size();
  if (n == 0) return e;
  for (double x : b) e.value += x;
  e.value /= double(n);
  if (n < 2) return e;
  double var = 0;
  for (double x : b) var += (x - e.value) * (x - e.value);
  e.error = std::sqrt(var / double(n - 1) / double(n));
  return e;
}

Estimate block_average(const std::vector<double>& s, int n_blocks) {
  const size_t per = s.size() / size_t(n_blocks > 0 ? n_blocks : 1);
  if (per == 0) return mean_and_error(s);
  std::vector<double> blocks;
  for (int b = 0; b < n_blocks; ++b) {
    double sum = 0;
    for (size_t i = b * per; i < (b + 1) * per; ++i) sum += s[i];
    blocks.push_back(sum / double(per));
  }
  return mean_and_error(blocks);
}
}  // namespace mpcflow::analysis
