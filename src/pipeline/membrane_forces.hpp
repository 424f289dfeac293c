#pragma once
// Force stage of the membranes (the force-compute of HOOMD-blue / LAMMPS's pair+bond+dihedral
// styles): every term of the model in one launch, a team per membrane (cell_forces.hpp). Owns
// the scratch (per-triangle geometry, bending A and B, the excluded-volume neighbour list).
//   compute(s)                 all terms -> s.f, s.energy, s.volume; clears s.forces_stale
//   term_forces(t, s, f, e)    one term alone into f, e (diagnosis, tests)
//   functor(s, ...)            the device functor the integrator runs inside its substeps
#include <sstream>
#include <string>
#include "kernels/membrane/cross_membrane_force.hpp"
#include "src/pipeline/membrane_model.hpp"
#include "src/state/membrane_state.hpp"

namespace mpcflow {
template <class Real, class Space = ExecSpace> class MembraneForces {
 public:
  MembraneForces(const MembraneModel& model, const MembraneState<Real, Space>& s)
      : m_(model), scratch_(s.n_vertices(), int(s.topo.triangles.extent(0)), s.n_membranes()),
        boxes_("membrane::boxes", s.n_membranes()) {
    Kokkos::deep_copy(scratch_.unstable, membrane::kStable);
  }
  const MembraneModel& model() const { return m_; }
  // The neighbour list's persistent arrays, by name, for a checkpoint: the list's order of
  // pairs depends on when it was last built, so an exact restart needs it as it was.
  template <class F> void list_arrays(F&& f) const {
    f("membrane.list_x", scratch_.x_list);
    f("membrane.list", scratch_.list);
    f("membrane.list_n", scratch_.list_n);
    f("membrane.list_order", scratch_.order);
    f("membrane.list_key", scratch_.key);
    f("membrane.list_valid", scratch_.list_valid);
  }
  void set_model(const MembraneModel& model) { m_ = model; }
  unsigned all_terms() const {
    return membrane::kTetherBit | membrane::kBendingBit | membrane::kAreaVolumeBit |
           (m_.spring_network ? membrane::kSpringsBit : 0u) | (m_.wall.kind != 0 ? membrane::kWallBit : 0u) |
           (m_.body_force != 0 ? membrane::kBodyForceBit : 0u);
  }

  membrane::CellForces<Real, Space> functor(const MembraneState<Real, Space>& s, unsigned terms,
                                            const Vec3View<Real, Space>& f, const View1<Real, Space>& e) const {
    membrane::CellForces<Real, Space> c;
    c.x = s.x; c.v = s.v; c.f = f; c.e = e;
    c.vertex_offset = s.vertex_offset; c.triangle_offset = s.triangle_offset;
    c.volume = s.volume; c.volume0 = s.volume0;
    c.topo = s.topo; c.springs = s.springs; c.s = scratch_;
    c.p = {m_.tether<Real>(), Real(m_.kappa), Real(m_.k_S), Real(m_.S0), Real(m_.k_V), Real(m_.k_el),
           Real(m_.list_skin * m_.bond_length), terms, m_.vertex_wall<Real>(), cross(s), Real(m_.mass * m_.body_force)};
    return c;
  }
  // Several membranes: their mutual repulsion at the current positions into f_ext, e_ext, which
  // the force passes add until the next call (before every force or substeps launch).
  bool cross(const MembraneState<Real, Space>& s) const { return m_.cross_repulsion && s.n_membranes() > 1; }
  void cross_forces(const MembraneState<Real, Space>& s) {
    if (!cross(s)) return;
    membrane::cross_membrane_force(Space(), membrane::CrossMembrane<Real, Space>{
        s.x, scratch_.f_ext, scratch_.e_ext, s.vertex_offset, boxes_, m_.tether<Real>(), Real(m_.box_z)});
  }
  membrane::CellForces<Real, Space> functor(const MembraneState<Real, Space>& s) const {
    return functor(s, all_terms(), s.f, s.energy);
  }

  void compute(MembraneState<Real, Space>& s) {
    cross_forces(s);
    membrane::cell_forces(Space(), functor(s));
    Kokkos::deep_copy(Space(), s.forces_stale, 0);
    check_list();
  }
  void term_forces(MembraneTerm t, const MembraneState<Real, Space>& s, const Vec3View<Real, Space>& f,
                   const View1<Real, Space>& e) {
    if (t == MembraneTerm::tether) cross_forces(s);
    membrane::cell_forces(Space(), functor(s, unsigned(t), f, e));
    check_list();
  }
  // A^ = L_i / sigma_i per vertex (the curvature vectors), from a bending pass with kappa = 1.
  Vec3View<Real, Space> curvature_vectors(const MembraneState<Real, Space>& s) {
    Vec3View<Real, Space> f("membrane::curv_f", s.n_vertices());
    View1<Real, Space> e("membrane::curv_e", s.n_vertices());
    auto c = functor(s, membrane::kBendingBit, f, e);
    c.p.kappa = Real(1);
    membrane::cell_forces(Space(), c);
    return scratch_.A;
  }
  const membrane::CellForceScratch<Real, Space>& scratch() const { return scratch_; }

  // Throws if a vertex had more list neighbours than kMaxList (read at the caller's sync point).
  void check_list() const {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), scratch_.list_overflow);
    for (int m = 0; m < int(h.extent(0)); ++m)
      if (h(m) > 0) {
        std::ostringstream os;
        os << "membrane " << m << ": a vertex has " << h(m) << " excluded-volume neighbours within l_c1 + skin "
           << "(at most " << membrane::kMaxList << " fit at mutual distances above l_min): the membrane has collapsed";
        throw MembraneInstabilityError(os.str());
      }
  }

 private:
  MembraneModel m_;
  membrane::CellForceScratch<Real, Space> scratch_;
  Kokkos::View<Real* [6], Kokkos::LayoutRight, typename Space::memory_space> boxes_;
};
}  // namespace mpcflow
