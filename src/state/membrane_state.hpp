#pragma once
// Device state of one or several membranes (SoA): positions, velocities, forces, per-vertex
// potential energy of the last force evaluation, membrane id per vertex, the triangle-derived
// topology and (for the RBC model) the fixed spring network; x0, the positions at the start of
// the current collision step (for the moving-triangle bounce-back); per membrane the number of
// periods image_z it was moved by along a periodic z (true z = z + image_z Lz) and whether its
// forces are stale (an accepted flip changed its bonds since the last force pass).
#include <array>
#include <stdexcept>
#include <vector>
#include "kernels/membrane/spring_network_force.hpp"
#include "kernels/membrane/topology_rebuild.hpp"
#include "src/state/membrane_mesh.hpp"

namespace mpcflow {
template <class Real, class Space = ExecSpace> struct MembraneState {
  Vec3View<Real, Space> x, v, f, x0;
  View1<Real, Space> energy;                          // per vertex, all terms
  View1<int, Space> membrane_id, vertex_offset, triangle_offset;
  View1<Real, Space> volume, volume0;                 // per membrane
  View1<int, Space> image_z, forces_stale;            // per membrane
  membrane::MeshTopology<Space> topo;
  membrane::SpringNetwork<Space> springs;             // empty unless the RBC network is on

  int n_vertices() const { return int(x.extent(0)); }
  int n_membranes() const { return int(volume.extent(0)); }

  // Uploads a mesh (velocities zero) and builds its topology; target volumes per membrane.
  // With box_z > 0 (periodic along z), a membrane given cut by the boundary (vertices wrapped
  // into [0, box_z)) is made continuous first (unwrap_periodic_z).
  static MembraneState from_mesh(const MembraneMesh& mesh_in, const std::vector<double>& target_volume,
                                 double box_z = 0) {
    MembraneMesh mesh = mesh_in;
    if (box_z > 0) unwrap_periodic_z(mesh, box_z);
    MembraneState s;
    const int n = mesh.n_vertices(), nt = int(mesh.triangles.size()), nm = mesh.n_membranes();
    if (int(target_volume.size()) != nm) throw std::invalid_argument("membrane state: one target volume per membrane");
    s.x = Vec3View<Real, Space>("membrane::x", n);
    s.v = Vec3View<Real, Space>("membrane::v", n);
    s.f = Vec3View<Real, Space>("membrane::f", n);
    s.x0 = Vec3View<Real, Space>("membrane::x0", n);
    s.image_z = View1<int, Space>("membrane::image_z", nm);
    s.forces_stale = View1<int, Space>("membrane::forces_stale", nm);
    s.energy = View1<Real, Space>("membrane::energy", n);
    s.membrane_id = View1<int, Space>("membrane::id", n);
    s.vertex_offset = View1<int, Space>("membrane::vertex_offset", nm + 1);
    s.triangle_offset = View1<int, Space>("membrane::triangle_offset", nm + 1);
    s.volume = View1<Real, Space>("membrane::volume", nm);
    s.volume0 = View1<Real, Space>("membrane::volume0", nm);
    s.topo.triangles = decltype(s.topo.triangles)("membrane::triangles", nt);
    auto hx = Kokkos::create_mirror_view(s.x);
    auto hid = Kokkos::create_mirror_view(s.membrane_id);
    auto hvo = Kokkos::create_mirror_view(s.vertex_offset);
    auto hto = Kokkos::create_mirror_view(s.triangle_offset);
    auto hv0 = Kokkos::create_mirror_view(s.volume0);
    auto ht = Kokkos::create_mirror_view(s.topo.triangles);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) hx(i, d) = Real(mesh.x[i][d]);
    for (int m = 0; m < nm; ++m) {
      for (int i = mesh.vertex_offset[m]; i < mesh.vertex_offset[m + 1]; ++i) hid(i) = m;
      hv0(m) = Real(target_volume[m]);
    }
    for (int m = 0; m <= nm; ++m) { hvo(m) = mesh.vertex_offset[m]; hto(m) = mesh.triangle_offset[m]; }
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) ht(t, k) = mesh.triangles[t][k];
    Kokkos::deep_copy(s.x, hx);
    Kokkos::deep_copy(s.x0, hx);
    Kokkos::deep_copy(s.membrane_id, hid);
    Kokkos::deep_copy(s.vertex_offset, hvo);
    Kokkos::deep_copy(s.triangle_offset, hto);
    Kokkos::deep_copy(s.volume0, hv0);
    Kokkos::deep_copy(s.topo.triangles, ht);
    if (!membrane::rebuild_topology(Space(), s.topo, n)) throw std::runtime_error("membrane state: mesh is not a closed manifold");
    return s;
  }

  // The RBC network: the current bonds, frozen into their own CSR (later flips leave it).
  void freeze_spring_network() {
    auto deg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), topo.deg);
    auto ring = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), topo.ring);
    const int n = n_vertices();
    springs.offset = View1<int, Space>("membrane::spring_offset", n + 1);
    auto ho = Kokkos::create_mirror_view(springs.offset);
    ho(0) = 0;
    for (int i = 0; i < n; ++i) ho(i + 1) = ho(i) + deg(i);
    springs.partner = View1<int, Space>("membrane::spring_partner", ho(n));
    auto hp = Kokkos::create_mirror_view(springs.partner);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < deg(i); ++k) hp(ho(i) + k) = ring(i, k);
    Kokkos::deep_copy(springs.offset, ho);
    Kokkos::deep_copy(springs.partner, hp);
  }

  // Host copy of positions and triangles (membrane ranges as uploaded).
  MembraneMesh to_mesh() const {
    MembraneMesh m;
    auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), x);
    auto ht = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), topo.triangles);
    auto hvo = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), vertex_offset);
    auto hto = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), triangle_offset);
    for (int i = 0; i < n_vertices(); ++i) m.x.push_back({double(hx(i, 0)), double(hx(i, 1)), double(hx(i, 2))});
    for (int t = 0; t < int(ht.extent(0)); ++t) m.triangles.push_back({ht(t, 0), ht(t, 1), ht(t, 2)});
    m.vertex_offset.assign(hvo.data(), hvo.data() + hvo.extent(0));
    m.triangle_offset.assign(hto.data(), hto.data() + hto.extent(0));
    return m;
  }
};
}  // namespace mpcflow
