#pragma once
// The run directory: scene.toml (the scene as run), summary.json, timeseries.csv, profile.csv,
// checkpoint (and checkpoint.prev).
#include <stdexcept>
#include <string>
#include <nlohmann/json.hpp>
#include "src/pipeline/run.hpp"

namespace mpcflow::io {
// --out names a non-empty directory or a file (a bad input: exit status 2).
struct RunDirectoryInUse : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Before the first step: DIR must not exist or be empty (unless overwrite); it is created and a
// probe file written and removed, so an unwritable DIR fails at once (std::runtime_error).
void prepare_run_directory(const std::string& dir, bool overwrite);
void probe_run_directory(const std::string& dir);
nlohmann::json summary_json(const Scene& scene, const RunResult& r);
void write_run_directory(const std::string& dir, const Scene& scene, const RunResult& r);
}  // namespace mpcflow::io
