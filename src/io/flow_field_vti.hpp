#pragma once
// The vesicle-frame flow field as files: VTK ImageData (.vti, ParaView: one cell per (r, zeta)
// bin, x = r, y = zeta, cell arrays density, v_r, v_z and the vector (v_r, v_z, 0) for glyphs
// and stream lines) and CSV (r, zeta, density, v_r, v_z per bin centre); both with the membrane's
// vertices per sample per bin (membrane_vertices) where the map has them. Both written to a
// temporary name and renamed.
#include <string>
#include "src/analysis/flow_field_map.hpp"

namespace mpcflow::io {
void write_flow_field_vti(const std::string& path, const analysis::FlowFieldMap& map);
std::string flow_field_csv(const analysis::FlowFieldMap& map);
}  // namespace mpcflow::io
