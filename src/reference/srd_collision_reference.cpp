// Reference SRD collision, cell by cell: real-particle mean u; with a wall, cut cells holding
// fewer than `fill` particles get fill - n resting virtual particles whose total momentum is
// Gaussian with variance (fill - n) kT per component; v_cm over real + virtual; rotation by
// the matrix R(n, alpha) = cos a I + (1 - cos a) n n^T + sin a [n]_x about a random axis; with
// the thermostat, the relative kinetic energy about the real mean is rescaled to a Gamma(3(n-1)/2,
// kT) draw (Marsaglia–Tsang with the same random stream as the kernel). Mirror mode: the
// virtual particles are first the images (-v) of the fill - n real particles nearest the wall.
// With further members (membrane vertices, vertex_collision_reference.cpp) the means are
// mass-weighted.
#include <algorithm>
#include <cmath>
#include "src/reference/random_reference.hpp"
#include "src/reference/wall_reference.hpp"

namespace mpcflow::reference {
namespace {
using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 rotation_matrix(const std::array<double, 3>& n, double alpha) {
  const double c = std::cos(alpha), s = std::sin(alpha);
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = (i == j ? c : 0.0) + (1 - c) * n[i] * n[j];
  m[0][1] -= s * n[2]; m[0][2] += s * n[1];
  m[1][0] += s * n[2]; m[1][2] -= s * n[0];
  m[2][0] -= s * n[1]; m[2][1] += s * n[0];
  return m;
}

double gamma_draw(double shape, RandomStream& rng) {
  const double d = shape - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
  while (true) {
    const double z = rng.normal();
    const double t = 1.0 + c * z;
    if (t <= 0) continue;
    const double v = t * t * t;
    if (std::log(rng.uniform()) < 0.5 * z * z + d - d * v + d * std::log(v)) return d * v;
  }
}

// The collision of every cell; `extra` (may be null): further members, mass-weighted means,
// rotated and rescaled like the solvent.
template <class Real>
void collide(Particles<Real>& p, const std::vector<std::vector<int>>& members, std::array<Real, 3> shift,
             const BoxSpec<Real>& box, const WallSpec<Real>& wall, const CollisionSpec& spec,
             const ExtraCellMembers<Real>* extra) {
  static const std::vector<int> none;
  const double vmass = extra ? extra->mass : 0.0;
  for (size_t c = 0; c < members.size(); ++c) {
    const auto& list = members[c];
    const auto& vlist = extra ? extra->members[c] : none;
    const int n = int(list.size()), n_all = n + int(vlist.size());
    if (n_all == 0) continue;
    std::array<double, 3> total{0, 0, 0};
    for (int i : list)
      for (int d = 0; d < 3; ++d) total[d] += p.v[i][d];
    double real_mass = n;
    for (int j : vlist) {
      for (int d = 0; d < 3; ++d) total[d] += vmass * extra->v[j][d];
      real_mass += vmass;
    }
    std::array<double, 3> u;
    for (int d = 0; d < 3; ++d) u[d] = total[d] / real_mass;
    double mass = real_mass;
    const int ix = int(c) % box.nx, iy = (int(c) / box.nx) % box.ny, iz = int(c) / (box.nx * box.ny);
    const std::array<double, 3> lo{ix * double(box.a) + shift[0], iy * double(box.a) + shift[1],
                                   iz * double(box.a) + shift[2]};
    if (wall.kind != WallKind::none && n < spec.fill && wall_cuts_cell(wall, lo, double(box.a))) {
      int resting = spec.fill - n;
      if (spec.mirror) {
        std::vector<std::pair<Real, int>> by_depth;
        for (int i : list) by_depth.push_back({Real(wall_depth(wall, p.r[i])), i});
        std::sort(by_depth.begin(), by_depth.end());
        const int images = std::min(n, spec.fill - n);
        for (int k = 0; k < images; ++k)
          for (int d = 0; d < 3; ++d) total[d] -= p.v[by_depth[k].second][d];
        resting -= images;
      }
      RandomStream vr(spec.seed, 6u /* virtual_particles */, spec.step, uint32_t(c));
      const double sd = std::sqrt(resting * spec.kT);
      for (int d = 0; d < 3; ++d) total[d] += sd * vr.normal();
      mass = real_mass + (spec.fill - n);
    } else if (n_all == 1) {
      continue;  // a lone particle in the bulk collides with nothing
    }
    std::array<double, 3> vcm;
    for (int d = 0; d < 3; ++d) vcm[d] = total[d] / mass;
    RandomStream ar(spec.seed, 4u /* collision: axis, then thermostat */, spec.step, uint32_t(c));
    const Mat3 R = rotation_matrix(ar.unit_vector(), spec.alpha);
    double scale = 1.0;
    if (spec.thermostat && n_all >= 2) {
      double e = 0;
      for (int i : list)
        for (int d = 0; d < 3; ++d) e += 0.5 * (p.v[i][d] - u[d]) * (p.v[i][d] - u[d]);
      for (int j : vlist)
        for (int d = 0; d < 3; ++d) e += 0.5 * vmass * (extra->v[j][d] - u[d]) * (extra->v[j][d] - u[d]);
      // 3(n_all - 1) quadratic degrees of freedom whatever the masses
      const double target = spec.kT * gamma_draw(1.5 * (n_all - 1), ar);
      if (e > 0) scale = std::sqrt(target / e);
    }
    // new real mean: vcm + R (u - vcm); new velocity: that + scale R (v - u)
    std::array<double, 3> mean_after;
    for (int a = 0; a < 3; ++a) {
      mean_after[a] = vcm[a];
      for (int b = 0; b < 3; ++b) mean_after[a] += R[a][b] * (u[b] - vcm[b]);
    }
    auto update = [&](std::array<Real, 3>& w) {
      std::array<double, 3> rel;
      for (int d = 0; d < 3; ++d) rel[d] = w[d] - u[d];
      for (int a = 0; a < 3; ++a) {
        double rot = 0;
        for (int b = 0; b < 3; ++b) rot += R[a][b] * rel[b];
        w[a] = Real(mean_after[a] + scale * rot);
      }
    };
    for (int i : list) update(p.v[i]);
    for (int j : vlist) update(extra->v[j]);
  }
}
}  // namespace

template <class Real>
void srd_collision_reference(Particles<Real>& p, const std::vector<std::vector<int>>& members,
                             std::array<Real, 3> shift, const BoxSpec<Real>& box,
                             const WallSpec<Real>& wall, const CollisionSpec& spec) {
  collide<Real>(p, members, shift, box, wall, spec, nullptr);
}
template <class Real>
void srd_collision_reference(Particles<Real>& p, const std::vector<std::vector<int>>& members,
                             std::array<Real, 3> shift, const BoxSpec<Real>& box, const WallSpec<Real>& wall,
                             const CollisionSpec& spec, const ExtraCellMembers<Real>& extra) {
  collide<Real>(p, members, shift, box, wall, spec, &extra);
}

#define MPCFLOW_INSTANTIATE(R)                                                                                       \
  template void srd_collision_reference<R>(Particles<R>&, const std::vector<std::vector<int>>&, std::array<R, 3>,     \
                                           const BoxSpec<R>&, const WallSpec<R>&, const CollisionSpec&);              \
  template void srd_collision_reference<R>(Particles<R>&, const std::vector<std::vector<int>>&, std::array<R, 3>,     \
                                           const BoxSpec<R>&, const WallSpec<R>&, const CollisionSpec&,               \
                                           const ExtraCellMembers<R>&);
MPCFLOW_INSTANTIATE(float)
MPCFLOW_INSTANTIATE(double)
#undef MPCFLOW_INSTANTIATE
}  // namespace mpcflow::reference
