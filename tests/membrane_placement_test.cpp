// A relaxed cell into the capillary: the .vtp snapshot read back as written, a tilted oblate
// placed coaxial with z (its short axis along z, centroid where asked, triangles still outward),
// and a train of copies spaced evenly along the periodic axis.
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <fstream>
#include "src/analysis/membrane_placement.hpp"
#include "src/analysis/membrane_shape.hpp"
#include "src/io/membrane_vtp.hpp"

using namespace mpcflow;

namespace {
// An oblate (axis ratio 0.5) whose short axis is tilted by 0.7 rad about x and 0.3 about z.
MembraneMesh tilted_oblate() {
  MembraneMesh m = make_sphere_mesh(200, 4.0);
  deform_to_spheroid(m, 0.5);
  for (auto& p : m.x) {
    const double y = std::cos(0.7) * p[1] - std::sin(0.7) * p[2], z = std::sin(0.7) * p[1] + std::cos(0.7) * p[2];
    const double x = std::cos(0.3) * p[0] - std::sin(0.3) * y, y2 = std::sin(0.3) * p[0] + std::cos(0.3) * y;
    p = {x + 1, y2 - 2, z + 3};
  }
  return m;
}
std::array<double, 3> centroid(const MembraneMesh& m, int k) {
  std::array<double, 3> c{0, 0, 0};
  for (int i = m.vertex_offset[k]; i < m.vertex_offset[k + 1]; ++i)
    for (int d = 0; d < 3; ++d) c[d] += m.x[i][d];
  for (double& v : c) v /= m.vertex_offset[k + 1] - m.vertex_offset[k];
  return c;
}
}  // namespace

TEST(MembranePlacement, CoaxialWithShortAxisAlongZ) {
  const MembraneMesh in = tilted_oblate();
  const MembraneMesh out = place_coaxial(in, 0, {9, 9, 20});
  const auto c = centroid(out, 0);
  EXPECT_NEAR(c[0], 9, 1e-12);
  EXPECT_NEAR(c[1], 9, 1e-12);
  EXPECT_NEAR(c[2], 20, 1e-12);
  // z-extent: the short semi-axis (0.5 of the equatorial one) once rotated onto z
  double zmax = 0, rmax = 0;
  for (const auto& p : out.x) {
    zmax = std::max(zmax, std::fabs(p[2] - 20));
    rmax = std::max(rmax, std::hypot(p[0] - 9, p[1] - 9));
  }
  EXPECT_NEAR(zmax / rmax, 0.5, 0.02);  // a mesh of 200 points samples the ellipsoid's extremes to ~2%
  const auto a = analyse_membrane(in, 0), b = analyse_membrane(out, 0);
  EXPECT_NEAR(b.volume, a.volume, 1e-9 * a.volume);  // a proper rotation: the volume stays positive
  EXPECT_GT(b.volume, 0);
  check_closed_surface(out);
}

// membrane.tilt = 90 degrees: the disc stands edge-on, its short axis along -y and its plane
// holding z (the paper's orientation of discoids in slow flow); a partial tilt turns the short
// axis to (0, -sin, cos).
TEST(MembranePlacement, TiltTurnsTheShortAxisAboutX) {
  const MembraneMesh in = tilted_oblate();
  for (const double tilt : {M_PI / 2, 0.4}) {
    const MembraneMesh out = place_coaxial(in, 0, {9, 9, 20}, tilt);
    const auto c = centroid(out, 0);
    EXPECT_NEAR(c[1], 9, 1e-12);
    EXPECT_NEAR(c[2], 20, 1e-12);
    // extent along the expected short axis over the largest extent: the oblate's 0.5 (to ~2%, as above)
    const double ny = -std::sin(tilt), nz = std::cos(tilt);
    double along = 0, across = 0;
    for (const auto& p : out.x) {
      const double h = ny * (p[1] - 9) + nz * (p[2] - 20);
      along = std::max(along, std::fabs(h));
      across = std::max(across, std::sqrt(std::pow(p[0] - 9, 2) + std::pow(p[1] - 9, 2) + std::pow(p[2] - 20, 2) - h * h));
    }
    EXPECT_NEAR(along / across, 0.5, 0.02) << "tilt " << tilt;
    EXPECT_GT(analyse_membrane(out, 0).volume, 0);
  }
  // the train places every copy with the same tilt
  const MembraneMesh t = capillary_train(in, 2, 9, 9, 80, M_PI / 2);
  double xspan = 0, zspan = 0;
  for (int i = 0; i < t.vertex_offset[1]; ++i) {
    xspan = std::max(xspan, std::fabs(t.x[i][0] - 9));
    zspan = std::max(zspan, std::fabs(t.x[i][2] - 20));
  }
  EXPECT_NEAR(xspan / zspan, 1.0, 0.03);  // the disc's plane is x-z: equal extents there
}

TEST(MembranePlacement, TrainAlongAxis) {
  const MembraneMesh t = capillary_train(tilted_oblate(), 4, 9, 9, 80);
  ASSERT_EQ(t.n_membranes(), 4);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(centroid(t, k)[2], 10 + 20 * k, 1e-9);
  check_closed_surface(t);
  EXPECT_THROW(capillary_train(t, 2, 9, 9, 80), std::invalid_argument);
}

TEST(MembranePlacement, VtpRoundTrip) {
  MembraneMesh two = make_sphere_mesh(60, 3.0);
  append_membrane(two, make_sphere_mesh(40, 2.0), {10, 0, 0});
  const std::string path = ::testing::TempDir() + "mpcflow_roundtrip.vtp";
  write_membrane_vtp(path, two, std::vector<double>(two.x.size(), 0.0));
  const MembraneMesh back = read_membrane_vtp(path);
  EXPECT_EQ(back.vertex_offset, two.vertex_offset);
  EXPECT_EQ(back.triangle_offset, two.triangle_offset);
  EXPECT_EQ(back.triangles, two.triangles);
  for (size_t i = 0; i < two.x.size(); ++i)
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(back.x[i][d], two.x[i][d], 1e-8 * (1 + std::fabs(two.x[i][d])));
  // a truncated file is rejected with its name in the message
  {
    std::ifstream is(path);
    std::string text((std::istreambuf_iterator<char>(is)), {});
    std::ofstream(path) << text.substr(0, text.size() / 2);
  }
  try {
    read_membrane_vtp(path);
    ADD_FAILURE() << "a truncated snapshot was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}
