#pragma once
// Membrane snapshot as VTK XML PolyData (.vtp, ASCII), readable by ParaView: points, triangles,
// per-vertex "mean_curvature" and "membrane_id", per-triangle "area". Written to PATH.tmp and
// renamed, so an interrupted run never leaves a half-written snapshot.
#include <string>
#include <vector>
#include "src/state/membrane_mesh.hpp"

namespace mpcflow {
void write_membrane_vtp(const std::string& path, const MembraneMesh& mesh, const std::vector<double>& mean_curvature);
// Reads a snapshot written by write_membrane_vtp (the membranes split by "membrane_id"), e.g.
// the relaxed discocyte of a relax run as the start of a capillary run. Throws
// std::runtime_error naming the file and what is wrong; the mesh is checked to be closed.
MembraneMesh read_membrane_vtp(const std::string& path);
}  // namespace mpcflow
