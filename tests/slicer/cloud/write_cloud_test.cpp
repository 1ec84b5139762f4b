#include "slicer/cloud/write_cloud.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <random>

#include "slicer/cloud/read_cloud.h"
#include "tests/slicer/cloud/cloud_test_support.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;
using test::error_of;
using ::testing::HasSubstr;

CloudPoints random_points(int n) {
  std::mt19937_64 rng(3);
  CloudPoints p(n, 3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a)
      p(i, a) = static_cast<double>(rng() % 2000000) / 7919.0 - 120.0;
  return p;
}

class WriteCloud : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cloudrp_write_cloud_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(WriteCloud, EveryWriterRoundTripsThroughTheReaders) {
  const CloudPoints p = random_points(500);
  const CloudPoints pf = p.cast<float>().cast<double>();
  struct Case {
    std::string file;
    std::function<void(const fs::path&)> write;
    const CloudPoints* expect;  // exact expected values
    std::string format;
  };
  PlyWriteOptions be;
  be.encoding = PlyEncoding::binary_big_endian;
  be.extra_name = "intensity";
  be.extra_values = Eigen::VectorXd::LinSpaced(500, 0, 1);
  PlyWriteOptions dbl;
  dbl.double_precision = true;
  PlyWriteOptions asc;
  asc.encoding = PlyEncoding::ascii;
  const std::vector<Case> cases = {
      {"le.ply", [&](const fs::path& f) { write_ply(f, p); }, &pf, "ply binary_little_endian"},
      {"be.ply", [&](const fs::path& f) { write_ply(f, p, be); }, &pf, "ply binary_big_endian"},
      {"dbl.ply", [&](const fs::path& f) { write_ply(f, p, dbl); }, &p, "ply binary_little_endian"},
      {"asc.ply", [&](const fs::path& f) { write_ply(f, p, asc); }, &pf, "ply ascii"},
      {"p.xyz", [&](const fs::path& f) { write_xyz(f, p); }, &p, "xyz"},
      {"p.csv", [&](const fs::path& f) { write_csv(f, p); }, &p, "csv"},
      {"a.pcd", [&](const fs::path& f) { write_pcd(f, p, PcdEncoding::ascii); }, &pf, "pcd ascii"},
      {"b.pcd", [&](const fs::path& f) { write_pcd(f, p, PcdEncoding::binary); }, &pf, "pcd binary"},
  };
  for (const Case& c : cases) {
    const fs::path f = dir_ / c.file;
    c.write(f);
    const PointCloud r = read_cloud(f);
    EXPECT_EQ(r.format, c.format) << c.file;
    if (c.expect == &p) {
      EXPECT_EQ(r.points, p) << c.file;  // doubles, binary or shortest round-trip text: exact
    } else {
      // Float formats: the value read is the float written (text: its shortest decimal).
      const Eigen::MatrixXf got = r.points.cast<float>(), want = pf.cast<float>();
      EXPECT_EQ(got, want) << c.file;
    }
  }
}

TEST_F(WriteCloud, WriteCloudChoosesTheFormatByExtension) {
  const CloudPoints p = random_points(10);
  for (const auto& [file, format] : std::vector<std::pair<std::string, std::string>>{
           {"a.ply", "ply binary_little_endian"}, {"a.xyz", "xyz"}, {"a.txt", "xyz"},
           {"a.csv", "csv"}, {"a.pcd", "pcd binary"}, {"a", "ply binary_little_endian"}}) {
    write_cloud(dir_ / file, p);
    EXPECT_EQ(read_cloud(dir_ / file).format, format) << file;
  }
}

TEST_F(WriteCloud, BadInputLeavesNoFileBehind) {
  CloudPoints p = random_points(5);
  p(3, 1) = std::numeric_limits<double>::quiet_NaN();
  const fs::path f = dir_ / "bad.ply";
  EXPECT_EQ(error_of([&] { write_ply(f, p); }),
            f.string() + ": cannot write: point index 3: non-finite coordinate (y = nan)");
  EXPECT_TRUE(fs::is_empty(dir_));  // neither the file nor a temporary
  PlyWriteOptions o;
  o.extra_name = "i";
  o.extra_values = Eigen::VectorXd::Zero(2);
  EXPECT_THAT(error_of([&] { write_ply(f, random_points(5), o); }),
              HasSubstr("cannot write: 2 values for property 'i', 5 points"));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(WriteCloud, UnwritableDirectoryIsAFormatError) {
  const fs::path f = dir_ / "no" / "such" / "dir" / "x.ply";
  EXPECT_THAT(error_of([&] { write_ply(f, random_points(3)); }), HasSubstr(f.string() + ": cannot write"));
}

}  // namespace
}  // namespace cloudrp
