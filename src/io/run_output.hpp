#pragma once
// The run directory: scene.toml (the scene as run), summary.json, timeseries.csv, profile.csv.
#include <string>
#include <nlohmann/json.hpp>
#include "src/pipeline/run.hpp"

namespace mpcflow::io {
nlohmann::json summary_json(const Scene& scene, const RunResult& r);
void write_run_directory(const std::string& dir, const Scene& scene, const RunResult& r);
}  // namespace mpcflow::io
