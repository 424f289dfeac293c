// Counter-based RNG: known-answer test against the Philox4x32-10 reference vectors
// (Random123 kat_vectors), and the statistics of the derived uniform/normal/unit-vector draws.
#include <gtest/gtest.h>
#include <cmath>
#include "kernels/common/rng.hpp"

using mpcflow::Philox4x32;

namespace {
// Random123's kat_vectors, philox4x32 10 rounds: counter, key -> output.
// Our generate() maps (item, block, step, purpose) -> counter and seed -> key.
Philox4x32 kat(uint32_t c0, uint32_t c1, uint32_t c2, uint32_t c3, uint32_t k0, uint32_t k1) {
  return Philox4x32::generate((uint64_t(k1) << 32) | k0, c3, c2, c0, c1);
}
}  // namespace

TEST(Rng, PhiloxKnownAnswers) {
  const auto z = kat(0, 0, 0, 0, 0, 0);
  EXPECT_EQ(z.v[0], 0x6627e8d5u);
  EXPECT_EQ(z.v[1], 0xe169c58du);
  EXPECT_EQ(z.v[2], 0xbc57ac4cu);
  EXPECT_EQ(z.v[3], 0x9b00dbd8u);
  const auto f = kat(0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu);
  EXPECT_EQ(f.v[0], 0x408f276du);
  EXPECT_EQ(f.v[1], 0x41c83b0eu);
  EXPECT_EQ(f.v[2], 0xa20bc7c6u);
  EXPECT_EQ(f.v[3], 0x6d5451fdu);
  const auto p = kat(0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u, 0xa4093822u, 0x299f31d0u);
  EXPECT_EQ(p.v[0], 0xd16cfe09u);
  EXPECT_EQ(p.v[1], 0x94fdccebu);
  EXPECT_EQ(p.v[2], 0x5001e420u);
  EXPECT_EQ(p.v[3], 0x24126ea1u);
}

// Normals: mean 0, variance 1, fourth moment 3, each within 5 standard errors of 2e5 draws
// (a false alarm has probability below 1e-5 per moment).
TEST(Rng, NormalMoments) {
  const int n = 200000;
  double m1 = 0, m2 = 0, m4 = 0;
  for (int i = 0; i < n / 2; ++i) {
    mpcflow::ItemRng<double> rng(12345u, mpcflow::RngPurpose::collision, 7u, uint32_t(i));
    for (int k = 0; k < 2; ++k) {
      const double x = rng.normal();
      m1 += x; m2 += x * x; m4 += x * x * x * x;
    }
  }
  m1 /= n; m2 /= n; m4 /= n;
  EXPECT_NEAR(m1, 0.0, 5.0 * std::sqrt(1.0 / n));
  EXPECT_NEAR(m2, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m4, 3.0, 5.0 * std::sqrt(96.0 / n));
}

// Unit vectors are isotropic: <n_d> = 0 and <n_d^2> = 1/3 per component (5 standard errors).
TEST(Rng, UnitVectorIsotropic) {
  const int n = 100000;
  double s[3] = {0, 0, 0}, q[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    mpcflow::ItemRng<double> rng(99u, mpcflow::RngPurpose::collision, 3u, uint32_t(i));
    const auto u = rng.unit_vector();
    EXPECT_NEAR(norm(u), 1.0, 1e-12);
    for (int d = 0; d < 3; ++d) { s[d] += u[d]; q[d] += u[d] * u[d]; }
  }
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(s[d] / n, 0.0, 5.0 * std::sqrt(1.0 / (3.0 * n)));
    EXPECT_NEAR(q[d] / n, 1.0 / 3.0, 5.0 * std::sqrt(4.0 / (45.0 * n)));
  }
}

