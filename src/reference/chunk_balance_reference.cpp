#include <cstddef>
#include <vector>
#include "src/reference/solvent_reference.hpp"

namespace mpcflow::reference {
std::vector<int> even_split_reference(const std::vector<double>& cost, int C) {
  double total = 0;
  for (double c : cost) total += c;
  std::vector<int> bound(C + 1, int(cost.size()));
  bound[0] = 0;
  double prefix = 0;
  int k = 1;
  for (std::size_t i = 0; i < cost.size() && k < C; ++i) {
    prefix += cost[i];
    while (k < C && prefix >= total * k / C) bound[k++] = int(i) + 1;
  }
  return bound;
}
}  // namespace mpcflow::reference
