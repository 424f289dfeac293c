#pragma once
// The membrane snapshots a run has taken (mesh and per-vertex mean curvature at given steps),
// kept in memory and in the checkpoint (membrane.snapshot_*, docs/checkpoint.md) and written at
// the end as DIR/membrane_<step>.vtp, so a resumed run writes the same files as one never stopped.
#include <string>
#include <utility>
#include <vector>
#include "src/io/checkpoint.hpp"
#include "src/io/membrane_vtp.hpp"
#include "src/state/membrane_mesh.hpp"

namespace mpcflow {
struct MembraneSnapshot {
  int64_t step = 0;
  MembraneMesh mesh;
  std::vector<double> curvature;
};
void write_membrane_snapshot(const std::string& dir, const MembraneSnapshot& s);

class MembraneSnapshots {
 public:
  void take(MembraneSnapshot s) { snaps_.push_back(std::move(s)); }
  void clear() { snaps_.clear(); }
  void write(const std::string& dir) const;
  void save(io::CheckpointWriter& w) const;
  // `shape`: a mesh of the run's sizes (offsets, counts); positions and triangles come from the file.
  void load(const io::CheckpointReader& r, const MembraneMesh& shape);

 private:
  std::vector<MembraneSnapshot> snaps_;
};
}  // namespace mpcflow
