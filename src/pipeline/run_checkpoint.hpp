#pragma once
// A run's checkpoint, DIR/checkpoint (format: src/io/checkpoint.hpp, docs/checkpoint.md): the
// scene as run, the run loop's position and accumulators, and the pipeline's state arrays.
#include <string>
#include "src/io/checkpoint.hpp"
#include "src/pipeline/run.hpp"

namespace mpcflow {
io::CheckpointWriter run_checkpoint(const Scene& scene, const RunLoop& loop, const Pipeline& pipe);
// Writes DIR/checkpoint atomically, keeping the previous one as DIR/checkpoint.prev; a state
// array with NaN or inf is an InstabilityError, and the previous checkpoints stay.
void write_run_checkpoint(const std::string& dir, const Scene& scene, const RunLoop& loop, const Pipeline& pipe);
// DIR/checkpoint, or DIR/checkpoint.prev when the first is missing or rejected (a crash between
// the two renames, a damaged file); `note` then says why. Throws CheckpointError if neither reads.
io::CheckpointReader read_run_checkpoint(const std::string& dir, std::string* note = nullptr);
// The scene a checkpoint was written by (as run: file and overrides).
Scene checkpoint_scene(const io::CheckpointReader& r);
// The absolute step of the state in a checkpoint (where a run --from it starts).
int64_t checkpoint_step(const io::CheckpointReader& r);
// The scene to build the pipeline that loads checkpoint r from (`scene`, the run's): the same
// with membrane.relax_steps = 0 when r carries the membrane model's bond length, the one thing
// the pipeline takes from the relaxed start mesh, whose state the checkpoint then replaces
// (~2 s of pre-relaxation per continued RBC run left out); otherwise `scene`.
Scene pipeline_scene(const Scene& scene, const io::CheckpointReader& r);
}  // namespace mpcflow
