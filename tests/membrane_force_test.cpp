// Membrane force kernels against the serial reference (float and double), force = -grad(energy)
// by central differences (double), and zero net internal force (momentum conservation).
#include <gtest/gtest.h>
#include <algorithm>
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;
using reference::Vec;

namespace {
struct Case {
  const char* name;
  MembraneTerm term;
  MembraneModel model;
};

// Two distorted membranes (162 and 92 vertices, coordinates displaced by up to 12% of a bond)
// far apart, so the volume term is tested per membrane.
MembraneMesh two_membranes() {
  MembraneMesh m = test::distorted_sphere(162, 1.0, 0.12, 11);
  append_membrane(m, test::distorted_sphere(92, 1.0, 0.12, 12), {20.0, 0.0, 0.0});
  return m;
}
const std::vector<double> kV0 = {60.0, 30.0};

// Every force term, with tether limits taken from the mesh's bond lengths so that both the
// attractive and the repulsive branches act (not the production limits: a distorted test mesh
// has bonds outside them).
std::vector<Case> cases(const MembraneMesh& mesh) {
  double bmin = 1e9, bmax = 0, bsum = 0, pmin = 1e9;
  const auto edges = reference::topology_rebuild_reference(test::to_ref(mesh));
  auto dist = [&](int a, int b) {
    double r2 = 0;
    for (int c = 0; c < 3; ++c) r2 += (mesh.x[a][c] - mesh.x[b][c]) * (mesh.x[a][c] - mesh.x[b][c]);
    return std::sqrt(r2);
  };
  for (const auto& e : edges) {
    bmin = std::min(bmin, dist(e.a, e.b));
    bmax = std::max(bmax, dist(e.a, e.b));
    bsum += dist(e.a, e.b);
  }
  for (int i = 0; i < mesh.n_vertices(); ++i)
    for (int j = i + 1; j < mesh.n_vertices(); ++j) pmin = std::min(pmin, dist(i, j));
  const double bmean = bsum / edges.size();
  MembraneModel base;
  // limits in units of the potentials' length unit b, here 0.8 of the mean bond (the mesh's
  // bonds are ~1: b != 1, so a kernel or twin that ignores b fails)
  const double b = 0.8 * bmean;
  base.bond_length = b;
  base.k_b = 2;
  base.kappa = 20;
  MembraneModel bond_zone = base, wide = base, area = base, springs = base;
  bond_zone.l_min = 0.95 * pmin / b; bond_zone.l_c1 = 0.95 * bmean / b; bond_zone.l_c0 = 1.05 * bmean / b;
  bond_zone.l_max = 1.02 * bmax / b;
  // repulsion reaching second neighbours (non-bonded pairs through the cell search)
  wide.l_min = 0.95 * pmin / b; wide.l_c1 = 1.9 * bmean / b; wide.l_c0 = 1.95 * bmean / b;
  wide.l_max = std::max(2.0 * bmean, 1.02 * bmax) / b;
  area.k_S = 4000; area.S0 = 0.41; area.k_V = 1;
  springs.spring_network = true; springs.k_el = 16;
  return {{"tether_bonds", MembraneTerm::tether, bond_zone}, {"tether_excluded_volume", MembraneTerm::tether, wide},
          {"bending", MembraneTerm::bending, base}, {"area_volume", MembraneTerm::area_volume, area},
          {"springs", MembraneTerm::springs, springs}};
}

reference::RefForces reference_term(const Case& c, const MembraneMesh& mesh) {
  const auto rm = test::to_ref(mesh);
  const auto& p = c.model;
  switch (c.term) {
    case MembraneTerm::tether: {
      const double b = p.bond_length;
      return reference::tether_force_reference(rm, {p.k_b, b * p.l_min, b * p.l_c1, b * p.l_c0, b * p.l_max, b});
    }
    case MembraneTerm::bending: return reference::bending_force_reference(rm, p.kappa);
    case MembraneTerm::area_volume: return reference::area_volume_force_reference(rm, p.k_S, p.S0, p.k_V, kV0);
    default: {
      std::vector<std::array<int, 2>> springs;
      for (const auto& e : reference::topology_rebuild_reference(rm)) springs.push_back({e.a, e.b});
      return reference::spring_network_force_reference(rm.x, springs, p.k_el);
    }
  }
}

// One term of the kernels on a state: energy (sum of per-vertex energies) and forces.
template <class Real> struct TermEval {
  MembraneState<Real> s;
  MembraneDynamics<Real> dyn;
  MembraneTerm term;
  TermEval(const Case& c, const MembraneMesh& mesh)
      : s(MembraneState<Real>::from_mesh(mesh, kV0)), dyn(c.model, s), term(c.term) {
    s.freeze_spring_network();
  }
  double energy() {
    dyn.term_forces(term, s, s.f, s.energy);
    Kokkos::fence();
    return test::sum_host(s.energy);
  }
};
}  // namespace

template <class Real> class MembraneForce : public ::testing::Test {};
using Reals = ::testing::Types<float, double>;
TYPED_TEST_SUITE(MembraneForce, Reals);

// Kernel vs reference. Tolerances relative to the largest force (and energy): double 1e-9, the
// two differ only in summation order and formula (rounding ~1e-15 times the ratio of partial
// terms to the net force, <= 1e4 on these meshes); float 2e-3, float epsilon 6e-8 times the same
// cancellation factor, and the float positions themselves are rounded (relative 6e-8 of
// coordinates ~5 a, which moves the stiff area and tether terms by ~1e-4 relative).
TYPED_TEST(MembraneForce, MatchesReference) {
  using Real = TypeParam;
  const double rel_tol = std::is_same<Real, double>::value ? 1e-9 : 2e-3;
  const MembraneMesh mesh = two_membranes();
  for (const Case& c : cases(mesh)) {
    SCOPED_TRACE(c.name);
    TermEval<Real> k(c, mesh);
    const double ek = k.energy();
    const auto fk = test::to_host(k.s.f);
    const auto ref = reference_term(c, mesh);
    EXPECT_NEAR(ek, ref.energy, rel_tol * std::fabs(ref.energy)) << c.name;
    EXPECT_LT(test::max_rel_diff(fk, ref.force), rel_tol) << c.name;
    double fmax = 0;
    for (const auto& f : ref.force) fmax = std::max(fmax, std::fabs(f[0]) + std::fabs(f[1]) + std::fabs(f[2]));
    EXPECT_GT(fmax, 1e-3) << c.name << ": the term must act on this mesh";
  }
}

// Internal forces sum to zero (total momentum conserved): |sum f| below 1e-12 (double) or 1e-4
// (float) of sum |f|, rounding of N terms each ~epsilon times |f|.
TYPED_TEST(MembraneForce, NetForceVanishes) {
  using Real = TypeParam;
  const double rel_tol = std::is_same<Real, double>::value ? 1e-12 : 1e-4;
  const MembraneMesh mesh = two_membranes();
  for (const Case& c : cases(mesh)) {
    TermEval<Real> k(c, mesh);
    k.energy();
    const auto f = test::to_host(k.s.f);
    Vec total{0, 0, 0};
    double abs_sum = 0;
    for (const auto& fi : f)
      for (int d = 0; d < 3; ++d) { total[d] += fi[d]; abs_sum += std::fabs(fi[d]); }
    for (int d = 0; d < 3; ++d) EXPECT_LT(std::fabs(total[d]), rel_tol * abs_sum) << c.name << " component " << d;
  }
}

// Force = -dE/dx by central differences at every third vertex (both membranes), h = 1e-5: truncation ~h^2 |E'''| / 6 and rounding
// ~1e-16 |E| / h are both below 1e-8 of the largest force here, so 1e-6 is a real test of the
// analytic gradient (a wrong term shows up at O(1)).
TEST(MembraneForceGradient, ForceIsMinusEnergyGradient) {
  const MembraneMesh mesh = two_membranes();
  const double h = 1e-5;
  for (const Case& c : cases(mesh)) {
    SCOPED_TRACE(c.name);
    TermEval<double> k(c, mesh);
    k.energy();
    const auto f = test::to_host(k.s.f);
    std::vector<Vec> fd, fk;
    for (int i = 0; i < int(f.size()); i += 3) {
      fk.push_back(f[i]);
      fd.push_back({0, 0, 0});
      for (int d = 0; d < 3; ++d) {
        const double x0 = test::get_entry(k.s.x, i, d);
        test::set_entry(k.s.x, i, d, x0 + h);
        const double ep = k.energy();
        test::set_entry(k.s.x, i, d, x0 - h);
        const double em = k.energy();
        test::set_entry(k.s.x, i, d, x0);
        fd.back()[d] = -(ep - em) / (2 * h);
      }
    }
    const double err = test::max_rel_diff(fk, fd);
    EXPECT_LT(err, 1e-6) << c.name;
    std::printf("[gradient] %-24s max |f - f_fd| / max |f_fd| = %.2e\n", c.name, err);
  }
}
