#include "src/io/flow_field_vti.hpp"

#include <iomanip>
#include <sstream>
#include "src/io/atomic_file.hpp"

namespace mpcflow::io {
void write_flow_field_vti(const std::string& path, const analysis::FlowFieldMap& m) {
  std::ostringstream os;
  os << std::setprecision(9);
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
     << "<ImageData WholeExtent=\"0 " << m.n_r << " 0 " << m.n_z << " 0 0\" Origin=\"0 " << -0.5 * m.lz
     << " 0\" Spacing=\"" << m.dr << ' ' << m.dz << " 1\">\n"
     << "<Piece Extent=\"0 " << m.n_r << " 0 " << m.n_z << " 0 0\">\n<CellData Scalars=\"v_z\" Vectors=\"velocity\">\n";
  auto array = [&](const char* name, const std::vector<double>& a) {
    os << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (double x : a) os << x << '\n';
    os << "</DataArray>\n";
  };
  array("density", m.density);
  array("v_r", m.v_r);
  array("v_z", m.v_z);
  if (!m.membrane.empty()) array("membrane_vertices", m.membrane);
  os << "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t k = 0; k < m.v_r.size(); ++k) os << m.v_r[k] << ' ' << m.v_z[k] << " 0\n";
  os << "</DataArray>\n</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
  write_file_atomic(path, os.str());
}

std::string flow_field_csv(const analysis::FlowFieldMap& m) {
  std::ostringstream os;
  const bool mem = !m.membrane.empty();
  os << std::setprecision(9) << "r,zeta,density,v_r,v_z" << (mem ? ",membrane_vertices\n" : "\n");
  for (int iz = 0; iz < m.n_z; ++iz)
    for (int ir = 0; ir < m.n_r; ++ir) {
      const size_t k = size_t(iz) * m.n_r + ir;
      os << (ir + 0.5) * m.dr << ',' << (iz + 0.5) * m.dz - 0.5 * m.lz << ',' << m.density[k] << ',' << m.v_r[k] << ','
         << m.v_z[k];
      if (mem) os << ',' << m.membrane[k];
      os << '\n';
    }
  return os.str();
}
}  // namespace mpcflow::io
