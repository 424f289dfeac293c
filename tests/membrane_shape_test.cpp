// Shape descriptors and classifier on shapes whose class is known by construction, and the
// .vtp snapshot writer.
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include "src/analysis/membrane_shape.hpp"
#include "src/io/membrane_vtp.hpp"
#include "src/state/membrane_mesh.hpp"

using namespace mpcflow;

namespace {
MembraneMesh sphere() { return make_sphere_mesh(500, 5.0); }
// Evans–Fung red-cell profile z(rho) = +-(D/2) sqrt(1 - r^2)(c0 + c2 r^2 + c4 r^4), r = rho/R,
// laid onto the sphere mesh by keeping each vertex's rho (centre thickness 0.2, rim ~0.7 of R).
MembraneMesh discocyte() {
  MembraneMesh m = sphere();
  for (auto& p : m.x) {
    const double r = std::min(std::hypot(p[0], p[1]) / 5.0, 1.0);
    const double h = 0.5 * 5.0 * std::sqrt(1 - r * r) * (0.207 + 2.003 * r * r - 1.123 * r * r * r * r);
    p[2] = p[2] >= 0 ? h : -h;
  }
  return m;
}
// A cup: the cap above z = R/2 is folded into the sphere, its pole ending at z = -0.75 R.
MembraneMesh stomatocyte() {
  MembraneMesh m = sphere();
  for (auto& p : m.x)
    if (p[2] > 2.5) p[2] = 2.5 - 2.5 * (p[2] - 2.5);
  return m;
}
MembraneMesh stretched(double sz) {
  MembraneMesh m = sphere();
  for (auto& p : m.x) p[2] *= sz;
  return m;
}
}  // namespace

TEST(MembraneShape, SphereDescriptors) {
  const MembraneShape s = analyse_membrane(sphere(), 0);
  // a 500-vertex inscribed polyhedron: area and volume a little below the sphere's (by ~0.7%
  // and ~1%, the chord error ~ b^2 / (8 R^2) per triangle), V* within 0.5% of 1
  EXPECT_NEAR(s.area, 4 * M_PI * 25, 0.01 * 4 * M_PI * 25);
  EXPECT_NEAR(s.volume, 4 * M_PI * 125 / 3, 0.015 * 4 * M_PI * 125 / 3);
  EXPECT_NEAR(s.reduced_volume, 1.0, 0.005);
  EXPECT_LT(s.asphericity, 1e-3);
  EXPECT_EQ(s.shape_class, "sphere");
}

TEST(MembraneShape, ClassifiesKnownShapes) {
  EXPECT_EQ(analyse_membrane(stretched(2.0), 0).shape_class, "prolate");
  EXPECT_EQ(analyse_membrane(stretched(0.5), 0).shape_class, "oblate");
  const MembraneShape d = analyse_membrane(discocyte(), 0);
  EXPECT_EQ(d.shape_class, "discocyte");
  EXPECT_LT(d.reduced_volume, 0.75);
  EXPECT_EQ(analyse_membrane(stomatocyte(), 0).shape_class, "stomatocyte");
  // a thin disk has asphericity 1/4
  EXPECT_NEAR(analyse_membrane(stretched(1e-3), 0).asphericity, 0.25, 1e-3);
}

TEST(MembraneVtp, WritesParaViewPolyData) {
  const MembraneMesh m = make_sphere_mesh(50, 2.0);
  const std::string path = ::testing::TempDir() + "membrane_test.vtp";
  write_membrane_vtp(path, m, std::vector<double>(50, 0.5));
  std::ifstream in(path);
  ASSERT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("NumberOfPoints=\"50\" NumberOfPolys=\"96\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"mean_curvature\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"area\""), std::string::npos);
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
  std::remove(path.c_str());
}
