// Reference earliest crossing of a straight path with a linearly moving triangle (PHYSICS.md §5),
// double precision. The coplanarity volume f(s) is sampled at s = 0, 1/3, 2/3, 1 and turned into
// monomial coefficients by Lagrange interpolation (exact for a cubic); its real roots come from
// the closed form (trigonometric for three roots, Cardano for one, as uDeviceX does; quadratic
// and linear forms when the leading coefficients vanish) for one root and the deflated quadratic
// for the other two, each polished by Newton steps on the directly evaluated f; the first root in
// (0, 1] whose point is inside the triangle is the crossing.
#include "src/reference/moving_triangle_reference.hpp"
#include <algorithm>
#include <cmath>
#include <limits>
#include "src/reference/vector_ops.hpp"

namespace mpcflow::reference {
namespace {
using namespace vec;
double len(const V3& a) { return std::sqrt(dot(a, a)); }

// Real roots of q2 s^2 + q1 s + q0 (stable form: no cancellation between -q1 and the root).
void quadratic_roots(double q0, double q1, double q2, std::vector<double>& r) {
  if (q2 == 0) {
    if (q1 != 0) r.push_back(-q0 / q1);
    return;
  }
  const double disc = q1 * q1 - 4 * q2 * q0;
  if (disc < 0) return;
  const double q = -0.5 * (q1 + std::copysign(std::sqrt(disc), q1));
  r.push_back(q / q2);
  if (q != 0) r.push_back(q0 / q);
}

// Real roots of c3 s^3 + c2 s^2 + c1 s + c0, unsorted. One real root from the closed form (the
// largest of three from the trigonometric form, else Cardano's), polished by Newton steps on the
// polynomial, then divided out and the quadratic left solved: the closed form alone loses a pair
// of close roots when c3 is small (its discriminant R^2 - Q^3 cancels to noise), the quadratic
// does not. The division runs from the constant term for a root larger than the geometric mean
// of the roots, from the leading term otherwise (the stable direction for each).
std::vector<double> cubic_roots(double c0, double c1, double c2, double c3) {
  std::vector<double> r;
  const double scale = std::fabs(c0) + std::fabs(c1) + std::fabs(c2) + std::fabs(c3);
  if (scale == 0) return r;
  if (std::fabs(c3) < 1e-12 * scale) {
    quadratic_roots(c0, c1, std::fabs(c2) < 1e-12 * scale ? 0.0 : c2, r);
    return r;
  }
  const double A = c2 / c3, B = c1 / c3, C = c0 / c3;
  const double Q = (A * A - 3 * B) / 9, R = (2 * A * A * A - 9 * A * B + 27 * C) / 54;
  double x;
  if (R * R < Q * Q * Q) {
    const double theta = std::acos(R / std::sqrt(Q * Q * Q));
    x = -2 * std::sqrt(Q) * std::cos(theta / 3) - A / 3;
    for (int k = 1; k < 3; ++k) {
      const double y = -2 * std::sqrt(Q) * std::cos((theta + 2 * M_PI * k) / 3) - A / 3;
      if (std::fabs(y) > std::fabs(x)) x = y;
    }
  } else {
    const double a = -std::copysign(std::cbrt(std::fabs(R) + std::sqrt(R * R - Q * Q * Q)), R);
    x = a + (a != 0 ? Q / a : 0) - A / 3;
  }
  for (int it = 0; it < 8; ++it) {
    const double p = ((c3 * x + c2) * x + c1) * x + c0, dp = (3 * c3 * x + 2 * c2) * x + c1;
    if (p == 0 || dp == 0) break;
    const double next = x - p / dp;
    if (next == x) break;
    x = next;
  }
  r.push_back(x);
  double b0, b1, b2;  // c3 s^3 + ... = (s - x)(b2 s^2 + b1 s + b0)
  if (x != 0 && std::fabs(x) * std::fabs(x) * std::fabs(x) > std::fabs(C)) {
    b0 = -c0 / x;
    b1 = (b0 - c1) / x;
    b2 = (b1 - c2) / x;
  } else {
    b2 = c3;
    b1 = c2 + x * b2;
    b0 = c1 + x * b1;
  }
  quadratic_roots(b0, b1, b2, r);
  return r;
}

// The triangle's edges from vertex a, the particle's offset from a, at s.
struct Frame {
  V3 e1, e2, q;
};
Frame frame_at(const MovingTriangleCase& m, double s) {
  const V3 as = add(m.x[0], scale(s, m.dx[0]));
  return {sub(add(m.x[1], scale(s, m.dx[1])), as), sub(add(m.x[2], scale(s, m.dx[2])), as), sub(scale(s, m.d), as)};
}
double volume_at(const MovingTriangleCase& m, double s) {
  const Frame f = frame_at(m, s);
  return dot(f.q, cross(f.e1, f.e2));
}

// Round-off sensitivity of the weights at s (|q| max|e| / |n| + 1) and max_k |dw_k/ds|.
void weight_sensitivity(const MovingTriangleCase& m, double s, double& cond_w, double& dw_ds) {
  const Frame f = frame_at(m, s);
  const double nn = len(cross(f.e1, f.e2));
  cond_w = nn > 0 ? len(f.q) * std::max(len(f.e1), len(f.e2)) / nn + 1 : std::numeric_limits<double>::infinity();
  const double h = 1e-7;
  std::array<double, 3> wp, wm, n;
  moving_triangle_barycentric(m, s + h, wp, n);
  moving_triangle_barycentric(m, s - h, wm, n);
  dw_ds = 0;
  for (int k = 0; k < 3; ++k) dw_ds = std::max(dw_ds, std::fabs(wp[k] - wm[k]) / (2 * h));
}
}  // namespace

void moving_triangle_barycentric(const MovingTriangleCase& m, double s, std::array<double, 3>& w, std::array<double, 3>& n) {
  const Frame f = frame_at(m, s);
  n = cross(f.e1, f.e2);
  w[1] = dot(cross(f.q, f.e2), n) / dot(n, n);
  w[2] = dot(cross(f.e1, f.q), n) / dot(n, n);
  w[0] = 1 - w[1] - w[2];
}

MovingTriangleRoots moving_triangle_roots(const MovingTriangleCase& m) {
  MovingTriangleRoots out;
  const double f0 = volume_at(m, 0), fa = volume_at(m, 1.0 / 3), fb = volume_at(m, 2.0 / 3), f1 = volume_at(m, 1);
  // Lagrange interpolation through s = 0, 1/3, 2/3, 1 -> monomial coefficients
  const double c0 = f0;
  const double c1 = (-11 * f0 + 18 * fa - 9 * fb + 2 * f1) / 2;
  const double c2 = (18 * f0 - 45 * fa + 36 * fb - 9 * f1) / 2;
  const double c3 = (-9 * f0 + 27 * fa - 27 * fb + 9 * f1) / 2;
  out.c = {c0, c1, c2, c3};
  const V3 dq = sub(m.d, m.dx[0]);
  out.scale = (len(m.x[0]) + len(dq)) * (len(sub(m.x[1], m.x[0])) + len(sub(m.dx[1], m.dx[0]))) *
              (len(sub(m.x[2], m.x[0])) + len(sub(m.dx[2], m.dx[0])));
  auto slope = [&](double s) { return c1 + s * (2 * c2 + 3 * c3 * s); };
  for (double s : cubic_roots(c0, c1, c2, c3)) {
    // Newton polish on f itself; a step that does not reduce |f| (a near-double root) is refused
    double fs = volume_at(m, s);
    for (int it = 0; it < 4 && fs != 0; ++it) {
      const double df = slope(s);
      if (df == 0) break;
      const double next = s - fs / df, fn = volume_at(m, next);
      if (!(std::fabs(fn) <= std::fabs(fs))) break;
      s = next;
      fs = fn;
    }
    CoplanarRoot r;
    r.s = s;
    r.slope = slope(s);
    moving_triangle_barycentric(m, s, r.w, r.n);
    r.cond_s = r.slope != 0 ? out.scale / std::fabs(r.slope) : std::numeric_limits<double>::infinity();
    weight_sensitivity(m, s, r.cond_w, r.dw_ds);
    out.roots.push_back(r);
  }
  std::sort(out.roots.begin(), out.roots.end(), [](const CoplanarRoot& a, const CoplanarRoot& b) { return a.s < b.s; });
  // f' = c1 + 2 c2 s + 3 c3 s^2
  for (double s : cubic_roots(c1, 2 * c2, 3 * c3, 0)) {
    if (s < 0 || s > 1) continue;
    MovingTriangleRoots::Critical c;
    c.s = s;
    c.f = c0 + s * (c1 + s * (c2 + s * c3));
    c.curvature = 2 * c2 + 6 * c3 * s;
    std::array<double, 3> n;
    moving_triangle_barycentric(m, s, c.w, n);
    weight_sensitivity(m, s, c.cond_w, c.dw_ds);
    out.critical.push_back(c);
  }
  return out;
}

TriangleCrossing earliest_crossing_reference(const MovingTriangleCase& m, double bary_tol, const CrossingAmbiguity& amb) {
  TriangleCrossing out;
  const MovingTriangleRoots R = moving_triangle_roots(m);
  out.f0 = R.c[0];
  if (out.f0 == 0) return out;
  // the side the particle starts on is uncertain in the other arithmetic
  if (std::fabs(out.f0) <= amb.rel_error * R.scale) out.ambiguous = true;
  auto band_s = [&](const CoplanarRoot& r) { return amb.band + amb.rel_error * r.cond_s; };
  const auto& roots = R.roots;
  for (size_t k = 1; k < roots.size(); ++k) {
    const double b = std::max(band_s(roots[k]), band_s(roots[k - 1]));
    if (roots[k].s - roots[k - 1].s < b && roots[k].s > -b && roots[k - 1].s < 1 + b) out.ambiguous = true;
  }
  double before = 0;  // the previous root in (0, s)
  for (const CoplanarRoot& r : roots) {
    const double side = before > 0 ? volume_at(m, 0.5 * (before + r.s)) : R.c[0];
    if (r.s > 0) before = r.s;
    // a crossing right at the start or the end of the segment (a root just below 0 is the
    // triangle the particle was pushed off: it moves away, no tie)
    const double b = band_s(r);
    if ((r.s > 0 && r.s < b) || std::fabs(r.s - 1) < b) out.ambiguous = true;
    if (r.s <= 0 || r.s > 1) continue;
    const double wmin = std::min({r.w[0], r.w[1], r.w[2]});
    if (std::fabs(wmin + bary_tol) < amb.band + amb.rel_error * (r.cond_w + r.dw_ds * r.cond_s)) out.ambiguous = true;
    if (!(wmin >= -bary_tol)) continue;  // NaN weights (a degenerate triangle): no crossing
    out.hit = true;
    out.f0 = side != 0 ? side : R.c[0];
    out.s = r.s;
    out.w = r.w;
    out.n = r.n;
    out.root = r;
    out.point = scale(r.s, m.d);
    for (int k = 0; k < 3; ++k) out.wall_displacement = add(out.wall_displacement, scale(r.w[k], m.dx[k]));
    break;
  }
  // a tangency before the crossing, on the triangle: its pair of roots (real or complex, ~2
  // sqrt(2 |f| / |f''|) apart) may be a pair of crossings in the other arithmetic
  for (const auto& c : R.critical) {
    const double f_err = amb.rel_error * R.scale;
    if (!(std::fabs(c.f) < std::fabs(c.curvature) * amb.band * amb.band + f_err)) continue;
    const double half_gap = std::sqrt(2 * (std::fabs(c.f) + f_err) / std::fabs(c.curvature)) + amb.band;
    if (c.s - half_gap > out.s) continue;
    const double wmin = std::min({c.w[0], c.w[1], c.w[2]});
    if (wmin >= -bary_tol - amb.band - amb.rel_error * c.cond_w - c.dw_ds * half_gap) out.ambiguous = true;
  }
  return out;
}
}  // namespace mpcflow::reference
