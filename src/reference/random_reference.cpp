#include "src/reference/random_reference.hpp"
#include <cmath>

namespace mpcflow::reference {
std::array<uint32_t, 4> philox4x32_10(std::array<uint32_t, 4> ctr, std::array<uint32_t, 2> key) {
  const uint32_t multiplier[2] = {0xD2511F53u, 0xCD9E8D57u};
  const uint32_t weyl[2] = {0x9E3779B9u, 0xBB67AE85u};
  for (int round = 0; round < 10; ++round) {
    const uint64_t a = uint64_t(multiplier[0]) * ctr[0];
    const uint64_t b = uint64_t(multiplier[1]) * ctr[2];
    std::array<uint32_t, 4> out;
    out[0] = uint32_t(b >> 32) ^ ctr[1] ^ key[0];
    out[1] = uint32_t(b & 0xffffffffu);
    out[2] = uint32_t(a >> 32) ^ ctr[3] ^ key[1];
    out[3] = uint32_t(a & 0xffffffffu);
    ctr = out;
    key[0] += weyl[0];
    key[1] += weyl[1];
  }
  return ctr;
}

RandomStream::RandomStream(uint64_t seed, unsigned purpose, uint32_t step, uint32_t item)
    : seed_(seed), purpose_(purpose), step_(step), item_(item) {}

uint32_t RandomStream::next_word() {
  if (used_ == 4) {
    words_ = philox4x32_10({item_, block_, step_, purpose_},
                           {uint32_t(seed_ & 0xffffffffu), uint32_t(seed_ >> 32)});
    ++block_;
    used_ = 0;
  }
  return words_[used_++];
}

double RandomStream::uniform() { return (next_word() + 0.5) / 4294967296.0; }

// Marsaglia's polar method: (u, v) uniform in the square, kept once inside the unit disc.
void RandomStream::disc(double& u, double& v, double& s) {
  for (;;) {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
    if (s > 0.0 && s < 1.0) return;
  }
}

double RandomStream::normal() {
  if (spare_ready_) {
    spare_ready_ = false;
    return spare_;
  }
  double u, v, s;
  disc(u, v, s);
  const double scale = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * scale;
  spare_ready_ = true;
  return u * scale;
}

// Marsaglia (1972): a disc point (u, v) maps to the sphere point (2u sqrt(1-s), 2v sqrt(1-s), 1-2s).
std::array<double, 3> RandomStream::unit_vector() {
  double u, v, s;
  disc(u, v, s);
  const double w = std::sqrt(1.0 - s);
  return {2.0 * u * w, 2.0 * v * w, 1.0 - 2.0 * s};
}
}  // namespace mpcflow::reference
