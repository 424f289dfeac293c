// Serial bond-flip sweep. The proposal set is computed by a scatter over bonds (each bond's
// priority offered to its four quad vertices), the energy change by evaluating the full
// reference energy on a copy of the mesh with that one flip applied.
#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include "src/reference/membrane_reference.hpp"
#include "src/reference/random_reference.hpp"

namespace mpcflow::reference {
namespace {
constexpr unsigned kPurposeBondFlip = 8;  // RngPurpose::bond_flip, docs/physics.md §6

std::array<uint32_t, 4> draw(const RefFlipParams& p, int u, int w) {
  const int lo = std::min(u, w), hi = std::max(u, w);
  return philox4x32_10({uint32_t(lo), uint32_t(hi), p.sweep, kPurposeBondFlip},
                       {uint32_t(p.seed), uint32_t(p.seed >> 32)});
}
double energy(const RefMesh& m, const RefFlipParams& p) {
  return bending_force_reference(m, p.kappa).energy + tether_force_reference(m, p.tether).energy +
         area_volume_force_reference(m, p.k_S, p.S0, p.k_V, p.V0).energy;
}
double dist(const Vec& a, const Vec& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
}  // namespace

int bond_flip_reference(RefMesh& m, const RefFlipParams& p) {
  const int n = int(m.x.size());
  const std::vector<RefEdge> edges = topology_rebuild_reference(m);
  std::vector<int> degree(n, 0);
  std::set<std::pair<int, int>> bonds;
  for (const auto& e : edges) {
    ++degree[e.a];
    ++degree[e.b];
    bonds.insert({e.a, e.b});
  }
  // best (priority, pair id) offered to each vertex
  std::vector<std::pair<uint32_t, long long>> best(n, {0u, -1LL});
  for (const auto& e : edges) {
    const std::pair<uint32_t, long long> key{draw(p, e.a, e.b)[0], (long long)e.a * n + e.b};
    for (int v : {e.a, e.b, e.c, e.d})
      if (best[v].second < 0 || key > best[v]) best[v] = key;
  }
  const double e0 = energy(m, p);
  std::vector<std::pair<int, Tri>> writes;
  for (const auto& e : edges) {
    const long long id = (long long)e.a * n + e.b;
    if (best[e.a].second != id || best[e.b].second != id || best[e.c].second != id || best[e.d].second != id) continue;
    if (degree[e.a] <= p.deg_min || degree[e.b] <= p.deg_min || degree[e.c] >= p.deg_max || degree[e.d] >= p.deg_max)
      continue;
    if (bonds.count(std::minmax(e.c, e.d))) continue;
    if (dist(m.x[e.c], m.x[e.d]) >= p.tether.l_max) continue;
    RefMesh trial = m;
    trial.tri[e.t0] = {e.a, e.d, e.c};
    trial.tri[e.t1] = {e.d, e.b, e.c};
    // the two new triangles must not fold onto each other
    auto normal = [&](const Tri& t) {
      const Vec &a = m.x[t[0]], &b = m.x[t[1]], &c = m.x[t[2]];
      const Vec u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      return Vec{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    };
    const Vec n0 = normal(trial.tri[e.t0]), n1 = normal(trial.tri[e.t1]);
    if (n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2] <= 0) continue;
    const std::vector<double> sigma = vertex_sigma_reference(trial);
    if (!(sigma[e.a] > 0 && sigma[e.b] > 0 && sigma[e.c] > 0 && sigma[e.d] > 0)) continue;
    const double du = energy(trial, p) - e0;
    if (!std::isfinite(du)) continue;
    const double u = (double(draw(p, e.a, e.b)[1]) + 0.5) / 4294967296.0;
    if (!(du <= 0 || u < std::exp(-du / p.kBT))) continue;
    writes.push_back({e.t0, trial.tri[e.t0]});
    writes.push_back({e.t1, trial.tri[e.t1]});
  }
  for (const auto& w : writes) m.tri[w.first] = w.second;
  return int(writes.size()) / 2;
}
}  // namespace mpcflow::reference
