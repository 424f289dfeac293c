#pragma once
// Mean and standard error from block averages: samples are split into n_blocks contiguous
// blocks; the error is the standard deviation of block means / sqrt(n_blocks), valid when a
// block is longer than the correlation time (Flyvbjerg & Petersen, J. Chem. Phys. 91 (1989) 461).
#include <vector>

namespace mpcflow::analysis {
struct Estimate {
  double value = 0, error = 0;
};
Estimate block_average(const std::vector<double>& samples, int n_blocks);
Estimate mean_and_error(const std::vector<double>& block_values);
}  // namespace mpcflow::analysis
