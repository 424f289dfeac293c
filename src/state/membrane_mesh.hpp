#pragma once
// Host-side membrane meshes (double precision): closed triangulated spheres built from
// Fibonacci points and their convex hull, an equal-area map onto an oblate spheroid, and
// copies of one mesh for several membranes in one state. Triangles are counter-clockwise seen from outside.
#include <array>
#include <vector>

namespace mpcflow {
struct MembraneMesh {
  std::vector<std::array<double, 3>> x;       // vertex positions
  std::vector<std::array<int, 3>> triangles;  // outward (counter-clockwise) vertex triples
  std::vector<int> vertex_offset{0};          // membrane m owns vertices [vo[m], vo[m+1])
  std::vector<int> triangle_offset{0};        // and triangles [to[m], to[m+1])
  int n_vertices() const { return int(x.size()); }
  int n_membranes() const { return int(vertex_offset.size()) - 1; }
};

// n >= 4 Fibonacci points on a sphere of the given radius, triangulated by their convex hull
// (incremental hull, O(n^2): fine up to a few thousand vertices; larger systems copy a mesh),
// then relaxed on the sphere towards equal triangle areas.
MembraneMesh make_sphere_mesh(int n, double radius, int smoothing_iterations = 100);
// Radius of an n-vertex sphere mesh whose 2n - 4 triangles have mean area s0.
double sphere_radius_for_triangle_area(int n, double s0);
// Maps a sphere mesh centred at the origin onto the spheroid of axis ratio c/a = axis_ratio (< 1:
// oblate, > 1: prolate along z) by an equal-area map (triangle areas stay as uniform as on the
// sphere, bonds within 0.75..1.4 of the mean up to N = 3000 at ratios >= 0.5), scaled so the mesh
// area is unchanged.
void deform_to_spheroid(MembraneMesh& mesh, double axis_ratio);
// Appends a copy of `one` shifted by `shift` as a new membrane.
void append_membrane(MembraneMesh& mesh, const MembraneMesh& one, std::array<double, 3> shift);
// Throws std::runtime_error unless every edge lies in exactly two triangles with opposite
// orientation and V - E + F = 2 per membrane.
void check_closed_surface(const MembraneMesh& mesh);
double mesh_area(const MembraneMesh& mesh);
// Makes every membrane continuous along a periodic z of length box_z: each vertex is moved by
// whole periods to the image nearest to its already placed neighbours (a walk over the bonds
// from the membrane's first vertex), so a membrane cut by the boundary is whole again.
void unwrap_periodic_z(MembraneMesh& mesh, double box_z);
double mean_bond_length(const MembraneMesh& mesh);
}  // namespace mpcflow
