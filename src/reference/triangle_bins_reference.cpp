// Reference triangle bins (docs/physics.md §7, "Triangle bins"), serial, in Real with the
// kernel's order of operations (so both give the same bits).
#include "src/reference/triangle_bins_reference.hpp"
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mpcflow::reference {
namespace {
template <class Real> using A3 = std::array<Real, 3>;
// the periodic image of a difference nearest zero, with the inverse of L precomputed (as the kernel)
template <class Real> Real nearest(Real x, Real L, Real inv_L) { return x - L * std::floor(x * inv_L + Real(0.5)); }
template <class Real> A3<Real> minus(const A3<Real>& a, const A3<Real>& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
template <class Real> Real dot3(const A3<Real>& a, const A3<Real>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

template <class Real>
TriangleBinsReference<Real> triangle_bins_reference(const std::vector<std::array<int, 3>>& tri,
                                                    const std::vector<std::array<Real, 3>>& x0,
                                                    const std::vector<std::array<Real, 3>>& x1,
                                                    const std::vector<int>& membrane_id, int n_membranes,
                                                    std::array<Real, 3> L, Real bin, Real pad, bool columns) {
  const size_t nt = tri.size();
  TriangleBinsReference<Real> out;
  out.bounds.resize(nt);
  out.shape.resize(nt);
  out.plane.resize(nt);
  out.tri_membrane.resize(nt);
  const A3<Real> inv_L{Real(1) / L[0], Real(1) / L[1], Real(1) / L[2]};
  for (size_t t = 0; t < nt; ++t) {
    // six positions relative to vertex a at the start: p[0] = a0 = 0, the others nearest it
    const A3<Real>& o = x0[tri[t][0]];
    std::array<A3<Real>, 6> p;
    for (int d = 0; d < 3; ++d) {
      p[0][d] = nearest(o[d] - o[d], L[d], inv_L[d]);
      for (int k = 0; k < 3; ++k) {
        if (k > 0) p[k][d] = p[0][d] + nearest(x0[tri[t][k]][d] - o[d], L[d], inv_L[d]);
        p[3 + k][d] = p[0][d] + nearest(x1[tri[t][k]][d] - o[d], L[d], inv_L[d]);
      }
    }
    A3<Real> lo = p[0], hi = p[0], c;
    for (int k = 1; k < 6; ++k)
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], p[k][d]);
        hi[d] = std::max(hi[d], p[k][d]);
      }
    for (int d = 0; d < 3; ++d) {
      c[d] = Real(0.5) * (lo[d] + hi[d]);
      out.bounds[t][d] = o[d] + c[d];
      out.bounds[t][3 + d] = Real(0.5) * (hi[d] - lo[d]) + pad;
    }
    std::array<A3<Real>, 6> rel;
    for (int k = 0; k < 6; ++k) {
      rel[k] = minus(p[k], c);
      for (int d = 0; d < 3; ++d) out.shape[t][3 * k + d] = rel[k][d];
    }
    // plane at x1: n = (b1 - a1) x (c1 - a1), slab of n . (p_k - c)
    const A3<Real> u = minus(p[4], p[3]), v = minus(p[5], p[3]);
    A3<Real> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const Real len = std::sqrt(dot3(n, n));
    Real s_lo = Real(-1e30), s_hi = Real(1e30);  // a degenerate triangle is never rejected
    if (len > Real(0)) {
      const Real inv = Real(1) / len;
      for (auto& x : n) x = inv * x;
      s_lo = s_hi = dot3(n, rel[0]);
      for (int k = 1; k < 6; ++k) {
        s_lo = std::min(s_lo, dot3(n, rel[k]));
        s_hi = std::max(s_hi, dot3(n, rel[k]));
      }
    }
    out.plane[t] = {n[0], n[1], n[2], s_lo, s_hi};
    out.tri_membrane[t] = membrane_id[tri[t][0]];
  }
  // each membrane's box, in triangle order relative to its first triangle's centre
  std::vector<A3<Real>> ref(n_membranes), lo(n_membranes), hi(n_membranes);
  std::vector<int> count(n_membranes, 0);
  for (size_t t = 0; t < nt; ++t) {
    const int m = out.tri_membrane[t];
    const auto& B = out.bounds[t];
    if (count[m]++ == 0) {
      ref[m] = {B[0], B[1], B[2]};
      lo[m] = {-B[3], -B[4], -B[5]};
      hi[m] = {B[3], B[4], B[5]};
      continue;
    }
    for (int d = 0; d < 3; ++d) {
      const Real r = B[d] - ref[m][d];
      lo[m][d] = std::min(lo[m][d], r - B[3 + d]);
      hi[m][d] = std::max(hi[m][d], r + B[3 + d]);
    }
  }
  out.grid.resize(n_membranes);
  int base = 0;
  for (int m = 0; m < n_membranes; ++m) {
    auto& G = out.grid[m];
    G.base = base;
    if (count[m] == 0) continue;  // no bins
    Real b = bin;
    for (;;) {
      for (int d = 0; d < 3; ++d) G.n[d] = 1 + int((hi[m][d] - lo[m][d]) / b);
      if (columns) G.n[2] = 1;
      if (double(G.n[0]) * G.n[1] * G.n[2] <= 32.0 * count[m] + 64) break;
      b *= Real(1.25);
    }
    G.inv_b = Real(1) / b;
    for (int d = 0; d < 3; ++d) {
      G.half[d] = Real(0.5) * b * Real(G.n[d]);
      G.c[d] = ref[m][d] + Real(0.5) * (lo[m][d] + hi[m][d]);
    }
    if (columns) G.half[2] = Real(0.5) * (hi[m][2] - lo[m][2]);  // columns keep the z extent
    for (int d = 0; d < (columns ? 2 : 3); ++d)
      if (2 * G.half[d] >= L[d])
        throw std::runtime_error("triangle_bins_reference: membrane " + std::to_string(m) + " spans " +
                                 std::to_string(double(2 * G.half[d])) + " along axis " + std::to_string(d) +
                                 ", not less than the periodic box (" + std::to_string(double(L[d])) + ")");
    base += G.n[0] * G.n[1] * G.n[2];
  }
  // every triangle's centre relative to its membrane's bin-box centre, then into the bins its
  // padded box overlaps
  out.bins.assign(base, {});
  for (size_t t = 0; t < nt; ++t) {
    const auto& G = out.grid[out.tri_membrane[t]];
    auto& B = out.bounds[t];
    for (int d = 0; d < 3; ++d) B[d] = B[d] - G.c[d];
    int k0[3] = {0, 0, 0}, k1[3] = {0, 0, 0};
    bool none = false;
    for (int d = 0; d < (columns ? 2 : 3); ++d) {
      const Real r = B[d] + G.half[d];
      const Real first = (r - B[3 + d]) * G.inv_b, last = (r + B[3 + d]) * G.inv_b;
      if (last < Real(0) || first >= Real(G.n[d])) none = true;
      k0[d] = first > Real(0) ? int(first) : 0;
      k1[d] = last < Real(G.n[d] - 1) ? int(last) : G.n[d] - 1;
    }
    if (none) continue;
    for (int kz = k0[2]; kz <= k1[2]; ++kz)
      for (int ky = k0[1]; ky <= k1[1]; ++ky)
        for (int kx = k0[0]; kx <= k1[0]; ++kx) out.bins[G.base + (kz * G.n[1] + ky) * G.n[0] + kx].push_back(int(t));
  }
  return out;
}

#define MPCFLOW_INSTANTIATE(R)                                                                                     \
  template TriangleBinsReference<R> triangle_bins_reference<R>(                                                   \
      const std::vector<std::array<int, 3>>&, const std::vector<std::array<R, 3>>&, const std::vector<std::array<R, 3>>&, \
      const std::vector<int>&, int, std::array<R, 3>, R, R, bool);
MPCFLOW_INSTANTIATE(float)
MPCFLOW_INSTANTIATE(double)
#undef MPCFLOW_INSTANTIATE
}  // namespace mpcflow::reference
