#include "src/state/membrane_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mpcflow {
namespace {
using P = std::array<double, 3>;
P sub(P a, P b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
P crs(P a, P b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dt(P a, P b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double orient(const std::vector<P>& p, const std::array<int, 3>& f, int q) {
  return dt(crs(sub(p[f[1]], p[f[0]]), sub(p[f[2]], p[f[0]])), sub(p[q], p[f[0]]));
}

// Incremental convex hull of points in convex position (all on a sphere): each point removes
// the faces it sees and closes the hole with a fan over the horizon edges, which keeps every
// face's orientation outward.
std::vector<std::array<int, 3>> sphere_hull(const std::vector<P>& p) {
  const int n = int(p.size());
  // seed tetrahedron: point 0, the farthest point from it, the farthest from their line, the
  // farthest from their plane (smoothed meshes are symmetric, so fixed picks can be coplanar)
  int t[4] = {0, 0, 0, 0};
  double best[3] = {0, 0, 0};
  for (int q = 1; q < n; ++q) {
    const P d = sub(p[q], p[0]);
    if (dt(d, d) > best[0]) { best[0] = dt(d, d); t[1] = q; }
  }
  for (int q = 1; q < n; ++q) {
    const P c = crs(sub(p[t[1]], p[0]), sub(p[q], p[0]));
    if (dt(c, c) > best[1]) { best[1] = dt(c, c); t[2] = q; }
  }
  for (int q = 1; q < n; ++q) {
    const double o = std::fabs(orient(p, {t[0], t[1], t[2]}, q));
    if (o > best[2]) { best[2] = o; t[3] = q; }
  }
  std::vector<std::array<int, 3>> faces = {{t[0], t[1], t[2]}, {t[0], t[3], t[1]},
                                           {t[1], t[3], t[2]}, {t[2], t[3], t[0]}};
  if (std::fabs(orient(p, faces[0], t[3])) < 1e-12) throw std::runtime_error("sphere mesh: degenerate seed tetrahedron");
  if (orient(p, faces[0], t[3]) > 0)
    for (auto& f : faces) std::swap(f[1], f[2]);
  std::vector<char> alive(4, 1);
  for (int q = 0; q < n; ++q) {
    if (q == t[0] || q == t[1] || q == t[2] || q == t[3]) continue;
    std::map<std::pair<int, int>, int> visible_edges;
    std::vector<int> visible;
    for (int f = 0; f < int(faces.size()); ++f) {
      if (!alive[f] || orient(p, faces[f], q) <= 1e-14) continue;
      visible.push_back(f);
      for (int k = 0; k < 3; ++k) visible_edges[{faces[f][k], faces[f][(k + 1) % 3]}] = f;
    }
    if (visible.empty()) throw std::runtime_error("sphere mesh: point " + std::to_string(q) + " inside hull");
    for (int f : visible) alive[f] = 0;
    for (const auto& e : visible_edges) {
      if (visible_edges.count({e.first.second, e.first.first})) continue;  // interior edge
      faces.push_back({e.first.first, e.first.second, q});
      alive.push_back(1);
    }
  }
  std::vector<std::array<int, 3>> out;
  for (int f = 0; f < int(faces.size()); ++f)
    if (alive[f]) out.push_back(faces[f]);
  return out;
}

double dist(P a, P b) { return std::sqrt(dt(sub(a, b), sub(a, b))); }

// One pass of flips of every bond ab (triangles (a, b, c), (b, a, d)) to the other diagonal cd
// where cd is shorter, cd is not a bond yet, degrees stay in [5, 7] and no triangle takes part
// in two flips (a Delaunay-like clean-up of a mapped mesh). Returns the number of flips.
int flip_to_shorter_diagonals(MembraneMesh& m) {
  std::map<std::pair<int, int>, int> side;  // directed edge -> its triangle
  for (int t = 0; t < int(m.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) side[{m.triangles[t][k], m.triangles[t][(k + 1) % 3]}] = t;
  std::vector<int> deg(m.x.size(), 0);
  for (const auto& t : m.triangles)
    for (int v : t) ++deg[v];
  std::vector<char> used(m.triangles.size(), 0);
  auto opposite = [&](int t, int u, int w) {
    for (int v : m.triangles[t])
      if (v != u && v != w) return v;
    return -1;
  };
  int flips = 0;
  for (const auto& [e, t0] : side) {
    const int a = e.first, b = e.second;
    if (a > b) continue;
    const int t1 = side.at({b, a});
    if (used[t0] || used[t1]) continue;
    const int c = opposite(t0, a, b), d = opposite(t1, a, b);
    if (side.count({c, d}) || side.count({d, c})) continue;
    if (dist(m.x[c], m.x[d]) >= dist(m.x[a], m.x[b])) continue;
    if (deg[a] <= 5 || deg[b] <= 5 || deg[c] >= 7 || deg[d] >= 7) continue;
    m.triangles[t0] = {a, d, c};  // (a, b, c), (b, a, d) -> (a, d, c), (d, b, c)
    m.triangles[t1] = {d, b, c};
    --deg[a]; --deg[b]; ++deg[c]; ++deg[d];
    used[t0] = used[t1] = 1;
    ++flips;
  }
  return flips;
}
}  // namespace

MembraneMesh make_sphere_mesh(int n, double radius, int smoothing_iterations) {
  if (n < 4) throw std::invalid_argument("sphere mesh: need at least 4 vertices, got " + std::to_string(n));
  MembraneMesh m;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
    m.x.push_back({radius * r * std::cos(phi), radius * r * std::sin(phi), radius * z});
  }
  std::vector<P> unit(m.x.size());
  for (int i = 0; i < n; ++i) unit[i] = {m.x[i][0] / radius, m.x[i][1] / radius, m.x[i][2] / radius};
  m.triangles = sphere_hull(unit);
  // Fibonacci hulls have triangle areas from 0.82 to 1.30 times the mean (near the poles), which
  // the stiff local area term (k_S = 4000) turns into forces of ~250 kBT/a at rest. Steepest
  // descent of sum_t (S_t - S_mean)^2 on the sphere (tangential steps of at most 2% of a bond,
  // re-triangulated by the hull every 10 iterations) evens the areas out.
  const double bond = std::sqrt(16.0 * M_PI / (std::sqrt(3.0) * (2 * n - 4)));
  for (int it = 0; n >= 12 && it < smoothing_iterations; ++it) {
    double mean = 0;
    for (const auto& t : m.triangles)
      mean += 0.5 * std::sqrt(dt(crs(sub(unit[t[1]], unit[t[0]]), sub(unit[t[2]], unit[t[0]])),
                                 crs(sub(unit[t[1]], unit[t[0]]), sub(unit[t[2]], unit[t[0]]))));
    mean /= double(m.triangles.size());
    std::vector<P> grad(n, P{0, 0, 0});
    for (const auto& t : m.triangles) {
      const P nrm = crs(sub(unit[t[1]], unit[t[0]]), sub(unit[t[2]], unit[t[0]]));
      const double two_s = std::sqrt(dt(nrm, nrm)), ds = 0.5 * two_s - mean;
      for (int k = 0; k < 3; ++k) {  // dS/dx_k = (1/2) n_hat x (x_{k+2} - x_{k+1})
        const P g = crs(nrm, sub(unit[t[(k + 2) % 3]], unit[t[(k + 1) % 3]]));
        for (int c = 0; c < 3; ++c) grad[t[k]][c] += ds * g[c] / two_s;
      }
    }
    double gmax = 0;
    for (const auto& g : grad) gmax = std::max(gmax, std::sqrt(dt(g, g)));
    if (gmax == 0) break;
    for (int i = 0; i < n; ++i) {
      P& u = unit[i];
      for (int c = 0; c < 3; ++c) u[c] -= 0.02 * bond * grad[i][c] / gmax;
      const double l = std::sqrt(dt(u, u));
      for (double& c : u) c /= l;
    }
    if (it % 10 == 9 || it + 1 == smoothing_iterations) m.triangles = sphere_hull(unit);
  }
  for (int i = 0; i < n; ++i) m.x[i] = {radius * unit[i][0], radius * unit[i][1], radius * unit[i][2]};
  m.vertex_offset = {0, n};
  m.triangle_offset = {0, int(m.triangles.size())};
  check_closed_surface(m);
  return m;
}

double sphere_radius_for_triangle_area(int n, double s0) {
  // A unit-sphere mesh has a little less area than 4 pi; measure it instead of assuming.
  const MembraneMesh unit = make_sphere_mesh(n, 1.0);
  return std::sqrt(s0 * double(unit.triangles.size()) / mesh_area(unit));
}

double mesh_area(const MembraneMesh& mesh) {
  double a = 0;
  for (const auto& t : mesh.triangles) {
    const P c = crs(sub(mesh.x[t[1]], mesh.x[t[0]]), sub(mesh.x[t[2]], mesh.x[t[0]]));
    a += 0.5 * std::sqrt(dt(c, c));
  }
  return a;
}

double mean_bond_length(const MembraneMesh& mesh) {
  // every bond is the edge (a, b) with a < b of exactly one of its two triangles
  double sum = 0;
  long count = 0;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] < t[(k + 1) % 3]) {
        const P d = sub(mesh.x[t[k]], mesh.x[t[(k + 1) % 3]]);
        sum += std::sqrt(dt(d, d));
        ++count;
      }
  return sum / double(count);
}

void deform_to_spheroid(MembraneMesh& mesh, double axis_ratio) {
  // Equal-area map onto the spheroid (sin psi cos phi, sin psi sin phi, axis_ratio cos psi):
  // a vertex keeps its azimuth phi, and its parametric angle psi is where the spheroid's cap
  // area above it is the same fraction of the whole as the sphere's cap above the vertex,
  // (1 - cos theta) / 2. Areas keep the sphere mesh's uniformity (a z-scaling would stretch
  // the poles' areas by ~1.27 and their bonds to ~1.43 b at N = 2000, beyond l_max).
  // Cap area F(psi) = int 2 pi sin p sqrt(cos^2 p + r^2 sin^2 p) dp, midpoint rule on a table.
  const double a0 = mesh_area(mesh), r2 = axis_ratio * axis_ratio;
  const int K = 4096;
  std::vector<double> F(K + 1, 0.0);
  for (int k = 1; k <= K; ++k) {
    const double p = M_PI * (k - 0.5) / K, c = std::cos(p), sn = std::sin(p);
    F[k] = F[k - 1] + 2 * M_PI * sn * std::sqrt(c * c + r2 * sn * sn) * (M_PI / K);
  }
  for (auto& p : mesh.x) {
    const double r = std::sqrt(dt(p, p)), rho = std::hypot(p[0], p[1]);
    const double f = 0.5 * (1 - p[2] / r) * F[K];
    const int k = std::clamp(int(std::lower_bound(F.begin(), F.end(), f) - F.begin()), 1, K);
    const double psi = M_PI * (k - 1 + (f - F[k - 1]) / (F[k] - F[k - 1])) / K;
    const double cx = rho > 0 ? p[0] / rho : 1.0, cy = rho > 0 ? p[1] / rho : 0.0;
    p = {std::sin(psi) * cx, std::sin(psi) * cy, axis_ratio * std::cos(psi)};
  }
  // The map stretches bonds along one direction and shortens them across it (up to 1.38 b):
  // flipping to the shorter diagonal restores the sphere mesh's 0.77-1.30 b.
  for (int pass = 0; pass < 5; ++pass)
    if (flip_to_shorter_diagonals(mesh) == 0) break;
  check_closed_surface(mesh);
  const double s = std::sqrt(a0 / mesh_area(mesh));
  for (auto& p : mesh.x)
    for (double& c : p) c *= s;
}

void append_membrane(MembraneMesh& mesh, const MembraneMesh& one, std::array<double, 3> shift) {
  const int v0 = mesh.n_vertices();
  for (const auto& p : one.x) mesh.x.push_back({p[0] + shift[0], p[1] + shift[1], p[2] + shift[2]});
  for (const auto& t : one.triangles) mesh.triangles.push_back({t[0] + v0, t[1] + v0, t[2] + v0});
  mesh.vertex_offset.push_back(mesh.n_vertices());
  mesh.triangle_offset.push_back(int(mesh.triangles.size()));
}

void check_closed_surface(const MembraneMesh& mesh) {
  for (int m = 0; m < mesh.n_membranes(); ++m) {
    std::map<std::pair<int, int>, int> directed;
    for (int t = mesh.triangle_offset[m]; t < mesh.triangle_offset[m + 1]; ++t)
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
        if (a < mesh.vertex_offset[m] || a >= mesh.vertex_offset[m + 1])
          throw std::runtime_error("mesh: triangle " + std::to_string(t) + " leaves membrane " + std::to_string(m));
        if (++directed[{a, b}] > 1)
          throw std::runtime_error("mesh: directed edge " + std::to_string(a) + "-" + std::to_string(b) + " twice");
      }
    for (const auto& e : directed)
      if (!directed.count({e.first.second, e.first.first}))
        throw std::runtime_error("mesh: edge " + std::to_string(e.first.first) + "-" +
                                 std::to_string(e.first.second) + " in one triangle only");
    const long nv = mesh.vertex_offset[m + 1] - mesh.vertex_offset[m];
    const long nf = mesh.triangle_offset[m + 1] - mesh.triangle_offset[m];
    const long ne = long(directed.size()) / 2;
    if (nv - ne + nf != 2)
      throw std::runtime_error("mesh: Euler characteristic " + std::to_string(nv - ne + nf) + " != 2");
  }
}
void unwrap_periodic_z(MembraneMesh& mesh, double box_z) {
  const int n = mesh.n_vertices();
  std::vector<std::vector<int>> nb(n);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) nb[t[k]].push_back(t[(k + 1) % 3]);
  std::vector<char> placed(n, 0);
  for (int m = 0; m < mesh.n_membranes(); ++m) {
    std::vector<int> queue{mesh.vertex_offset[m]};
    placed[queue[0]] = 1;
    for (size_t q = 0; q < queue.size(); ++q) {
      const int i = queue[q];
      for (int j : nb[i]) {
        if (placed[j]) continue;
        mesh.x[j][2] -= box_z * std::round((mesh.x[j][2] - mesh.x[i][2]) / box_z);
        placed[j] = 1;
        queue.push_back(j);
      }
    }
  }
}
}  // namespace mpcflow
