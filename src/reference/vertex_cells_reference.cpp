// Reference neighbour candidates of the membrane's spatial hash, by brute force over all pairs:
// j != i is a candidate of i when their cells of size h (floor(x / h) per axis) differ by at
// most one in every direction, which is exactly the set the hashed 27-cell search must visit.
#include <cmath>
#include <cstdlib>
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
std::vector<std::vector<int>> vertex_cell_neighbours_reference(const std::vector<std::array<double, 3>>& x, double h) {
  const size_t n = x.size();
  std::vector<std::array<long, 3>> cell(n);
  for (size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) cell[i][d] = long(std::floor(x[i][d] / h));
  std::vector<std::vector<int>> out(n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      bool near = true;
      for (int d = 0; d < 3; ++d) near = near && std::labs(cell[i][d] - cell[j][d]) <= 1;
      if (near) out[i].push_back(int(j));
    }
  return out;
}
}  // namespace mpcflow::reference
