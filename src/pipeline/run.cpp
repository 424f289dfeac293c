#include "src/pipeline/run.hpp"
#include <cmath>
#include <Kokkos_Timer.hpp>
#include "src/analysis/poiseuille_fit.hpp"
#include "src/analysis/srd_theory.hpp"
#include <map>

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

RunResult run_scene(const Scene& scene, Pipeline& pipe, const Progress& progress) {
  RunResult res;
  res.n_particles = pipe.n_particles();
  const int64_t total = scene.run.warmup + scene.run.steps;
  const int B = scene.run.blocks;
  const double dq = scene.output.profile_bin;
  std::vector<std::vector<std::array<double, 2>>> block_profile(B);
  std::vector<double> temps, vzs;
  std::vector<int> sample_block;
  std::vector<std::vector<MembraneSample>> membrane_samples;
  Kokkos::Timer timer;
  double last_report = 0;
  for (int64_t step = 0; step < total; ++step) {
    pipe.advance(uint32_t(step));
    const int64_t sampled = step - scene.run.warmup;
    if (sampled >= 0 && sampled % scene.run.sample_every == 0) {
      const Sample s = pipe.sample();
      check_sample(s, step, scene);
      res.series.push_back({step, s.temperature, s.momentum[0], s.momentum[1], s.momentum[2], s.mean_vz});
      temps.push_back(s.temperature);
      vzs.push_back(s.mean_vz);
      if (!s.membranes.empty()) membrane_samples.push_back(s.membranes);
      const int b = int(std::min<int64_t>(B - 1, sampled * B / scene.run.steps));
      auto& acc = block_profile[b];
      if (acc.empty()) acc.assign(s.profile.size(), {0.0, 0.0});
      for (size_t k = 0; k < s.profile.size(); ++k) {
        acc[k][0] += s.profile[k][0];
        acc[k][1] += s.profile[k][1];
      }
    }
    if (progress && timer.seconds() - last_report > 0.5) {
      last_report = timer.seconds();
      progress(step + 1, total, (step + 1) / last_report);
    }
  }
  pipe.check_state(total - 1);
  res.wall_time_s = timer.seconds();
  res.steps = total;
  res.particle_steps_per_s = double(res.n_particles) * total / res.wall_time_s;
  res.stage_times = pipe.stage_times();
  res.temperature = analysis::block_average(temps, B);
  res.mean_velocity = analysis::block_average(vzs, B);
  res.membranes = membrane_results(membrane_samples, B);

  const auto th = analysis::srd_theory(scene.solvent.density, scene.solvent.kT, scene.solvent.dt,
                                       scene.solvent.alpha_deg * M_PI / 180.0);
  res.eta_theory = th.eta;
  res.eta_kin_theory = th.eta_kin;
  res.eta_col_theory = th.eta_col;
  if (!scene.flow()) return res;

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
}  // namespace mpcflow
