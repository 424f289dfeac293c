#include "src/scene/membrane_start.hpp"
#include <algorithm>
#include <cmath>
#include "src/analysis/membrane_placement.hpp"
#include "src/io/membrane_vtp.hpp"
#include "src/pipeline/membrane_relax.hpp"

namespace mpcflow {
MembraneMesh membrane_initial_mesh(const MembraneSection& m) {
  if (!m.initial_mesh.empty()) return read_membrane_vtp(m.initial_mesh);
  MembraneMesh mesh = make_sphere_mesh(m.vertices, sphere_radius_for_triangle_area(m.vertices, m.area / (2 * m.vertices - 4)));
  if (m.initial_shape == "oblate") deform_to_spheroid(mesh, m.oblate_ratio);
  if (m.initial_shape == "prolate") deform_to_spheroid(mesh, m.prolate_ratio);
  return mesh;
}

namespace {
MembraneMesh placed_train(const Scene& s, const MembraneMesh& one) {
  const double cx = s.box.lx / 2, cy = s.box.ly / 2;
  const double tilt = s.membrane.tilt * M_PI / 180;
  const MembraneMesh placed = place_coaxial(one, 0, {cx, cy, s.box.lz / 2}, tilt);  // as the train places each
  double r_max = 0, z_lo = 1e300, z_hi = -1e300;
  for (const auto& p : placed.x) {
    r_max = std::max(r_max, std::hypot(p[0] - cx, p[1] - cy));
    z_lo = std::min(z_lo, p[2]);
    z_hi = std::max(z_hi, p[2]);
  }
  const int n = s.membrane.count;
  // clearance a/4 from a cylinder wall: the paper's coaxial discocyte (R0 / Rcap = 0.71) reaches
  // r = 7.3-7.5 a in Rcap = 8 a (its rim fluctuates by ~0.1 a), so one cell would exclude the
  // paper's start; a/4 keeps 2.5 times the rim's fluctuation off the wall
  const double clearance = 0.25 * s.box.cell;
  if (s.wall.type == "cylinder" && r_max > s.wall.radius - clearance)
    throw SceneError("scene key 'wall.radius' = " + std::to_string(s.wall.radius) + ": the membrane reaches r = " +
                     std::to_string(r_max) + " from the axis; allowed: radius >= " + std::to_string(r_max + clearance) +
                     " (a clearance of box.cell / 4)");
  if (s.wall.type == "slit" && 2 * r_max > s.wall.width - 2 * s.box.cell)
    throw SceneError("scene key 'wall.width' = " + std::to_string(s.wall.width) + ": the membrane is " +
                     std::to_string(2 * r_max) + " wide; allowed: width >= " + std::to_string(2 * r_max + 2 * s.box.cell));
  // the leak check takes each membrane in one periodic image: less than half the box each way
  if (z_hi - z_lo > 0.9 * s.box.lz / n || 2 * r_max > 0.9 * std::min(s.box.lx, s.box.ly))
    throw SceneError("scene key 'membrane.count' = " + std::to_string(n) + ": " + std::to_string(n) +
                     " membranes of length " + std::to_string(z_hi - z_lo) + " and width " + std::to_string(2 * r_max) +
                     " do not fit the box " + std::to_string(s.box.lx) + " x " + std::to_string(s.box.ly) + " x " +
                     std::to_string(s.box.lz) + "; allowed: length < 0.9 box.lz / count, width < 0.9 box.lx, box.ly");
  // the train's first cell at membrane.z (coordinates need not lie in the box: unwrapped)
  MembraneMesh train = capillary_train(one, n, cx, cy, s.box.lz, tilt);
  const double dz = s.membrane.z - 0.5 * s.box.lz / n;
  for (auto& p : train.x) p[2] += dz;
  return train;
}
}  // namespace

MembraneMesh coupled_initial_mesh(const Scene& s) {
  const MembraneMesh start = membrane_initial_mesh(s.membrane);
  if (s.membrane.relax_steps == 0) return placed_train(s, start);
  return placed_train(s, relax_membrane(start, s.membrane, s.solvent.kT, s.run.seed, s.membrane.relax_steps));
}

void check_coupled_start(const Scene& s) { placed_train(s, membrane_initial_mesh(s.membrane)); }
}  // namespace mpcflow
