#pragma once
// Shape descriptors of one membrane of a mesh (host, double, Eigen): area, volume, reduced
// volume V* = V / (4 pi R0^3 / 3) with R0 = sqrt(A / 4 pi), gyration-tensor eigenvalues,
// asphericity, the profile along an axis and a shape class (criteria in docs/physics.md §6).
#include <array>
#include <string>
#include <vector>
#include "src/state/membrane_mesh.hpp"

namespace mpcflow {
// The membrane seen along a unit axis e through its vertex centroid c; heights z = (x - c).e.
// "Front" is the +e end (in a capillary with e = z along the flow: the leading end).
struct AxialProfile {
  std::array<double, 3> axis{};
  double z_min = 0, z_max = 0, length = 0;  // extent along e, length = z_max - z_min
  double r_max = 0;                         // largest distance of a vertex from the axis line
  std::vector<double> crossings;            // heights where the axis line pierces the membrane, ascending, each once
  // concavity at the two ends: z_max - (highest crossing), (lowest crossing) - z_min; 0 with no crossing
  double dimple_front = 0, dimple_rear = 0;
  // mean curvature H (1/R on a sphere, < 0 where concave) at the highest and lowest crossing:
  // the Gompper–Kroll H_i of the pierced triangle's corners interpolated barycentrically
  double h_front = 0, h_rear = 0;
};

struct MembraneShape {
  double area = 0, volume = 0, reduced_volume = 0, asphericity = 0;
  std::array<double, 3> gyration{};  // eigenvalues, ascending
  // along the symmetry axis: the eigenvector whose eigenvalue stands apart (the long axis if
  // lambda3 - lambda2 > lambda2 - lambda1, else the short one)
  bool long_axis_unique = false;
  AxialProfile profile;
  // most distinct crossings of the membrane by a line through the centroid along any of the
  // three principal axes (>= 4: an invagination, two sheets on one side)
  int max_crossings = 0;
  std::string shape_class;  // sphere, irregular, stomatocyte, prolate, discocyte, oblate
};

MembraneShape analyse_membrane(const MembraneMesh& mesh, int membrane);
// The profile of one membrane along a unit axis (e.g. the capillary axis for the flow classes).
AxialProfile axial_profile(const MembraneMesh& mesh, int membrane, const std::array<double, 3>& axis);
// Area of each triangle and signed mean curvature H_i = (L_i / sigma_i) . n_i / 2 per vertex
// from the Gompper–Kroll vectors L_i / sigma_i (n_i: area-weighted vertex normal; H = 1/R > 0
// on a sphere).
std::vector<double> triangle_areas(const MembraneMesh& mesh);
std::vector<double> mean_curvature(const MembraneMesh& mesh, const std::vector<std::array<double, 3>>& l_over_sigma);
}  // namespace mpcflow
