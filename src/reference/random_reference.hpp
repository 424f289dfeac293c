#pragma once
// Reference random numbers, written independently of kernels/common/rng.hpp from the Philox
// paper (Salmon et al. 2011) and the mapping documented in docs/physics.md:
// key = seed, counter = (item, block, step, purpose); uniform = (w + 1/2) / 2^32;
// normals by Marsaglia's polar method (first value returned, second kept); unit vectors by
// Marsaglia's 1972 disc-to-sphere map.
#include <array>
#include <cstdint>

namespace mpcflow::reference {
std::array<uint32_t, 4> philox4x32_10(std::array<uint32_t, 4> counter, std::array<uint32_t, 2> key);

class RandomStream {
 public:
  RandomStream(uint64_t seed, unsigned purpose, uint32_t step, uint32_t item);
  double uniform();
  double normal();
  std::array<double, 3> unit_vector();

 private:
  uint32_t next_word();
  void disc(double& u, double& v, double& s);
  uint64_t seed_;
  uint32_t purpose_, step_, item_, block_ = 0;
  std::array<uint32_t, 4> words_{};
  int used_ = 4;
  bool spare_ready_ = false;
  double spare_ = 0.0;
};
}  // namespace mpcflow::reference
