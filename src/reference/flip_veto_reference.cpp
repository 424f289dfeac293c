// Reference flip veto: every solvent particle against every quad's tetrahedron; inside when the
// barycentric coordinates of the point (Cramer's rule on the edge vectors from a) are all > 0.
#include <cmath>
#include "src/reference/coupling_reference.hpp"

namespace mpcflow::reference {
namespace {
double det3(const std::array<double, 3>& u, const std::array<double, 3>& v, const std::array<double, 3>& w) {
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
}
}  // namespace

template <class Real>
std::vector<int> flip_veto_reference(const std::vector<std::array<int, 4>>& quads, const std::vector<std::array<double, 3>>& x,
                                     const std::vector<std::array<Real, 3>>& solvent, const BoxSpec<Real>& box) {
  const double L[3] = {double(box.a) * box.nx, double(box.a) * box.ny, double(box.a) * box.nz};
  auto image = [&](double d, int c) { return d - L[c] * std::floor(d / L[c] + 0.5); };
  std::vector<int> veto(quads.size(), 0);
  for (size_t e = 0; e < quads.size(); ++e) {
    const auto& A = x[quads[e][0]];
    std::array<double, 3> u[3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) u[k][c] = image(x[quads[e][k + 1]][c] - A[c], c);
    const double D = det3(u[0], u[1], u[2]);
    if (D == 0) continue;
    for (const auto& s : solvent) {
      std::array<double, 3> p;
      for (int c = 0; c < 3; ++c) p[c] = image(double(s[c]) - A[c], c);
      const double l1 = det3(p, u[1], u[2]) / D, l2 = det3(u[0], p, u[2]) / D, l3 = det3(u[0], u[1], p) / D;
      if (l1 > 0 && l2 > 0 && l3 > 0 && l1 + l2 + l3 < 1) {
        veto[e] = 1;
        break;
      }
    }
  }
  return veto;
}

template std::vector<int> flip_veto_reference<float>(const std::vector<std::array<int, 4>>&,
                                                     const std::vector<std::array<double, 3>>&,
                                                     const std::vector<std::array<float, 3>>&, const BoxSpec<float>&);
template std::vector<int> flip_veto_reference<double>(const std::vector<std::array<int, 4>>&,
                                                      const std::vector<std::array<double, 3>>&,
                                                      const std::vector<std::array<double, 3>>&, const BoxSpec<double>&);
}  // namespace mpcflow::reference
