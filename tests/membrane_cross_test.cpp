// Excluded volume between membranes (kernels/membrane/cross_membrane_force.hpp): the held
// repulsion against its serial twin (also across a periodic z boundary), and two cells pushed
// together do not interpenetrate (without the term they do).
#include <gtest/gtest.h>
#include <algorithm>
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;
using reference::Vec;

namespace {
// Smallest distance between a vertex of membrane 0 and one of membrane 1 (minimum image in z).
double min_cross_distance(const std::vector<Vec>& x, int n0, double Lz = 0) {
  double best = 1e30;
  for (int i = 0; i < n0; ++i)
    for (int j = n0; j < int(x.size()); ++j) {
      double d2 = 0;
      for (int c = 0; c < 3; ++c) {
        double d = x[i][c] - x[j][c];
        if (c == 2 && Lz > 0) d -= Lz * std::round(d / Lz);
        d2 += d * d;
      }
      best = std::min(best, d2);
    }
  return std::sqrt(best);
}
}  // namespace

// Two distorted spheres whose surfaces are ~0.5 apart (within the soft model's l_c1 = 1.5) and a
// third far away; once in open space and once with the second across the periodic z boundary
// (shifted by Lz: the minimum image brings it back). The kernel sums the same pair terms as the
// all-pairs reference in another order: round-off only (1e-12 relative).
TEST(MembraneCross, MatchesReference) {
  const MembraneModel model = test::soft_model(1.5, 1.55, 7);
  for (double Lz : {0.0, 40.0}) {
    MembraneMesh mesh = test::distorted_sphere(162, 1.0, 0.08, 41);
    append_membrane(mesh, test::distorted_sphere(92, 1.0, 0.08, 42), {6.3, 0.0, -Lz});
    append_membrane(mesh, test::distorted_sphere(50, 1.0, 0.08, 43), {30.0, 0.0, 0.0});
    MembraneModel m = model;
    m.box_z = Lz;
    auto s = MembraneState<double>::from_mesh(mesh, {70.0, 30.0, 10.0});
    MembraneForces<double> forces(m, s);
    ASSERT_TRUE(forces.cross(s));
    forces.cross_forces(s);
    const reference::RefTether tether{m.k_b, m.l_min, m.l_c1, m.l_c0, m.l_max};  // bond_length 1
    const auto ref = reference::cross_membrane_force_reference(test::to_ref(mesh), tether, Lz);
    ASSERT_GT(ref.energy, 0.0) << "the first two membranes must be within range";
    EXPECT_LT(test::max_rel_diff(test::to_host(forces.scratch().f_ext), ref.force), 1e-12) << "Lz " << Lz;
    EXPECT_NEAR(test::sum_host(forces.scratch().e_ext), ref.energy, 1e-12 * ref.energy) << "Lz " << Lz;
    // the force pass adds it: the tether term equals the intra-membrane reference plus this
    forces.term_forces(MembraneTerm::tether, s, s.f, s.energy);
    auto both = reference::tether_force_reference(test::to_ref(mesh), tether);
    for (size_t i = 0; i < both.force.size(); ++i)
      for (int c = 0; c < 3; ++c) both.force[i][c] += ref.force[i][c];
    EXPECT_LT(test::max_rel_diff(test::to_host(s.f), both.force), 1e-12) << "Lz " << Lz;
  }
}

// Two vesicles of the paper's model (bond ~1 a, k_S = 4000, kappa = 20) 1 a apart, thrown at each
// other at 0.5 a/tau each (1 a of closing per 100 steps of 0.01) for 300 steps. Theory: the
// repulsion diverges at l_min = 0.67 b, and a vertex passing through a triangle of side ~b comes
// within b/sqrt(3) = 0.58 b < l_min of a corner; so with the term no pair of vertices of
// different membranes gets closer than l_min, and without it they pass through (closer than
// 0.3 b).
TEST(MembraneCross, TwoCellsPushedTogetherDoNotInterpenetrate) {
  const MembraneMesh one = make_sphere_mesh(162, sphere_radius_for_triangle_area(162, 0.43));
  double x_max = 0;
  for (const auto& p : one.x) x_max = std::max(x_max, p[0]);
  for (bool cross : {true, false}) {
    MembraneMesh mesh = one;
    append_membrane(mesh, one, {2 * x_max + 1.0, 0.0, 0.0});
    MembraneModel model;
    model.bond_length = mean_bond_length(one);
    model.S0 = mesh_area(one) / double(one.triangles.size());
    model.dt = 0.01;
    model.substeps = 2;
    model.cross_repulsion = cross;
    const double v0 = reference::membrane_volume_reference(test::to_ref(one))[0];
    auto s = MembraneState<double>::from_mesh(mesh, {v0, v0});
    auto v = Kokkos::create_mirror_view(s.v);
    for (int i = 0; i < s.n_vertices(); ++i) { v(i, 0) = i < 162 ? 0.5 : -0.5; v(i, 1) = 0; v(i, 2) = 0; }
    Kokkos::deep_copy(s.v, v);
    MembraneDynamics<double> dyn(model, s);
    dyn.compute_forces(s);
    double closest = 1e30;
    for (int step = 0; step < 300; ++step) {
      try {
        dyn.step(s);
      } catch (const MembraneInstabilityError&) {
        ASSERT_FALSE(cross) << "with the repulsion the run must stay stable";
        break;
      }
      closest = std::min(closest, min_cross_distance(test::to_host(s.x), 162));
    }
    if (cross) EXPECT_GT(closest, model.l_min * model.bond_length);
    else EXPECT_LT(closest, 0.3 * model.bond_length) << "control: without the term the cells must pass through";
  }
}
