#pragma once
// Gompper–Kroll discretized bending energy (J. Phys. I France 6 (1996) 1305; PHYSICS.md §4):
//   E = (kappa/2) sum_i |L_i|^2 / sigma_i,  L_i = sum_j w_ij (r_i - r_j),
//   w_ij = (cot theta_1 + cot theta_2)/2 (= sigma_ij / r_ij),  sigma_i = (1/4) sum_j w_ij r_ij^2.
// Force by the chain rule through the cotangents: with A_i = dE/dL_i = kappa L_i / sigma_i and
// B_i = -dE/dsigma_i = kappa |L_i|^2 / (2 sigma_i^2), the angle at s opposite bond pq (cot c)
// contributes  g dc/dr + direct terms on p and q,
//   g = (A_p - A_q).(r_p - r_q)/2 - (B_p + B_q) r_pq^2 / 8,
//   d/dr_p: c [(A_p - A_q)/2 - (B_p + B_q)(r_p - r_q)/4],  d/dr_q: minus that.
// Two kernels, both one thread per vertex, gathers only:
//   bending_curvature: reads the vertex and its ring (deg positions), writes A_i, B_i, e(i) += E_i;
//   bending_force:     per incident triangle, the three angles' contributions to this vertex;
//                      reads 2 ring neighbours' positions and A, B per triangle, writes 3 floats.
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

template <class Real, class Space>
void bending_curvature(const Space& space, const MeshTopology<Space>& topo, const Vec3View<Real, Space>& x,
                       const Vec3View<Real, Space>& A, const View1<Real, Space>& B, const View1<Real, Space>& e,
                       Real kappa) {
  const int n = int(x.extent(0));
  const auto ring_offset = topo.ring_offset, ring = topo.ring;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::bending_curvature"), Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        int nb[kMaxRing];
        const int off = ring_offset(i), deg = ring_offset(i + 1) - off;
        for (int k = 0; k < deg; ++k) nb[k] = ring(off + k);
        Vec3<Real> L;
        Real sigma;
        const Real l2s = vertex_curvature(x, i, nb, deg, L, sigma);
        store3(A, i, (kappa / sigma) * L);
        B(i) = Real(0.5) * kappa * l2s / sigma;
        e(i) += Real(0.5) * kappa * l2s;
      });
}

template <class Real, class Space>
void bending_force(const Space& space, const MeshTopology<Space>& topo, const Vec3View<Real, Space>& x,
                   const Vec3View<Real, Space>& A, const View1<Real, Space>& B, const Vec3View<Real, Space>& f) {
  const int n = int(x.extent(0));
  const auto ring_offset = topo.ring_offset, ring = topo.ring;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::bending_force"), Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int v) {
        const int off = ring_offset(v), deg = ring_offset(v + 1) - off;
        const Vec3<Real> xv = load3(x, v), Av = load3(A, v);
        const Real Bv = B(v);
        // g of the bond pq (see the header).
        auto g_of = [](Vec3<Real> xp, Vec3<Real> xq, Vec3<Real> Ap, Vec3<Real> Aq, Real Bp, Real Bq) {
          const Vec3<Real> d = xp - xq;
          return Real(0.5) * dot(Ap - Aq, d) - Real(0.125) * (Bp + Bq) * norm2(d);
        };
        Vec3<Real> grad{0, 0, 0};
        for (int k = 0; k < deg; ++k) {
          const int a = ring(off + k), b = ring(off + (k + 1) % deg);
          const Vec3<Real> xa = load3(x, a), xb = load3(x, b), Aa = load3(A, a), Ab = load3(A, b);
          const Real Ba = B(a), Bb = B(b);
          Vec3<Real> gp, gq;
          // angle at v, opposite bond ab: v enters only through the cotangent
          cot_angle(xv, xa, xb, gp, gq);
          grad -= g_of(xa, xb, Aa, Ab, Ba, Bb) * (gp + gq);
          // angle at a, opposite bond vb: v is p
          const Real ca = cot_angle(xa, xv, xb, gp, gq);
          grad += g_of(xv, xb, Av, Ab, Bv, Bb) * gp + ca * (Real(0.5) * (Av - Ab) - Real(0.25) * (Bv + Bb) * (xv - xb));
          // angle at b, opposite bond va: v is p
          const Real cb = cot_angle(xb, xv, xa, gp, gq);
          grad += g_of(xv, xa, Av, Aa, Bv, Ba) * gp + cb * (Real(0.5) * (Av - Aa) - Real(0.25) * (Bv + Ba) * (xv - xa));
        }
        f(v, 0) -= grad.x; f(v, 1) -= grad.y; f(v, 2) -= grad.z;
      });
}
}  // namespace mpcflow::membrane
