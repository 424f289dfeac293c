#include "src/pipeline/run.hpp"
#include <cmath>
#include <Kokkos_Timer.hpp>
#include "src/analysis/poiseuille_fit.hpp"
#include "src/analysis/srd_theory.hpp"
#include <map>
#include <sstream>

namespace mpcflow {
namespace {
// Fit geometry: cylinder (q = r, factor 4, wall at R) or slit (q = |y - y_c|, factor 2, wall at d/2).
struct FitGeometry {
  double factor, q_wall, centre;
  bool radial;
};

std::vector<analysis::ProfileBin> to_fit_bins(const std::vector<std::array<double, 2>>& acc, double dq,
                                              const FitGeometry& g) {
  std::vector<analysis::ProfileBin> bins;
  for (size_t k = 0; k < acc.size(); ++k) {
    const double q = (k + 0.5) * dq;
    bins.push_back({g.radial ? q : std::fabs(q - g.centre), acc[k][0], acc[k][1]});
  }
  return bins;
}

std::vector<MembraneResult> membrane_results(const std::vector<std::vector<MembraneSample>>& samples, int blocks) {
  std::vector<MembraneResult> out;
  if (samples.empty()) return out;
  for (size_t m = 0; m < samples.front().size(); ++m) {
    std::vector<double> a, v, vs, asph, eb;
    std::map<std::string, int> classes;
    for (const auto& s : samples) {
      const MembraneSample& x = s[m];
      a.push_back(x.shape.area);
      v.push_back(x.shape.volume);
      vs.push_back(x.shape.reduced_volume);
      asph.push_back(x.shape.asphericity);
      eb.push_back(x.bending_energy);
      ++classes[x.shape.shape_class];
    }
    MembraneResult r{analysis::block_average(a, blocks), analysis::block_average(v, blocks),
                     analysis::block_average(vs, blocks), analysis::block_average(asph, blocks),
                     analysis::block_average(eb, blocks), ""};
    int best = 0;
    for (const auto& c : classes)
      if (c.second > best) { best = c.second; r.shape_class = c.first; }
    out.push_back(r);
  }
  return out;
}

void check_sample(const Sample& s, int64_t step, const Scene& scene) {
  if (!std::isfinite(s.temperature) || !std::isfinite(s.mean_vz))
    throw InstabilityError("step " + std::to_string(step) + ": temperature or velocity is not finite (NaN/inf)");
  // Without a thermostat gravity heats the fluid steadily; a factor 100 is a blow-up. With it
  // the temperature is held within fluctuations, so a factor 2 already means failure.
  const double limit = scene.solvent.thermostat == "mbs" ? 2.0 : 100.0;
  if (scene.solvent_enabled && s.temperature > limit * scene.solvent.kT)
    throw InstabilityError("step " + std::to_string(step) + ": kinetic temperature " + std::to_string(s.temperature) +
                           " exceeds " + std::to_string(limit) + " x solvent.kT (energy blow-up)");
}
}  // namespace

RunLoop::RunLoop(const Scene& scene, Pipeline& pipeline, int64_t origin)
    : scene_(scene), pipe_(pipeline), origin_(origin), block_profile_(scene.run.blocks) {}

bool RunLoop::run(const std::function<bool(int64_t)>& after_step, const Progress& progress) {
  const int64_t total = total_steps(), first = done_;
  const int B = scene_.run.blocks;
  Kokkos::Timer timer;
  double last_report = 0;
  auto account = [&] {
    wall_time_s_ += timer.seconds();
    timed_steps_ += done_ - first;
  };
  while (done_ < total) {
    const int64_t step = origin_ + done_;
    pipe_.advance(uint32_t(step));
    const int64_t sampled = done_ - scene_.run.warmup;
    if (sampled >= 0 && sampled % scene_.run.sample_every == 0) {
      const Sample s = pipe_.sample();
      check_sample(s, step, scene_);
      series_.push_back({step, s.temperature, s.momentum[0], s.momentum[1], s.momentum[2], s.mean_vz});
      temps_.push_back(s.temperature);
      vzs_.push_back(s.mean_vz);
      if (!s.membranes.empty()) membrane_samples_.push_back(s.membranes);
      const int b = int(std::min<int64_t>(B - 1, sampled * B / scene_.run.steps));
      auto& acc = block_profile_[b];
      if (acc.empty()) acc.assign(s.profile.size(), {0.0, 0.0});
      for (size_t k = 0; k < s.profile.size(); ++k) {
        acc[k][0] += s.profile[k][0];
        acc[k][1] += s.profile[k][1];
      }
    }
    ++done_;
    if (progress && timer.seconds() - last_report > 0.5) {
      last_report = timer.seconds();
      progress(done_, total, (done_ - first) / last_report);
    }
    if (done_ < total && after_step && after_step(done_)) {
      account();
      return false;
    }
  }
  pipe_.check_state(origin_ + total - 1);
  account();
  return true;
}

RunResult run_scene(const Scene& scene, Pipeline& pipe, const Progress& progress) {
  RunLoop loop(scene, pipe);
  loop.run({}, progress);
  return loop.result();
}

RunResult RunLoop::result() const {
  const Scene& scene = scene_;
  const int B = scene.run.blocks;
  const double dq = scene.output.profile_bin;
  const auto& block_profile = block_profile_;
  const auto& temps = temps_;
  RunResult res;
  res.n_particles = pipe_.n_particles();
  res.wall_time_s = wall_time_s_;
  res.steps = total_steps();
  res.steps_done = done_;
  res.warnings = scene_warnings(scene);
  res.particle_steps_per_s = wall_time_s_ > 0 ? double(res.n_particles) * timed_steps_ / wall_time_s_ : 0.0;
  res.stage_times = pipe_.stage_times();
  res.series = series_;
  res.temperature = analysis::block_average(temps, B);
  res.mean_velocity = analysis::block_average(vzs_, B);
  res.membranes = membrane_results(membrane_samples_, B);

  const auto th = analysis::srd_theory(scene.solvent.density, scene.solvent.kT, scene.solvent.dt,
                                       scene.solvent.alpha_deg * M_PI / 180.0);
  res.eta_theory = th.eta;
  res.eta_kin_theory = th.eta_kin;
  res.eta_col_theory = th.eta_col;
  if (!scene.flow() || temps.empty()) return res;  // no samples yet: an interrupted warm-up

  const bool cyl = scene.wall.type == "cylinder";
  const FitGeometry geom{cyl ? 4.0 : 2.0, cyl ? scene.wall.radius : scene.wall.width / 2, scene.box.ly / 2, cyl};
  // The bulk fit leaves out the layer of cells the wall cuts (q > q_wall - a), where the virtual
  // particles act and the density and velocity deviate locally (docs/physics.md §3).
  const double q_fit = geom.q_wall - scene.box.cell;
  res.fit_q_max = q_fit;
  const double rho_g = scene.solvent.density * scene.solvent.gravity / std::pow(scene.box.cell, 3);
  res.mean_velocity_theory = cyl ? rho_g * std::pow(geom.q_wall, 2) / (8 * th.eta)
                                 : rho_g * std::pow(2 * geom.q_wall, 2) / (12 * th.eta);
  std::vector<std::array<double, 2>> all(block_profile[0].size(), {0.0, 0.0});
  std::vector<double> eta_b, slip_b, centre_b;
  for (const auto& acc : block_profile) {
    if (acc.empty()) continue;
    const auto f = analysis::fit_poiseuille(to_fit_bins(acc, dq, geom), rho_g, geom.factor, geom.q_wall, q_fit);
    eta_b.push_back(f.eta);
    slip_b.push_back(f.slip);
    centre_b.push_back(f.centre);
    for (size_t k = 0; k < acc.size(); ++k) {
      all[k][0] += acc[k][0];
      all[k][1] += acc[k][1];
    }
  }
  const auto fit = analysis::fit_poiseuille(to_fit_bins(all, dq, geom), rho_g, geom.factor, geom.q_wall, q_fit);
  res.viscosity = {fit.eta, analysis::mean_and_error(eta_b).error};
  res.slip_velocity = {fit.slip, analysis::mean_and_error(slip_b).error};
  res.centre_velocity = {fit.centre, analysis::mean_and_error(centre_b).error};

  // Profile rows: number density per bin volume, mean v_z with its block error, and theory.
  const double n_samples = double(temps.size());
  for (size_t k = 0; k < all.size(); ++k) {
    const double q0 = k * dq, q1 = (k + 1) * dq, qc = (k + 0.5) * dq;
    const double vol = cyl ? M_PI * (q1 * q1 - q0 * q0) * scene.box.lz : dq * scene.box.lx * scene.box.lz;
    std::vector<double> vb;
    for (const auto& acc : block_profile)
      if (!acc.empty() && acc[k][0] > 0) vb.push_back(acc[k][1] / acc[k][0]);
    const double qq = cyl ? qc : qc - geom.centre;
    const double inside = std::fabs(qq) < geom.q_wall ? 1.0 : 0.0;
    const double vth = inside * rho_g * (geom.q_wall * geom.q_wall - qq * qq) / (geom.factor * th.eta);
    res.profile.push_back({qc, all[k][0] / (n_samples * vol), all[k][0] > 0 ? all[k][1] / all[k][0] : 0.0,
                           analysis::mean_and_error(vb).error, vth});
  }
  return res;
}

void RunLoop::save(io::CheckpointWriter& w) const {
  w.put_scalar<int64_t>("run.origin", origin_);
  w.put_scalar<int64_t>("run.steps_done", done_);
  std::vector<int64_t> steps;
  std::vector<double> values;
  for (const auto& p : series_) {
    steps.push_back(p.step);
    values.insert(values.end(), {p.temperature, p.px, p.py, p.pz, p.mean_vz});
  }
  w.put("run.series.step", steps);
  w.put("run.series.values", values);
  w.put("run.temperature", temps_);
  w.put("run.mean_vz", vzs_);
  std::vector<int64_t> bins;
  std::vector<double> sums;
  for (const auto& acc : block_profile_) {
    bins.push_back(int64_t(acc.size()));
    for (const auto& b : acc) sums.insert(sums.end(), {b[0], b[1]});
  }
  w.put("run.profile.bins", bins);
  w.put("run.profile.sums", sums);
  // membrane samples: only what the block averages use
  std::vector<int64_t> per_sample;
  std::vector<double> m;
  std::string classes;
  for (const auto& s : membrane_samples_) {
    per_sample.push_back(int64_t(s.size()));
    for (const auto& x : s) {
      m.insert(m.end(), {x.shape.area, x.shape.volume, x.shape.reduced_volume, x.shape.asphericity, x.bending_energy});
      classes += x.shape.shape_class + "\n";
    }
  }
  w.put("run.membrane.count", per_sample);
  w.put("run.membrane.values", m);
  w.put_text("run.membrane.classes", classes);
}

void RunLoop::load(const io::CheckpointReader& r) {
  auto bad = [&](const std::string& what) { throw io::CheckpointError(r.origin() + ": inconsistent run record (" + what + ")"); };
  origin_ = r.scalar<int64_t>("run.origin");
  done_ = r.scalar<int64_t>("run.steps_done");
  if (done_ < 0 || done_ > total_steps()) bad("steps done " + std::to_string(done_) + " of " + std::to_string(total_steps()));
  const auto steps = r.get<int64_t>("run.series.step");
  const auto values = r.get<double>("run.series.values");
  temps_ = r.get<double>("run.temperature");
  vzs_ = r.get<double>("run.mean_vz");
  if (values.size() != 5 * steps.size() || temps_.size() != steps.size() || vzs_.size() != steps.size()) bad("series lengths");
  series_.clear();
  for (size_t i = 0; i < steps.size(); ++i)
    series_.push_back({steps[i], values[5 * i], values[5 * i + 1], values[5 * i + 2], values[5 * i + 3], values[5 * i + 4]});
  const auto bins = r.get<int64_t>("run.profile.bins");
  const auto sums = r.get<double>("run.profile.sums");
  if (int(bins.size()) != scene_.run.blocks) bad(std::to_string(bins.size()) + " profile blocks, the scene has " + std::to_string(scene_.run.blocks));
  size_t at = 0;
  for (size_t b = 0; b < bins.size(); ++b) {
    if (bins[b] < 0 || at + 2 * size_t(bins[b]) > sums.size()) bad("profile sums");
    block_profile_[b].assign(size_t(bins[b]), {0.0, 0.0});
    for (auto& x : block_profile_[b]) { x = {sums[at], sums[at + 1]}; at += 2; }
  }
  if (at != sums.size()) bad("profile sums");
  const auto per_sample = r.get<int64_t>("run.membrane.count");
  const auto m = r.get<double>("run.membrane.values");
  std::istringstream classes(r.text("run.membrane.classes"));
  membrane_samples_.clear();
  at = 0;
  for (int64_t n : per_sample) {
    if (n < 0 || at + 5 * size_t(n) > m.size()) bad("membrane samples");
    std::vector<MembraneSample> s(static_cast<size_t>(n));
    for (auto& x : s) {
      x.shape.area = m[at]; x.shape.volume = m[at + 1]; x.shape.reduced_volume = m[at + 2];
      x.shape.asphericity = m[at + 3]; x.bending_energy = m[at + 4];
      at += 5;
      if (!std::getline(classes, x.shape.shape_class)) bad("membrane shape classes");
    }
    membrane_samples_.push_back(std::move(s));
  }
  if (at != m.size()) bad("membrane samples");
}
}  // namespace mpcflow
