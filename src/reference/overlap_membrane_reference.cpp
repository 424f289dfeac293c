// Serial twin of the overlapped stream's reach classification (kernels/coupling/overlap_membrane.hpp):
// plain loops in double, the path box written out as in MembraneBounce::query_box.
#include <algorithm>
#include <cmath>
#include "src/reference/coupling_reference.hpp"

namespace mpcflow::reference {
template <class Real>
ReachClass reach_reference(const Particles<Real>& p, const WallSpec<Real>& wall, const BoxSpec<Real>& box,
                           const SurfaceSpec& surface, const std::vector<int>& vertex_offset, double max_move,
                           double margin, double h, double g, double tie) {
  const double L[3] = {double(box.a) * box.nx, double(box.a) * box.ny, double(box.a) * box.nz};
  const int nm = int(vertex_offset.size()) - 1;
  std::vector<std::array<double, 3>> centre(nm), half(nm);
  for (int m = 0; m < nm; ++m)
    for (int d = 0; d < 3; ++d) {
      double lo = surface.x0[vertex_offset[m]][d], hi = lo;
      for (int i = vertex_offset[m]; i < vertex_offset[m + 1]; ++i) {
        lo = std::min(lo, surface.x0[i][d]);
        hi = std::max(hi, surface.x0[i][d]);
      }
      centre[m][d] = 0.5 * (lo + hi);
      half[m][d] = 0.5 * (hi - lo) + max_move + margin;
    }
  ReachClass out;
  out.in_reach.assign(p.r.size(), 0);
  out.ambiguous.assign(p.r.size(), 0);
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
    for (int m = 0; m < nm; ++m) {
      bool in = true, near_face = false;
      for (int d = 0; d < 3; ++d) {
        const double gap = std::fabs(std::remainder(c[d] - centre[m][d], L[d])) - (half[m][d] + q[d]);
        in = in && gap <= 0;
        near_face = near_face || std::fabs(gap) < tie;
      }
      out.in_reach[i] |= in;
      out.ambiguous[i] |= near_face;
    }
  }
  return out;
}

template ReachClass reach_reference<float>(const Particles<float>&, const WallSpec<float>&, const BoxSpec<float>&,
                                           const SurfaceSpec&, const std::vector<int>&, double, double, double, double,
                                           double);
template ReachClass reach_reference<double>(const Particles<double>&, const WallSpec<double>&, const BoxSpec<double>&,
                                            const SurfaceSpec&, const std::vector<int>&, double, double, double, double,
                                            double);
}  // namespace mpcflow::reference
