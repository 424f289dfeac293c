// Reference streaming: exact ballistic flight under gravity along z; a path that leaves the
// fluid is cut at the wall (time from the quadratic |r_perp + v_perp t| = R, or the plane),
// the velocity reversed there and the flight continued for the rest of the step.
#include <cmath>
#include "src/reference/wall_reference.hpp"

namespace mpcflow::reference {
namespace {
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
    if (wall.kind == WallKind::none || wall_inside(wall, r_free)) {
      r = r_free;
      v = v_free;
    } else {
      // at most 64 bounces; a particle still bouncing then waits on the wall for the rest of the step
      Real remaining = h;
      for (int k = 0; k < 64 && remaining > 0; ++k) {
        const Real t = wall_hit_time(wall, r, v);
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
