#include "src/scene/memory_estimate.hpp"
#include <fstream>
#include <sstream>
#include <string>

namespace mpcflow {
int64_t estimate_memory_bytes(const Scene& s, int threads) {
  const double real = s.run.precision == "float" ? 4 : 8;
  double bytes = 0;
  if (s.solvent_enabled) {
    const double n = double(s.n_particles()), cells = double(s.box.nx()) * s.box.ny() * s.box.nz();
    bytes += n * (30 * real + 12) + cells * 4 * (1 + (threads > 0 ? threads : 1));
  }
  if (s.membrane.enabled) bytes += 2048.0 * s.membrane.vertices;
  return int64_t(bytes);
}

int64_t machine_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  int64_t kb = 0;
  while (f >> key >> kb) {
    if (key == "MemTotal:") return kb * 1024;
    f.ignore(1 << 10, '\n');
  }
  return 0;
}

void check_memory(const Scene& s, int threads, int64_t available) {
  const int64_t need = estimate_memory_bytes(s, threads);
  if (available > 0 && need > available) {
    std::ostringstream o;
    o.precision(3);
    o << "scene: needs about " << double(need) / (1 << 30) << " GiB (" << s.n_particles()
      << " solvent particles; solvent.density x fluid volume), the machine has " << double(available) / (1 << 30)
      << " GiB: reduce the box or solvent.density";
    throw SceneError(o.str());
  }
}
}  // namespace mpcflow
