#include "src/io/membrane_vtp.hpp"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include "src/analysis/membrane_shape.hpp"

namespace mpcflow {
void write_membrane_vtp(const std::string& path, const MembraneMesh& mesh, const std::vector<double>& mean_curvature) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream os(tmp);
    if (!os) throw std::runtime_error("cannot write " + tmp);
    os << std::setprecision(9);
    const size_t nv = mesh.x.size(), nt = mesh.triangles.size();
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       << "<PolyData>\n<Piece NumberOfPoints=\"" << nv << "\" NumberOfPolys=\"" << nt << "\">\n"
       << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& p : mesh.x) os << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    os << "</DataArray></Points>\n<Polys>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto& t : mesh.triangles) os << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    os << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
    for (size_t t = 0; t < nt; ++t) os << 3 * (t + 1) << '\n';
    os << "</DataArray>\n</Polys>\n<PointData Scalars=\"mean_curvature\" Normals=\"Normals\">\n"
       << "<DataArray type=\"Float64\" Name=\"mean_curvature\" format=\"ascii\">\n";
    for (double h : mean_curvature) os << h << '\n';
    os << "</DataArray>\n<DataArray type=\"Int32\" Name=\"membrane_id\" format=\"ascii\">\n";
    for (int m = 0; m < mesh.n_membranes(); ++m)
      for (int i = mesh.vertex_offset[m]; i < mesh.vertex_offset[m + 1]; ++i) os << m << '\n';
    // outward unit normals (the triangles are counter-clockwise seen from outside): ParaView
    // shades and culls by them, so the inside and the outside faces are told apart
    const auto n = outward_normals(mesh);
    os << "</DataArray>\n<DataArray type=\"Float64\" Name=\"Normals\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& v : n.vertex) os << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
    os << "</DataArray>\n</PointData>\n<CellData Scalars=\"area\" Normals=\"outward_normal\">\n"
       << "<DataArray type=\"Float64\" Name=\"area\" format=\"ascii\">\n";
    for (double a : triangle_areas(mesh)) os << a << '\n';
    os << "</DataArray>\n<DataArray type=\"Float64\" Name=\"outward_normal\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& v : n.triangle) os << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
    os << "</DataArray>\n</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
    if (!os) throw std::runtime_error("write failed: " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + path);
}
}  // namespace mpcflow

namespace mpcflow {
namespace {
// The whitespace-separated values of the DataArray whose opening tag contains `key`, after `from`.
std::vector<double> data_array(const std::string& text, const std::string& key, const std::string& path) {
  const size_t tag = text.find(key);
  const size_t start = tag == std::string::npos ? tag : text.find('>', tag);
  const size_t end = start == std::string::npos ? start : text.find("</DataArray>", start);
  if (end == std::string::npos) throw std::runtime_error(path + ": no DataArray " + key + " (not an mpcflow membrane .vtp)");
  std::istringstream is(text.substr(start + 1, end - start - 1));
  std::vector<double> out;
  for (double v; is >> v;) out.push_back(v);
  if (!is.eof()) throw std::runtime_error(path + ": DataArray " + key + " holds a value that is not a number");
  return out;
}
}  // namespace

MembraneMesh read_membrane_vtp(const std::string& path) {
  std::ifstream is(path);
  if (!is) throw std::runtime_error("cannot read membrane mesh " + path);
  std::stringstream ss;
  ss << is.rdbuf();
  const std::string text = ss.str();
  if (text.find("</VTKFile>") == std::string::npos) throw std::runtime_error(path + ": truncated (no </VTKFile>)");
  const auto x = data_array(text, "NumberOfComponents=\"3\"", path);
  const auto conn = data_array(text, "Name=\"connectivity\"", path);
  const auto id = data_array(text, "Name=\"membrane_id\"", path);
  if (x.size() % 3 != 0 || conn.size() % 3 != 0 || id.size() * 3 != x.size())
    throw std::runtime_error(path + ": point, triangle and membrane_id counts do not match");
  MembraneMesh mesh;
  const int n = int(id.size());
  for (int i = 0; i < n; ++i) {
    mesh.x.push_back({x[3 * i], x[3 * i + 1], x[3 * i + 2]});
    if (i > 0 && id[i] != id[i - 1]) {
      if (id[i] != id[i - 1] + 1) throw std::runtime_error(path + ": membrane ids are not consecutive");
      mesh.vertex_offset.push_back(i);
    }
  }
  mesh.vertex_offset.push_back(n);
  for (size_t t = 0; t < conn.size(); t += 3) {
    const std::array<int, 3> tri{int(conn[t]), int(conn[t + 1]), int(conn[t + 2])};
    for (int k : tri)
      if (k < 0 || k >= n) throw std::runtime_error(path + ": triangle " + std::to_string(t / 3) + " names vertex " + std::to_string(k));
    // triangles are stored membrane by membrane: a new membrane starts where the first vertex changes membrane
    const int m = int(id[tri[0]]);
    if (m + 1 > int(mesh.triangle_offset.size())) mesh.triangle_offset.push_back(int(mesh.triangles.size()));
    mesh.triangles.push_back(tri);
  }
  mesh.triangle_offset.push_back(int(mesh.triangles.size()));
  if (mesh.triangle_offset.size() != mesh.vertex_offset.size())
    throw std::runtime_error(path + ": triangles are not grouped by membrane");
  try {
    check_closed_surface(mesh);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return mesh;
}
}  // namespace mpcflow
