#include "src/analysis/membrane_placement.hpp"

#include <stdexcept>
#include <Eigen/Dense>

namespace mpcflow {
MembraneMesh place_coaxial(const MembraneMesh& mesh, int m, std::array<double, 3> centre, double tilt) {
  if (m < 0 || m >= mesh.n_membranes()) throw std::invalid_argument("place_coaxial: no membrane " + std::to_string(m));
  const int v0 = mesh.vertex_offset[m], v1 = mesh.vertex_offset[m + 1];
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i = v0; i < v1; ++i) c += Eigen::Vector3d(mesh.x[i][0], mesh.x[i][1], mesh.x[i][2]);
  c /= double(v1 - v0);
  Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
  for (int i = v0; i < v1; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(mesh.x[i][0], mesh.x[i][1], mesh.x[i][2]) - c;
    g += d * d.transpose();
  }
  // eigenvectors in ascending eigenvalue order: rows of the rotation map them to z, x, y
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(g);
  Eigen::Matrix3d rot;
  rot.row(0) = es.eigenvectors().col(1);
  rot.row(1) = es.eigenvectors().col(2);
  rot.row(2) = es.eigenvectors().col(0);
  if (rot.determinant() < 0) rot.row(0) *= -1;  // a proper rotation keeps the triangles outward
  rot = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix() * rot;
  MembraneMesh out;
  for (int i = v0; i < v1; ++i) {
    const Eigen::Vector3d p = rot * (Eigen::Vector3d(mesh.x[i][0], mesh.x[i][1], mesh.x[i][2]) - c);
    out.x.push_back({p[0] + centre[0], p[1] + centre[1], p[2] + centre[2]});
  }
  for (int t = mesh.triangle_offset[m]; t < mesh.triangle_offset[m + 1]; ++t)
    out.triangles.push_back({mesh.triangles[t][0] - v0, mesh.triangles[t][1] - v0, mesh.triangles[t][2] - v0});
  out.vertex_offset.push_back(out.n_vertices());
  out.triangle_offset.push_back(int(out.triangles.size()));
  return out;
}

MembraneMesh capillary_train(const MembraneMesh& one, int count, double cx, double cy, double lz, double tilt) {
  if (one.n_membranes() != 1) throw std::invalid_argument("capillary_train: expects a one-membrane mesh");
  if (count < 1) throw std::invalid_argument("capillary_train: count must be at least 1");
  const MembraneMesh first = place_coaxial(one, 0, {cx, cy, 0.5 * lz / count}, tilt);
  MembraneMesh out;
  for (int k = 0; k < count; ++k) append_membrane(out, first, {0, 0, k * lz / count});
  return out;
}
}  // namespace mpcflow
