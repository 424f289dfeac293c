#pragma once
// Small scenes for tests that run whole pipelines many times: a capillary of ~570 particles with
// flow, and a 42-vertex vesicle deflating over 10 steps. Tests add their [run] keys by override.
namespace mpcflow::test {
inline const char* tiny_capillary = R"(
[box]
lx = 10
ly = 10
lz = 4
[solvent]
density = 5
gravity = 0.01
[wall]
type = "cylinder"
radius = 3
)";
inline const char* tiny_vesicle = R"(
[membrane]
vertices = 42
area = 60
volume = 30
volume_ramp_steps = 10
)";
}  // namespace mpcflow::test
