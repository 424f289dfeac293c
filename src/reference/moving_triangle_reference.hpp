#pragma once
// Serial twin of kernels/coupling/moving_triangle.hpp: the earliest crossing of a straight
// particle path with a triangle whose vertices move linearly, in double precision, written from
// PHYSICS.md §5 independently of kernels/ (closed-form cubic instead of the kernel's bracketed
// Newton search).
#include <array>
#include <vector>

namespace mpcflow::reference {
// One path segment s in [0, 1], all positions relative to the particle's start: vertex k at
// x[k] + s dx[k], the particle at s d.
struct MovingTriangleCase {
  std::array<std::array<double, 3>, 3> x, dx;
  std::array<double, 3> d;
};

// A real root of the coplanarity volume f(s) = (s d - a(s)) . ((b(s) - a(s)) x (c(s) - a(s))),
// with the barycentric weights of the particle's point there, the normal (b - a) x (c - a) and
// the first-order sensitivities that bound another arithmetic's error at this root: a relative
// error eps in evaluating f moves the root by eps cond_s, the weights by eps (cond_w + dw_ds cond_s).
struct CoplanarRoot {
  double s, slope;
  std::array<double, 3> w, n;
  double cond_s;  // scale / |f'(s)|
  double cond_w;  // |q| max|e| / |n| + 1: round-off sensitivity of the weights at fixed s
  double dw_ds;   // max_k |dw_k / ds|
};
struct MovingTriangleRoots {
  std::array<double, 4> c;  // f(s) = c0 + c1 s + c2 s^2 + c3 s^3
  double scale;             // bound on the size of the terms of f for s in [0, 1]
  std::vector<CoplanarRoot> roots;  // every real root, ascending
  // the critical points of f in [0, 1] (where the path may touch the plane without crossing)
  struct Critical {
    double s, f, curvature;  // f and f'' there
    std::array<double, 3> w;
    double cond_w, dw_ds;
  };
  std::vector<Critical> critical;
};
MovingTriangleRoots moving_triangle_roots(const MovingTriangleCase& m);

// Barycentric weights of the particle's point s d projected on the triangle at s, and the normal.
void moving_triangle_barycentric(const MovingTriangleCase& m, double s, std::array<double, 3>& w,
                                 std::array<double, 3>& n);

// Which decisions another arithmetic may legitimately take otherwise: a root within `band` +
// rel_error cond_s of another root, of 0 or of 1; a weight at a root within `band` + rel_error
// (cond_w + dw_ds cond_s) of -bary_tol; a tangency (critical point in [0, 1] with the point
// inside the triangle) where |f| < |f''| band^2 + rel_error scale (its root pair, real or not, is
// within ~3 band). rel_error = 0: fixed bands only.
struct CrossingAmbiguity {
  double band = 0, rel_error = 0;
};

struct TriangleCrossing {
  bool hit = false;
  // f0: the side the particle came from, as f's value just before the crossing (midway from the
  // previous root in (0, s), f(0) if none): not f(0)'s sign when the path crossed the plane
  // outside the triangle first (docs/physics.md §7, leak causes)
  double s = 2, f0 = 0;
  std::array<double, 3> w{}, n{};          // weights and normal at the hit
  std::array<double, 3> point{};           // the hit point s d
  std::array<double, 3> wall_displacement{};  // sum_k w_k dx_k: the hit point's motion over the segment
  bool ambiguous = false;
  CoplanarRoot root{};                     // the root that gave the hit
};
// The earliest root s in (0, 1] of f with the point inside the triangle (every weight >= -bary_tol);
// none when f(0) = 0 (the particle starts on the plane).
TriangleCrossing earliest_crossing_reference(const MovingTriangleCase& m, double bary_tol, const CrossingAmbiguity& amb);
}  // namespace mpcflow::reference
