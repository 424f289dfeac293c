#pragma once
// Updaters of the membranes (HOOMD-blue's updaters): the bond-flip Monte Carlo sweep and the
// target-volume ramp. Neither recomputes forces: an accepted flip marks its membrane's forces
// stale, and the next force pass (MembraneIntegrator::finish or run) sees the new bonds.
//   BondFlipUpdater::sweep(s)          one parallel sweep (bond_flip.hpp); sweep_team, take_sweeps
//                                      and add for a launch that runs sweeps with other work
//   BondFlipUpdater::sweep(s, veto)    the same, with a device functor veto(edge, a, b, c, d)
//                                      or veto(a, b, c, d) -> true rejects flipping bond ab
//                                      (to cd) that the energy accepted, e.g. because a solvent
//                                      particle sits in the tetrahedron abcd; or
//                                      membrane::EdgeMaskVeto<Space>{mask} for a per-edge mask
//   VolumeRamp::apply(s, step)         V0 of every membrane at collision step `step`
#include <vector>
#include "kernels/membrane/area_volume_force.hpp"
#include "kernels/membrane/bond_flip.hpp"
#include "src/pipeline/membrane_model.hpp"
#include "src/state/membrane_state.hpp"

namespace mpcflow {
template <class Real, class Space = ExecSpace> class BondFlipUpdater {
 public:
  BondFlipUpdater(const MembraneModel& model, const MembraneState<Real, Space>& s)
      : m_(model), scratch_(s.n_vertices(), s.topo.n_edges(), int(s.topo.triangles.extent(0)), s.n_membranes()) {}
  void set_model(const MembraneModel& model) { m_ = model; }
  // Proposals, acceptances and rejections summed over all sweeps.
  const membrane::FlipCount& total() const { return total_; }
  uint32_t sweeps_done() const { return sweep_; }
  void restore(uint32_t sweeps, const membrane::FlipCount& total) { sweep_ = sweeps; total_ = total; }

  template <class Veto = membrane::NoFlipVeto>
  membrane::FlipCount sweep(MembraneState<Real, Space>& s, Veto veto = Veto()) {
    return add(membrane::bond_flip_sweep(Space(), sweep_team(s, veto), take_sweeps(1)));
  }
  // The parts of a sweep for a launch that runs it with other work (flip_sweeps_and_close):
  // the team's functor, the parameters of the next n sweeps (then counted as done), and add()
  // for their counts.
  template <class Veto>
  membrane::FlipSweepTeam<Real, Space, Veto> sweep_team(const MembraneState<Real, Space>& s, Veto veto) const {
    return {s.topo, s.x, s.vertex_offset, s.triangle_offset, s.volume, s.volume0, s.forces_stale, scratch_, veto};
  }
  membrane::FlipParams<Real> take_sweeps(int n) {
    const membrane::FlipParams<Real> fp{m_.seed, sweep_, Real(m_.kBT), Real(m_.kappa), Real(m_.k_S), Real(m_.S0),
                                        Real(m_.k_V), m_.tether<Real>(), m_.deg_min, m_.deg_max};
    sweep_ += uint32_t(n);
    return fp;
  }
  membrane::FlipCount add(const membrane::FlipCount& c) {
    total_ += c;
    return c;
  }

 private:
  MembraneModel m_;
  membrane::FlipScratch<Real, Space> scratch_;
  uint32_t sweep_ = 0;
  membrane::FlipCount total_;
};

template <class Real, class Space = ExecSpace> class VolumeRamp {
 public:
  explicit VolumeRamp(int ramp_steps) : steps_(ramp_steps) {}
  bool active(int64_t step) const { return steps_ > 0 && step <= steps_; }
  const std::vector<double>& start() const { return start_; }
  const std::vector<double>& target() const { return target_; }
  void restore(const std::vector<double>& start, const std::vector<double>& target) { start_ = start; target_ = target; }
  // V0 = V_start + (V_target - V_start) min(1, (step + 1) / ramp_steps); V_start and V_target are
  // the volumes and targets at step 0.
  void apply(MembraneState<Real, Space>& s, int64_t step) {
    if (!active(step)) return;
    if (step == 0) {
      membrane::membrane_volume(Space(), s.topo, s.x, s.triangle_offset, s.volume);
      auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.volume);
      auto t = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.volume0);
      for (int m = 0; m < s.n_membranes(); ++m) { start_.push_back(double(v(m))); target_.push_back(double(t(m))); }
    }
    const double f = double(step + 1) / steps_;
    auto h = Kokkos::create_mirror_view(s.volume0);
    for (int m = 0; m < s.n_membranes(); ++m) h(m) = Real(start_[m] + (target_[m] - start_[m]) * (f < 1 ? f : 1));
    Kokkos::deep_copy(Space(), s.volume0, h);
  }

 private:
  int steps_;
  std::vector<double> start_, target_;
};
}  // namespace mpcflow
