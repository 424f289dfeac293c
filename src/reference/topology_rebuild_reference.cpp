#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
std::vector<RefEdge> topology_rebuild_reference(const RefMesh& m) {
  // directed edge (p, q) of triangle t -> (third vertex, t)
  std::map<std::pair<int, int>, std::pair<int, int>> third;
  for (int t = 0; t < int(m.tri.size()); ++t)
    for (int k = 0; k < 3; ++k)
      third[{m.tri[t][k], m.tri[t][(k + 1) % 3]}] = {m.tri[t][(k + 2) % 3], t};
  std::vector<RefEdge> edges;
  for (const auto& [pq, ct] : third) {
    if (pq.first > pq.second) continue;
    const auto back = third.find({pq.second, pq.first});
    if (back == third.end()) throw std::runtime_error("reference topology: open edge");
    edges.push_back({pq.first, pq.second, ct.first, back->second.first, ct.second, back->second.second});
  }
  return edges;
}
}  // namespace mpcflow::reference
