// Excluded-volume neighbours by brute force over the pairs of each membrane.
#include <cstddef>
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
std::vector<std::vector<int>> neighbour_list_reference(const RefMesh& m, double cutoff) {
  std::vector<std::vector<int>> out(m.x.size());
  for (std::size_t k = 0; k + 1 < m.vertex_offset.size(); ++k)
    for (int i = m.vertex_offset[k]; i < m.vertex_offset[k + 1]; ++i)
      for (int j = m.vertex_offset[k]; j < m.vertex_offset[k + 1]; ++j) {
        double r2 = 0;
        for (int c = 0; c < 3; ++c) r2 += (m.x[i][c] - m.x[j][c]) * (m.x[i][c] - m.x[j][c]);
        if (j != i && r2 < cutoff * cutoff) out[i].push_back(j);
      }
  return out;
}
}  // namespace mpcflow::reference
