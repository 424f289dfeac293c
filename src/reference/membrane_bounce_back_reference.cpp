// Reference bounce-back on moving triangles: every particle against every triangle. The
// particle flies its chord r + s d over the rest of the step; vertex i moves linearly from x0
// to x1; the coplanarity volume (p - a).((b - a) x (c - a)) is a cubic in s, its real roots in
// (0, 1] come from the closed form (trigonometric for three roots, Cardano for one, quadratic and
// linear forms when the leading coefficients vanish), each polished by Newton steps; the first
// root whose point is inside the triangle is the crossing, and the particle is put back on the
// side f has just before that root (midway from the previous root), which is not the side at
// s = 0 when the path crossed the plane outside the triangle first. Walls as in stream_reference.
#include <algorithm>
#include <cmath>
#include "src/reference/coupling_reference.hpp"
#include "src/reference/vector_ops.hpp"
#include "src/reference/wall_reference.hpp"

namespace mpcflow::reference {
namespace {
using namespace vec;
double nearest_image(double x, double L) { return x - L * std::floor(x / L + 0.5); }

// Real roots of c3 s^3 + c2 s^2 + c1 s + c0, unsorted.
std::vector<double> cubic_roots(double c0, double c1, double c2, double c3) {
  std::vector<double> r;
  const double scale = std::fabs(c0) + std::fabs(c1) + std::fabs(c2) + std::fabs(c3);
  if (scale == 0) return r;
  if (std::fabs(c3) < 1e-12 * scale) {
    if (std::fabs(c2) < 1e-12 * scale) {
      if (c1 != 0) r.push_back(-c0 / c1);
      return r;
    }
    const double disc = c1 * c1 - 4 * c2 * c0;
    if (disc < 0) return r;
    const double q = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
    r.push_back(q / c2);
    if (q != 0) r.push_back(c0 / q);
    return r;
  }
  const double A = c2 / c3, B = c1 / c3, C = c0 / c3;
  const double Q = (A * A - 3 * B) / 9, R = (2 * A * A * A - 9 * A * B + 27 * C) / 54;
  if (R * R < Q * Q * Q) {
    const double theta = std::acos(R / std::sqrt(Q * Q * Q));
    for (int k = 0; k < 3; ++k) r.push_back(-2 * std::sqrt(Q) * std::cos((theta + 2 * M_PI * k) / 3) - A / 3);
  } else {
    const double a = -std::copysign(std::cbrt(std::fabs(R) + std::sqrt(R * R - Q * Q * Q)), R);
    r.push_back(a + (a != 0 ? Q / a : 0) - A / 3);
  }
  return r;
}

struct Crossing {
  double s = 2;
  int tri = -1;
  double w[3] = {0, 0, 0};
  V3 n{0, 0, 0};
  double f0 = 0;
};
}  // namespace

template <class Real>
BounceCount bounce_back_reference(Particles<Real>& p, const WallSpec<Real>& wall, const BoxSpec<Real>& box,
                                  const SurfaceSpec& surf, std::vector<std::array<double, 3>>& vertex_v,
                                  const BounceSpec& spec) {
  const double L[3] = {double(box.a) * box.nx, double(box.a) * box.ny, double(box.a) * box.nz};
  const Real h = Real(spec.h), g = Real(spec.g);
  const double amb = spec.ambiguity;
  BounceCount out;
  out.ambiguous.assign(p.r.size(), 0);
  struct Hit { int tri; double w[3]; V3 J; };
  std::vector<Hit> hits;
  for (size_t i = 0; i < p.r.size(); ++i) {
    std::array<Real, 3> r = p.r[i], u = p.v[i];
    Real t0 = 0;
    int n_hit = 0, n_wall = 0;
    for (;;) {
      const Real left = h - t0;
      if (!(left > 0)) break;
      const std::array<Real, 3> d{u[0] * left, u[1] * left, (u[2] + Real(0.5) * g * left) * left};
      const std::array<Real, 3> end{r[0] + d[0], r[1] + d[1], r[2] + d[2]};
      Real t_wall = left + 1;
      if (wall.kind != WallKind::none && !wall_inside(wall, end)) t_wall = wall_hit_time(wall, r, u);
      const V3 rd{double(r[0]), double(r[1]), double(r[2])}, dd{double(d[0]), double(d[1]), double(d[2])};
      Crossing best;
      std::vector<double> all_s;
      for (size_t t = 0; t < surf.tri.size(); ++t) {
        // vertex offsets from the particle, one periodic image (a nearest the particle, b, c nearest a)
        V3 v0[3], v1[3];
        const V3& A0 = surf.x0[surf.tri[t][0]];
        for (int k = 0; k < 3; ++k) {
          const V3& P0 = surf.x0[surf.tri[t][k]];
          const V3& P1 = surf.x1[surf.tri[t][k]];
          for (int c = 0; c < 3; ++c) {
            const double a_rel = nearest_image(A0[c] - rd[c], L[c]);
            v0[k][c] = a_rel + nearest_image(P0[c] - A0[c], L[c]);
            v1[k][c] = a_rel + nearest_image(P1[c] - A0[c], L[c]);
          }
        }
        // the path and the swept triangle must share their boxes (a shortcut, not a search structure)
        bool apart = false;
        for (int c = 0; c < 3; ++c) {
          const double lo = std::min({v0[0][c], v0[1][c], v0[2][c], v1[0][c], v1[1][c], v1[2][c]});
          const double hi = std::max({v0[0][c], v0[1][c], v0[2][c], v1[0][c], v1[1][c], v1[2][c]});
          apart = apart || lo > std::max(0.0, dd[c]) || hi < std::min(0.0, dd[c]);
        }
        if (apart) continue;
        const double frac = double(t0) / double(h);
        V3 a[3], da[3];
        for (int k = 0; k < 3; ++k) {
          a[k] = add(v0[k], scale(frac, sub(v1[k], v0[k])));
          da[k] = sub(v1[k], a[k]);
        }
        // f(s) = (s d - a(s)) . (e1(s) x e2(s)), expanded by sampling it at four points (exact for a cubic)
        auto f = [&](double s) {
          const V3 as = add(a[0], scale(s, da[0]));
          const V3 e1 = sub(add(a[1], scale(s, da[1])), as), e2 = sub(add(a[2], scale(s, da[2])), as);
          return dot(sub(scale(s, dd), as), cross(e1, e2));
        };
        const double f0 = f(0), fa = f(1.0 / 3), fb = f(2.0 / 3), f1 = f(1);
        // Lagrange interpolation through s = 0, 1/3, 2/3, 1 -> monomial coefficients
        const double c0 = f0;
        const double c1 = (-11 * f0 + 18 * fa - 9 * fb + 2 * f1) / 2;
        const double c2 = (18 * f0 - 45 * fa + 36 * fb - 9 * f1) / 2;
        const double c3 = (-9 * f0 + 27 * fa - 27 * fb + 9 * f1) / 2;
        if (f0 == 0) continue;
        std::vector<double> roots = cubic_roots(c0, c1, c2, c3);
        for (double& s : roots)
          for (int it = 0; it < 4; ++it) {
            const double df = c1 + s * (2 * c2 + 3 * c3 * s);
            if (df != 0) s -= f(s) / df;
          }
        std::sort(roots.begin(), roots.end());
        for (size_t k = 1; k < roots.size(); ++k)
          if (roots[k] - roots[k - 1] < amb && roots[k] > -amb && roots[k - 1] < 1 + amb) out.ambiguous[i] = 1;
        double before = 0;  // the previous root in (0, s): the side the particle came from is f's between
        for (double s : roots) {
          const double side = before > 0 ? f(0.5 * (before + s)) : f0;
          if (s > 0) before = s;
          // a crossing right at the start or the end of the segment (a root just below 0 is the
          // triangle the particle was pushed off: it moves away, no tie)
          if ((s > 0 && s < amb) || std::fabs(s - 1) < amb) out.ambiguous[i] = 1;
          if (s <= 0 || s > 1) continue;
          const V3 as = add(a[0], scale(s, da[0]));
          const V3 e1 = sub(add(a[1], scale(s, da[1])), as), e2 = sub(add(a[2], scale(s, da[2])), as);
          const V3 q = sub(scale(s, dd), as), n = cross(e1, e2);
          double w[3];
          w[1] = dot(cross(q, e2), n) / dot(n, n);
          w[2] = dot(cross(e1, q), n) / dot(n, n);
          w[0] = 1 - w[1] - w[2];
          const double wmin = std::min({w[0], w[1], w[2]});
          if (std::fabs(wmin + spec.bary_tol) < amb) out.ambiguous[i] = 1;
          if (wmin < -spec.bary_tol) continue;
          all_s.push_back(s);
          if (s < best.s) {
            best.s = s;
            best.tri = int(t);
            for (int k = 0; k < 3; ++k) best.w[k] = w[k];
            best.n = n;
            best.f0 = side != 0 ? side : f0;
          }
          break;
        }
      }
      for (double s : all_s)
        if (s != best.s && std::fabs(s - best.s) < amb) out.ambiguous[i] = 1;
      const double t_hit = best.s * double(left);
      if (best.tri >= 0 && std::fabs(t_hit - double(t_wall)) < amb * double(h)) out.ambiguous[i] = 1;
      if (best.tri < 0 || double(t_wall) <= t_hit) {
        const Real t = t_wall >= left ? left : t_wall;
        r[0] += u[0] * t;
        r[1] += u[1] * t;
        r[2] += (u[2] + Real(0.5) * g * t) * t;
        u[2] += g * t;
        if (t_wall >= left) break;
        for (auto& c : u) c = -c;
        t0 += t_wall;
        if (++n_wall == 64) break;
        continue;
      }
      V3 uw{0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        const int vtx = surf.tri[best.tri][k];
        V3 disp;
        for (int c = 0; c < 3; ++c) disp[c] = nearest_image(surf.x1[vtx][c] - surf.x0[vtx][c], L[c]);
        uw = add(uw, scale(best.w[k] / spec.h, disp));
      }
      const V3 uh{double(u[0]), double(u[1]), double(u[2]) + spec.g * t_hit};
      const V3 un = sub(scale(2, uw), uh);
      const double side = best.f0 > 0 ? spec.push : -spec.push;
      const V3 rn = add(add(rd, scale(best.s, dd)), scale(side / std::sqrt(dot(best.n, best.n)), best.n));
      Hit hit{best.tri, {best.w[0], best.w[1], best.w[2]}, scale(spec.mass, sub(uh, un))};
      hits.push_back(hit);
      for (int c = 0; c < 3; ++c) {
        r[c] = Real(rn[c]);
        u[c] = Real(un[c]);
      }
      t0 = Real(double(t0) + t_hit);
      ++out.hits;
      if (++n_hit == 2) ++out.multi;
      if (n_hit == spec.max_hits) {  // trapped: rides with the triangle's point for the rest of the step
        ++out.capped;
        for (int c = 0; c < 3; ++c) r[c] = Real(double(r[c]) + (spec.h - double(t0)) * uw[c]);
        break;
      }
    }
    for (int c = 0; c < 3; ++c) {
      const Real Lc = Real(L[c]);
      if (r[c] >= Lc) r[c] -= Lc;
      if (r[c] < 0) r[c] += Lc;
    }
    p.r[i] = r;
    p.v[i] = u;
  }
  for (const Hit& hit : hits)
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) vertex_v[surf.tri[hit.tri][k]][c] += hit.w[k] * hit.J[c] / spec.vertex_mass;
  return out;
}

template BounceCount bounce_back_reference<float>(Particles<float>&, const WallSpec<float>&, const BoxSpec<float>&,
                                                  const SurfaceSpec&, std::vector<std::array<double, 3>>&,
                                                  const BounceSpec&);
template BounceCount bounce_back_reference<double>(Particles<double>&, const WallSpec<double>&, const BoxSpec<double>&,
                                                   const SurfaceSpec&, std::vector<std::array<double, 3>>&,
                                                   const BounceSpec&);
}  // namespace mpcflow::reference
