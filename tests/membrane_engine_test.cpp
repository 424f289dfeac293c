// The membrane engine's own pieces: the excluded-volume neighbour list against brute force and
// its rebuild trigger, one velocity Verlet substep against the serial reference, forces after a
// step with flips equal to forces computed afresh (no stale forces), a membrane across a
// periodic z boundary, and the staged collision-step API (x0, open substeps, flips, finish).
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <set>
#include "tests/membrane_test_util.hpp"

using namespace mpcflow;
using reference::Vec;

namespace {
// A 162-vertex distorted sphere with soft constants and a wide repulsion (reaching second
// neighbours), so that the list matters and flips are accepted.
struct Soft {
  MembraneMesh mesh = test::distorted_sphere(162, 1.0, 0.08, 31);
  MembraneModel model = test::soft_model(1.5, 1.55, 5);
  std::vector<double> v0{70.0};
  Soft() {
    model.dt = 0.01;
    model.flip_every = 1;
  }
  reference::RefModel ref() const {
    return {{model.k_b, model.l_min, model.l_c1, model.l_c0, model.l_max}, model.kappa, model.k_S, model.S0,
            model.k_V, 0.0, v0, {}};
  }
};

template <class Real, class Space>
std::vector<std::set<int>> device_list(const MembraneForces<Real, Space>& forces) {
  auto n = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), forces.scratch().list_n);
  auto l = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), forces.scratch().list);
  std::vector<std::set<int>> out(n.extent(0));
  for (size_t i = 0; i < out.size(); ++i) out[i] = std::set<int>(&l(i, 0), &l(i, 0) + n(i));
  return out;
}
std::vector<std::set<int>> as_sets(const std::vector<std::vector<int>>& v) {
  std::vector<std::set<int>> out;
  for (const auto& x : v) out.emplace_back(x.begin(), x.end());
  return out;
}
void move_host(MembraneState<double>& s, int i, Vec d) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.x);
  for (int c = 0; c < 3; ++c) h(i, c) += d[c];
  Kokkos::deep_copy(s.x, h);
}
}  // namespace

// The list holds exactly the same-membrane pairs within l_c1 + skin at its last build; small
// moves (below half the skin) keep it, and the forces stay those of the all-pairs reference;
// a large move rebuilds it.
TEST(MembraneNeighbourList, MatchesBruteForceAndRebuildsOnDisplacement) {
  Soft p;
  MembraneMesh mesh = p.mesh;
  append_membrane(mesh, test::distorted_sphere(92, 1.0, 0.08, 32), {1.5, 0.0, 0.0});  // overlapping: not listed
  const std::vector<double> v0{70.0, 30.0};
  auto s = MembraneState<double>::from_mesh(mesh, v0);
  MembraneModel model = p.model;
  model.cross_repulsion = false;  // the overlap between the membranes is the point here
  MembraneForces<double> forces(model, s);
  const double rc = p.model.l_c1 + p.model.list_skin * p.model.bond_length;
  forces.compute(s);
  EXPECT_EQ(device_list(forces), as_sets(reference::neighbour_list_reference(test::to_ref(s.to_mesh()), rc)));
  const auto built = device_list(forces);
  // 0.4 of half the skin: no rebuild, forces still exact
  move_host(s, 7, {0.2 * 0.5 * p.model.list_skin, 0, 0});
  move_host(s, 8, {0, -0.2 * 0.5 * p.model.list_skin, 0});
  auto rm = test::to_ref(s.to_mesh());
  forces.term_forces(MembraneTerm::tether, s, s.f, s.energy);
  EXPECT_EQ(device_list(forces), built);
  const auto ref = reference::tether_force_reference(rm, {p.model.k_b, p.model.l_min, p.model.l_c1, p.model.l_c0,
                                                          p.model.l_max});
  EXPECT_LT(test::max_rel_diff(test::to_host(s.f), ref.force), 1e-9);
  // a move above half the skin: rebuilt at the new positions
  move_host(s, 40, {0.6 * p.model.list_skin, 0.0, 0.0});
  forces.compute(s);
  EXPECT_EQ(device_list(forces), as_sets(reference::neighbour_list_reference(test::to_ref(s.to_mesh()), rc)));
  EXPECT_NE(device_list(forces), built);
}

// One closed substep (gamma = 0) against the reference: kick, drift, all forces, kick, in
// double within 1e-9 of the largest value (forces differ from the reference only in summation
// order, see MembraneForce.MatchesReference; the kicks are the same arithmetic).
TEST(MembraneIntegratorSubstep, MatchesReference) {
  // three substeps in one launch (the second and third kick-drifts fused into the force
  // passes) against membrane_substeps_reference; two overlapping membranes, so the repulsion
  // between them (held over the launch in both) acts
  Soft p;
  p.model.gamma = 0;
  MembraneMesh mesh = p.mesh;
  append_membrane(mesh, test::distorted_sphere(92, 1.0, 0.08, 32), {6.3, 0.0, 0.0});  // surfaces ~0.5 apart
  const std::vector<double> v0{70.0, 30.0};
  auto s = MembraneState<double>::from_mesh(mesh, v0);
  std::vector<Vec> v(s.n_vertices());
  auto hv = Kokkos::create_mirror_view(s.v);
  for (int i = 0; i < s.n_vertices(); ++i) {
    reference::RandomStream rng(3, 1u, 0u, uint32_t(i));
    for (int c = 0; c < 3; ++c) hv(i, c) = v[i][c] = 0.3 * rng.normal();
  }
  Kokkos::deep_copy(s.v, hv);
  MembraneDynamics<double> dyn(p.model, s);
  dyn.compute_forces(s);
  auto rm = test::to_ref(mesh);
  reference::RefModel rp = p.ref();
  rp.V0 = v0;
  rp.cross = true;
  ASSERT_GT(reference::cross_membrane_force_reference(rm, rp.tether, 0.0).energy, 0.0) << "the membranes must touch";
  dyn.integrator().run(s, dyn.forces(), 3, true);
  reference::membrane_substeps_reference(rm, v, rp, p.model.dt, p.model.mass, 3);
  EXPECT_LT(test::max_rel_diff(test::to_host(s.x), rm.x), 1e-12);
  EXPECT_LT(test::max_rel_diff(test::to_host(s.v), v), 1e-9);
}

// membrane.gravity: the body force m g z^ on every vertex. Three substeps against the reference
// (which adds it on its own), then the centre of mass: the internal terms sum to zero (each is
// invariant under translation), so over n substeps of dt its velocity gains exactly g n dt;
// 1e-10 of that gain bounds the round-off of summing 162 forces of |f| ~ 10..100 over 60
// substeps (~1e-13 each).
TEST(MembraneBodyForce, MatchesReferenceAndAcceleratesTheCentreOfMass) {
  Soft p;
  p.model.gamma = 0;
  p.model.body_force = 0.05;
  auto s = MembraneState<double>::from_mesh(p.mesh, p.v0);
  MembraneDynamics<double> dyn(p.model, s);
  dyn.compute_forces(s);
  auto com_vz = [&]() {
    double vz = 0;
    for (const auto& v : test::to_host(s.v)) vz += v[2];
    return vz / s.n_vertices();
  };
  const double vz0 = com_vz();
  auto rm = test::to_ref(p.mesh);
  std::vector<Vec> v(s.n_vertices(), {0, 0, 0});
  reference::RefModel rp = p.ref();
  rp.body_force = p.model.mass * p.model.body_force;
  dyn.integrator().run(s, dyn.forces(), 3, true);
  reference::membrane_substeps_reference(rm, v, rp, p.model.dt, p.model.mass, 3);
  EXPECT_LT(test::max_rel_diff(test::to_host(s.x), rm.x), 1e-12);
  EXPECT_LT(test::max_rel_diff(test::to_host(s.v), v), 1e-9);
  dyn.integrator().run(s, dyn.forces(), 57, true);
  const double gain = p.model.body_force * 60 * p.model.dt;
  EXPECT_NEAR(com_vz() - vz0, gain, 1e-10 * gain);
}

// The staged step: x0 is the position at the start of the step, the open substeps leave the
// positions final, the flip sweep comes between, and finish_step's forces are exactly those a
// fresh evaluation gives for the new bonds (bitwise: same kernel, same order).
TEST(MembraneCollisionStep, FlipsBetweenOpenSubstepsAndFinish) {
  Soft p;
  p.model.substeps = 3;
  auto s = MembraneState<double>::from_mesh(p.mesh, p.v0);
  MembraneDynamics<double> dyn(p.model, s);
  dyn.compute_forces(s);
  int accepted = 0;
  for (int step = 0; step < 20; ++step) {
    const auto before = test::to_host(s.x);
    dyn.begin_step(s);
    EXPECT_EQ(test::to_host(s.x0), before);
    dyn.run_substeps(s);
    const auto after_md = test::to_host(s.x);
    accepted += dyn.flip_sweep(s).accepted;
    dyn.finish_step(s);
    EXPECT_EQ(test::to_host(s.x), after_md) << "flips and the closing kick move no vertex";
    const auto f = test::to_host(s.f);
    dyn.compute_forces(s);
    EXPECT_EQ(test::to_host(s.f), f) << "step " << step;
  }
  EXPECT_GT(accepted, 0);
  EXPECT_EQ(dyn.integrator().substeps_done(), 60u);
}

// A membrane across z = 0 of a box periodic with Lz: given wrapped into [0, Lz) it is made
// whole, and its forces equal those of the same membrane away from the boundary (double,
// 1e-9 of the largest force: the positions differ by the shift's rounding, ~1e-15 relative);
// begin_step moves a membrane by whole periods (image_z counts them) so the coordinates stay
// bounded, and the trajectory is that of the unwrapped run.
TEST(MembranePeriodicZ, CrossingTheBoundaryChangesNothing) {
  Soft p;
  const double Lz = 20;
  MembraneMesh inside = p.mesh, across = p.mesh;
  for (auto& x : inside.x) x[2] += 10;  // radius ~3.5: clear of both faces
  for (auto& x : across.x) x[2] = std::fmod(x[2] + Lz, Lz);  // cut by z = 0, wrapped
  auto a = MembraneState<double>::from_mesh(inside, p.v0, Lz);
  auto b = MembraneState<double>::from_mesh(across, p.v0, Lz);
  MembraneDynamics<double> da(p.model, a), db(p.model, b);
  da.compute_forces(a);
  db.compute_forces(b);
  EXPECT_LT(test::max_rel_diff(test::to_host(b.f), test::to_host(a.f)), 1e-9);
  EXPECT_NEAR(da.potential_energy(a), db.potential_energy(b), 1e-9 * std::fabs(da.potential_energy(a)));

  // drift along z through three periods: uniform velocity 20 a per time unit on top (4 substeps
  // keep the step below the 0.1 b limit), 300 steps of 0.01
  // (the production model of the 162-vertex sphere at rest, gamma = 0)
  const auto paper = test::paper_sphere(162);
  MembraneModel m = paper.model;
  m.gamma = 0;
  m.flip_every = 0;
  m.substeps = 4;
  MembraneMesh start = paper.mesh;
  for (auto& x : start.x) x[2] += 10;
  const std::vector<double> pv0{paper.v0};
  auto run = [&](double box_z, int& image, std::vector<Vec>& x) {
    MembraneModel mm = m;
    mm.box_z = box_z;
    auto s = MembraneState<double>::from_mesh(start, pv0, box_z);
    auto hv = Kokkos::create_mirror_view(s.v);
    for (int i = 0; i < s.n_vertices(); ++i) hv(i, 2) = 20.0;
    Kokkos::deep_copy(s.v, hv);
    MembraneDynamics<double> d(mm, s);
    d.compute_forces(s);
    double zmax = 0;
    for (int step = 0; step < 300; ++step) {
      d.step(s);
      for (const auto& xi : test::to_host(s.x)) zmax = std::max(zmax, std::fabs(xi[2]));
    }
    image = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.image_z)(0);
    x = test::to_host(s.x);
    return zmax;
  };
  int img_wrapped = 0, img_free = 0;
  std::vector<Vec> xw, xf;
  const double zmax_wrapped = run(Lz, img_wrapped, xw);
  run(0, img_free, xf);
  EXPECT_EQ(img_free, 0);
  EXPECT_EQ(img_wrapped, int(std::floor(xf[0][2] / Lz)));  // 60 a: 3 periods
  EXPECT_GE(img_wrapped, 2);
  EXPECT_LT(zmax_wrapped, Lz + 10);
  // the same trajectory up to the rounding of the shifts (1e-15), grown over 3 time units of
  // the membrane's dynamics: 1e-8 of the coordinates
  for (auto& x : xw) x[2] += img_wrapped * Lz;
  EXPECT_LT(test::max_rel_diff(xw, xf), 1e-8);
}
