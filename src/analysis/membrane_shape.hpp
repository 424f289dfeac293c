#pragma once
// Shape descriptors of one membrane of a mesh (host, double, Eigen): area, volume, reduced
// volume V* = V / (4 pi R0^3 / 3) with R0 = sqrt(A / 4 pi), gyration-tensor eigenvalues,
// asphericity and a shape class (criteria in docs/physics.md §6).
#include <array>
#include <string>
#include <vector>
#include "src/state/membrane_mesh.hpp"

namespace mpcflow {
struct MembraneShape {
  double area = 0, volume = 0, reduced_volume = 0, asphericity = 0;
  std::array<double, 3> gyration{};  // eigenvalues, ascending
  // along the symmetry axis (the eigenvector whose eigenvalue stands apart): extent of the
  // membrane and the z of the points where the axis pierces it, relative to the centroid
  double axial_extent = 0;
  std::vector<double> axis_crossings;
  std::string shape_class;  // sphere, prolate, oblate, discocyte, stomatocyte
};

MembraneShape analyse_membrane(const MembraneMesh& mesh, int membrane);
// Area of each triangle and signed mean curvature H_i = (L_i / sigma_i) . n_i / 2 per vertex
// from the Gompper–Kroll vectors L_i / sigma_i (n_i: area-weighted vertex normal; H = 1/R > 0
// on a sphere).
std::vector<double> triangle_areas(const MembraneMesh& mesh);
std::vector<double> mean_curvature(const MembraneMesh& mesh, const std::vector<std::array<double, 3>>& l_over_sigma);
}  // namespace mpcflow
