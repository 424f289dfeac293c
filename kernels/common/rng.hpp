#pragma once
// Counter-based random numbers: Philox4x32-10 (Salmon et al., SC'11, "Parallel random numbers:
// as easy as 1, 2, 3"). A draw is a pure function of (seed; purpose, step, item, draw number),
// so every backend and thread count sees the same numbers, and no generator state is stored.
//   key     = (seed low 32 bits, seed high 32 bits)
//   counter = (item, draw block, step, purpose)
// Each counter gives four 32-bit words. Uniforms are (w + 1/2) 2^-32, strictly inside (0, 1);
// normals come from Box–Muller on consecutive word pairs (both outputs used).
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

  // Standard normal, Box–Muller; the second value of each pair is kept for the next call.
  KOKKOS_INLINE_FUNCTION Real normal() {
    if (have_spare_) { have_spare_ = false; return spare_; }
    const double u1 = (double(word()) + 0.5) * 2.3283064365386963e-10;
    const double u2 = (double(word()) + 0.5) * 2.3283064365386963e-10;
    const double r = math::sqrt(-2.0 * math::log(u1));
    const double phi = 2.0 * math::pi<double>() * u2;
    spare_ = Real(r * math::sin(phi));
    have_spare_ = true;
    return Real(r * math::cos(phi));
  }

  // Uniform unit vector (isotropic): z uniform in (-1, 1), azimuth uniform.
  KOKKOS_INLINE_FUNCTION Vec3<Real> unit_vector() {
    const double z = 2.0 * ((double(word()) + 0.5) * 2.3283064365386963e-10) - 1.0;
    const double phi = 2.0 * math::pi<double>() * ((double(word()) + 0.5) * 2.3283064365386963e-10);
    const double s = math::sqrt(1.0 - z * z);
    return {Real(s * math::cos(phi)), Real(s * math::sin(phi)), Real(z)};
  }

 private:
  uint64_t seed_;
  uint32_t purpose_, step_, item_;
  uint32_t block_ = 0;
  int used_ = 4;
  Philox4x32 words_{};
  bool have_spare_ = false;
  Real spare_ = Real(0);
};
}  // namespace mpcflow
