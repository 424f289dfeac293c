#pragma once
// Placing a relaxed membrane into a capillary (the paper's start: a discocyte coaxial with the
// tube): the membrane's centroid is moved to a point and the mesh rotated so that the eigenvector
// of its gyration tensor with the smallest eigenvalue (a discocyte's symmetry axis) lies along z.
// A train of identical cells spaced evenly along the periodic axis is made of copies.
#include <array>
#include "src/state/membrane_mesh.hpp"

namespace mpcflow {
// Membrane `membrane` of `mesh`, rotated coaxial with z and centred at `centre`, as a one-
// membrane mesh (vertex and triangle order kept); then tilted by `tilt` radians about the x axis
// (the short axis turns from z towards -y: pi/2 stands the disc edge-on, its plane holding z).
MembraneMesh place_coaxial(const MembraneMesh& mesh, int membrane, std::array<double, 3> centre, double tilt = 0);
// `count` copies of a one-membrane mesh, placed as by place_coaxial (with `tilt`) on the axis
// (cx, cy) at z = (k + 1/2) lz / count.
MembraneMesh capillary_train(const MembraneMesh& one, int count, double cx, double cy, double lz, double tilt = 0);
}  // namespace mpcflow
