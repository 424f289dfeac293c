// Reference point-in-mesh labels (winding number) and leak repair, brute force over all
// triangles, double precision.
#include <algorithm>
#include <cmath>
#include "src/reference/coupling_reference.hpp"
#include "src/reference/vector_ops.hpp"

namespace mpcflow::reference {
namespace {
using namespace vec;
double len(const V3& a) { return std::sqrt(dot(a, a)); }

struct Geometry {
  const SurfaceSpec& s;
  double L[3];
  // Triangle t's vertices relative to p: vertex a in the image nearest p, b and c nearest a.
  std::array<V3, 3> around(int t, const V3& p) const {
    std::array<V3, 3> v;
    const V3& A = s.x1[s.tri[t][0]];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) {
        const double a = A[c] - p[c], rel = s.x1[s.tri[t][k]][c] - A[c];
        v[k][c] = a - L[c] * std::floor(a / L[c] + 0.5) + rel - L[c] * std::floor(rel / L[c] + 0.5);
      }
    return v;
  }
  int label(const V3& p) const {
    int nm = 0;
    for (int m : s.membrane) nm = std::max(nm, m + 1);
    std::vector<double> omega(nm, 0.0);
    for (size_t t = 0; t < s.tri.size(); ++t) {
      const auto v = around(int(t), p);
      const double la = len(v[0]), lb = len(v[1]), lc = len(v[2]);
      const double num = dot(v[0], cross(v[1], v[2]));
      const double den = la * lb * lc + dot(v[0], v[1]) * lc + dot(v[1], v[2]) * la + dot(v[2], v[0]) * lb;
      omega[s.membrane[t]] += 2 * std::atan2(num, den);
    }
    for (int m = 0; m < nm; ++m)
      if (omega[m] / (4 * M_PI) > 0.5) return m;
    return -1;
  }
};

// Nearest point of segment [a, b] to the origin.
V3 nearest_on_segment(const V3& a, const V3& b) {
  const V3 ab = sub(b, a);
  const double t = std::clamp(-dot(a, ab) / dot(ab, ab), 0.0, 1.0);
  return add(a, scale(t, ab));
}
// Nearest point of the triangle to the origin.
V3 nearest_on_triangle(const std::array<V3, 3>& v) {
  const V3 n = cross(sub(v[1], v[0]), sub(v[2], v[0]));
  const V3 foot = scale(dot(v[0], n) / dot(n, n), n);
  bool inside = true;
  for (int k = 0; k < 3; ++k)
    inside = inside && dot(cross(sub(v[(k + 1) % 3], v[k]), sub(foot, v[k])), n) >= 0;
  if (inside) return foot;
  V3 best = nearest_on_segment(v[0], v[1]);
  for (int k = 1; k < 3; ++k) {
    const V3 q = nearest_on_segment(v[k], v[(k + 1) % 3]);
    if (dot(q, q) < dot(best, best)) best = q;
  }
  return best;
}
}  // namespace

template <class Real>
std::vector<int> label_reference(const std::vector<std::array<Real, 3>>& r, const SurfaceSpec& surface,
                                 const BoxSpec<Real>& box) {
  const Geometry g{surface, {double(box.a) * box.nx, double(box.a) * box.ny, double(box.a) * box.nz}};
  std::vector<int> out(r.size());
  for (size_t i = 0; i < r.size(); ++i) out[i] = g.label({double(r[i][0]), double(r[i][1]), double(r[i][2])});
  return out;
}

template <class Real>
LeakCountReference check_leaks_reference(Particles<Real>& p, std::vector<int>& label, const SurfaceSpec& surface,
                                         const BoxSpec<Real>& box, double push) {
  const Geometry g{surface, {double(box.a) * box.nx, double(box.a) * box.ny, double(box.a) * box.nz}};
  LeakCountReference out;
  for (size_t i = 0; i < p.r.size(); ++i) {
    const V3 pos{double(p.r[i][0]), double(p.r[i][1]), double(p.r[i][2])};
    const int side = g.label(pos);
    if (side == label[i]) continue;
    ++out.wrong;
    const int m = label[i] >= 0 ? label[i] : side;
    double best = 1e300;
    V3 q_best{0, 0, 0}, n_best{0, 0, 0};
    for (size_t t = 0; t < surface.tri.size(); ++t) {
      if (surface.membrane[t] != m) continue;
      const auto v = g.around(int(t), pos);
      const V3 q = nearest_on_triangle(v);
      if (dot(q, q) < best) {
        best = dot(q, q);
        q_best = q;
        n_best = cross(sub(v[1], v[0]), sub(v[2], v[0]));
      }
    }
    const double out_sign = label[i] == m ? -push : push;
    V3 moved = add(add(pos, q_best), scale(out_sign / len(n_best), n_best));
    if (g.label(moved) == label[i]) {
      for (int c = 0; c < 3; ++c) {
        if (moved[c] >= g.L[c]) moved[c] -= g.L[c];
        if (moved[c] < 0) moved[c] += g.L[c];
        p.r[i][c] = Real(moved[c]);
      }
      ++out.restored;
    } else {
      label[i] = side;
    }
  }
  return out;
}

template std::vector<int> label_reference<float>(const std::vector<std::array<float, 3>>&, const SurfaceSpec&,
                                                 const BoxSpec<float>&);
template std::vector<int> label_reference<double>(const std::vector<std::array<double, 3>>&, const SurfaceSpec&,
                                                  const BoxSpec<double>&);
template LeakCountReference check_leaks_reference<float>(Particles<float>&, std::vector<int>&, const SurfaceSpec&,
                                                         const BoxSpec<float>&, double);
template LeakCountReference check_leaks_reference<double>(Particles<double>&, std::vector<int>&, const SurfaceSpec&,
                                                          const BoxSpec<double>&, double);
}  // namespace mpcflow::reference
