// Earliest crossing of a straight path with a moving triangle (kernels/coupling/moving_triangle.hpp)
// against its twin (src/reference/moving_triangle_reference.cpp) case by case on random input,
// general and near-degenerate, on Serial and the default backend, float and double.
//
// The kernel finds the root by bracketed Newton on its own expansion of the cubic in Real; the
// twin by the closed form and deflation on a sampled expansion in double, polished on f itself:
// different operations, so the values agree to first-order error bounds, not bitwise. An evaluation of f carries a
// round-off of k eps S (S the size of f's terms, k ~ 20 operations per term: edge differences,
// cross and dot products, Horner), which moves a simple root by k eps S / |f'(s)| = k eps cond_s and
// the weights by k eps (cond_w + |dw/ds| cond_s); K = 64 (about 3x that count, eps of Real) bounds
// both arithmetics' error. A decision within such a bound of a tie (a root at 0 or 1, two roots
// or a tangency, a weight at the edge -bary_tol, the sign of f(0)) may legitimately go either way:
// the twin flags it (CrossingAmbiguity with rel_error = K eps), flagged cases are counted and
// printed, every other case must agree.
#include <gtest/gtest.h>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include "kernels/coupling/moving_triangle.hpp"
#include "kernels/coupling/membrane_bounce_back.hpp"
#include "src/reference/moving_triangle_reference.hpp"
#include "src/reference/vector_ops.hpp"
#include "tests/solvent_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;
using reference::vec::V3;

template <class C> class MovingTriangle : public ::testing::Test {};
TYPED_TEST_SUITE(MovingTriangle, Backends);

namespace {
constexpr double kBound = 64;  // K of the header

// The kernel on every case, one work item each: inputs a, b, c, da, db, dc, d (21 Real); outputs
// s, w (3), n (3), f0, the hit point s d (3), the hit point's motion sum_k w_k dx_k (3).
template <class Real, class Exec> struct KernelCrossings {
  using mem = typename Exec::memory_space;
  Kokkos::View<Real* [21], Kokkos::LayoutRight, mem> in;
  Kokkos::View<Real* [14], Kokkos::LayoutRight, mem> out;
  Kokkos::View<int*, mem> hit;
  Real bary_tol;
  KOKKOS_INLINE_FUNCTION Vec3<Real> at(int i, int k) const { return {in(i, 3 * k), in(i, 3 * k + 1), in(i, 3 * k + 2)}; }
  KOKKOS_INLINE_FUNCTION void put(int i, int k, Vec3<Real> v) const {
    for (int d = 0; d < 3; ++d) out(i, k + d) = v[d];
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    coupling::MovingTriangle<Real> mt;
    mt.a = at(i, 0);
    mt.b = at(i, 1);
    mt.c = at(i, 2);
    mt.da = at(i, 3);
    mt.db = at(i, 4);
    mt.dc = at(i, 5);
    mt.d = at(i, 6);
    Real s = Real(0), w[3] = {Real(0), Real(0), Real(0)}, f0 = Real(0);
    Vec3<Real> n{Real(0), Real(0), Real(0)};
    hit(i) = coupling::earliest_crossing(mt, bary_tol, s, w, n, f0) ? 1 : 0;
    out(i, 0) = s;
    for (int k = 0; k < 3; ++k) out(i, 1 + k) = w[k];
    put(i, 4, n);
    out(i, 7) = f0;
    put(i, 8, s * mt.d);
    put(i, 11, w[0] * mt.da + w[1] * mt.db + w[2] * mt.dc);
  }
};

struct KernelResult {
  bool hit;
  double s, f0;
  std::array<double, 3> w, n, point, disp;
};

template <class Real, class Exec>
std::vector<KernelResult> run_kernel(const std::vector<reference::MovingTriangleCase>& cases, Real bary_tol) {
  const int n = int(cases.size());
  using K = KernelCrossings<Real, Exec>;
  const K k{decltype(K::in)("mt_in", n), decltype(K::out)("mt_out", n), decltype(K::hit)("mt_hit", n), bary_tol};
  auto in = Kokkos::create_mirror_view(k.in);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      for (int v = 0; v < 3; ++v) {
        in(i, 3 * v + d) = Real(cases[i].x[v][d]);
        in(i, 9 + 3 * v + d) = Real(cases[i].dx[v][d]);
      }
      in(i, 18 + d) = Real(cases[i].d[d]);
    }
  Kokkos::deep_copy(k.in, in);
  Kokkos::parallel_for("test::moving_triangle", Kokkos::RangePolicy<Exec>(0, n), k);
  auto out = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), k.out);
  auto hit = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), k.hit);
  std::vector<KernelResult> r(n);
  for (int i = 0; i < n; ++i) {
    r[i].hit = hit(i) != 0;
    r[i].s = out(i, 0);
    r[i].f0 = out(i, 7);
    for (int d = 0; d < 3; ++d) {
      r[i].w[d] = out(i, 1 + d);
      r[i].n[d] = out(i, 4 + d);
      r[i].point[d] = out(i, 8 + d);
      r[i].disp[d] = out(i, 11 + d);
    }
  }
  return r;
}

using reference::vec::add;
using reference::vec::cross;
using reference::vec::dot;
using reference::vec::scale;
using reference::vec::sub;
double len(const V3& a) { return std::sqrt(dot(a, a)); }

// Random cases. Every one is built around a chosen crossing: at s = s_star the particle passes
// the point with weights w_star of the moving triangle, with f'(s_star) = tau |n| (tau = 0: a
// tangency, a double root). Positions are absolute, then made relative to the particle's start.
struct Generator {
  std::mt19937_64 gen;
  explicit Generator(unsigned seed) : gen(seed) {}
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); }
  double sign() { return uni(0, 1) < 0.5 ? -1.0 : 1.0; }
  double decade(double lo, double hi) { return std::pow(10.0, -uni(lo, hi)); }  // 10^-U(lo, hi)
  V3 ball(double r) {
    for (;;) {
      const V3 v{uni(-r, r), uni(-r, r), uni(-r, r)};
      if (dot(v, v) <= r * r) return v;
    }
  }
  // a triangle of size ~0.5 moving by a drift and a jitter, well-shaped (|n| >= 0.1 max edge^2)
  // at the start and at the end and not turned over
  void triangle(std::array<V3, 3>& X, std::array<V3, 3>& dX, double jitter) {
    auto normal = [](const std::array<V3, 3>& P, double& emax) {
      const V3 e1 = sub(P[1], P[0]), e2 = sub(P[2], P[0]), e3 = sub(P[2], P[1]);
      emax = std::max({dot(e1, e1), dot(e2, e2), dot(e3, e3)});
      return cross(e1, e2);
    };
    for (;;) {
      for (auto& x : X) x = ball(0.6);
      const V3 drift = ball(0.3);
      for (auto& d : dX) d = add(drift, ball(jitter));
      std::array<V3, 3> X1;
      for (int k = 0; k < 3; ++k) X1[k] = add(X[k], dX[k]);
      double m0, m1;
      const V3 n0 = normal(X, m0), n1 = normal(X1, m1);
      if (len(n0) >= 0.1 * m0 && len(n1) >= 0.1 * m1 && dot(n0, n1) > 0) return;
    }
  }
  reference::MovingTriangleCase around(double s_star, std::array<double, 3> w_star, double tau, double jitter = 0.15) {
    std::array<V3, 3> X, dX;
    triangle(X, dX, jitter);
    const V3 a = add(X[0], scale(s_star, dX[0]));
    const V3 e1 = sub(add(X[1], scale(s_star, dX[1])), a), e2 = sub(add(X[2], scale(s_star, dX[2])), a);
    const V3 de1 = sub(dX[1], dX[0]), de2 = sub(dX[2], dX[0]);
    const V3 n = cross(e1, e2);
    const V3 dn = add(cross(e1, de2), cross(de1, e2));  // n'(s_star): e1, e2 are taken at s_star
    const V3 q = add(scale(w_star[1], e1), scale(w_star[2], e2));
    const V3 P = add(a, q);
    const V3 nh = scale(1 / len(n), n);
    // in-plane direction of length 0.3-1.5, then the normal part giving f'(s_star) = tau |n|:
    // f' = (d - dx_a) . n + q . n'
    V3 t = ball(1.0);
    t = sub(t, scale(dot(t, nh), nh));
    t = scale(uni(0.3, 1.5) / len(t), t);
    const double beta = (tau * len(n) + dot(dX[0], n) - dot(q, dn)) / len(n);
    const V3 d = add(t, scale(beta, nh));
    const V3 p0 = sub(P, scale(s_star, d));
    reference::MovingTriangleCase c;
    for (int k = 0; k < 3; ++k) {
      c.x[k] = sub(X[k], p0);
      c.dx[k] = dX[k];
    }
    c.d = d;
    return c;
  }
  std::array<double, 3> inside() {
    const double u = uni(0, 1), v = uni(0, 1);
    return u + v <= 1 ? std::array<double, 3>{1 - u - v, u, v} : std::array<double, 3>{u + v - 1, 1 - u, 1 - v};
  }
  double tau() { return sign() * uni(0.1, 2.0); }
};

// The categories: name and generator of one case (bary_tol: the kernel's edge tolerance).
std::vector<std::pair<std::string, std::vector<reference::MovingTriangleCase>>> make_cases(double bary_tol) {
  Generator g(2024u);
  std::vector<std::pair<std::string, std::vector<reference::MovingTriangleCase>>> cats;
  auto add_cat = [&](const std::string& name, int n, auto&& make) {
    std::vector<reference::MovingTriangleCase> v;
    for (int i = 0; i < n; ++i) v.push_back(make());
    cats.push_back({name, v});
  };
  // crossings anywhere in s in (-0.5, 1.5), weights in [-0.5, 1.5]: about half hit
  add_cat("general", 20000, [&] {
    std::array<double, 3> w{g.uni(-0.5, 1.5), g.uni(-0.5, 1.5), 0};
    w[2] = 1 - w[0] - w[1];
    return g.around(g.uni(-0.5, 1.5), {w[2], w[0], w[1]}, g.tau());
  });
  // the triangle and the path in one plane (z = z0 after a random rotation half the time): f is 0
  // or round-off everywhere
  add_cat("coplanar", 3000, [&] {
    reference::MovingTriangleCase c;
    std::array<V3, 3> X, dX;
    auto nz = [&](double s) {  // the normal of the triangle projected on z = 0 at s
      const V3 a = add(X[0], scale(s, dX[0])), b = add(X[1], scale(s, dX[1])), cc = add(X[2], scale(s, dX[2]));
      return (b[0] - a[0]) * (cc[1] - a[1]) - (b[1] - a[1]) * (cc[0] - a[0]);
    };
    do g.triangle(X, dX, 0.1);
    while (!(std::fabs(nz(0)) > 0.05 && nz(0) * nz(0.5) > 0 && nz(0) * nz(1) > 0));
    const double z0 = g.uni(0, 1) < 0.3 ? 0.0 : g.sign() * g.decade(6, 15);
    for (int k = 0; k < 3; ++k) {
      c.x[k] = {X[k][0], X[k][1], -z0};
      c.dx[k] = {dX[k][0], dX[k][1], 0};
    }
    c.d = {g.uni(-1, 1), g.uni(-1, 1), 0};
    if (g.uni(0, 1) < 0.5) {  // rotate everything by a random orthonormal frame
      V3 u = g.ball(1), v = g.ball(1);
      u = scale(1 / len(u), u);
      v = sub(v, scale(dot(u, v), u));
      v = scale(1 / len(v), v);
      const V3 w = cross(u, v);
      auto rot = [&](const V3& p) { return add(add(scale(p[0], u), scale(p[1], v)), scale(p[2], w)); };
      for (int k = 0; k < 3; ++k) {
        c.x[k] = rot(c.x[k]);
        c.dx[k] = rot(c.dx[k]);
      }
      c.d = rot(c.d);
    }
    return c;
  });
  // grazing: the path crosses the moving plane at a tiny angle, |f'| = 1e-3 .. 1e-10 of |n|
  add_cat("grazing", 3000, [&] { return g.around(g.uni(0.05, 0.95), g.inside(), g.sign() * g.decade(3, 10)); });
  // through a point 1e-2 .. 1e-13 inside or outside an edge (-bary_tol) or a vertex (two weights)
  add_cat("edge/vertex", 3000, [&] {
    const int k = int(g.uni(0, 3)) % 3, j = (k + 1) % 3, l = (k + 2) % 3;
    std::array<double, 3> w;
    w[k] = -bary_tol + g.sign() * g.decade(2, 13);
    if (g.uni(0, 1) < 0.3) {  // near vertex j
      w[l] = -bary_tol + g.sign() * g.decade(2, 13);
      w[j] = 1 - w[k] - w[l];
    } else {  // near edge jl
      const double f = g.uni(0.05, 0.95);
      w[j] = f * (1 - w[k]);
      w[l] = (1 - f) * (1 - w[k]);
    }
    return g.around(g.uni(0.05, 0.95), w, g.tau());
  });
  // the crossing 1e-1 .. 1e-13 after 0, or that close to 1 on either side
  add_cat("near s=0", 3000, [&] { return g.around(g.decade(1, 13), g.inside(), g.tau()); });
  add_cat("near s=1", 3000, [&] { return g.around(1 + g.sign() * g.decade(1, 13), g.inside(), g.tau()); });
  // a tangency (double root) on the triangle inside the segment
  add_cat("double root", 3000, [&] { return g.around(g.uni(0.05, 0.95), g.inside(), 0.0); });
  return cats;
}

// x, dx, d to the last digit (a failing case can be rerun)
std::string describe(const reference::MovingTriangleCase& c) {
  std::string out = "x, dx, d =";
  char buf[32];
  auto put = [&](const V3& v) {
    for (double q : v) {
      std::snprintf(buf, sizeof buf, " %.17g", q);
      out += buf;
    }
  };
  for (const auto& v : c.x) put(v);
  for (const auto& v : c.dx) put(v);
  put(c.d);
  return out;
}

double max_abs_diff(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::max({std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1]), std::fabs(a[2] - b[2])});
}

template <class Real, class Exec> void check_against_twin() {
  const double eps = std::numeric_limits<Real>::epsilon();
  const Real bary_tol = coupling::BounceParams<Real>::defaults(Real(1)).bary_tol;
  const reference::CrossingAmbiguity amb{0.0, kBound * eps};
  for (auto& [name, cases] : make_cases(double(bary_tol))) {
    // both see the same input: rounded to Real
    for (auto& c : cases) {
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d) {
          c.x[k][d] = double(Real(c.x[k][d]));
          c.dx[k][d] = double(Real(c.dx[k][d]));
        }
      for (int d = 0; d < 3; ++d) c.d[d] = double(Real(c.d[d]));
    }
    const auto kernel = run_kernel<Real, Exec>(cases, bary_tol);
    int twin_hits = 0, kernel_hits = 0, flagged = 0, unflagged_hits = 0, differ_flagged = 0, differ = 0, compared = 0;
    double worst = 0;  // largest error / bound over the values compared
    std::string worst_what;
    for (size_t i = 0; i < cases.size(); ++i) {
      const auto& c = cases[i];
      const auto t = reference::earliest_crossing_reference(c, double(bary_tol), amb);
      const auto& k = kernel[i];
      twin_hits += t.hit;
      kernel_hits += k.hit;
      flagged += t.ambiguous;
      unflagged_hits += t.hit && !t.ambiguous;
      if (k.hit != t.hit) {
        (t.ambiguous ? differ_flagged : differ) += 1;
        EXPECT_TRUE(t.ambiguous) << name << " case " << i << ": kernel hit " << k.hit << " at s = " << k.s
                                 << ", twin hit " << t.hit << " at s = " << t.s << "; " << describe(c);
        continue;
      }
      if (!t.hit || t.ambiguous) continue;
      ++compared;
      const auto& r = t.root;
      const double E1 = len(sub(c.x[1], c.x[0])) + len(sub(c.dx[1], c.dx[0]));
      const double E2 = len(sub(c.x[2], c.x[0])) + len(sub(c.dx[2], c.dx[0]));
      const double dl = len(c.d), dsum = len(c.dx[0]) + len(c.dx[1]) + len(c.dx[2]);
      const double tol_s = kBound * eps * (r.cond_s + 1);
      const double tol_w = kBound * eps * (r.cond_w + r.dw_ds * (r.cond_s + 1));
      const std::pair<const char*, std::pair<double, double>> checks[] = {
          {"s", {std::fabs(k.s - t.s), tol_s}},
          {"w", {max_abs_diff(k.w, t.w), tol_w}},
          {"n", {max_abs_diff(k.n, t.n), kBound * eps * E1 * E2 * (1 + 2 * (r.cond_s + 1))}},
          {"point", {max_abs_diff(k.point, t.point), dl * tol_s + kBound * eps * dl}},
          {"wall displacement", {max_abs_diff(k.disp, t.wall_displacement), (tol_w + kBound * eps) * dsum}}};
      // the side the particle came from: kernel and twin evaluate f at different points before the root
      EXPECT_EQ(k.f0 > 0, t.f0 > 0) << name << " case " << i << ": side before the crossing, kernel " << k.f0 << ", twin " << t.f0;
      for (const auto& [what, e] : checks) {
        EXPECT_LE(e.first, e.second) << name << " case " << i << ": " << what;
        if (e.first / e.second > worst) {
          worst = e.first / e.second;
          worst_what = what;
        }
      }
    }
    std::printf("[ %s ] %-12s cases %5zu  hits: twin %5d kernel %5d  flagged %4d  decisions differ: %d flagged, %d not  "
                "compared %5d, worst error/bound %.3g (%s)\n",
                sizeof(Real) == 4 ? "float" : "double", name.c_str(), cases.size(), twin_hits, kernel_hits, flagged,
                differ_flagged, differ, compared, worst, worst_what.c_str());
    EXPECT_EQ(differ, 0) << name;
    if (name == "coplanar") {
      EXPECT_EQ(unflagged_hits, 0) << "a crossing of a path in the triangle's plane";
    } else {
      EXPECT_GT(twin_hits, int(cases.size()) / 20) << name << ": too few crossings to test";
    }
    if (name == "general") {
      EXPECT_LT(flagged, int(cases.size()) / 100) << "more than 1% of general cases near a tie";
    }
  }
}
}  // namespace

TYPED_TEST(MovingTriangle, MatchesTwinOnRandomAndDegenerateCases) {
  check_against_twin<typename TypeParam::Real, typename TypeParam::Exec>();
}
