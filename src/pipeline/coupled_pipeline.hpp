#pragma once
// The coupled scene: solvent + capillary wall + membranes (docs/physics.md §7). One collision
// step of length h:
//   membrane   begin_step (x0 = x), n_sub velocity-Verlet substeps of h / n_sub (no Langevin:
//              the collisions are the heat bath), the last force pass and half kick left open
//   stream     solvent stream (+ gravity on the solvent only, + wall) fused with the cell count and
//              the bounce-back on the triangles moving x0 -> x (kernels/coupling/
//              membrane_bounce_back.hpp); then the counting sort's scan and scatter
//   impulses   the recorded bounce impulses folded into the vertex velocities
//   flips      (every membrane.flip_every steps) flip sweeps whose accepted flips are vetoed when
//              their tetrahedron holds a solvent particle (flip_veto.hpp), and in the same launch
//   finish     forces with the new bonds, closing half kick, stability check
//   collision  SRD collision with the vertices as members of mass M_v (vertex_collision.hpp)
//   leak check every run.sync_every steps (default 10): point-in-mesh against the labels, put back (leak_check.hpp);
//              with run.leak_trace every step, the wrong-side particles traced first (leak_trace.hpp);
//              vertices beyond the wall stop the run (despite the vertex-wall force: docs/physics.md §7)
//   reorder    every run.reorder_every steps, the labels permuted with the particles.
#include <memory>
#include <sstream>
#include <type_traits>
#include <Kokkos_ScatterView.hpp>
#include <Kokkos_Timer.hpp>
#include "kernels/coupling/flip_veto.hpp"
#include "kernels/coupling/leak_check.hpp"
#include "kernels/coupling/membrane_bounce_back.hpp"
#include "kernels/coupling/overlap_membrane.hpp"
#include "kernels/coupling/vertex_collision.hpp"
#include "src/io/checkpoint_views.hpp"
#include "src/io/csv_rows.hpp"
#include "src/io/membrane_snapshots.hpp"
#include "src/pipeline/capillary_sample.hpp"
#include "src/pipeline/leak_trace.hpp"
#include "src/pipeline/membrane_pipeline.hpp"
#include "src/pipeline/stage_timer.hpp"
#include "src/pipeline/solvent_sample.hpp"
#include "src/state/solvent_state.hpp"

namespace mpcflow {
// Counters of the coupling since the start of the run.
struct CouplingCounts {
  int64_t bounces = 0;       // reflections on triangles
  int64_t leaks = 0;         // particles found on the wrong side by the leak check
  int64_t not_restored = 0;  // of those, left on the side found (label changed)
  int64_t particle_steps = 0;
};

template <class Real, class Exec, class Wall, bool Thermo> class CoupledPipeline final : public Pipeline {
  using mem = typename Exec::memory_space;
  // Membrane-sized work on Kokkos::Serial on host backends (types.hpp, SmallSpace). Cost: on a
  // quiet host one cell's membrane step does not use the second thread (~0.1 ms per step), and
  // several cells run one after another.
  using Small = SmallSpace<Exec>;

 public:
  CoupledPipeline(const Scene& s, const Wall& wall, observables::ProfileGeometry<Real> profile, int n_bins)
      : section_(s.membrane),
        wall_(wall),
        grid_{s.box.nx(), s.box.ny(), s.box.nz(), Real(s.box.cell)},
        state_(int(s.n_particles()), grid_.n_cells()),
        stream_{Real(s.solvent.dt), Real(s.solvent.gravity), grid_.Lx(), grid_.Ly(), grid_.Lz()},
        reorder_every_(s.run.reorder_every),
        check_every_(s.run.sync_every > 0 ? s.run.sync_every : 1),
        leak_every_(s.run.leak_trace ? 1 : s.run.sync_every > 0 ? s.run.sync_every : 10),
        profile_geom_(profile),
        capillary_(capillary_setup(s)),
        profile_bins_("mpcflow::profile_bins", n_bins),
        label_("coupling::label", int(s.n_particles())),
        label_spare_("coupling::label2", int(s.n_particles())),
        stage_({"membrane_md", "stream_bounce_count", "cell_sort", "bounce_impulses", "flips_and_finish",
                "collision", "leak_check", "reorder", "observables", "leak_build"},
               s.run.sync_every > 0 ? s.run.sync_every : default_sync_every<Exec>()) {
    const double alpha = s.solvent.alpha_deg * M_PI / 180.0;
    const int fill = (s.wall.type != "none" && s.wall.virtual_particles != "none") ? int(std::lround(s.solvent.density)) : 0;
    collide_ = {Real(std::cos(alpha)), Real(std::sin(alpha)), Real(s.solvent.kT), fill,
                s.wall.virtual_particles == "mirror", s.run.seed, 0u};
    const Wall w = wall;
    initialize_solvent(state_, coupling::box_of(grid_), Real(s.solvent.kT), s.run.seed,
                       [w](Vec3<Real> r) { return w.inside(r); });
    // membranes: the section's model at the collision step h, no Langevin friction
    const MembraneMesh mesh = coupled_initial_mesh(s);
    model_ = membrane_model(section_, mesh, s.run.seed);
    model_.dt = s.solvent.dt;
    model_.gamma = 0;
    model_.kBT = s.solvent.kT;
    model_.box_z = s.box.lz;
    model_.wall = membrane_wall(wall);  // the vertex-wall repulsion (docs/physics.md §7)
    model_.body_force = section_.gravity ? s.solvent.gravity : 0;  // membrane.gravity (docs/physics.md §7)
    ms_ = MembraneState<Real, Small>::from_mesh(mesh, std::vector<double>(mesh.n_membranes(), section_.volume), s.box.lz);
    network_pending_ = model_.spring_network && section_.network_step > 0;
    if (network_pending_) model_.spring_network = false;
    else if (model_.spring_network) ms_.freeze_spring_network();
    dyn_ = std::make_unique<MembraneDynamics<Real, Small>>(model_, ms_);
    dyn_->compute_forces(ms_);
    // the bounce-back's near particles sit in one index range: the sort's chunks follow the cost
    state_.cells.part.adaptive = true;
    vertex_cells_ = solvent::CellList<Small>(ms_.n_vertices(), grid_.n_cells(), solvent::default_chunks<Small>() > 0 ? 1 : 0);
    // membrane.bounce_back (docs/physics.md §7): the pair rule's recoil needs 1 / M_v
    bounce_.p = coupling::BounceParams<Real>::defaults(Real(1), section_.bounce_back == "pair" ? Real(1 / model_.mass) : Real(0));
    bounce_.hits = coupling::HitBuffer<Real, Exec>(std::max(4096, 16 * int(ms_.topo.triangles.extent(0))));
    // labels: inside membrane k or outside (-1), by the point-in-mesh test at the start
    coupling::build_mesh_inside(Small(), inside_, ms_.topo.triangles, ms_.x, ms_.membrane_id, ms_.vertex_offset, grid_);
    coupling::label_particles(Exec(), state_.x, label_, inside_);
    overlap_ = solvent::host_backend<Exec>::value && Exec().concurrency() > 1 && !s.run.leak_trace;
    if (s.run.leak_trace)
      trace_ = std::make_unique<LeakTrace<Real, Exec, Small>>(
          LeakTraceSetup{s.box.lx, s.box.ly, s.box.lz, s.box.cell, s.solvent.dt, s.solvent.gravity, s.wall.type, s.wall.radius, s.wall.width});
    Kokkos::fence();
  }

  void advance(uint32_t step) override {
    const Exec exec;
    shift_ = solvent::grid_shift<Real>(collide_.seed, step, grid_.a);
    if (network_pending_ && int64_t(step) == section_.network_step) {
      dyn_->enable_spring_network(ms_, section_.k_el);
      network_pending_ = false;
    }
    try {
      const auto tri = ms_.topo.triangles;
      bounce_.m.tri = tri;
      bounce_.m.x0 = ms_.x0;
      bounce_.m.x1 = ms_.x;
      if (overlap_) {
        stream_beside_substeps(exec, step);
      } else {
        stage_(0, [&] {
          dyn_->begin_step(ms_);
          dyn_->run_substeps(ms_);
        });
        if (trace_) trace_->before_stream(state_.x, state_.v, tri);
        stage_(1, [&] {
          bin_triangles();
          coupling::stream_bounce_back_and_count(exec, state_.x, state_.v, wall_, stream_, escaped_, bounce_, shift_,
                                                 grid_, state_.cells);
        });
      }
      stage_(2, [&] { solvent::finish_cell_list(exec, state_.cells); });
      collide_.step = step;
      if (overlap_) {
        stage_(5, [&] { collide_beside(exec, step, leak_due(step)); });
      } else {
        close_membranes(step, false);
        stage_(5, [&] {
          coupling::build_vertex_cell_list(Small(), ms_.x, shift_, grid_, vertex_cells_);
          solvent::srd_collision<Real, Wall, Thermo>(exec, state_.x, state_.v, state_.cells, shift_, grid_, wall_, collide_,
                                                     coupling::VertexMembers<Real, Exec>(ms_.v, vertex_cells_, Real(model_.mass)));
        });
      }
    } catch (const MembraneInstabilityError& e) {
      throw InstabilityError("step " + std::to_string(step) + ": " + e.what());
    }
    counts_.particle_steps += state_.size();
    if (leak_due(step)) stage_(6, [&] { leak_check(step); });
    if (reorder_every_ > 0 && (step + 1) % uint32_t(reorder_every_) == 0) stage_(7, [&] { reorder(exec); });
    if (step % uint32_t(check_every_) == 0) check_state(step);
    last_step_ = step + 1;
    if (section_.snapshot_every > 0 && last_step_ % section_.snapshot_every == 0) snapshots_.take(snapshot(last_step_));
  }

  void check_state(int64_t step) override {
    int out = 0;
    Kokkos::deep_copy(out, escaped_);
    if (out > 0)
      throw InstabilityError("step " + std::to_string(step) + ": " + std::to_string(out) +
                             " solvent particles ended outside the wall (bounce-back failed: check solvent.dt)");
    const int beyond = vertices_beyond_wall();
    if (beyond > 0)
      throw InstabilityError("step " + std::to_string(step) + ": " + std::to_string(beyond) +
                             " membrane vertices at or beyond the wall despite the vertex-wall repulsion (range " +
                             std::to_string(model_.wall.range) + ", strength " + std::to_string(model_.wall.strength) +
                             "): the flow pushes the membrane into the wall; use a wider wall.radius or a slower flow)");
  }

  // Observables (docs/physics.md §8): the solvent's, the total momentum, each membrane's shape
  // (the flow class along z as its shape_class), and with a capillary vves, vsol, the flow-frame
  // descriptors, the flow field in membrane 0's frame and the particles on the wrong side.
  Sample sample() override {
    Sample out;
    stage_(8, [&] {
      sample_solvent(state_, profile_geom_, profile_bins_, out);
      // total momentum: solvent (mass 1) + vertices (mass M_v), conserved without wall and gravity
      auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ms_.v);
      const MembraneMesh mesh = ms_.to_mesh();
      const auto eb = dyn_->bending_energy(ms_);
      double vves = 0;
      const std::vector<double> vz_label = solvent_vz_by_label();
      for (int m = 0; m < mesh.n_membranes(); ++m) {
        std::array<double, 3> p{0, 0, 0};
        const int n = mesh.vertex_offset[m + 1] - mesh.vertex_offset[m];
        double v2 = 0;
        for (int i = mesh.vertex_offset[m]; i < mesh.vertex_offset[m + 1]; ++i)
          for (int d = 0; d < 3; ++d) {
            p[d] += model_.mass * double(v(i, d));
            v2 += double(v(i, d)) * v(i, d);
          }
        for (int d = 0; d < 3; ++d) out.momentum[d] += p[d];
        vves += p[2];
        MembraneShape sh = analyse_membrane(mesh, m);
        const double vz = p[2] / (model_.mass * n);
        if (capillary_.on) add_flow_shape(mesh, m, capillary_.axis, vz, sh, out);
        // kinetic temperature of the vertices about their centre of mass (equipartition with the
        // solvent bath: 1 kBT within sqrt(2 / (3n - 3)), docs/physics.md §7)
        const double p2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        out.scalars.push_back({"membrane." + std::to_string(m) + ".vertex_temperature",
                               (model_.mass * v2 - p2 / (model_.mass * n)) / (3.0 * (n - 1))});
        // the enclosed fluid's mean axial velocity beside the vertices' (p[2] / (M_v n)): carried along
        out.scalars.push_back({"membrane." + std::to_string(m) + ".interior_vz", vz_label[m + 1]});
        out.membranes.push_back({sh, eb[m]});
      }
      vves /= model_.mass * ms_.n_vertices();
      const double vsol = vz_label[0];
      if (capillary_.on) {
        out.scalars.push_back({"capillary.vves", vves});
        out.scalars.push_back({"capillary.vsol", vsol});
        out.scalars.push_back({"leaks.wrong_side", double(label_mismatches())});
        double z_ref = 0;
        for (int i = mesh.vertex_offset[0]; i < mesh.vertex_offset[1]; ++i) z_ref += mesh.x[i][2];
        field_.sample(state_.x, state_.v, ms_.x, ms_.v, capillary_, z_ref / mesh.vertex_offset[1], out);
      }
      const auto& sh = out.membranes[0].shape;
      const auto& f = out.scalars;
      auto named = [&](const std::string& key) {
        for (const auto& x : f)
          if (x.first == key) return x.second;
        return 0.0;
      };
      series_ << last_step_ << ',' << last_step_ * model_.dt << ',' << out.temperature << ',' << vves << ',' << vsol
              << ',' << out.mean_vz << ',' << sh.reduced_volume << ',' << sh.asphericity << ','
              << named("membrane.0.lmax") << ',' << named("membrane.0.rmax") << ',' << named("membrane.0.ldmp") << ','
              << named("membrane.0.h_front") << ',' << named("membrane.0.h_rear") << ',' << sh.shape_class << ','
              << counts_.bounces << ',' << counts_.leaks << ',' << counts_.not_restored << ',' << dyn_->flips().accepted
              << ',' << named("membrane.0.ldmp_rim") << ',' << named("membrane.0.azimuthal_spread") << ','
              << named("membrane.0.vertex_temperature") << ',' << named("membrane.0.rim_tilt") << ','
              << named("membrane.0.rim_tilt_x") << ',' << named("membrane.0.rim_tilt_y") << ','
              << named("membrane.0.cross_ellipticity") << '\n';
    });
    return out;
  }

  std::vector<std::pair<std::string, int64_t>> counters() const override {
    return {{"bounces", counts_.bounces},
            {"leaks", counts_.leaks},
            {"not_restored", counts_.not_restored},
            {"particle_steps", counts_.particle_steps}};
  }

  void write_outputs(const std::string& dir) const override {
    io::write_file_atomic(dir + "/coupled_timeseries.csv", std::string(kSeriesColumns) + "\n" + series_.str());
    snapshots_.write(dir);
    if (trace_) trace_->write(dir);
    write_membrane_snapshot(dir, snapshot(last_step_));
  }

  // Checkpoints: the solvent, its labels, the membranes (membrane_checkpoint.hpp), the counters
  // and, on a resume, the output records (coupled_timeseries.csv so far, the snapshots), so a
  // resumed run writes the files of one never stopped.
  void save_state(io::CheckpointWriter& w) const override {
    io::put_view(w, "solvent.x", state_.x);
    io::put_view(w, "solvent.v", state_.v);
    io::put_view(w, "coupling.label", label_);
    save_membrane_state(w, ms_, *dyn_);
    w.put_scalar<int32_t>("membrane.network_pending", network_pending_);
    const std::vector<int64_t> c{counts_.bounces, counts_.leaks, counts_.not_restored, counts_.particle_steps};
    w.put("coupling.counts", c);
    w.put_text("coupling.series_csv", series_.str());
    w.put_scalar<int64_t>("coupling.last_step", last_step_);
    snapshots_.save(w);
  }
  void load_state(const io::CheckpointReader& r, bool resume) override {
    io::get_view(r, "solvent.x", state_.x);
    io::get_view(r, "solvent.v", state_.v);
    io::get_view(r, "coupling.label", label_);
    load_membrane_state(r, ms_, *dyn_);
    model_.bond_length = dyn_->model().bond_length;  // the checkpoint's, if it carries one
    network_pending_ = r.scalar<int32_t>("membrane.network_pending") != 0;
    last_step_ = r.scalar<int64_t>("coupling.last_step");
    if (!resume) {
      // a new run from this state: the network (if the old run froze one) stays and the new
      // scene's k_el applies, as kappa and the other model keys do (the standalone pipeline alike)
      dyn_->set_spring_constant(section_.k_el);
      return;
    }
    const auto c = r.get<int64_t>("coupling.counts");
    if (c.size() != 4) throw io::CheckpointError(r.origin() + ": coupling.counts of another version");
    counts_ = {c[0], c[1], c[2], c[3]};
    try {
      series_.str(io::pad_csv_rows(r.text("coupling.series_csv"), kSeriesColumns));
    } catch (const std::runtime_error& e) {
      throw io::CheckpointError(r.origin() + ": " + e.what());
    }
    series_.seekp(0, std::ios::end);
    snapshots_.load(r, ms_.to_mesh());
  }

  int n_particles() const override { return state_.size() + ms_.n_vertices(); }
  const std::vector<StageTime>& stage_times() const override { return stage_.times(); }
  // Solvent x, v then vertex x, v.
  std::vector<double> positions_and_velocities() const override {
    auto a = host_snapshot(state_.x, state_.v);
    const auto b = host_snapshot(ms_.x, ms_.v);
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }

  const CouplingCounts& counts() const { return counts_; }
  // The state, for the benchmarks' fixtures (bench/coupling_bench.cpp).
  const SolventState<Real, Exec>& solvent() const { return state_; }
  const MembraneState<Real, Small>& membrane() const { return ms_; }
  // Per label (-1 outside, then membranes 0, 1, ...): how many solvent particles carry it.
  std::vector<int64_t> label_census() const {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), label_);
    std::vector<int64_t> n(ms_.n_membranes() + 1, 0);
    for (size_t i = 0; i < h.extent(0); ++i) ++n[h(i) + 1];
    return n;
  }
  // Particles whose label disagrees with a fresh point-in-mesh test of the current state.
  int label_mismatches() {
    const Exec exec;
    const auto fresh = label_spare_;  // the reorder's scratch, free between steps: no allocation per sample
    coupling::build_mesh_inside(Small(), inside_, ms_.topo.triangles, ms_.x, ms_.membrane_id, ms_.vertex_offset, grid_);
    coupling::label_particles(exec, state_.x, fresh, inside_);
    int bad = 0;
    const auto lab = label_;
    Kokkos::parallel_reduce(
        "coupling::label_mismatches", Kokkos::RangePolicy<Exec>(exec, 0, state_.size()),
        KOKKOS_LAMBDA(const int i, int& n) { n += fresh(i) != lab(i); }, bad);
    return bad;
  }

  // The most a vertex may move in one collision step (n_sub x the substeps' step limit): what
  // the overlapped stream widens the membranes' reach by.
  double max_move_per_step() const { return model_.substeps * model_.max_step * model_.bond_length; }

  // Stage helpers; public because nvcc's extended (device) lambdas need a public enclosing function.
  void bin_triangles() {
    coupling::bin_triangles(Small(), bounce_.m.bins, ms_.topo.triangles, ms_.x0, ms_.x, ms_.membrane_id,
                            ms_.n_membranes(), coupling::box_of(grid_), Real(0.5) * grid_.a, bounce_.p.push, false);
  }

  // Host backends with two or more threads (overlap_membrane.hpp): the substeps, the bins and
  // the vertices' cells on one thread beside the stream of the particles out of the membranes'
  // reach, then the rest of the stream. Stage membrane_md is the side task's own time, spent
  // inside stream_bounce_count's (the stages' sum exceeds the step by it).
  void stream_beside_substeps(const Exec& exec, uint32_t step) {
    if constexpr (solvent::host_backend<Exec>::value) {  // overlap_ is false elsewhere
      double md_seconds = 0;
      stage_(1, [&] {
        dyn_->begin_step(ms_);
        const Real max_move = Real(max_move_per_step());
        coupling::build_reach(Small(), reach_, ms_.x0, ms_.vertex_offset, coupling::box_of(grid_), max_move,
                              bounce_.p.reach_margin());
        coupling::stream_far_beside(exec, state_.x, state_.v, wall_, stream_, escaped_, reach_, shift_, grid_, state_.cells,
                                    [&] {
                                      Kokkos::Timer t;
                                      dyn_->run_substeps(ms_);
                                      bin_triangles();
                                      coupling::build_vertex_cell_list(Small(), ms_.x, shift_, grid_, vertex_cells_);
                                      n_occupied_ = coupling::occupied_cells<Small, Exec>(vertex_cells_, occupied_);
                                      md_seconds = t.seconds();
                                    });
        const Real out = coupling::reach_excess(Small(), reach_, ms_.x, ms_.membrane_id);
        if (out > Real(0))
          throw InstabilityError("step " + std::to_string(step) + ": a membrane vertex moved " +
                                 std::to_string(double(out + max_move)) + " a beyond its start-of-step box in one " +
                                 "collision step, more than the " + std::to_string(double(max_move)) +
                                 " a (substeps x membrane step limit) the solvent's stream assumed: the membrane is unstable");
        coupling::stream_marked_and_count(exec, state_.x, state_.v, wall_, stream_, escaped_, bounce_, shift_, grid_,
                                          state_.cells);
      });
      stage_.add(0, md_seconds);
    }
  }
  // The bounce impulses, then the flip sweeps and the closing forces in one launch (stages 3-4): timed by stage_ in
  // a sequence of launches, by their own clock when run beside the collision.
  void close_membranes(uint32_t step, bool beside) {
    const auto run = [&](int k, auto&& f) {
      if (!beside) return stage_(k, f);
      Kokkos::Timer t;
      f();
      stage_.add(k, t.seconds());
    };
    run(3, [&] {
      const auto b = coupling::apply_bounce_impulses(Small(), bounce_.hits, ms_.topo.triangles, ms_.v, Real(model_.mass));
      counts_.bounces += b.hits;
      if (b.lost > 0)
        throw InstabilityError("step " + std::to_string(step) + ": " + std::to_string(b.hits) +
                               " membrane bounces overflowed the hit buffer of " + std::to_string(bounce_.hits.capacity()) +
                               " (solvent too fast near the membrane?)");
    });
    run(4, [&] {
      const coupling::FlipVetoTest<Real, Exec> veto{ms_.x, state_.x, state_.cells.offset, state_.cells.members, shift_, grid_};
      dyn_->flip_and_finish_step(ms_, veto);
    });
  }

  // Host backends with two or more threads: the collision of the cells without vertices beside
  // stages 3-4 and, on a leak-check step, the check's serial builds (overlap_membrane.hpp; the
  // builds read the vertices' positions and bonds, which the collision leaves alone), then the
  // cells with vertices.
  void collide_beside(const Exec& exec, uint32_t step, bool leak_builds) {
    if constexpr (solvent::host_backend<Exec>::value) {  // overlap_ is false elsewhere
      using Members = coupling::VertexMembers<Real, Exec>;
      const solvent::CellCollision<Real, Wall, Thermo, Exec, Members> collide{
          state_.x, state_.v, state_.cells.offset, state_.cells.members, shift_, grid_, wall_, collide_,
          Members(ms_.v, vertex_cells_, Real(model_.mass))};
      coupling::srd_collision_beside(exec, collide, grid_.n_cells(), occupied_, n_occupied_,
                                     [&] {
                                       close_membranes(step, true);
                                       if (!leak_builds) return;
                                       Kokkos::Timer t;
                                       build_leak_structures();
                                       stage_.add(9, t.seconds());
                                     });
    }
  }

  bool leak_due(int64_t step) const { return step % leak_every_ == 0; }
  // The leak check's point-in-mesh columns and near bins at the final positions and bonds (flips
  // changed the bounce-back's triangles).
  void build_leak_structures() {
    const auto tri = ms_.topo.triangles;
    coupling::build_mesh_inside(Small(), inside_, tri, ms_.x, ms_.membrane_id, ms_.vertex_offset, grid_);
    coupling::bin_triangles(Small(), near_, tri, ms_.x, ms_.x, ms_.membrane_id, ms_.n_membranes(), coupling::box_of(grid_),
                            Real(0.5) * grid_.a, bounce_.p.push, false);
  }
  void leak_check(int64_t step) {
    const Exec exec;
    const auto tri = ms_.topo.triangles;
    if (!overlap_) build_leak_structures();  // overlapped: built beside the collision
    if (trace_ && trace_->after_step(step, label_, state_.x, inside_, near_, bounce_.hits, ms_.x0, ms_.x, tri) == 0) return;
    const auto c = coupling::check_leaks(exec, state_.x, label_, state_.cells, shift_, grid_, inside_, near_, bounce_.p.push);
    counts_.leaks += c.wrong;
    counts_.not_restored += c.wrong - c.restored;
  }

  void reorder(const Exec& exec) {
    const auto members = state_.cells.members;
    const auto lab = label_, spare = label_spare_;
    Kokkos::parallel_for(
        "coupling::reorder_labels", Kokkos::RangePolicy<Exec>(exec, 0, state_.size()),
        KOKKOS_LAMBDA(const int k) { spare(k) = lab(members(k)); });
    std::swap(label_, label_spare_);
    state_.reorder(exec);
  }

  int vertices_beyond_wall() const {
    if constexpr (!walls::has_wall<Wall>::value) return 0;
    const Wall w = wall_;
    const auto x = ms_.x;
    const Real lz = grid_.Lz();
    int out = 0;
    Kokkos::parallel_reduce(
        "coupling::vertices_beyond_wall", Kokkos::RangePolicy<Small>(0, ms_.n_vertices()),
        KOKKOS_LAMBDA(const int i, int& n) {
          Vec3<Real> r = load3(x, i);
          r.z = math::wrap(r.z, lz);
          n += !w.inside(r);
        },
        out);
    return out;
  }

  MembraneSnapshot snapshot(int64_t step) const {
    MembraneSnapshot s{step, ms_.to_mesh(), {}};
    s.curvature = mean_curvature(s.mesh, dyn_->curvature_vectors(ms_));
    return s;
  }

  // Mean axial velocity of the solvent per label, element label + 1 (0 outside, k + 1 inside
  // membrane k): one pass, per-thread sums (ScatterView, as the flow field's bins).
  std::vector<double> solvent_vz_by_label() const {
    const int n_labels = ms_.n_membranes() + 1;
    Kokkos::View<double* [2], Kokkos::LayoutRight, typename Exec::memory_space> sums("coupling::vz_by_label", n_labels);
    Kokkos::Experimental::ScatterView<double* [2], Kokkos::LayoutRight, Exec> sv(sums);
    const auto v = state_.v;
    const auto lab = label_;
    Kokkos::parallel_for(
        "coupling::vz_by_label", Kokkos::RangePolicy<Exec>(0, state_.size()), KOKKOS_LAMBDA(const int i) {
          auto a = sv.access();
          a(lab(i) + 1, 0) += 1.0;
          a(lab(i) + 1, 1) += double(v(i, 2));
        });
    Kokkos::Experimental::contribute(sums, sv);
    const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sums);
    std::vector<double> out(n_labels);
    for (int k = 0; k < n_labels; ++k) out[k] = h(k, 0) > 0 ? h(k, 1) / h(k, 0) : 0.0;
    return out;
  }

 private:
  // coupled_timeseries.csv's columns (the rows of sample() in this order)
  static constexpr const char* kSeriesColumns =
      "step,time,temperature,vves,vsol,vz_all,reduced_volume,asphericity,lmax,rmax,ldmp,h_front,h_rear,shape_class,"
      "bounces,leaks,leaks_not_restored,flips_accepted,ldmp_rim,azimuthal_spread,vertex_temperature,rim_tilt,"
      "rim_tilt_x,rim_tilt_y,cross_ellipticity";
  // Fenced stage timing on every call (host backends: free; a device build would sample it as
  // SolventPipeline does).

  MembraneSection section_;
  Wall wall_;
  Grid<Real> grid_;
  SolventState<Real, Exec> state_;
  solvent::StreamParams<Real> stream_;
  solvent::CollisionParams<Real> collide_{};
  Vec3<Real> shift_{0, 0, 0};
  int reorder_every_;
  int check_every_;  // escapes and vertices beyond the wall: run.sync_every, else every step
  int leak_every_;   // leak check: run.sync_every, else every 10 steps
  observables::ProfileGeometry<Real> profile_geom_;
  CapillarySetup capillary_;
  Kokkos::View<double* [2], Kokkos::LayoutRight, mem> profile_bins_;
  View1<int, Exec> label_, label_spare_;
  StageTimer stage_;
  Kokkos::View<int, mem> escaped_{"mpcflow::escaped"};
  MembraneModel model_;
  MembraneState<Real, Small> ms_;
  std::unique_ptr<MembraneDynamics<Real, Small>> dyn_;
  bool network_pending_ = false;
  solvent::CellList<Small> vertex_cells_;
  coupling::MembraneBounce<Real, Exec, Wall> bounce_;
  coupling::MembraneReach<Real, Exec> reach_;
  bool overlap_ = false;  // stream_beside_substeps, collide_beside
  View1<int, Exec> occupied_;  // the cells holding vertices (collide_beside)
  int n_occupied_ = 0;
  coupling::MeshInside<Real, Exec> inside_;
  coupling::TriangleBins<Real, Exec> near_;
  std::unique_ptr<LeakTrace<Real, Exec, Small>> trace_;  // run.leak_trace only
  CouplingCounts counts_;
  std::ostringstream series_;
  int64_t last_step_ = 0;
  FlowFieldSampler<Real, Exec> field_;
  MembraneSnapshots snapshots_;
};
}  // namespace mpcflow
