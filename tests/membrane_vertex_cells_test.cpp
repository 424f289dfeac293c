// The spatial hash of membrane vertices against a brute-force all-pairs reference: every vertex
// visits exactly the vertices of its 27 surrounding cells, each once, whatever the hash
// collisions (float and double, a dense random cloud and a sparse one with many empty buckets).
#include <gtest/gtest.h>
#include <algorithm>
#include <random>
#include "kernels/membrane/vertex_cells.hpp"
#include "src/reference/membrane_reference.hpp"

using namespace mpcflow;

namespace {
// Collects the visited vertices. A functor with a KOKKOS_INLINE_FUNCTION operator (not a host
// lambda): for_each_nearby is host-device code, and nvcc rejects host calls from it.
struct Collect {
  Kokkos::View<int*, Kokkos::HostSpace> out;
  Kokkos::View<int, Kokkos::HostSpace> count;
  KOKKOS_INLINE_FUNCTION void operator()(int j) const { out(count()++) = j; }
};
}  // namespace

template <class R> class MembraneVertexCells : public ::testing::Test {};
using Precisions = ::testing::Types<float, double>;
TYPED_TEST_SUITE(MembraneVertexCells, Precisions);

TYPED_TEST(MembraneVertexCells, NeighboursMatchBruteForce) {
  using Real = TypeParam;
  using Space = Kokkos::Serial;  // host Views: the search is called here from host code
  for (const double extent : {6.0, 40.0}) {
    std::mt19937_64 gen(23);
    std::uniform_real_distribution<double> u(-extent, extent);
    const int n = 600;
    Vec3View<Real, Space> x("x", n);
    std::vector<std::array<double, 3>> xr(n);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) {
        x(i, d) = Real(u(gen));
        xr[i][d] = double(x(i, d));
      }
    const Real h = Real(1.3);
    membrane::VertexCells<Real, Space> cells;
    membrane::build_vertex_cells(Space(), cells, x, h);
    const auto ref = reference::vertex_cell_neighbours_reference(xr, double(h));
    const Collect collect{Kokkos::View<int*, Kokkos::HostSpace>("visited", n), Kokkos::View<int, Kokkos::HostSpace>("count")};
    for (int i = 0; i < n; ++i) {
      collect.count() = 0;
      membrane::for_each_nearby(cells, x, load3(x, i), i, collect);
      std::vector<int> got(collect.out.data(), collect.out.data() + collect.count());
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, ref[i]) << "vertex " << i << ", extent " << extent;
    }
  }
}
