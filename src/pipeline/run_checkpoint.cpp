#include "src/pipeline/run_checkpoint.hpp"

namespace mpcflow {
io::CheckpointWriter run_checkpoint(const Scene& scene, const RunLoop& loop, const Pipeline& pipe) {
  io::CheckpointWriter w;
  w.put_text("mpcflow.scene", scene.toml);
  loop.save(w);
  pipe.save_state(w);
  return w;
}

void write_run_checkpoint(const std::string& dir, const Scene& scene, const RunLoop& loop, const Pipeline& pipe) {
  const auto w = run_checkpoint(scene, loop, pipe);
  // a NaN the sampled observables have not met yet: keep the last good checkpoint instead
  if (!w.non_finite_array().empty())
    throw InstabilityError("step " + std::to_string(loop.origin() + loop.steps_done() - 1) + ": the array '" +
                           w.non_finite_array() + "' holds NaN or inf values (found writing the checkpoint)");
  w.write(dir + "/checkpoint");
}

io::CheckpointReader read_run_checkpoint(const std::string& dir, std::string* note) {
  try {
    return io::CheckpointReader::open(dir + "/checkpoint");
  } catch (const io::CheckpointError& first) {
    try {
      auto r = io::CheckpointReader::open(dir + "/checkpoint.prev");
      if (note) *note = std::string(first.what()) + "; using the previous checkpoint, " + dir + "/checkpoint.prev";
      return r;
    } catch (const io::CheckpointError&) {
      throw first;
    }
  }
}

Scene checkpoint_scene(const io::CheckpointReader& r) {
  try {
    return load_scene("", {}, r.text("mpcflow.scene"));
  } catch (const SceneError& e) {
    throw io::CheckpointError(r.origin() + ": the scene in the checkpoint is not valid for this mpcflow: " + e.what());
  }
}

int64_t checkpoint_step(const io::CheckpointReader& r) { return r.scalar<int64_t>("run.origin") + r.scalar<int64_t>("run.steps_done"); }

Scene pipeline_scene(const Scene& scene, const io::CheckpointReader& r) {
  Scene s = scene;
  if (r.has("membrane.bond_length")) s.membrane.relax_steps = 0;
  return s;
}
}  // namespace mpcflow
