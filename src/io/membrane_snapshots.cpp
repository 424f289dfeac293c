#include "src/io/membrane_snapshots.hpp"

#include <iomanip>
#include <sstream>

namespace mpcflow {
void write_membrane_snapshot(const std::string& dir, const MembraneSnapshot& s) {
  std::ostringstream name;
  name << dir << "/membrane_" << std::setw(9) << std::setfill('0') << s.step << ".vtp";
  write_membrane_vtp(name.str(), s.mesh, s.curvature);
}

void MembraneSnapshots::write(const std::string& dir) const {
  for (const auto& s : snaps_) write_membrane_snapshot(dir, s);
}

void MembraneSnapshots::save(io::CheckpointWriter& w) const {
  std::vector<int64_t> steps;
  std::vector<double> x, h;
  std::vector<int32_t> tri;
  for (const auto& s : snaps_) {
    steps.push_back(s.step);
    for (const auto& p : s.mesh.x) x.insert(x.end(), p.begin(), p.end());
    for (const auto& t : s.mesh.triangles) tri.insert(tri.end(), t.begin(), t.end());
    h.insert(h.end(), s.curvature.begin(), s.curvature.end());
  }
  w.put("membrane.snapshot_step", steps);
  w.put("membrane.snapshot_x", x);
  w.put("membrane.snapshot_triangles", tri);
  w.put("membrane.snapshot_curvature", h);
}

void MembraneSnapshots::load(const io::CheckpointReader& r, const MembraneMesh& shape) {
  const auto steps = r.get<int64_t>("membrane.snapshot_step");
  const auto x = r.get<double>("membrane.snapshot_x");
  const auto tri = r.get<int32_t>("membrane.snapshot_triangles");
  const auto h = r.get<double>("membrane.snapshot_curvature");
  const size_t nv = shape.x.size(), nt = shape.triangles.size();
  if (x.size() != steps.size() * 3 * nv || tri.size() != steps.size() * 3 * nt || h.size() != steps.size() * nv)
    throw io::CheckpointError(r.origin() + ": membrane snapshots of another mesh size");
  snaps_.clear();
  for (size_t k = 0; k < steps.size(); ++k) {
    MembraneSnapshot s{steps[k], shape, std::vector<double>(h.begin() + k * nv, h.begin() + (k + 1) * nv)};
    for (size_t i = 0; i < nv; ++i) s.mesh.x[i] = {x[3 * (k * nv + i)], x[3 * (k * nv + i) + 1], x[3 * (k * nv + i) + 2]};
    for (size_t t = 0; t < nt; ++t) s.mesh.triangles[t] = {tri[3 * (k * nt + t)], tri[3 * (k * nt + t) + 1], tri[3 * (k * nt + t) + 2]};
    snaps_.push_back(std::move(s));
  }
}
}  // namespace mpcflow
