// Assembles the pipeline from the scene: precision x wall x thermostat are chosen here, once,
// so the kernels carry no run-time switches for them.
#include "src/pipeline/coupled_pipeline.hpp"
#include "src/pipeline/membrane_pipeline.hpp"
#include "src/pipeline/solvent_pipeline.hpp"
#include "kernels/walls/cylinder_wall.hpp"
#include "kernels/walls/no_wall.hpp"
#include "kernels/walls/slit_wall.hpp"

namespace mpcflow {
namespace {
template <class Real, class Exec, class Wall>
std::unique_ptr<Pipeline> with_thermostat(const Scene& s, const Wall& w, observables::ProfileGeometry<Real> g, int bins) {
  if (s.coupled()) {
    if (s.solvent.thermostat == "mbs") return std::make_unique<CoupledPipeline<Real, Exec, Wall, true>>(s, w, g, bins);
    return std::make_unique<CoupledPipeline<Real, Exec, Wall, false>>(s, w, g, bins);
  }
  if (s.solvent.thermostat == "mbs") return std::make_unique<SolventPipeline<Real, Exec, Wall, true>>(s, w, g, bins);
  return std::make_unique<SolventPipeline<Real, Exec, Wall, false>>(s, w, g, bins);
}

template <class Real, class Exec> std::unique_ptr<Pipeline> with_wall(const Scene& s) {
  const Real cx = Real(s.box.lx / 2), cy = Real(s.box.ly / 2), dq = Real(s.output.profile_bin);
  if (s.wall.type == "cylinder") {
    const int bins = int(std::ceil(s.wall.radius / dq));
    return with_thermostat<Real, Exec>(s, walls::CylinderWall<Real>{Real(s.wall.radius), cx, cy},
                                       {observables::ProfileAxis::radial, cx, cy, dq}, bins);
  }
  const int bins = int(std::ceil(s.box.ly / dq));
  const observables::ProfileGeometry<Real> across{observables::ProfileAxis::y, cx, cy, dq};
  if (s.wall.type == "slit") {
    const Real half = Real(s.wall.width / 2);
    return with_thermostat<Real, Exec>(s, walls::SlitWall<Real>{cy - half, cy + half}, across, bins);
  }
  return with_thermostat<Real, Exec>(s, walls::NoWall<Real>{}, across, bins);
}

template <class Exec> std::unique_ptr<Pipeline> with_precision(const Scene& s) {
  if (s.membrane.enabled && !s.solvent_enabled) {
    if (s.run.precision == "float") return std::make_unique<MembranePipeline<float, Exec>>(s);
    return std::make_unique<MembranePipeline<double, Exec>>(s);
  }
  if (s.run.precision == "float") return with_wall<float, Exec>(s);
  return with_wall<double, Exec>(s);
}
}  // namespace

std::unique_ptr<Pipeline> make_pipeline(const Scene& s) { return with_precision<Kokkos::DefaultExecutionSpace>(s); }
std::unique_ptr<Pipeline> make_serial_pipeline(const Scene& s) { return with_precision<Kokkos::Serial>(s); }
}  // namespace mpcflow
