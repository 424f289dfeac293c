#pragma once
// Velocity Verlet substeps of all membranes in one launch: a league over membranes, one team
// per membrane (on a CPU one thread, or a few when there are fewer cells than threads) that runs
// every substep of a collision step on its cell without leaving the kernel (cell_forces.hpp).
// Per substep, with BAOAB when gamma > 0 (langevin_verlet.hpp):
//   KD   v += (dt/2m) f; x += dt v (or the A O A split);
//   F    all forces at the new x;
//   K    v += (dt/2m) f, with the stability check of every vertex folded into this pass.
// The force evaluation's last pass (a gather that reads only the vertex's own position) runs K
// and the next substep's KD for each vertex, so a substep costs the force evaluation's three
// team barriers and nothing else; only the first KD of a launch is a pass of its own.
// run(n, close): n KD's, each followed by F K, except that the last F K is left out when
// close = false: the positions are then final and the forces pending, so that a pipeline can
// stream the solvent, bounce it off the triangles x0 -> x, sweep bond flips, and only then
// close the step with run(0, true) = F K, whose forces see the new bonds (no second force
// pass for flips). A membrane whose forces are stale (stale(m) = 1, set by an accepted flip)
// first recomputes them. A failing vertex stops its membrane's loop at that substep (its own
// drift is left out; the others of that pass have drifted); the lowest one is kept per
// membrane (cell_forces.hpp) and read by the host at the end of the launch (the only sync
// point).
// begin_collision_step: for a box periodic in z (Lz > 0) every membrane is moved by whole
// periods so that its first vertex lies in [0, Lz) (image_z counts the periods): coordinates
// stay bounded, so float keeps its precision however far a cell drifts, while a membrane is
// never cut (its coordinates are continuous across the boundary, forces need no minimum
// image); then x0 = x for the moving-triangle bounce-back.
#include "kernels/membrane/bond_flip.hpp"
#include "kernels/membrane/cell_forces.hpp"
#include "kernels/membrane/langevin_verlet.hpp"

namespace mpcflow::membrane {
template <bool kThermostat, class Real, class Space>
void velocity_verlet_substeps(const Space& space, const CellForces<Real, Space>& c, const View1<int, Space>& stale,
                              LangevinParams<Real> lp, Real max_step, int n, bool close) {
  const int nm = int(c.volume.extent(0));
  using Member = typename Kokkos::TeamPolicy<Space>::member_type;
  const Real kick = Real(0.5) * lp.dt / lp.mass;
  const OuCoefficients<Real> ou(lp);
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::substeps"), Kokkos::TeamPolicy<Space>(space, nm, membrane_team_size(space, nm)),
      KOKKOS_LAMBDA(const Member& team) {
        const int m = team.league_rank();
        if (c.s.unstable(m) != kStable) return;
        if (stale(m) && n > 0) c.compute(team, m);
        if (n > 0 || close) Kokkos::single(Kokkos::PerTeam(team), [&]() { stale(m) = 0; });
        if (n > 0) {
          Kokkos::parallel_for(Kokkos::TeamThreadRange(team, c.vertex_offset(m), c.vertex_offset(m + 1)),
                               [&](int i) { kick_drift_vertex<kThermostat>(c.x, c.v, c.f, lp, ou, i); });
          team.team_barrier();
        }
        // substep k's forces and closing kick, fused with substep k + 1's kick and drift
        for (int k = 0; k < n || (k == 0 && close); ++k) {
          const bool next = k + 1 < n;
          if (!next && !close) break;
          LangevinParams<Real> q = lp;
          q.substep += uint32_t(k + 1);
          const SubstepClose<Real> sc{kick, lp.dt, max_step, next ? &q : nullptr, &ou};
          c.template compute<kThermostat>(team, m, sc);
          if (c.s.unstable(m) != kStable) return;
        }
      });
}

// The step's flip sweeps (sweeps n_sweeps, numbered from p.sweep) and its closing force pass and
// half kick, run(0, true), in one launch: bit for bit bond_flip_sweep n_sweeps times and then
// velocity_verlet_substeps(0, true), with one launch (and, for many cells, one pass over the
// cells' state) fewer per step: 0-8% of the two launches' time in an A/B on one trajectory
// (bench/RESULTS.md). Returns the summed counts.
template <bool kThermostat, class Real, class Space, class Veto>
FlipCount flip_sweeps_and_close(const Space& space, const CellForces<Real, Space>& c, const FlipSweepTeam<Real, Space, Veto>& sweep,
                                FlipParams<Real> p, int n_sweeps, LangevinParams<Real> lp, Real max_step) {
  const int nm = int(c.volume.extent(0));
  using Member = typename Kokkos::TeamPolicy<Space>::member_type;
  const Real kick = Real(0.5) * lp.dt / lp.mass;
  const OuCoefficients<Real> ou(lp);
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::flips_and_close"), Kokkos::TeamPolicy<Space>(space, nm, membrane_team_size(space, nm)),
      KOKKOS_LAMBDA(const Member& team) {
        const int m = team.league_rank();
        sweep.zero_counts(team, m);
        if (c.s.unstable(m) != kStable) return;
        for (int k = 0; k < n_sweeps; ++k) {
          FlipParams<Real> q = p;
          q.sweep += uint32_t(k);
          sweep(team, m, q);
          team.team_barrier();  // the next pass reads the patched topology
        }
        Kokkos::single(Kokkos::PerTeam(team), [&]() { sweep.stale(m) = 0; });
        const SubstepClose<Real> sc{kick, lp.dt, max_step, nullptr, &ou};
        c.template compute<kThermostat>(team, m, sc);
      });
  return sweep.counts();
}

template <class Real, class Space>
void begin_collision_step(const Space& space, const Vec3View<Real, Space>& x, const Vec3View<Real, Space>& x0,
                          const Vec3View<Real, Space>& x_list, const View1<int, Space>& vertex_offset,
                          const View1<int, Space>& image_z, Real Lz) {
  const int nm = int(image_z.extent(0));
  using Member = typename Kokkos::TeamPolicy<Space>::member_type;
  Kokkos::parallel_for(
      MPCFLOW_LABEL("membrane::begin_step"), Kokkos::TeamPolicy<Space>(space, nm, membrane_team_size(space, nm)),
      KOKKOS_LAMBDA(const Member& team) {
        const int m = team.league_rank(), v0 = vertex_offset(m), v1 = vertex_offset(m + 1);
        int periods = 0;
        if (Lz > Real(0)) periods = int(math::floor(x(v0, 2) / Lz));
        team.team_barrier();  // every thread has read x(v0) before it moves
        const Real shift = Real(periods) * Lz;
        Kokkos::parallel_for(Kokkos::TeamThreadRange(team, v0, v1), [&](int i) {
          if (periods != 0) { x(i, 2) -= shift; x_list(i, 2) -= shift; }
          x0(i, 0) = x(i, 0); x0(i, 1) = x(i, 1); x0(i, 2) = x(i, 2);
        });
        Kokkos::single(Kokkos::PerTeam(team), [&]() { image_z(m) += periods; });
      });
}
}  // namespace mpcflow::membrane
