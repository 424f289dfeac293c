#pragma once
// Orchestration of the membrane: force terms, substeps (velocity Verlet, optional Langevin
// thermostat), bond-flip sweeps with topology rebuild, and the stability check that names the
// offending term and vertex. Owns the scratch Views; the kernels live in kernels/membrane/.
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>
#include "kernels/membrane/area_volume_force.hpp"
#include "kernels/membrane/bending_force.hpp"
#include "kernels/membrane/bond_flip.hpp"
#include "kernels/membrane/langevin_verlet.hpp"
#include "kernels/membrane/stability_check.hpp"
#include "kernels/membrane/tether_force.hpp"
#include "src/state/membrane_state.hpp"

namespace mpcflow {
// Membrane model and integration parameters (units a = m_solvent = kBT = 1).
struct MembraneModel {
  double kappa = 20, k_S = 4000, S0 = 0.41, k_V = 1;
  // Tether and excluded volume: limits as multiples of the initial mean bond length b (see
  // docs/physics.md §6): the flat middle [l_c1, l_c0] brackets b, l_max = 1.4 b admits the
  // longest bonds of the initial sphere mesh (1.29 b), and a vertex cannot pass through a
  // triangle without either coming within l_c1 of its corners or stretching its area far from S0.
  double k_b = 80, l_min = 0.67, l_c1 = 0.85, l_c0 = 1.15, l_max = 1.4, bond_length = 1;
  bool spring_network = false;
  double k_el = 0;
  double mass = 10, gamma = 0, kBT = 1, dt = 0.005;
  int substeps = 1, flip_every = 0, deg_min = 3, deg_max = 9;
  // Target volumes move linearly from the initial volumes to volume0 over this many steps (a
  // deflation from a sphere to V* = 0.59 at once would put ~1e4 kBT into the k_V term).
  int volume_ramp_steps = 0;
  double max_step = 0.1;  // largest displacement per substep, in units of b
  uint64_t seed = 1;
  // The paper's mean bond length for S0: an equilateral triangle of area S0.
  static double bond_length_for_area(double s0) { return std::sqrt(4.0 * s0 / std::sqrt(3.0)); }
};

struct MembraneInstabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class MembraneTerm { tether, bending, area_volume, springs };
inline const char* term_name(MembraneTerm t) {
  switch (t) {
    case MembraneTerm::tether: return "tether/excluded volume";
    case MembraneTerm::bending: return "bending";
    case MembraneTerm::area_volume: return "area/volume constraint";
    default: return "spring network";
  }
}

template <class Real, class Space = ExecSpace> class MembraneDynamics {
 public:
  MembraneDynamics(const MembraneModel& model, const MembraneState<Real, Space>& s) : m_(model) {
    const int n = s.n_vertices();
    A_ = Vec3View<Real, Space>("membrane::bending_A", n);
    B_ = View1<Real, Space>("membrane::bending_B", n);
    winner_ = View1<int64_t, Space>("membrane::flip_winner", n);
  }
  uint32_t substeps_done() const { return substep_; }
  // What a checkpoint needs besides the state arrays: the RNG stream counters (substep, sweep,
  // step), the flip totals, the volume ramp's start values and whether the network is on.
  struct Counters {
    uint32_t substep = 0, sweep = 0, step = 0;
    membrane::FlipCount flips;
    std::vector<double> v_start, v_target;
    bool spring_network = false;
    double k_el = 0;
  };
  Counters counters() const { return {substep_, sweep_, step_, flips_, v_start_, v_target_, m_.spring_network, m_.k_el}; }
  void restore(const Counters& c) {
    substep_ = c.substep; sweep_ = c.sweep; step_ = c.step; flips_ = c.flips;
    v_start_ = c.v_start; v_target_ = c.v_target;
    m_.spring_network = c.spring_network;
    m_.k_el = c.k_el;
  }
  // Flip proposals and acceptances summed over the sweeps done by step().
  const membrane::FlipCount& flips() const { return flips_; }

  membrane::TetherParams<Real> tether() const {
    const Real b = Real(m_.bond_length);
    return {Real(m_.k_b), b * Real(m_.l_min), b * Real(m_.l_c1), b * Real(m_.l_c0), b * Real(m_.l_max)};
  }

  // Adds one term's forces to f and its energies to e (the volume must be current).
  void add_term(MembraneTerm term, MembraneState<Real, Space>& s, const Vec3View<Real, Space>& f,
                const View1<Real, Space>& e) {
    const Space space;
    switch (term) {
      case MembraneTerm::tether:
        membrane::build_vertex_cells(space, cells_, s.x, tether().l_c1);
        membrane::tether_force(space, s.topo, cells_, s.x, f, e, tether());
        break;
      case MembraneTerm::bending:
        membrane::bending_curvature(space, s.topo, s.x, A_, B_, e, Real(m_.kappa));
        membrane::bending_force(space, s.topo, s.x, A_, B_, f);
        break;
      case MembraneTerm::area_volume:
        membrane::area_volume_force(space, s.topo, s.x, s.membrane_id, s.vertex_offset, s.volume, s.volume0, f, e,
                                    membrane::AreaVolumeParams<Real>{Real(m_.k_S), Real(m_.S0), Real(m_.k_V)});
        break;
      case MembraneTerm::springs:
        membrane::spring_network_force(space, s.springs, s.x, f, e, Real(m_.k_el));
        break;
    }
  }
  int n_terms() const { return m_.spring_network ? 4 : 3; }

  // Total force into s.f, per-vertex energy into s.energy, membrane volumes into s.volume.
  void compute_forces(MembraneState<Real, Space>& s) {
    Kokkos::deep_copy(Space(), s.f, Real(0));
    Kokkos::deep_copy(Space(), s.energy, Real(0));
    membrane::membrane_volume(Space(), s.topo, s.x, s.triangle_offset, s.volume);
    for (int t = 0; t < n_terms(); ++t) add_term(MembraneTerm(t), s, s.f, s.energy);
  }

  // Potential energy of the last compute_forces (a host sum in index order: deterministic).
  double potential_energy(const MembraneState<Real, Space>& s) const {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.energy);
    double u = 0;
    for (int i = 0; i < int(h.extent(0)); ++i) u += double(h(i));
    return u;
  }

  // One substep of dt / substeps; the forces in s.f must be current on entry (call
  // compute_forces once before the first step) and are current on exit.
  void substep(MembraneState<Real, Space>& s) {
    const Space space;
    const Real dt = Real(m_.dt / m_.substeps), mass = Real(m_.mass);
    const membrane::LangevinParams<Real> lp{dt, mass, Real(m_.gamma), Real(m_.kBT), m_.seed, substep_};
    if (m_.gamma > 0) membrane::kick_drift<true>(space, s.x, s.v, s.f, lp);
    else membrane::kick_drift<false>(space, s.x, s.v, s.f, lp);
    compute_forces(s);
    membrane::kick(space, s.v, s.f, dt, mass);
    ++substep_;
    check(s, dt);
  }

  // One MPC-step's worth of membrane motion: substeps, then a flip sweep every flip_every steps.
  void step(MembraneState<Real, Space>& s) {
    if (m_.volume_ramp_steps > 0 && int(step_) <= m_.volume_ramp_steps) ramp_volume(s);
    for (int k = 0; k < m_.substeps; ++k) substep(s);
    ++step_;
    if (m_.flip_every > 0 && step_ % m_.flip_every == 0) {
      const auto c = flip_sweep(s);
      flips_.proposed += c.proposed;
      flips_.accepted += c.accepted;
      compute_forces(s);
    }
  }

  // Freezes the current bonds as the RBC network and switches its forces on (the RBC of a
  // scene gets its network on the relaxed fluid shape, which is then its stress-free shape).
  void enable_spring_network(MembraneState<Real, Space>& s, double k_el) {
    s.freeze_spring_network();
    m_.spring_network = true;
    m_.k_el = k_el;
    compute_forces(s);
  }

  // Bending energy of each membrane (host sums in index order).
  std::vector<double> bending_energy(const MembraneState<Real, Space>& s) {
    View1<Real, Space> e("membrane::bending_e", s.n_vertices());
    membrane::bending_curvature(Space(), s.topo, s.x, A_, B_, e, Real(m_.kappa));
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e);
    auto vo = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.vertex_offset);
    std::vector<double> out(s.n_membranes(), 0.0);
    for (int m = 0; m < s.n_membranes(); ++m)
      for (int i = vo(m); i < vo(m + 1); ++i) out[m] += double(h(i));
    return out;
  }
  // L_i / sigma_i per vertex (Gompper–Kroll curvature vectors, for the mean curvature).
  std::vector<std::array<double, 3>> curvature_vectors(const MembraneState<Real, Space>& s) {
    View1<Real, Space> e("membrane::bending_e", s.n_vertices());
    membrane::bending_curvature(Space(), s.topo, s.x, A_, B_, e, Real(1));
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), A_);
    std::vector<std::array<double, 3>> out(s.n_vertices());
    for (int i = 0; i < s.n_vertices(); ++i) out[i] = {double(h(i, 0)), double(h(i, 1)), double(h(i, 2))};
    return out;
  }

  // One parallel sweep of bond flips.
  membrane::FlipCount flip_sweep(MembraneState<Real, Space>& s) {
    const Space space;
    membrane::membrane_volume(space, s.topo, s.x, s.triangle_offset, s.volume);
    const membrane::FlipParams<Real> fp{m_.seed, sweep_++, Real(m_.kBT), Real(m_.kappa), Real(m_.k_S), Real(m_.S0),
                                        Real(m_.k_V), tether(), m_.deg_min, m_.deg_max};
    const auto acc = membrane::bond_flip_sweep(space, s.topo, s.x, s.membrane_id, s.volume, s.volume0, winner_, fp);
    if (!membrane::rebuild_topology(space, s.topo, s.n_vertices()))
      throw std::runtime_error("membrane: bond flips broke the surface topology");
    return acc;
  }

 private:
  void ramp_volume(MembraneState<Real, Space>& s) {
    if (step_ == 0) {
      membrane::membrane_volume(Space(), s.topo, s.x, s.triangle_offset, s.volume);
      auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.volume);
      auto t = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), s.volume0);
      for (int m = 0; m < s.n_membranes(); ++m) { v_start_.push_back(double(v(m))); v_target_.push_back(double(t(m))); }
    }
    const double f = double(step_ + 1) / m_.volume_ramp_steps;
    auto h = Kokkos::create_mirror_view(s.volume0);
    for (int m = 0; m < s.n_membranes(); ++m) h(m) = Real(v_start_[m] + (v_target_[m] - v_start_[m]) * (f < 1 ? f : 1));
    Kokkos::deep_copy(Space(), s.volume0, h);
  }

  void check(MembraneState<Real, Space>& s, Real dt) {
    membrane::Instability why;
    const auto tp = tether();
    const int i = membrane::stability_check(Space(), s.topo, s.x, s.v, s.f, dt, Real(m_.max_step * m_.bond_length),
                                            tp.l_min, tp.l_max, why);
    if (i < s.n_vertices()) throw MembraneInstabilityError(diagnose(s, i, why, dt));
  }

  std::string diagnose(MembraneState<Real, Space>& s, int i, membrane::Instability why, Real dt) {
    static const char* what[] = {"", "a non-finite position, velocity or force", "a displacement above the limit",
                                 "a bond shorter than l_min", "a bond longer than l_max"};
    std::ostringstream os;
    os << "membrane unstable at substep " << substep_ << ": vertex " << i << " has " << what[int(why)]
       << " (dt = " << dt << ", step limit " << m_.max_step * m_.bond_length << ")";
    Vec3View<Real, Space> f("membrane::diag_f", s.n_vertices());
    View1<Real, Space> e("membrane::diag_e", s.n_vertices());
    double worst = -1;
    MembraneTerm worst_term = MembraneTerm::tether;
    for (int t = 0; t < n_terms(); ++t) {
      Kokkos::deep_copy(Space(), f, Real(0));
      add_term(MembraneTerm(t), s, f, e);
      auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(f, i, Kokkos::ALL()));
      const double fi = std::sqrt(double(h(0)) * h(0) + double(h(1)) * h(1) + double(h(2)) * h(2));
      if (!(fi <= worst)) { worst = fi; worst_term = MembraneTerm(t); }
    }
    os << "; largest force there: " << term_name(worst_term) << " |f| = " << worst
       << "; reduce the membrane time step or raise the substeps";
    return os.str();
  }

  MembraneModel m_;
  Vec3View<Real, Space> A_;
  View1<Real, Space> B_;
  View1<int64_t, Space> winner_;
  membrane::VertexCells<Real, Space> cells_;
  uint32_t substep_ = 0, sweep_ = 0, step_ = 0;
  membrane::FlipCount flips_;
  std::vector<double> v_start_, v_target_;
};
}  // namespace mpcflow
