// The checkpoint file format: named typed arrays survive a round trip bit for bit; a truncated,
// bit-flipped, foreign or other-version file is rejected with a message saying which.
#include <gtest/gtest.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include "src/io/checkpoint.hpp"
#include "src/io/csv_rows.hpp"

using namespace mpcflow::io;

namespace {
CheckpointWriter sample_writer() {
  CheckpointWriter w;
  w.put("x", std::vector<double>{1.5, -0.0, std::numeric_limits<double>::denorm_min(), std::nan("")});
  w.put("xf", std::vector<float>{0.1f, 3e38f});
  w.put("tri", std::vector<int32_t>{0, 1, 2, -7});
  w.put_scalar<int64_t>("step", int64_t(1) << 40);
  w.put_scalar<uint32_t>("counter", 4000000000u);
  w.put_text("scene", "[run]\nsteps = 10\n");
  w.put("empty", std::vector<double>{});
  return w;
}

std::string error_of(const std::string& bytes) {
  try {
    CheckpointReader r(bytes, "ckpt");
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Checkpoint, RoundTripIsExact) {
  const std::string bytes = sample_writer().bytes();
  const CheckpointReader r(bytes, "ckpt");
  const auto x = r.get<double>("x");
  ASSERT_EQ(x.size(), 4u);
  EXPECT_EQ(x[0], 1.5);
  EXPECT_TRUE(std::signbit(x[1]));
  EXPECT_EQ(x[2], std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(std::isnan(x[3]));
  EXPECT_EQ(r.get<float>("xf")[1], 3e38f);
  EXPECT_EQ(r.get<int32_t>("tri")[3], -7);
  EXPECT_EQ(r.scalar<int64_t>("step"), int64_t(1) << 40);
  EXPECT_EQ(r.scalar<uint32_t>("counter"), 4000000000u);
  EXPECT_EQ(r.text("scene"), "[run]\nsteps = 10\n");
  EXPECT_TRUE(r.get<double>("empty").empty());
  EXPECT_EQ(sample_writer().bytes(), bytes) << "the same content must give the same bytes";
}

TEST(Checkpoint, RejectsEveryTruncation) {
  const std::string bytes = sample_writer().bytes();
  for (size_t n = 0; n < bytes.size(); ++n) {
    const std::string msg = error_of(bytes.substr(0, n));
    ASSERT_FALSE(msg.empty()) << "truncated to " << n << " bytes was accepted";
    EXPECT_TRUE(msg.find("truncated") != std::string::npos || msg.find("not an mpcflow checkpoint") != std::string::npos) << msg;
  }
}

TEST(Checkpoint, RejectsEverySingleBitFlip) {
  const std::string bytes = sample_writer().bytes();
  for (size_t i = 0; i < bytes.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::string b = bytes;
      b[i] = char(b[i] ^ (1 << bit));
      ASSERT_FALSE(error_of(b).empty()) << "bit " << bit << " of byte " << i << " flipped was accepted";
    }
  std::string b = bytes;
  b[40] = char(b[40] ^ 4);
  EXPECT_NE(error_of(b).find("checksum"), std::string::npos) << error_of(b);
}

TEST(Checkpoint, RejectsForeignAndOtherVersion) {
  EXPECT_NE(error_of("\x89HDF\r\n\x1a\n and more bytes of another format........").find("not an mpcflow checkpoint"), std::string::npos);
  EXPECT_NE(error_of("").find("not an mpcflow checkpoint"), std::string::npos);
  std::string b = sample_writer().bytes();
  b[8] = 2;  // version 2, checksum left as it was: the version is reported first
  EXPECT_NE(error_of(b).find("version 2"), std::string::npos) << error_of(b);
}

TEST(Checkpoint, WrongNameTypeOrSizeIsNamed) {
  const CheckpointReader r(sample_writer().bytes(), "ckpt");
  auto msg = [&](auto f) {
    try {
      f();
    } catch (const CheckpointError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg([&] { r.get<double>("nope"); }).find("no array 'nope'"), std::string::npos);
  EXPECT_NE(msg([&] { r.get<float>("x"); }).find("holds float64, expected float32"), std::string::npos);
  double three[3];
  EXPECT_NE(msg([&] { r.get_into("x", three, 3); }).find("has 4 values; this system needs 3"), std::string::npos);
}

TEST(Checkpoint, FileWriteKeepsThePreviousOne) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(testing::TempDir()) / "mpcflow_ckpt_file";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "checkpoint").string();
  CheckpointWriter first;
  first.put_scalar<int64_t>("step", 1);
  first.write(path);
  CheckpointWriter second;
  second.put_scalar<int64_t>("step", 2);
  second.write(path);
  EXPECT_EQ(CheckpointReader::open(path).scalar<int64_t>("step"), 2);
  EXPECT_EQ(CheckpointReader::open(path + ".prev").scalar<int64_t>("step"), 1);
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_THROW(CheckpointReader::open((dir / "missing").string()), CheckpointError);
  fs::remove_all(dir);
}

// A run resumed by an mpcflow whose time series has more columns: the old rows padded with empty
// fields to the new header's count, the file rectangular; more fields than the header refused.
TEST(Checkpoint, TimeSeriesRowsPaddedToTheHeader) {
  EXPECT_EQ(pad_csv_rows("1,2\n3,4,5\n", "a,b,c"), "1,2,\n3,4,5\n");
  EXPECT_EQ(pad_csv_rows("", "a,b,c"), "");
  EXPECT_EQ(pad_csv_rows("7\n", "a"), "7\n");
  EXPECT_THROW(pad_csv_rows("1,2,3,4\n", "a,b,c"), std::runtime_error);
}
