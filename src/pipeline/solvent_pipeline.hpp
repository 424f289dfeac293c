#pragma once
// The solvent pipeline: grid shift -> stream (+ gravity, + wall bounce-back) fused with the
// sort's count pass -> scan and scatter of the counting sort -> SRD collision (+ virtual
// particles, + thermostat) -> every n steps the reordering.
// Wall type and thermostat are template parameters: a scene without them pays for neither.
#include "kernels/solvent/cell_list.hpp"
#include "kernels/solvent/srd_collision.hpp"
#include "kernels/solvent/stream.hpp"
#include "src/io/checkpoint_views.hpp"
#include "src/pipeline/pipeline.hpp"
#include "src/pipeline/stage_timer.hpp"
#include "src/pipeline/solvent_sample.hpp"
#include "src/state/host_snapshot.hpp"
#include "src/state/solvent_state.hpp"

namespace mpcflow {
template <class Real, class Exec, class Wall, bool Thermo> class SolventPipeline final : public Pipeline {
 public:
  SolventPipeline(const Scene& s, const Wall& wall, observables::ProfileGeometry<Real> profile, int n_bins)
      : wall_(wall),
        grid_{s.box.nx(), s.box.ny(), s.box.nz(), Real(s.box.cell)},
        state_(int(s.n_particles()), grid_.n_cells()),
        stream_{Real(s.solvent.dt), Real(s.solvent.gravity), grid_.Lx(), grid_.Ly(), grid_.Lz()},
        reorder_every_(s.run.reorder_every),
        check_every_(s.run.sync_every > 0 ? s.run.sync_every : default_sync_every<Exec>()),
        profile_geom_(profile),
        profile_bins_("mpcflow::profile_bins", n_bins),
        stage_({"stream_count", "cell_sort", "collision", "reorder", "observables"}, check_every_) {
    state_.cells.part.adaptive = true;  // the sort's chunks follow the threads' measured speed (chunk_balance.hpp)
    const double alpha = s.solvent.alpha_deg * M_PI / 180.0;
    const int fill = (s.wall.type != "none" && s.wall.virtual_particles != "none") ? int(std::lround(s.solvent.density)) : 0;
    collide_ = {Real(std::cos(alpha)), Real(std::sin(alpha)), Real(s.solvent.kT), fill,
                s.wall.virtual_particles == "mirror", s.run.seed, 0u};
    const Wall w = wall;
    initialize_solvent(state_, Vec3<Real>{grid_.Lx(), grid_.Ly(), grid_.Lz()}, Real(s.solvent.kT), s.run.seed,
                       [w](Vec3<Real> r) { return w.inside(r); });
  }

  void advance(uint32_t step) override {
    const Exec exec;
    shift_ = solvent::grid_shift<Real>(collide_.seed, step, grid_.a);
    stage_(0, [&] { solvent::stream_and_count(exec, state_.x, state_.v, wall_, stream_, escaped_, shift_, grid_, state_.cells); });
    stage_(1, [&] { solvent::finish_cell_list(exec, state_.cells); });
    collide_.step = step;
    stage_(2, [&] { solvent::srd_collision<Real, Wall, Thermo>(exec, state_.x, state_.v, state_.cells, shift_, grid_, wall_, collide_); });
    if (reorder_every_ > 0 && (step + 1) % uint32_t(reorder_every_) == 0)
      stage_(3, [&] { state_.reorder(exec); });
    if (step % uint32_t(check_every_) == 0) check_state(step);
  }

  void check_state(int64_t step) override {
    int out = 0;
    Kokkos::deep_copy(out, escaped_);
    if (out > 0)
      throw InstabilityError("step " + std::to_string(step) + ": " + std::to_string(out) + " solvent particles ended outside the wall " +
                             (check_every_ > 1 ? "in the steps since step " + std::to_string(last_checked_) + " " : "") +
                             "(bounce-back failed: check solvent.dt and the velocities)");
    last_checked_ = step;
  }

  Sample sample() override {
    Sample out;
    stage_(4, [&] { sample_solvent(state_, profile_geom_, profile_bins_, out); });
    return out;
  }

  void save_state(io::CheckpointWriter& w) const override {
    io::put_view(w, "solvent.x", state_.x);
    io::put_view(w, "solvent.v", state_.v);
  }
  void load_state(const io::CheckpointReader& r, bool) override {
    io::get_view(r, "solvent.x", state_.x);
    io::get_view(r, "solvent.v", state_.v);
  }

  int n_particles() const override { return state_.size(); }
  const std::vector<StageTime>& stage_times() const override { return stage_.times(); }
  std::vector<double> positions_and_velocities() const override { return host_snapshot(state_.x, state_.v); }

 private:
  // check_every_: the escape check is a copy from device memory, free on host backends, so by
  // default every step there, every 16 steps on a device (and by the run loop at the end);
  // stage timing is sampled at the same interval (stage_timer.hpp).

  Wall wall_;
  Grid<Real> grid_;
  SolventState<Real, Exec> state_;
  solvent::StreamParams<Real> stream_;
  solvent::CollisionParams<Real> collide_{};
  Vec3<Real> shift_{0, 0, 0};
  int reorder_every_;
  int check_every_;  // run.sync_every
  observables::ProfileGeometry<Real> profile_geom_;
  Kokkos::View<double* [2], Kokkos::LayoutRight, typename Exec::memory_space> profile_bins_;
  StageTimer stage_;
  Kokkos::View<int, typename Exec::memory_space> escaped_{"mpcflow::escaped"};
  int64_t last_checked_ = 0;
};
}  // namespace mpcflow
