// Reference streaming: exact ballistic flight under gravity along z; a path that leaves the
// fluid is cut at the wall (time from the quadratic |r_perp + v_perp t| = R, or the plane),
// the velocity reversed there and the flight continued for the rest of the step.
#include <cmath>
#include "src/reference/solvent_reference.hpp"

namespace mpcflow::reference {
namespace {
template <class Real> bool is_inside(const WallSpec<Real>& w, const std::array<Real, 3>& r) {
  if (w.kind == WallKind::cylinder)
    return (r[0] - w.cx) * (r[0] - w.cx) + (r[1] - w.cy) * (r[1] - w.cy) < w.radius * w.radius;
  if (w.kind == WallKind::slit) return r[1] > w.y_lo && r[1] < w.y_hi;
  return true;
}

// Earliest t >= 0 at which the straight transverse path meets the wall; infinity if never.
template <class Real> Real hit_time(const WallSpec<Real>& w, const std::array<Real, 3>& r, const std::array<Real, 3>& v) {
  const Real never = Real(INFINITY);
  if (w.kind == WallKind::slit) {
    if (v[1] > 0) return std::max((w.y_hi - r[1]) / v[1], Real(0));
    if (v[1] < 0) return std::max((w.y_lo - r[1]) / v[1], Real(0));
    return never;
  }
  const Real px = r[0] - w.cx, py = r[1] - w.cy;
  const Real qa = v[0] * v[0] + v[1] * v[1];
  if (qa == 0) return never;
  const Real qb = 2 * (px * v[0] + py * v[1]);
  const Real qc = px * px + py * py - w.radius * w.radius;
  const Real root = std::sqrt(std::max(qb * qb - 4 * qa * qc, Real(0)));
  // the larger root is the exit point of a particle inside; written without cancellation
  const Real t = qb > 0 ? (-2 * qc) / (qb + root) : (root - qb) / (2 * qa);
  return std::max(t, Real(0));
}

template <class Real> void flight(std::array<Real, 3>& r, std::array<Real, 3>& v, Real t, Real g) {
  r[0] += v[0] * t;
  r[1] += v[1] * t;
  r[2] += (v[2] + Real(0.5) * g * t) * t;
  v[2] += g * t;
}

template <class Real> Real periodic(Real x, Real L) {
  if (x >= L) x -= L;
  if (x < 0) x += L;
  return x;
}
}  // namespace

template <class Real>
int stream_reference(Particles<Real>& p, const WallSpec<Real>& wall, const BoxSpec<Real>& box, Real h, Real g) {
  const Real L[3] = {box.a * box.nx, box.a * box.ny, box.a * box.nz};
  const Real tol = sizeof(Real) == 4 ? Real(1e-5) : Real(1e-12);
  int outside = 0;
  for (size_t i = 0; i < p.r.size(); ++i) {
    std::array<Real, 3> r = p.r[i], v = p.v[i];
    std::array<Real, 3> r_free = r, v_free = v;
    flight(r_free, v_free, h, g);
    if (wall.kind == WallKind::none || is_inside(wall, r_free)) {
      r = r_free;
      v = v_free;
    } else {
      // at most 64 bounces; a particle still bouncing then waits on the wall for the rest of the step
      Real remaining = h;
      for (int k = 0; k < 64 && remaining > 0; ++k) {
        const Real t = hit_time(wall, r, v);
        const bool hits = t < remaining;
        flight(r, v, hits ? t : remaining, g);
        if (!hits) break;
        for (auto& c : v) c = -c;
        remaining -= t;
      }
    }
    if (wall.kind == WallKind::cylinder) {
      const Real d2 = (r[0] - wall.cx) * (r[0] - wall.cx) + (r[1] - wall.cy) * (r[1] - wall.cy);
      if (d2 > wall.radius * wall.radius * (1 + tol)) ++outside;
    } else if (wall.kind == WallKind::slit) {
      const Real band = tol * (std::fabs(wall.y_lo) + std::fabs(wall.y_hi));
      if (r[1] < wall.y_lo - band || r[1] > wall.y_hi + band) ++outside;
    }
    for (int d = 0; d < 3; ++d) r[d] = periodic(r[d], L[d]);
    p.r[i] = r;
    p.v[i] = v;
  }
  return outside;
}

template int stream_reference<float>(Particles<float>&, const WallSpec<float>&, const BoxSpec<float>&, float, float);
template int stream_reference<double>(Particles<double>&, const WallSpec<double>&, const BoxSpec<double>&, double, double);
}  // namespace mpcflow::reference
