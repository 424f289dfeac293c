// Serial twin of kernels/membrane/membrane_team.hpp: the team size per membrane, and the sum
// over each membrane's triangles taken per fixed block of 8 (in triangle order), then over the
// blocks in order -- the bits the force pass and the flip sweep give V on any team size.
#include <algorithm>
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
int membrane_team_size_reference(bool device, int concurrency, int n_membranes) {
  if (device) return 128;
  return std::max(1, concurrency / std::max(1, n_membranes));
}

template <class Real>
std::vector<Real> blocked_triangle_sums_reference(const std::vector<Real>& terms, const std::vector<int>& triangle_offset) {
  constexpr int kBlock = 8;
  std::vector<Real> out;
  for (size_t m = 0; m + 1 < triangle_offset.size(); ++m) {
    Real total = 0;
    for (int b = triangle_offset[m]; b < triangle_offset[m + 1]; b += kBlock) {
      Real block = 0;
      for (int t = b; t < std::min(b + kBlock, triangle_offset[m + 1]); ++t) block += terms[t];
      total += block;
    }
    out.push_back(total);
  }
  return out;
}
template std::vector<float> blocked_triangle_sums_reference(const std::vector<float>&, const std::vector<int>&);
template std::vector<double> blocked_triangle_sums_reference(const std::vector<double>&, const std::vector<int>&);
}  // namespace mpcflow::reference
