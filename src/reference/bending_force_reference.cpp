// Gompper–Kroll bending energy by a scatter over triangle corners: the corner s opposite bond
// pq adds cot(theta_s)/2 to w_pq, so L_p += cot/2 (x_p - x_q), sigma_p += cot/8 |x_pq|^2, and
// the same for q. Forces by the chain rule, with d cot / d theta = -1/sin^2 theta and
// d theta / d u = (cos theta u_hat - w_hat) / (|u| sin theta).
#include <cmath>
#include "src/reference/membrane_reference.hpp"

namespace mpcflow::reference {
namespace {
Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
void axpy(Vec& y, double s, const Vec& x) { for (int c = 0; c < 3; ++c) y[c] += s * x[c]; }

struct Corner {
  double cot;
  Vec g_s, g_p, g_q;  // d cot / d x
};
Corner corner(const Vec& xs, const Vec& xp, const Vec& xq) {
  const Vec u = sub(xp, xs), w = sub(xq, xs);
  const double lu = std::sqrt(dot(u, u)), lw = std::sqrt(dot(w, w));
  const double cs = dot(u, w) / (lu * lw), sn = std::sqrt(1.0 - cs * cs);
  Corner c{cs / sn, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  const double f = -1.0 / (sn * sn * sn);
  for (int k = 0; k < 3; ++k) {
    c.g_p[k] = f * (cs * u[k] / lu - w[k] / lw) / lu;
    c.g_q[k] = f * (cs * w[k] / lw - u[k] / lu) / lw;
    c.g_s[k] = -c.g_p[k] - c.g_q[k];
  }
  return c;
}
}  // namespace

RefForces bending_force_reference(const RefMesh& m, double kappa) {
  const int n = int(m.x.size());
  std::vector<Vec> L(n, Vec{0, 0, 0});
  std::vector<double> sigma(n, 0.0);
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k) {
      const int s = t[k], p = t[(k + 1) % 3], q = t[(k + 2) % 3];
      const double c = corner(m.x[s], m.x[p], m.x[q]).cot;
      const Vec d = sub(m.x[p], m.x[q]);
      axpy(L[p], 0.5 * c, d);
      axpy(L[q], -0.5 * c, d);
      sigma[p] += c / 8 * dot(d, d);
      sigma[q] += c / 8 * dot(d, d);
    }
  RefForces out;
  out.force.assign(n, {0, 0, 0});
  std::vector<Vec> A(n);
  std::vector<double> B(n);
  for (int i = 0; i < n; ++i) {
    out.energy += 0.5 * kappa * dot(L[i], L[i]) / sigma[i];
    for (int c = 0; c < 3; ++c) A[i][c] = kappa * L[i][c] / sigma[i];
    B[i] = 0.5 * kappa * dot(L[i], L[i]) / (sigma[i] * sigma[i]);
  }
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k) {
      const int s = t[k], p = t[(k + 1) % 3], q = t[(k + 2) % 3];
      const Corner c = corner(m.x[s], m.x[p], m.x[q]);
      const Vec d = sub(m.x[p], m.x[q]), dA = sub(A[p], A[q]);
      const double g = 0.5 * dot(dA, d) - (B[p] + B[q]) / 8 * dot(d, d);
      axpy(out.force[s], -g, c.g_s);
      axpy(out.force[p], -g, c.g_p);
      axpy(out.force[q], -g, c.g_q);
      for (int j = 0; j < 3; ++j) {
        const double direct = c.cot * (0.5 * dA[j] - 0.25 * (B[p] + B[q]) * d[j]);
        out.force[p][j] -= direct;
        out.force[q][j] += direct;
      }
    }
  return out;
}
std::vector<double> vertex_sigma_reference(const RefMesh& m) {
  std::vector<double> sigma(m.x.size(), 0.0);
  for (const auto& t : m.tri)
    for (int k = 0; k < 3; ++k) {
      const int s = t[k], p = t[(k + 1) % 3], q = t[(k + 2) % 3];
      const double c = corner(m.x[s], m.x[p], m.x[q]).cot;
      const Vec d = sub(m.x[p], m.x[q]);
      sigma[p] += c / 8 * dot(d, d);
      sigma[q] += c / 8 * dot(d, d);
    }
  return sigma;
}
}  // namespace mpcflow::reference
