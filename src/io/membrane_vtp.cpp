#include "src/io/membrane_vtp.hpp"

#include <cstdio>
#include <fstream>
#include <iomanip>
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
    os << "</DataArray>\n</Polys>\n<PointData Scalars=\"mean_curvature\">\n"
       << "<DataArray type=\"Float64\" Name=\"mean_curvature\" format=\"ascii\">\n";
    for (double h : mean_curvature) os << h << '\n';
    os << "</DataArray>\n<DataArray type=\"Int32\" Name=\"membrane_id\" format=\"ascii\">\n";
    for (int m = 0; m < mesh.n_membranes(); ++m)
      for (int i = mesh.vertex_offset[m]; i < mesh.vertex_offset[m + 1]; ++i) os << m << '\n';
    os << "</DataArray>\n</PointData>\n<CellData Scalars=\"area\">\n"
       << "<DataArray type=\"Float64\" Name=\"area\" format=\"ascii\">\n";
    for (double a : triangle_areas(mesh)) os << a << '\n';
    os << "</DataArray>\n</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
    if (!os) throw std::runtime_error("write failed: " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + path);
}
}  // namespace mpcflow
