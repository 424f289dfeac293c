#pragma once
// The initial membranes of a scene (host side: load_scene checks them before a run).
#include "src/scene/scene.hpp"
#include "src/state/membrane_mesh.hpp"

namespace mpcflow {
// The mesh of membrane.initial_mesh (resolved by load_scene), else a sphere of mean triangle
// area S0 = area / (2 vertices - 4), optionally oblate.
MembraneMesh membrane_initial_mesh(const MembraneSection& m);
// The membranes of a coupled scene: the [membrane] mesh, relaxed standalone for
// membrane.relax_steps steps (membrane_relax.hpp; seconds of work), coaxial with the box axis
// (its short axis along z, place_coaxial), membrane.count copies spaced evenly along z. Throws
// SceneError if they do not fit the capillary (one box.cell clearance) or the periodic box.
MembraneMesh coupled_initial_mesh(const Scene& s);
// The same checks on the mesh before its relaxation (cheap: load_scene's check; the relaxed
// shape is checked again when the run builds it).
void check_coupled_start(const Scene& s);
}  // namespace mpcflow
