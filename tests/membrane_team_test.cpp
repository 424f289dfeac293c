// The membrane team's helpers (kernels/membrane/membrane_team.hpp) against their serial twin
// (src/reference/membrane_team_reference.cpp): on random per-triangle terms of membranes with
// 1 to 996 triangles (block boundaries inside, at and past the ends), the per-block sums taken
// by the team and totalled by every thread are bit for bit the twin's on Serial and OpenMP at
// every team size, so V does not depend on how a cell's triangles are shared out; the corner
// pass's iteration gives every triangle to the thread that took its block's sum; the partial
// ranges of the membranes do not overlap.
#include <gtest/gtest.h>
#include <cmath>
#include <random>
#include <vector>
#include "kernels/membrane/membrane_team.hpp"
#include "src/reference/membrane_reference.hpp"

using namespace mpcflow;

namespace {
const std::vector<int> kTriangles = {1, 7, 8, 9, 996, 13, 16};

std::vector<int> offsets() {
  std::vector<int> o{0};
  for (int n : kTriangles) o.push_back(o.back() + n);
  return o;
}

template <class Real, class Space> void check_team(int team_size) {
  const std::vector<int> to = offsets();
  const int nm = int(kTriangles.size()), nt = to.back();
  std::mt19937_64 gen(17);
  std::uniform_real_distribution<double> u(-50, 50);
  std::vector<Real> terms(nt);
  for (auto& t : terms) t = Real(u(gen));
  using mem = typename Space::memory_space;
  Kokkos::View<Real*, mem> term("term", nt), partial("partial", membrane::sum_blocks(nt, nm)), total("total", nm);
  Kokkos::View<int*, mem> offset("offset", nm + 1), sum_owner("sum_owner", nt), visit_owner("visit_owner", nt),
      visits("visits", nt);
  auto ht = Kokkos::create_mirror_view(term);
  auto ho = Kokkos::create_mirror_view(offset);
  for (int t = 0; t < nt; ++t) ht(t) = terms[t];
  for (int m = 0; m <= nm; ++m) ho(m) = to[m];
  Kokkos::deep_copy(term, ht);
  Kokkos::deep_copy(offset, ho);
  using Member = typename Kokkos::TeamPolicy<Space>::member_type;
  Kokkos::parallel_for(
      "test::membrane_team", Kokkos::TeamPolicy<Space>(Space(), nm, team_size), KOKKOS_LAMBDA(const Member& team) {
        const int m = team.league_rank(), t0 = offset(m), t1 = offset(m + 1), r = team.team_rank();
        membrane::triangle_blocks(team, m, t0, t1, partial, [&](int t) {
          sum_owner(t) = r;
          return term(t);
        });
        membrane::for_triangle_blocks(team, t0, t1, [&](int t) {
          visit_owner(t) = r;
          visits(t) += 1;
        });
        team.team_barrier();
        const Real v = membrane::block_total(partial, m, t0, t1);
        if (r == team.team_size() - 1) total(m) = v;  // the last thread's: every thread's is the same
      });
  const auto got = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), total);
  const auto so = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sum_owner);
  const auto vo = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), visit_owner);
  const auto nv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), visits);
  const auto want = reference::blocked_triangle_sums_reference(terms, to);
  for (int m = 0; m < nm; ++m) {
    EXPECT_EQ(got(m), want[m]) << "membrane " << m << " (" << kTriangles[m] << " triangles), team " << team_size;
    double plain = 0;
    for (int t = to[m]; t < to[m + 1]; ++t) plain += double(terms[t]);
    // the blocking only reorders the sum: n terms of magnitude <= 50, each addition rounding
    // by at most eps times the running sum (<= 50 n): a bound n^2 50 eps (float 6e-8, double 1.1e-16)
    const double eps = sizeof(Real) == 4 ? 6e-8 : 1.1e-16;
    EXPECT_NEAR(double(got(m)), plain, double(kTriangles[m]) * kTriangles[m] * 50 * eps) << m;
  }
  for (int t = 0; t < nt; ++t) {
    EXPECT_EQ(nv(t), 1) << "triangle " << t;
    EXPECT_EQ(vo(t), so(t)) << "triangle " << t << ": the corner pass's thread is not the one that summed it";
  }
}
}  // namespace

TEST(MembraneTeam, BlockedSumsMatchTheTwinOnEveryTeamSize) {
  check_team<double, Kokkos::Serial>(1);
  check_team<float, Kokkos::Serial>(1);
  const int c = Kokkos::DefaultHostExecutionSpace().concurrency();
  for (int ts = 1; ts <= c; ++ts) {
    check_team<double, Kokkos::DefaultHostExecutionSpace>(ts);
    check_team<float, Kokkos::DefaultHostExecutionSpace>(ts);
  }
}

TEST(MembraneTeam, PartialRangesDoNotOverlap) {
  const std::vector<int> to = offsets();
  const int nm = int(kTriangles.size());
  for (int m = 0; m + 1 < nm; ++m) {
    const int end = membrane::block_start(to[m], m) + (kTriangles[m] + membrane::kSumBlock - 1) / membrane::kSumBlock;
    EXPECT_LE(end, membrane::block_start(to[m + 1], m + 1)) << "membrane " << m;
  }
  const int last = membrane::block_start(to[nm - 1], nm - 1) +
                   (kTriangles[nm - 1] + membrane::kSumBlock - 1) / membrane::kSumBlock;
  EXPECT_LE(last, membrane::sum_blocks(to.back(), nm));
}

TEST(MembraneTeam, TeamSizeMatchesTheTwin) {
  const Kokkos::DefaultHostExecutionSpace host;
  for (int nm : {1, 2, 3, 100})
    EXPECT_EQ(membrane::membrane_team_size(host, nm), reference::membrane_team_size_reference(false, host.concurrency(), nm))
        << nm << " membranes";
  EXPECT_EQ(membrane::membrane_team_size(host, 0), reference::membrane_team_size_reference(false, host.concurrency(), 0));
}
