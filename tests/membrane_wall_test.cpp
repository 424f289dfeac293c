// The vertex wall inside the membrane force pass (kernels/membrane/cell_forces.hpp with
// kernels/coupling/vertex_wall.hpp): its forces against the serial reference, a membrane
// thrown at the wall stays inside (and without the wall it does not), and a vertex beyond the
// wall stops the run with a diagnosis.
#include <gtest/gtest.h>
#include <string>
#include "src/reference/coupling_reference.hpp"
#include "src/reference/wall_reference.hpp"
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;

namespace {
// A 162-vertex vesicle (bond ~1, radius 3.3) in a cylinder of radius R = 4.4 about (5, 5),
// shifted along x so that its outermost vertex is `gap` from the wall.
constexpr double kR = 4.4, kC = 5.0;
MembraneModel wall_model(const MembraneMesh& mesh) {
  MembraneModel m;
  m.bond_length = mean_bond_length(mesh);
  m.S0 = mesh_area(mesh) / double(mesh.triangles.size());
  m.dt = 0.005;
  m.wall.kind = coupling::VertexWall<double>::cylinder;
  m.wall.R = kR; m.wall.cx = kC; m.wall.cy = kC;
  return m;
}
MembraneMesh vesicle(double gap) {
  MembraneMesh m = make_sphere_mesh(162, sphere_radius_for_triangle_area(162, 0.43));
  double x_max = 0;
  for (const auto& p : m.x) x_max = std::max(x_max, p[0]);
  for (auto& p : m.x) { p[0] += kC + kR - gap - x_max; p[1] += kC; }
  return m;
}
double max_rho(const std::vector<reference::Vec>& x) {
  double r = 0;
  for (const auto& p : x) r = std::max(r, std::hypot(p[0] - kC, p[1] - kC));
  return r;
}
}  // namespace

// Theory: the wall term alone is U = eps (r_w/delta - 1)^2 per vertex in range; the kernel and
// the reference evaluate the same closed form, so they agree to round-off (1e-12 relative).
TEST(MembraneWall, TermMatchesReference) {
  const MembraneMesh mesh = vesicle(0.2);
  const MembraneModel model = wall_model(mesh);
  auto s = MembraneState<double>::from_mesh(mesh, {100.0});
  MembraneForces<double> forces(model, s);
  forces.term_forces(MembraneTerm::wall, s, s.f, s.energy);
  reference::WallSpec<double> spec;
  spec.kind = reference::WallKind::cylinder;
  spec.radius = kR; spec.cx = kC; spec.cy = kC;
  int outside = 0;
  const auto ref = reference::vertex_wall_reference(mesh.x, spec, 0.5, 1.0, outside);
  EXPECT_EQ(outside, 0);
  int in_range = 0;
  for (const auto& f : ref) in_range += f[0] != 0 || f[1] != 0;
  ASSERT_GT(in_range, 3) << "the set-up must put vertices within the wall's range";
  EXPECT_LT(test::max_rel_diff(test::to_host(s.f), ref), 1e-12);
}

// A vesicle 1 a from the wall moving at 0.6 a/tau towards it (kinetic energy 1.8 kBT per
// vertex) for 600 substeps of 0.005 (1.8 a of travel): without the wall its vertices pass rho = R; with it none does (the wall's
// energy diverges at delta = 0, and 1.8 kBT reaches delta = r_w / (1 + sqrt 1.8) = 0.21 a for a
// lone vertex; the membrane's elasticity spreads the load).
TEST(MembraneWall, KeepsAMovingVesicleInside) {
  for (bool wall : {false, true}) {
    const MembraneMesh mesh = vesicle(1.0);
    MembraneModel model = wall_model(mesh);
    if (!wall) model.wall.kind = 0;
    auto s = MembraneState<double>::from_mesh(mesh, {reference::membrane_volume_reference(test::to_ref(mesh))[0]});
    auto v = Kokkos::create_mirror_view(s.v);
    for (int i = 0; i < s.n_vertices(); ++i) { v(i, 0) = 0.6; v(i, 1) = 0; v(i, 2) = 0; }
    Kokkos::deep_copy(s.v, v);
    MembraneDynamics<double> dyn(model, s);
    dyn.compute_forces(s);
    double reach = 0;
    bool stopped = false;
    try {
      for (int step = 0; step < 600; ++step) {
        dyn.step(s);
        reach = std::max(reach, max_rho(test::to_host(s.x)));
      }
    } catch (const MembraneInstabilityError& e) {
      stopped = true;
      EXPECT_NE(std::string(e.what()).find("beyond the wall"), std::string::npos) << e.what();
    }
    if (wall) {
      EXPECT_FALSE(stopped);
      EXPECT_LT(reach, kR) << "a vertex reached the wall";
    } else {
      EXPECT_TRUE(stopped || reach > kR) << "control: without the wall the vesicle must reach it (max rho " << reach << ")";
    }
  }
}

// A membrane whose outermost vertex lies 0.05 a beyond the wall: the first substep stops with
// that reason.
TEST(MembraneWall, VertexBeyondTheWallStopsWithADiagnosis) {
  const MembraneMesh mesh = vesicle(-0.05);
  const MembraneModel model = wall_model(mesh);
  auto s = MembraneState<double>::from_mesh(mesh, {100.0});
  MembraneDynamics<double> dyn(model, s);
  dyn.compute_forces(s);
  try {
    dyn.substep(s);
    FAIL() << "a vertex beyond the wall must stop the run";
  } catch (const MembraneInstabilityError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("beyond the wall"), std::string::npos) << what;
  }
}
