#pragma once
// Gompper–Kroll discretized bending energy (J. Phys. I France 6 (1996) 1305; PHYSICS.md §4):
//   E = (kappa/2) sum_i |L_i|^2 / sigma_i,  L_i = sum_j w_ij (r_i - r_j),
//   w_ij = (cot theta_1 + cot theta_2)/2 (= sigma_ij / r_ij),  sigma_i = (1/4) sum_j w_ij r_ij^2.
// Force by the chain rule through the cotangents: with A_i = dE/dL_i = kappa L_i / sigma_i and
// B_i = -dE/dsigma_i = kappa |L_i|^2 / (2 sigma_i^2), the angle at s opposite bond pq (cot c)
// contributes  g dc/dr + direct terms on p and q,
//   g = (A_p - A_q).(r_p - r_q)/2 - (B_p + B_q) r_pq^2 / 8,
//   d/dr_p: c [(A_p - A_q)/2 - (B_p + B_q)(r_p - r_q)/4],  d/dr_q: minus that.
// The device helpers here (cotangents and their gradients, the curvature of one ring) serve the
// membrane force pass (cell_forces.hpp, which stores the cotangents per triangle once) and the
// flip energy (bond_flip.hpp, rings edited in registers).
#include "kernels/membrane/topology_rebuild.hpp"

namespace mpcflow::membrane {
// cot of the angle at k in triangle (k, p, q) and its gradients with respect to r_p and r_q
// (the gradient at r_k is -(gp + gq)).
template <class Real>
KOKKOS_INLINE_FUNCTION Real cot_angle(Vec3<Real> k, Vec3<Real> p, Vec3<Real> q, Vec3<Real>& gp, Vec3<Real>& gq) {
  const Vec3<Real> u = p - k, w = q - k;
  const Real d = dot(u, w), uu = norm2(u), ww = norm2(w);
  const Real c = norm(cross(u, w)), ic = Real(1) / c, dc3 = d * ic * ic * ic;
  gp = ic * w - dc3 * (ww * u - d * w);
  gq = ic * u - dc3 * (uu * w - d * u);
  return d * ic;
}
template <class Real> KOKKOS_INLINE_FUNCTION Real cot_angle(Vec3<Real> k, Vec3<Real> p, Vec3<Real> q) {
  const Vec3<Real> u = p - k, w = q - k;
  return dot(u, w) / norm(cross(u, w));
}

// L_i and sigma_i of vertex i with the counter-clockwise ring nb[0..deg) (the flip kernel passes
// a modified ring). Returns the vertex energy divided by kappa/2.
template <class Real, class XV>
KOKKOS_INLINE_FUNCTION Real vertex_curvature(const XV& x, int i, const int* nb, int deg, Vec3<Real>& L, Real& sigma) {
  const Vec3<Real> xi = load3(x, i);
  L = {0, 0, 0};
  sigma = 0;
  for (int k = 0; k < deg; ++k) {
    const Vec3<Real> xj = load3(x, nb[k]), xn = load3(x, nb[(k + 1) % deg]), xp = load3(x, nb[(k + deg - 1) % deg]);
    const Real w = Real(0.5) * (cot_angle(xn, xi, xj) + cot_angle(xp, xi, xj));
    const Vec3<Real> d = xi - xj;
    L += w * d;
    sigma += Real(0.25) * w * norm2(d);
  }
  return norm2(L) / sigma;
}

}  // namespace mpcflow::membrane
