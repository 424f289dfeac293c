#pragma once
// Counter-based random numbers: Philox4x32-10 (Salmon et al., SC'11, "Parallel random numbers:
// as easy as 1, 2, 3"). A draw is a pure function of (seed; purpose, step, item, draw number),
// so every backend and thread count sees the same numbers, and no generator state is stored.
//   key     = (seed low 32 bits, seed high 32 bits)
//   counter = (item, draw block, step, purpose)
// Each counter gives four 32-bit words. Uniforms are (w + 1/2) 2^-32, strictly inside (0, 1).
// Normals: Marsaglia's polar method (pairs (u, v) uniform in the square until s = u^2 + v^2 < 1,
// then u sqrt(-2 ln s / s) and v sqrt(-2 ln s / s), the second kept for the next call). Unit
// vectors: Marsaglia (Ann. Math. Stat. 43 (1972) 645), the same rejection pair mapped onto the
// sphere. Both avoid trigonometric functions, the collision's main arithmetic cost.
#include <cstdint>
#include "kernels/common/math.hpp"
#include "kernels/common/types.hpp"

namespace mpcflow {
struct Philox4x32 {
  uint32_t v[4];

  KOKKOS_INLINE_FUNCTION static Philox4x32 generate(uint64_t seed, uint32_t purpose, uint32_t step,
                                                    uint32_t item, uint32_t block) {
    uint32_t c0 = item, c1 = block, c2 = step, c3 = purpose;
    uint32_t k0 = uint32_t(seed), k1 = uint32_t(seed >> 32);
    for (int r = 0; r < 10; ++r) {
      const uint64_t p0 = uint64_t(0xD2511F53u) * c0;
      const uint64_t p1 = uint64_t(0xCD9E8D57u) * c2;
      const uint32_t hi0 = uint32_t(p0 >> 32), lo0 = uint32_t(p0);
      const uint32_t hi1 = uint32_t(p1 >> 32), lo1 = uint32_t(p1);
      c0 = hi1 ^ c1 ^ k0;
      c1 = lo1;
      c2 = hi0 ^ c3 ^ k1;
      c3 = lo0;
      k0 += 0x9E3779B9u;
      k1 += 0xBB67AE85u;
    }
    return Philox4x32{{c0, c1, c2, c3}};
  }
};

// The random stream of one work item (a particle, a cell, a vertex) at one step.
// Lives in registers; draws blocks of four words lazily.
template <class Real> class ItemRng {
 public:
  KOKKOS_INLINE_FUNCTION ItemRng(uint64_t seed, RngPurpose purpose, uint32_t step, uint32_t item)
      : seed_(seed), purpose_(uint32_t(purpose)), step_(step), item_(item) {}

  KOKKOS_INLINE_FUNCTION uint32_t word() {
    if (used_ == 4) {
      words_ = Philox4x32::generate(seed_, purpose_, step_, item_, block_++);
      used_ = 0;
    }
    return words_.v[used_++];
  }
  // Uniform in (0, 1), computed in double then rounded, so float and double runs draw the same
  // numbers to float precision.
  KOKKOS_INLINE_FUNCTION Real uniform() { return Real((double(word()) + 0.5) * 2.3283064365386963e-10); }

  // Standard normal (polar method); the second value of each pair is kept for the next call.
  KOKKOS_INLINE_FUNCTION Real normal() {
    if (have_spare_) { have_spare_ = false; return spare_; }
    double u, v, s;
    disc_point(u, v, s);
    const double f = math::sqrt(-2.0 * math::log(s) / s);
    spare_ = Real(v * f);
    have_spare_ = true;
    return Real(u * f);
  }

  // Uniform unit vector (isotropic): (2u sqrt(1 - s), 2v sqrt(1 - s), 1 - 2s).
  KOKKOS_INLINE_FUNCTION Vec3<Real> unit_vector() {
    double u, v, s;
    disc_point(u, v, s);
    const double f = 2.0 * math::sqrt(1.0 - s);
    return {Real(u * f), Real(v * f), Real(1.0 - 2.0 * s)};
  }

 private:
  // A point uniform in the unit disc (rejection from the square (-1, 1)^2), s = u^2 + v^2 in (0, 1).
  KOKKOS_INLINE_FUNCTION void disc_point(double& u, double& v, double& s) {
    do {
      u = 2.0 * ((double(word()) + 0.5) * 2.3283064365386963e-10) - 1.0;
      v = 2.0 * ((double(word()) + 0.5) * 2.3283064365386963e-10) - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
  }

  uint64_t seed_;
  uint32_t purpose_, step_, item_;
  uint32_t block_ = 0;
  int used_ = 4;
  Philox4x32 words_{};
  bool have_spare_ = false;
  Real spare_ = Real(0);
};
}  // namespace mpcflow
