#pragma once
// Memory a scene needs, estimated before anything is allocated, and the machine's memory: a
// scene that cannot fit is a bad input, not a crash an hour into the run.
#include <cstdint>
#include "src/scene/scene.hpp"

namespace mpcflow {
// Peak bytes of the run: solvent x, v and their reorder spares (12 reals per particle), three
// int arrays (cell, members, reorder spare), per cell the offsets and the chunk counts of the
// counting sort (`threads` chunks), and a checkpoint's transient copies (host mirror, record
// buffer, file image: 18 reals per particle); a membrane's arrays are ~2 kB per vertex.
int64_t estimate_memory_bytes(const Scene& s, int threads);
// MemTotal from /proc/meminfo in bytes, or 0 if it cannot be read.
int64_t machine_memory_bytes();
// Throws SceneError with the estimate when it exceeds `available` (> 0).
void check_memory(const Scene& s, int threads, int64_t available);
}  // namespace mpcflow
