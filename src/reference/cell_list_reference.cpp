// Reference cell sort: shift from the RNG's first three uniforms of the grid-shift stream,
// cell index (ix + nx (iy + ny iz)) of the shifted grid with periodic wrap, members appended
// in particle order (so each cell's list is sorted by index).
#include <cmath>
#include "src/reference/random_reference.hpp"
#include "src/reference/solvent_reference.hpp"

namespace mpcflow::reference {
template <class Real> std::array<Real, 3> grid_shift_reference(uint64_t seed, uint32_t step, Real a) {
  RandomStream rng(seed, 3u /* grid_shift */, step, 0u);
  std::array<Real, 3> s;
  for (auto& c : s) c = Real(rng.uniform()) * a;
  return s;
}

template <class Real>
void cell_list_reference(const Particles<Real>& p, std::array<Real, 3> shift, const BoxSpec<Real>& box,
                         std::vector<int>& cell, std::vector<std::vector<int>>& members) {
  const int n[3] = {box.nx, box.ny, box.nz};
  members.assign(size_t(box.nx) * box.ny * box.nz, {});
  cell.resize(p.r.size());
  for (size_t i = 0; i < p.r.size(); ++i) {
    int idx[3];
    for (int d = 0; d < 3; ++d) {
      int k = int(std::floor((p.r[i][d] - shift[d]) * (Real(1) / box.a)));
      idx[d] = ((k % n[d]) + n[d]) % n[d];
    }
    cell[i] = idx[0] + n[0] * (idx[1] + n[1] * idx[2]);
    members[cell[i]].push_back(int(i));
  }
}

template <class Real>
void reorder_reference(Particles<Real>& p, std::vector<int>& cell, const std::vector<std::vector<int>>& members) {
  Particles<Real> out;
  std::vector<int> out_cell;
  for (const auto& list : members)
    for (int i : list) {
      out.r.push_back(p.r[i]);
      out.v.push_back(p.v[i]);
      out_cell.push_back(cell[i]);
    }
  p = out;
  cell = out_cell;
}

template void reorder_reference<float>(Particles<float>&, std::vector<int>&, const std::vector<std::vector<int>>&);
template void reorder_reference<double>(Particles<double>&, std::vector<int>&, const std::vector<std::vector<int>>&);
template std::array<float, 3> grid_shift_reference<float>(uint64_t, uint32_t, float);
template std::array<double, 3> grid_shift_reference<double>(uint64_t, uint32_t, double);
template void cell_list_reference<float>(const Particles<float>&, std::array<float, 3>, const BoxSpec<float>&,
                                         std::vector<int>&, std::vector<std::vector<int>>&);
template void cell_list_reference<double>(const Particles<double>&, std::array<double, 3>, const BoxSpec<double>&,
                                          std::vector<int>&, std::vector<std::vector<int>>&);
}  // namespace mpcflow::reference
