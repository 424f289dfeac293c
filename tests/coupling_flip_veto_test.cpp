// Flip veto (kernels/coupling/flip_veto.hpp) against the all-pairs reference on random input.
#include <gtest/gtest.h>
#include "kernels/coupling/flip_veto.hpp"
#include "src/reference/membrane_reference.hpp"
#include "tests/coupling_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;

template <class C> class FlipVeto : public ::testing::Test {};
TYPED_TEST_SUITE(FlipVeto, Backends);

// The quads of two jittered spheres across z = 0 (one across x = 10) and 4e4 random particles
// (density 40, so that about a third of the thin tetrahedra, ~0.01 a^3, hold one): the kernel
// vetoes exactly the bonds the reference does.
TYPED_TEST(FlipVeto, MatchesReference) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const auto box = slit_box<Real>();
  const auto g = grid_of(box);
  const auto surf = moving_spheres(200, 2.4, {3.5, 8.4, 6.0, 0.3}, 0.0, {0, 0, 0}, 5u);
  reference::RefMesh rm;
  rm.x = surf.x0;
  rm.tri = surf.tri;
  rm.vertex_offset = {0, int(surf.x0.size()) / 2, int(surf.x0.size())};
  rm.triangle_offset = {0, int(surf.tri.size()) / 2, int(surf.tri.size())};
  std::vector<std::array<int, 4>> quads;
  for (const auto& e : reference::topology_rebuild_reference(rm)) quads.push_back({e.a, e.b, e.c, e.d});
  Kokkos::View<int* [4], Kokkos::LayoutRight, typename Exec::memory_space> edges("edges", quads.size());
  auto he = Kokkos::create_mirror_view(edges);
  for (size_t e = 0; e < quads.size(); ++e)
    for (int k = 0; k < 4; ++k) he(e, k) = quads[e][k];
  Kokkos::deep_copy(edges, he);
  const auto p = random_particles<Real>(40000, box, reference::WallSpec<Real>{}, 51u);
  auto x = to_view<Real, Exec>(p.r, "x");
  const auto s = solvent::grid_shift<Real>(4u, 2u, box.a);
  solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), solvent::default_chunks<Exec>());
  solvent::build_cell_list(Exec(), x, s, g, cl);
  View1<int, Exec> veto("veto", quads.size());
  const int n = coupling::mark_flip_vetoes(Exec(), edges, to_view<Real, Exec>(as_real<Real>(surf.x0), "vx"), x, cl, s, g, veto);
  // the reference sees the vertices in the working precision too
  const auto ref = reference::flip_veto_reference(quads, as_double(as_real<Real>(surf.x0)), p.r, box);
  auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), veto);
  int n_ref = 0, mismatch = 0;
  for (size_t e = 0; e < quads.size(); ++e) {
    n_ref += ref[e];
    mismatch += hv(e) != ref[e];
  }
  EXPECT_EQ(mismatch, 0);
  EXPECT_EQ(n, n_ref);
  EXPECT_GT(n_ref, int(quads.size()) / 10);
  EXPECT_LT(n_ref, int(quads.size()) * 9 / 10);
}
