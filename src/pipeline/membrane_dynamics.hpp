#pragma once
// The membranes' stages composed for one collision step (the standalone scenes use step(); a
// coupled pipeline calls the stages itself). Stages (each its own header):
//   MembraneForces      (membrane_forces.hpp)       all force terms, one launch
//   MembraneIntegrator  (membrane_integrator.hpp)   velocity Verlet / BAOAB substeps
//   BondFlipUpdater     (membrane_flip_updater.hpp) flip Monte Carlo, VolumeRamp
//   analyzers           (membrane_analyzers.hpp)    energies, curvature vectors
//
// API of one collision step of length dt (= h) with `substeps` MD substeps:
//   dyn.begin_step(s);            // volume ramp, periodic-z re-centring, s.x0 = s.x
//   dyn.run_substeps(s);          // all substeps; the last one's force pass and half kick are
//                                 // left open: s.x final, s.v half kicked
//   ... solvent streaming and bounce-back on the triangles moving s.x0 -> s.x ...
//   dyn.flip_sweep(s, veto);      // if dyn.flip_due(): flip_sweeps sweeps; veto(edge, a, b, c, d) or
//                                 // veto(a, b, c, d) -> true rejects flipping bond ab to cd
//                                 // (a device functor, called only for flips the energy
//                                 // accepted; omit it for none)
//   dyn.finish_step(s);           // forces at s.x with the new bonds, closing half kick,
//                                 // stability check; then s.f, s.v are current
//   ... collision ...
// dyn.flip_and_finish_step(s, veto) is the last two in one launch, bit for bit; dyn.step(s) does
// begin_step, run_substeps and flip_and_finish_step (the flip sweep every flip_every steps).
// Simple entry points with the old meaning: compute_forces(s) (once before the first step),
// substep(s) (one closed substep), flip_sweep(s) outside a step (the next substep first
// recomputes the forces of membranes with accepted flips).
#include <array>
#include <vector>
#include "src/pipeline/membrane_analyzers.hpp"
#include "src/pipeline/membrane_flip_updater.hpp"
#include "src/pipeline/membrane_integrator.hpp"

namespace mpcflow {
template <class Real, class Space = ExecSpace> class MembraneDynamics {
 public:
  MembraneDynamics(const MembraneModel& model, const MembraneState<Real, Space>& s)
      : m_(model), forces_(model, s), integrator_(model), flips_(model, s), ramp_(model.volume_ramp_steps) {}

  MembraneForces<Real, Space>& forces() { return forces_; }
  const MembraneForces<Real, Space>& forces() const { return forces_; }
  MembraneIntegrator<Real, Space>& integrator() { return integrator_; }
  BondFlipUpdater<Real, Space>& flip_updater() { return flips_; }
  const MembraneModel& model() const { return m_; }
  uint32_t substeps_done() const { return integrator_.substeps_done(); }
  int64_t steps_done() const { return step_; }
  // What a checkpoint needs besides the state arrays: the RNG stream counters (substep, sweep,
  // step), the flip totals, the volume ramp's start values, whether the network is on, and the
  // bond length the potentials scale with (taken from the start mesh: a checkpoint that carries
  // it needs no start mesh of the same shape; 0 = keep the model's).
  struct Counters {
    uint32_t substep = 0, sweep = 0;
    int64_t step = 0;
    membrane::FlipCount flips;
    std::vector<double> v_start, v_target;
    bool spring_network = false;
    double k_el = 0;
    double bond_length = 0;
  };
  Counters counters() const {
    return {integrator_.substeps_done(), flips_.sweeps_done(), step_, flips_.total(), ramp_.start(), ramp_.target(),
            m_.spring_network, m_.k_el, m_.bond_length};
  }
  void restore(const Counters& c) {
    if (c.bond_length > 0) m_.bond_length = c.bond_length;
    integrator_.restore_substeps(c.substep);
    flips_.restore(c.sweep, c.flips);
    step_ = c.step;
    ramp_.restore(c.v_start, c.v_target);
    m_.spring_network = c.spring_network;
    set_spring_constant(c.k_el);  // hands the model, bond length and network included, to the stages
  }
  // Proposals and acceptances summed over all sweeps.
  const membrane::FlipCount& flips() const { return flips_.total(); }
  membrane::TetherParams<Real> tether() const { return m_.tether<Real>(); }

  // Total force into s.f, per-vertex energy into s.energy, membrane volumes into s.volume.
  void compute_forces(MembraneState<Real, Space>& s) { forces_.compute(s); }
  // One term's forces into f and its energies into e.
  void term_forces(MembraneTerm t, const MembraneState<Real, Space>& s, const Vec3View<Real, Space>& f,
                   const View1<Real, Space>& e) {
    forces_.term_forces(t, s, f, e);
  }
  double potential_energy(const MembraneState<Real, Space>& s) const { return membrane_potential_energy(s); }

  // One closed substep of dt / substeps (forces current on entry, as after compute_forces).
  void substep(MembraneState<Real, Space>& s) { integrator_.run(s, forces_, 1, true); }

  void begin_step(MembraneState<Real, Space>& s) {
    ramp_.apply(s, step_);
    integrator_.begin_step(s, forces_);
  }
  void run_substeps(MembraneState<Real, Space>& s) { integrator_.run(s, forces_, m_.substeps, false); }
  bool flip_due() const { return m_.flip_every > 0 && (step_ + 1) % m_.flip_every == 0; }
  // model.flip_sweeps sweeps, each on the topology the one before patched (the positions are
  // those of the step's last drift); the counts summed.
  template <class Veto = membrane::NoFlipVeto>
  membrane::FlipCount flip_sweep(MembraneState<Real, Space>& s, Veto veto = Veto()) {
    membrane::FlipCount sum;
    for (int k = 0; k < m_.flip_sweeps; ++k) sum += flips_.sweep(s, veto);
    return sum;
  }
  void finish_step(MembraneState<Real, Space>& s) {
    integrator_.finish(s, forces_);
    ++step_;
  }
  // flip_sweep(s, veto) if flip_due(), then finish_step(s), bit for bit, in one launch: each
  // cell's state is read once for both (membrane_substeps.hpp, flip_sweeps_and_close).
  template <class Veto = membrane::NoFlipVeto>
  membrane::FlipCount flip_and_finish_step(MembraneState<Real, Space>& s, Veto veto = Veto()) {
    membrane::FlipCount c;
    if (flip_due()) c = integrator_.flips_and_finish(s, forces_, flips_, m_.flip_sweeps, veto);
    else integrator_.finish(s, forces_);
    ++step_;
    return c;
  }

  // One collision step's membrane motion: substeps, then a flip sweep every flip_every steps.
  void step(MembraneState<Real, Space>& s) {
    begin_step(s);
    run_substeps(s);
    flip_and_finish_step(s);
  }

  // The network's spring constant (a model key: a run continued from another run's state takes
  // its own scene's; the network itself, frozen or not, comes with the state).
  void set_spring_constant(double k_el) {
    m_.k_el = k_el;
    forces_.set_model(m_);
    integrator_.set_model(m_);
    flips_.set_model(m_);
  }

  // Freezes the current bonds as the RBC network and switches its forces on (the RBC of a
  // scene gets its network on the relaxed fluid shape, which is then its stress-free shape).
  void enable_spring_network(MembraneState<Real, Space>& s, double k_el) {
    s.freeze_spring_network();
    m_.spring_network = true;
    set_spring_constant(k_el);
    compute_forces(s);
  }

  std::vector<double> bending_energy(const MembraneState<Real, Space>& s) { return membrane_bending_energy(forces_, s); }
  std::vector<std::array<double, 3>> curvature_vectors(const MembraneState<Real, Space>& s) {
    return membrane_curvature_vectors(forces_, s);
  }

 private:
  MembraneModel m_;
  MembraneForces<Real, Space> forces_;
  MembraneIntegrator<Real, Space> integrator_;
  BondFlipUpdater<Real, Space> flips_;
  VolumeRamp<Real, Space> ramp_;
  int64_t step_ = 0;
};
}  // namespace mpcflow
