// Shear modulus of the RBC spring network (zero-rest-length springs k_el on the bonds): a flat
// periodic equilateral patch sheared through the kernel itself, against mu = sqrt(3) k_el.
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>
#include "kernels/membrane/spring_network_force.hpp"
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;

namespace {
// An L x L triangular lattice (spacing 1) in the periodic rhombus a1 = (L, 0), a2 = (L/2, L sqrt3/2).
// The kernel has no periodic images, so a bond that leaves the cell points at a ghost vertex:
// an extra entry (with no springs of its own) placed at the partner's image. Each bond is in the
// CSR of both its real ends, so the real vertices' energies sum to the periodic network's.
struct PeriodicPatch {
  int l, n;
  std::vector<std::array<double, 2>> ref;        // reference positions of the real vertices
  std::vector<std::array<int, 3>> ghost;         // real vertex, image shift (i1, i2)
  std::vector<int> offset, partner;
  explicit PeriodicPatch(int l_) : l(l_), n(l_ * l_) {
    std::map<std::array<int, 3>, int> ghost_id;
    const int dir[6][2] = {{1, 0}, {0, 1}, {-1, 1}, {-1, 0}, {0, -1}, {1, -1}};
    offset.push_back(0);
    for (int j = 0; j < l; ++j)
      for (int i = 0; i < l; ++i) {
        ref.push_back({i + 0.5 * j, 0.5 * std::sqrt(3.0) * j});
        for (const auto& d : dir) {
          const int ii = i + d[0], jj = j + d[1];
          const int s1 = ii < 0 ? -1 : ii >= l ? 1 : 0, s2 = jj < 0 ? -1 : jj >= l ? 1 : 0;
          const int real = (jj - s2 * l) * l + (ii - s1 * l);
          if (s1 == 0 && s2 == 0) { partner.push_back(real); continue; }
          const std::array<int, 3> key{real, s1, s2};
          if (!ghost_id.count(key)) { ghost_id[key] = n + int(ghost.size()); ghost.push_back(key); }
          partner.push_back(ghost_id[key]);
        }
        offset.push_back(int(partner.size()));
      }
    for (size_t g = 0; g < ghost.size(); ++g) offset.push_back(offset.back());
  }
  double area() const { return 0.5 * std::sqrt(3.0) * l * l; }
  // All entries (real + ghosts) for real positions x (2D) in the cell deformed by F.
  std::vector<std::array<double, 2>> with_ghosts(std::vector<std::array<double, 2>> x, const double f[2][2]) const {
    for (const auto& g : ghost) {
      const double sx = g[1] * l + g[2] * 0.5 * l, sy = g[2] * 0.5 * std::sqrt(3.0) * l;
      x.push_back({x[g[0]][0] + f[0][0] * sx + f[0][1] * sy, x[g[0]][1] + f[1][0] * sx + f[1][1] * sy});
    }
    return x;
  }
};

// Energy and forces of the patch from spring_network_force (OpenMP, double).
struct KernelNetwork {
  membrane::SpringNetwork<ExecSpace> net;
  double k_el;
  KernelNetwork(const PeriodicPatch& p, double k) : k_el(k) {
    net.offset = View1<int, ExecSpace>("offset", p.offset.size());
    net.partner = View1<int, ExecSpace>("partner", p.partner.size());
    auto ho = Kokkos::create_mirror_view(net.offset);
    auto hp = Kokkos::create_mirror_view(net.partner);
    for (size_t i = 0; i < p.offset.size(); ++i) ho(i) = p.offset[i];
    for (size_t i = 0; i < p.partner.size(); ++i) hp(i) = p.partner[i];
    Kokkos::deep_copy(net.offset, ho);
    Kokkos::deep_copy(net.partner, hp);
  }
  // returns the energy of the real vertices [0, n_real); forces of the real vertices in f
  double operator()(const std::vector<std::array<double, 2>>& all, int n_real, std::vector<std::array<double, 2>>* f) const {
    Vec3View<double, ExecSpace> x("x", all.size()), fv("f", all.size());
    View1<double, ExecSpace> e("e", all.size());
    auto hx = Kokkos::create_mirror_view(x);
    for (size_t i = 0; i < all.size(); ++i) { hx(i, 0) = all[i][0]; hx(i, 1) = all[i][1]; hx(i, 2) = 0; }
    Kokkos::deep_copy(x, hx);
    membrane::spring_network_force(ExecSpace(), net, x, fv, e, k_el);
    auto he = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e);
    auto hf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), fv);
    double u = 0;
    for (int i = 0; i < n_real; ++i) u += he(i);
    if (f) {
      f->resize(n_real);
      for (int i = 0; i < n_real; ++i) (*f)[i] = {hf(i, 0), hf(i, 1)};
    }
    return u;
  }
};

std::vector<std::array<double, 2>> affine(const std::vector<std::array<double, 2>>& ref, const double f[2][2]) {
  std::vector<std::array<double, 2>> x;
  for (const auto& r : ref) x.push_back({f[0][0] * r[0] + f[0][1] * r[1], f[1][0] * r[0] + f[1][1] * r[1]});
  return x;
}
}  // namespace

// Theory (docs/physics.md §6): per vertex three bonds b_a with sum b_a b_a^T = (3/2) b^2 I, so
// under a homogeneous deformation F the energy density is w = (3/4) k b^2 tr(F^T F) / (sqrt3/2 b^2)
// = (sqrt3/2) k_el (lambda1^2 + lambda2^2): tension U/A = sqrt3 k_el, and simple shear gamma adds
// (sqrt3/2) k_el gamma^2 = mu gamma^2 / 2, i.e. mu = sqrt3 k_el, for any bond length. Simple shear
// is exactly quadratic, so the measured mu must agree to rounding (1e-9); pure shear
// F = diag(e^eps, e^-eps) gives d2w/d eps2 = 4 mu up to O(eps^2 / 3) = 3e-7 at eps = 1e-3.
TEST(MembraneElasticity, PeriodicNetworkShearModulusIsSqrt3Kel) {
  const PeriodicPatch p(8);
  const double k = 1.96, mu_theory = std::sqrt(3.0) * k;
  const KernelNetwork energy(p, k);
  auto u_of = [&](const double f[2][2]) { return energy(p.with_ghosts(affine(p.ref, f), f), p.n, nullptr); };
  const double one[2][2] = {{1, 0}, {0, 1}};
  const double u0 = u_of(one);
  EXPECT_NEAR(u0 / p.area(), mu_theory, 1e-12 * mu_theory);  // prestress tension sqrt3 k_el
  const double g = 0.01, sp[2][2] = {{1, g}, {0, 1}}, sm[2][2] = {{1, -g}, {0, 1}};
  const double mu_simple = (u_of(sp) + u_of(sm) - 2 * u0) / (g * g * p.area());
  const double eps = 1e-3, pp[2][2] = {{std::exp(eps), 0}, {0, std::exp(-eps)}},
               pm[2][2] = {{std::exp(-eps), 0}, {0, std::exp(eps)}};
  const double mu_pure = (u_of(pp) + u_of(pm) - 2 * u0) / (4 * eps * eps * p.area());
  std::printf("[shear modulus] sqrt3 k_el = %.6f: simple shear %.6f, pure shear %.6f\n", mu_theory, mu_simple, mu_pure);
  EXPECT_NEAR(mu_simple, mu_theory, 1e-9 * mu_theory);
  EXPECT_NEAR(mu_pure, mu_theory, 1e-6 * mu_theory);
}

// Non-affine relaxation does not soften the equilateral network: from the sheared cell with
// every vertex displaced randomly by up to 0.2, steepest descent on the kernel's forces
// (step 0.05 / k_el, below the stability limit 2 / (12 k_el) of the lattice Laplacian) returns
// to the affine energy (within 1e-8: 4000 iterations shrink the slowest mode, eigenvalue
// ~ 4 pi^2 k / L^2, by exp(-0.05 * 0.6 * 4000)).
TEST(MembraneElasticity, ShearedNetworkRelaxesToTheAffineState) {
  const PeriodicPatch p(8);
  const double k = 1.96;
  const KernelNetwork energy(p, k);
  const double sp[2][2] = {{1, 0.05}, {0, 1}};
  const double u_affine = energy(p.with_ghosts(affine(p.ref, sp), sp), p.n, nullptr);
  auto x = affine(p.ref, sp);
  for (int i = 0; i < p.n; ++i) {
    reference::RandomStream rng(3, 1u, 0u, uint32_t(i));
    for (int c = 0; c < 2; ++c) x[i][c] += 0.2 * (2 * rng.uniform() - 1);
  }
  std::vector<std::array<double, 2>> f;
  double u = 0;
  for (int it = 0; it < 4000; ++it) {
    u = energy(p.with_ghosts(x, sp), p.n, &f);
    for (int i = 0; i < p.n; ++i)
      for (int c = 0; c < 2; ++c) x[i][c] += 0.05 / k * f[i][c];
  }
  EXPECT_NEAR(u, u_affine, 1e-8 * u_affine);
}

// The model's network is not equilateral: frozen on a relaxed mesh, its affine modulus is
// mu = (k_el / 4A) sum_t (a^2 + b^2 + c^2) >= sqrt3 k_el (a^2 + b^2 + c^2 >= 4 sqrt3 S for
// every triangle, equality for the equilateral one). Reported for the 500-vertex sphere (the
// value is in docs/physics.md); required: the bound.
TEST(MembraneElasticity, AffineModulusOfTheSphereMesh) {
  const MembraneMesh m = test::paper_sphere(500).mesh;
  double s2 = 0, area = 0;
  for (const auto& t : m.triangles) {
    double e2[3];
    for (int k = 0; k < 3; ++k) {
      e2[k] = 0;
      for (int c = 0; c < 3; ++c) e2[k] += std::pow(m.x[t[k]][c] - m.x[t[(k + 1) % 3]][c], 2);
    }
    s2 += e2[0] + e2[1] + e2[2];
  }
  area = mesh_area(m);
  const double ratio = s2 / (4 * std::sqrt(3.0) * area);
  std::printf("[shear modulus] 500-vertex sphere mesh: affine mu / (sqrt3 k_el) = %.4f\n", ratio);
  EXPECT_GE(ratio, 1.0);
}
