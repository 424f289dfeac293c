#pragma once
// Small scenes for tests that run whole pipelines many times: a capillary of ~570 particles with
// flow, a 42-vertex vesicle deflating over 10 steps, and that vesicle in a capillary. Tests add their [run] keys by override.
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
// Coupled: a 42-vertex vesicle (R ~ 1.5) in a capillary R = 4 of ~2500 particles with flow.
inline const char* tiny_coupled = R"(
[box]
lx = 10
ly = 10
lz = 10
[solvent]
density = 5
gravity = 0.02
[wall]
type = "cylinder"
radius = 4
[membrane]
vertices = 42
area = 30
volume = 14
volume_ramp_steps = 0
flip_every = 1
)";
}  // namespace mpcflow::test
