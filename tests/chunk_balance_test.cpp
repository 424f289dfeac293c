// The adaptive cut of the chunked cell sort (kernels/solvent/chunk_balance.hpp): it converges
// to the even split of a concentrated cost, respects its bounds, and leaves the cell list
// unchanged wherever it cuts (the last is in solvent_kernels_test.cpp, CellListMatchesReference).
#include <gtest/gtest.h>
#include <algorithm>
#include <vector>
#include "kernels/solvent/chunk_balance.hpp"
#include "src/reference/solvent_reference.hpp"

using mpcflow::solvent::ChunkPartition;
using mpcflow::solvent::rebalance_chunks;

namespace {
// The "measurement" of a count pass: each sub-block's time is the sum of the per-particle costs.
void time_sub_blocks(ChunkPartition& p, const std::vector<double>& cost) {
  for (int j = 0; j < p.chunks() * ChunkPartition::kSub; ++j) {
    double t = 0;
    for (int i = p.sub_bound(j); i < p.sub_bound(j + 1); ++i) t += cost[i];
    p.seconds(j) = t;
  }
  p.timed = true;
}
double worst_chunk(const ChunkPartition& p, const std::vector<double>& cost) {
  double worst = 0;
  for (int k = 0; k < p.chunks(); ++k) {
    double t = 0;
    for (int i = p.bound(k); i < p.bound(k + 1); ++i) t += cost[i];
    worst = std::max(worst, t);
  }
  return worst;
}
// A real run's profile: a plain stream costs 1 per particle, the 17% of the particles in the
// membrane's index range [0.30 n, 0.46 n) that take the near path 44 more (bench/RESULTS.md:
// 7 ns against 0.31 us at 1 thread).
std::vector<double> membrane_cost(int n) {
  std::vector<double> c(n, 1.0);
  for (int i = int(0.30 * n); i < int(0.46 * n); ++i)
    if (i % 6 == 0) c[i] += 44;
  return c;
}
}  // namespace

// From the equal cut the worst chunk carries ~1.6x its share; within 12 steps the cut is within
// 2% of the even split (halving the move each step: 2^-12 of the first error, plus the
// sub-block resolution n / (C 16) of the linear interpolation, which the halving also shrinks).
TEST(ChunkBalance, ConvergesToTheEvenSplitOfAConcentratedCost) {
  const int n = 160850;
  const auto cost = membrane_cost(n);
  double total = 0;
  for (double c : cost) total += c;
  for (int C : {2, 3, 4}) {
    ChunkPartition p(n, C);
    p.adaptive = true;
    const double before = worst_chunk(p, cost) / (total / C);
    for (int step = 0; step < 12; ++step) {
      time_sub_blocks(p, cost);
      rebalance_chunks(p, n);
    }
    const double after = worst_chunk(p, cost) / (total / C);
    EXPECT_GT(before, 1.15) << C << " chunks";
    EXPECT_LT(after, 1.02) << C << " chunks";
    EXPECT_EQ(p.bound(0), 0);
    EXPECT_EQ(p.bound(C), n);
    for (int k = 0; k < C; ++k) EXPECT_GE(p.bound(k + 1) - p.bound(k), n / (4 * C));
    // against the serial twin's exact even split: the cost between the two cuts is within the
    // same 2% of a chunk's share
    const std::vector<int> ref = mpcflow::reference::even_split_reference(cost, C);
    for (int k = 1; k < C; ++k) {
      double between = 0;
      for (int i = std::min(p.bound(k), ref[k]); i < std::max(p.bound(k), ref[k]); ++i) between += cost[i];
      EXPECT_LT(between, 0.02 * total / C) << C << " chunks, cut " << k << ": " << p.bound(k) << " against " << ref[k];
    }
  }
}

// A uniform cost keeps the equal cut; all the cost in one particle cannot shrink a chunk below
// n / (4 C); without a measurement, or not adaptive, nothing moves; a new particle count starts
// from the equal cut.
TEST(ChunkBalance, KeepsItsBounds) {
  const int n = 1000;
  ChunkPartition p(n, 2);
  p.adaptive = true;
  std::vector<double> uniform(n, 1.0);
  time_sub_blocks(p, uniform);
  rebalance_chunks(p, n);
  EXPECT_EQ(p.bound(1), 500);

  std::vector<double> spike(n, 0.0);
  spike[10] = 1.0;
  for (int step = 0; step < 30; ++step) {
    time_sub_blocks(p, spike);
    rebalance_chunks(p, n);
  }
  EXPECT_EQ(p.bound(1), n / 8);

  rebalance_chunks(p, n);  // no measurement since the last move
  EXPECT_EQ(p.bound(1), n / 8);
  p.adaptive = false;
  time_sub_blocks(p, uniform);
  rebalance_chunks(p, n);
  EXPECT_EQ(p.bound(1), n / 8);

  rebalance_chunks(p, 2 * n);
  EXPECT_EQ(p.bound(1), n);
  EXPECT_EQ(p.bound(2), 2 * n);
  EXPECT_FALSE(p.timed);
}
