#include "src/analysis/membrane_shape.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/Dense>

namespace mpcflow {
namespace {
using V3 = Eigen::Vector3d;
V3 pos(const MembraneMesh& m, int i) { return {m.x[i][0], m.x[i][1], m.x[i][2]}; }

// Classes, in order: sphere (asphericity < 0.01); stomatocyte (the symmetry axis pierces the
// membrane at four or more points, or at two whose midpoint lies more than a quarter of the
// axial extent from the centroid: a cup, both sheets on one side);
// prolate (the unique axis is the long one); discocyte (oblate with a centre thickness below
// 80% of the axial extent: biconcave); oblate otherwise.
std::string classify(const MembraneShape& s, bool long_axis_unique) {
  if (s.asphericity < 0.01) return "sphere";
  const auto& z = s.axis_crossings;
  if (z.size() >= 4 || (z.size() == 2 && std::fabs(z[0] + z[1]) > 0.5 * s.axial_extent)) return "stomatocyte";
  if (long_axis_unique) return "prolate";
  if (z.size() == 2 && z[1] - z[0] < 0.8 * s.axial_extent) return "discocyte";
  return "oblate";
}
}  // namespace

std::vector<double> triangle_areas(const MembraneMesh& mesh) {
  std::vector<double> a;
  for (const auto& t : mesh.triangles)
    a.push_back(0.5 * (pos(mesh, t[1]) - pos(mesh, t[0])).cross(pos(mesh, t[2]) - pos(mesh, t[0])).norm());
  return a;
}

std::vector<double> mean_curvature(const MembraneMesh& mesh, const std::vector<std::array<double, 3>>& l_over_sigma) {
  std::vector<V3> normal(mesh.x.size(), V3::Zero());
  for (const auto& t : mesh.triangles) {
    const V3 n = (pos(mesh, t[1]) - pos(mesh, t[0])).cross(pos(mesh, t[2]) - pos(mesh, t[0]));
    for (int k = 0; k < 3; ++k) normal[t[k]] += n;
  }
  std::vector<double> h(mesh.x.size());
  for (size_t i = 0; i < h.size(); ++i)
    h[i] = 0.5 * V3(l_over_sigma[i][0], l_over_sigma[i][1], l_over_sigma[i][2]).dot(normal[i].normalized());
  return h;
}

MembraneShape analyse_membrane(const MembraneMesh& mesh, int membrane) {
  MembraneShape s;
  const int v0 = mesh.vertex_offset[membrane], v1 = mesh.vertex_offset[membrane + 1];
  const int t0 = mesh.triangle_offset[membrane], t1 = mesh.triangle_offset[membrane + 1];
  V3 com = V3::Zero();
  for (int i = v0; i < v1; ++i) com += pos(mesh, i);
  com /= double(v1 - v0);
  for (int t = t0; t < t1; ++t) {
    const auto& tr = mesh.triangles[t];
    const V3 a = pos(mesh, tr[0]) - com, b = pos(mesh, tr[1]) - com, c = pos(mesh, tr[2]) - com;
    s.area += 0.5 * (b - a).cross(c - a).norm();
    s.volume += a.dot(b.cross(c)) / 6.0;
  }
  const double r0 = std::sqrt(s.area / (4 * M_PI));
  s.reduced_volume = s.volume / (4.0 * M_PI / 3.0 * r0 * r0 * r0);
  Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
  for (int i = v0; i < v1; ++i) {
    const V3 d = pos(mesh, i) - com;
    g += d * d.transpose();
  }
  g /= double(v1 - v0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(g);
  const V3 lam = eig.eigenvalues();
  for (int k = 0; k < 3; ++k) s.gyration[k] = lam[k];
  const double rg2 = lam.sum();
  s.asphericity = ((lam[0] - lam[1]) * (lam[0] - lam[1]) + (lam[1] - lam[2]) * (lam[1] - lam[2]) +
                   (lam[2] - lam[0]) * (lam[2] - lam[0])) / (2 * rg2 * rg2);
  const bool long_unique = lam[2] - lam[1] > lam[1] - lam[0];
  const V3 u = eig.eigenvectors().col(long_unique ? 2 : 0);
  double zmin = 1e300, zmax = -1e300;
  for (int i = v0; i < v1; ++i) {
    const double z = (pos(mesh, i) - com).dot(u);
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
  }
  s.axial_extent = zmax - zmin;
  // where the axis through the centroid pierces a triangle (2D point-in-triangle in the plane
  // normal to u, then the height along u by barycentric interpolation)
  const V3 e1 = u.unitOrthogonal(), e2 = u.cross(e1);
  for (int t = t0; t < t1; ++t) {
    double px[3], py[3], pz[3];
    for (int k = 0; k < 3; ++k) {
      const V3 d = pos(mesh, mesh.triangles[t][k]) - com;
      px[k] = d.dot(e1); py[k] = d.dot(e2); pz[k] = d.dot(u);
    }
    const double det = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
    if (det == 0) continue;
    const double l1 = ((0 - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (0 - py[0])) / det;
    const double l2 = ((px[1] - px[0]) * (0 - py[0]) - (0 - px[0]) * (py[1] - py[0])) / det;
    if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
    s.axis_crossings.push_back(pz[0] + l1 * (pz[1] - pz[0]) + l2 * (pz[2] - pz[0]));
  }
  std::sort(s.axis_crossings.begin(), s.axis_crossings.end());
  s.shape_class = classify(s, long_unique);
  return s;
}
}  // namespace mpcflow
