// Serial twin of the overlapped stream's reach classification (kernels/coupling/overlap_membrane.hpp):
// plain loops in double over every particle and triangle, the path box written out as in
// MembraneBounce::query_box.
#include <algorithm>
#include <cmath>
#include "src/reference/coupling_reference.hpp"

namespace mpcflow::reference {
template <class Real>
ReachClass reach_reference(const Particles<Real>& p, const WallSpec<Real>& wall, const BoxSpec<Real>& box,
                           const SurfaceSpec& surface, double widen, double loose, double h, double g, double tie) {
  const double L[3] = {double(box.a) * box.nx, double(box.a) * box.ny, double(box.a) * box.nz};
  const size_t nt = surface.tri.size();
  // each triangle's box at x0 (its vertices in the image of its first)
  std::vector<std::array<double, 3>> centre(nt), half(nt);
  for (size_t t = 0; t < nt; ++t)
    for (int d = 0; d < 3; ++d) {
      const double o = surface.x0[surface.tri[t][0]][d];
      double lo = 0, hi = 0;
      for (int k = 1; k < 3; ++k) {
        const double x = std::remainder(surface.x0[surface.tri[t][k]][d] - o, L[d]);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      centre[t][d] = o + 0.5 * (lo + hi);
      half[t][d] = 0.5 * (hi - lo);
    }
  ReachClass out;
  out.in_reach.assign(p.r.size(), 0);
  out.loose.assign(p.r.size(), 0);
  for (size_t i = 0; i < p.r.size(); ++i) {
    double r[3], u[3], dr[3];
    for (int d = 0; d < 3; ++d) {
      r[d] = double(p.r[i][d]);
      u[d] = double(p.v[i][d]);
      dr[d] = u[d] * h;
    }
    dr[2] = (u[2] + 0.5 * g * h) * h;
    double c[3], q[3];  // the path box: the chord's box, or a ball's around r if the chord leaves the wall
    bool leaves = false;
    if (wall.kind == WallKind::cylinder) {
      const double x = r[0] + dr[0] - double(wall.cx), y = r[1] + dr[1] - double(wall.cy);
      leaves = !(x * x + y * y < double(wall.radius) * double(wall.radius));
    }
    const double reach = (std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) + std::fabs(g) * h) * h;
    for (int d = 0; d < 3; ++d) {
      c[d] = leaves ? r[d] : r[d] + 0.5 * dr[d];
      q[d] = leaves ? reach : 0.5 * std::fabs(dr[d]);
    }
    for (size_t t = 0; t < nt; ++t) {
      bool in = true, in_loose = true;
      for (int d = 0; d < 3; ++d) {
        const double gap = std::fabs(std::remainder(c[d] - centre[t][d], L[d])) - (half[t][d] + q[d]);
        in = in && gap <= widen - tie;
        in_loose = in_loose && gap <= loose + tie;
      }
      out.in_reach[i] |= in;
      out.loose[i] |= in_loose;
    }
  }
  return out;
}

template ReachClass reach_reference<float>(const Particles<float>&, const WallSpec<float>&, const BoxSpec<float>&,
                                           const SurfaceSpec&, double, double, double, double, double);
template ReachClass reach_reference<double>(const Particles<double>&, const WallSpec<double>&, const BoxSpec<double>&,
                                            const SurfaceSpec&, double, double, double, double, double);
}  // namespace mpcflow::reference
