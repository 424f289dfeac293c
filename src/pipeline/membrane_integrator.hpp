#pragma once
// Integration method of the membranes (HOOMD-blue's integration method, LAMMPS's fix nve /
// fix langevin): velocity Verlet substeps, BAOAB Langevin when gamma > 0, in one launch for all
// membranes (membrane_substeps.hpp), with the stability check folded into the force pass and
// read once per call.
//   begin_step(s)               periodic-z re-centring (box_z > 0) and x0 = x
//   run(s, forces, n, close)    n substeps of dt / substeps; close = false leaves the last
//                               force evaluation and half kick to finish(), so that flips (and
//                               the solvent's bounce-back) can come between
//   finish(s, forces)           forces at the final positions and the closing half kick
//   flips_and_finish(...)       a step's flip sweeps and finish() in one launch
#include <sstream>
#include <string>
#include "kernels/membrane/membrane_substeps.hpp"
#include "src/pipeline/membrane_flip_updater.hpp"
#include "src/pipeline/membrane_forces.hpp"

namespace mpcflow {
template <class Real, class Space = ExecSpace> class MembraneIntegrator {
 public:
  explicit MembraneIntegrator(const MembraneModel& model) : m_(model) {}
  void set_model(const MembraneModel& model) { m_ = model; }
  uint32_t substeps_done() const { return substep_; }
  void restore_substeps(uint32_t n) { substep_ = n; }
  bool pending() const { return pending_; }
  Real dt() const { return Real(m_.dt / m_.substeps); }

  void begin_step(MembraneState<Real, Space>& s, const MembraneForces<Real, Space>& forces) {
    membrane::begin_collision_step(Space(), s.x, s.x0, forces.scratch().x_list, s.vertex_offset, s.image_z,
                                   Real(m_.box_z));
  }

  void run(MembraneState<Real, Space>& s, MembraneForces<Real, Space>& forces, int n, bool close) {
    if (pending_ && n > 0) throw std::logic_error("membrane integrator: finish() the open substep first");
    const auto lp = langevin();
    forces.cross_forces(s);
    const auto c = forces.functor(s);
    if (m_.gamma > 0) membrane::velocity_verlet_substeps<true>(Space(), c, s.forces_stale, lp, max_step(), n, close);
    else membrane::velocity_verlet_substeps<false>(Space(), c, s.forces_stale, lp, max_step(), n, close);
    substep_ += uint32_t(n);
    pending_ = n > 0 ? !close : (pending_ && !close);
    check(s, forces);
  }
  void finish(MembraneState<Real, Space>& s, MembraneForces<Real, Space>& forces) { run(s, forces, 0, true); }
  // n_sweeps flip sweeps, then finish(), in one launch (flip_sweeps_and_close): bit for bit the
  // sweeps of `flips` and then finish().
  template <class Veto>
  membrane::FlipCount flips_and_finish(MembraneState<Real, Space>& s, MembraneForces<Real, Space>& forces,
                                       BondFlipUpdater<Real, Space>& flips, int n_sweeps, Veto veto) {
    const auto lp = langevin();
    forces.cross_forces(s);  // positions only: the flips do not change them
    const auto c = forces.functor(s);
    const auto sweep = flips.sweep_team(s, veto);
    const auto fp = flips.take_sweeps(n_sweeps);
    const membrane::FlipCount n =
        m_.gamma > 0 ? membrane::flip_sweeps_and_close<true>(Space(), c, sweep, fp, n_sweeps, lp, max_step())
                     : membrane::flip_sweeps_and_close<false>(Space(), c, sweep, fp, n_sweeps, lp, max_step());
    pending_ = false;
    check(s, forces);
    return flips.add(n);
  }

 private:
  // The next substep's integration parameters (its noise keyed by substep_), and the step limit.
  membrane::LangevinParams<Real> langevin() const {
    return {dt(), Real(m_.mass), Real(m_.gamma), Real(m_.kBT), m_.seed, substep_};
  }
  Real max_step() const { return Real(m_.max_step * m_.bond_length); }

  // The sync point: lowest failing vertex of each membrane (8 * local vertex + reason).
  void check(MembraneState<Real, Space>& s, MembraneForces<Real, Space>& forces) {
    forces.check_list();
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), forces.scratch().unstable);
    for (int m = 0; m < int(h.extent(0)); ++m)
      if (h(m) != membrane::kStable) {
        auto vo = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.vertex_offset);
        throw MembraneInstabilityError(diagnose(s, forces, vo(m) + h(m) / 8, membrane::Instability(h(m) % 8)));
      }
  }

  std::string diagnose(MembraneState<Real, Space>& s, MembraneForces<Real, Space>& forces, int i,
                       membrane::Instability why) {
    static const char* what[] = {"", "a non-finite position, velocity or force", "a displacement above the limit",
                                 "a bond shorter than l_min", "a bond longer than l_max",
                                 "a position at or beyond the wall"};
    std::ostringstream os;
    os << "membrane unstable by substep " << substep_ << ": vertex " << i << " has " << what[int(why)]
       << " (dt = " << dt() << ", step limit " << max_step() << ")";
    Vec3View<Real, Space> f("membrane::diag_f", s.n_vertices());
    View1<Real, Space> e("membrane::diag_e", s.n_vertices());
    double worst = -1;
    MembraneTerm worst_term = MembraneTerm::tether;
    for (MembraneTerm t : kMembraneTerms) {
      if (!(forces.all_terms() & unsigned(t))) continue;
      forces.term_forces(t, s, f, e);
      auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(f, i, Kokkos::ALL()));
      const double fi = std::sqrt(double(h(0)) * h(0) + double(h(1)) * h(1) + double(h(2)) * h(2));
      if (!(fi <= worst)) { worst = fi; worst_term = t; }
    }
    os << "; largest force there: " << term_name(worst_term) << " |f| = " << worst
       << "; reduce the membrane time step or raise the substeps";
    return os.str();
  }

  MembraneModel m_;
  uint32_t substep_ = 0;
  bool pending_ = false;
};
}  // namespace mpcflow
