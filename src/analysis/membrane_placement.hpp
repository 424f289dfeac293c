#pragma once
// Placing a relaxed membrane into a capillary (the paper's start: a discocyte coaxial with the
// tube): the membrane's centroid is moved to a point and the mesh rotated so that the eigenvector
// of its gyration tensor with the smallest eigenvalue (a discocyte's symmetry axis) lies along z.
// A train of identical cells spaced evenly along the periodic axis is made of copies.
#include <array>
#include "src/state/membrane_mesh.hpp"

namespace mpcflow {
// Membrane `membrane` of `mesh`, rotated coaxial with z and centred at `centre`, as a one-
// membrane mesh (vertex and triangle order kept).
MembraneMesh place_coaxial(const MembraneMesh& mesh, int membrane, std::array<double, 3> centre);
// `count` copies of a one-membrane mesh centred on the axis (cx, cy) at z = (k + 1/2) lz / count.
MembraneMesh capillary_train(const MembraneMesh& one, int count, double cx, double cy, double lz);
}  // namespace mpcflow
