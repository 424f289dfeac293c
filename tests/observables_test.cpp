// The observables against their serial references (src/reference/*observ*, flow_field_reference)
// on random particles in the cylinder, on Serial and OpenMP, in float and double. The kernels
// sum in another order (per-thread bin copies, a tree reduction), so sums agree to round-off
// of the double accumulators (relative 1e-9 over ~2e4 terms), counts exactly.
#include <gtest/gtest.h>
#include "kernels/observables/cell_temperature.hpp"
#include "kernels/observables/flow_field.hpp"
#include "kernels/observables/flow_profile.hpp"
#include "kernels/solvent/cell_list.hpp"
#include "src/reference/observables_reference.hpp"
#include "tests/solvent_fixtures.hpp"

using namespace mpcflow;
using namespace mpcflow::testing;

template <class C> class Observables : public ::testing::Test {};
TYPED_TEST_SUITE(Observables, Backends);

namespace {
void expect_close(double a, double b, const char* what, size_t k) {
  EXPECT_NEAR(a, b, 1e-9 * (1 + std::fabs(b))) << what << " bin " << k;
}
// 20000 particles in the cylinder with a drift 0.3 along z, on the host and the device.
template <class Real, class Exec> struct Sampled {
  reference::BoxSpec<Real> box = cylinder_box<Real>();
  reference::Particles<Real> p;
  Vec3View<Real, Exec> x, v;
  explicit Sampled(unsigned seed)
      : p(random_particles<Real>(20000, box, cylinder_spec<Real>(), seed, 1.0, 0.3)),
        x(to_view<Real, Exec>(p.r, "x")), v(to_view<Real, Exec>(p.v, "v")) {}
};
}  // namespace

TYPED_TEST(Observables, CellTemperatureMatchesReference) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const Sampled<Real, Exec> s0(5u);
  const auto& box = s0.box;
  const auto& p = s0.p;
  const auto& x = s0.x;
  const auto& v = s0.v;
  const auto g = grid_of(box);
  const auto s = solvent::grid_shift<Real>(3u, 9u, box.a);
  solvent::CellList<Exec> cl(int(p.r.size()), g.n_cells(), solvent::default_chunks<Exec>());
  solvent::build_cell_list(Exec(), x, s, g, cl);
  std::vector<int> cell_ref;
  std::vector<std::vector<int>> members_ref;
  reference::cell_list_reference(p, reference::grid_shift_reference<Real>(3u, 9u, box.a), box, cell_ref, members_ref);
  const auto t = observables::cell_temperature(Exec(), v, cl);
  const auto r = reference::cell_temperature_reference(p, members_ref);
  expect_close(t.temperature(), r.temperature, "temperature", 0);
  expect_close(t.ekin, r.kinetic_energy, "kinetic energy", 0);
  expect_close(t.px, r.momentum[0], "px", 0);
  expect_close(t.py, r.momentum[1], "py", 0);
  expect_close(t.pz, r.momentum[2], "pz", 0);
}

TYPED_TEST(Observables, FlowProfileMatchesReference) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const Sampled<Real, Exec> s(6u);
  const auto& p = s.p;
  const auto& x = s.x;
  const auto& v = s.v;
  Kokkos::View<double* [2], Kokkos::LayoutRight, typename Exec::memory_space> bins("bins", 12);
  observables::flow_profile(Exec(), x, v, {observables::ProfileAxis::radial, Real(6), Real(6), Real(0.5)}, bins);
  const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins);
  const auto r = reference::flow_profile_reference(p, true, 6.0, 6.0, 0.5, 12);
  for (size_t k = 0; k < r.size(); ++k) {
    EXPECT_EQ(h(k, 0), r[k][0]) << "count bin " << k;
    expect_close(h(k, 1), r[k][1], "sum v_z", k);
  }
}

// The field in a frame whose reference point sits near the periodic boundary (z_ref = 9.7 in
// Lz = 10), so the minimum image matters for most particles.
TYPED_TEST(Observables, FlowFieldMatchesReference) {
  using Real = typename TypeParam::Real;
  using Exec = typename TypeParam::Exec;
  const Sampled<Real, Exec> s(7u);
  const auto& p = s.p;
  const auto& x = s.x;
  const auto& v = s.v;
  const observables::FieldGeometry geom{6.0, 6.0, 0.5, 0.5, 10.0, 10, 20};
  const int nb = geom.n_r * geom.n_z;
  Kokkos::View<double* [3], Kokkos::LayoutRight, typename Exec::memory_space> bins("bins", nb);
  observables::flow_field(Exec(), x, v, geom, 9.7, bins);
  const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins);
  const auto r = reference::flow_field_reference(p, 6.0, 6.0, 0.5, 0.5, 10.0, geom.n_r, geom.n_z, 9.7);
  double total = 0;
  for (int k = 0; k < nb; ++k) {
    EXPECT_EQ(h(k, 0), r[k][0]) << "count bin " << k;
    expect_close(h(k, 1), r[k][1], "sum v_r", k);
    expect_close(h(k, 2), r[k][2], "sum v_z", k);
    total += h(k, 0);
  }
  EXPECT_EQ(total, double(p.r.size()));
}
