#include "slicer/cloud/read_cloud.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "slicer/cloud/write_cloud.h"
#include "tests/slicer/cloud/cloud_test_support.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;
using test::error_of;
using ::testing::HasSubstr;
using ::testing::StartsWith;

CloudPoints some_points() {
  CloudPoints p(4, 3);
  p << 0, 0, 0, 1, 0, 0.5, 0, 1, 1, 0.25, 0.75, 2;
  return p;
}

std::string ply_bytes() {
  std::ostringstream s;
  write_ply(s, some_points());
  return s.str();
}

TEST(ReadCloud, ContentWinsOverAWrongOrMissingExtension) {
  EXPECT_EQ(read_cloud_from_memory(ply_bytes(), "scan.xyz").format, "ply binary_little_endian");
  EXPECT_EQ(read_cloud_from_memory(ply_bytes(), "scan").points, some_points());
  EXPECT_EQ(read_cloud_from_memory("1,2,3\n", "points.ply").format, "csv");
  EXPECT_EQ(read_cloud_from_memory("1 2 3\n", "points.pcd").format, "xyz");
  std::ostringstream pcd;
  write_pcd(pcd, some_points(), PcdEncoding::binary);
  EXPECT_EQ(read_cloud_from_memory(pcd.str(), "noext").format, "pcd binary");
}

TEST(ReadCloud, ExtensionDecidesWhenTheContentSaysNothing) {
  // Unrecognisable content under a known extension gets that reader's specific message.
  EXPECT_THAT(error_of([] { read_cloud_from_memory("hello\n", "scan.xyz"); }),
              StartsWith("scan.xyz: line 1: column 1: expected a number"));
  EXPECT_THAT(error_of([] { read_cloud_from_memory("hello\n", "scan.ply"); }),
              StartsWith("scan.ply: line 1: not a PLY file"));
}

TEST(ReadCloud, UnknownFormatAndEmptyInput) {
  EXPECT_EQ(error_of([] { read_cloud_from_memory("hello\n", "scan.bin"); }),
            "scan.bin: unknown cloud format: not PLY, PCD, XYZ or CSV (starts with 'hello\\x0a')");
  EXPECT_EQ(error_of([] { read_cloud_from_memory("", "scan.bin"); }), "scan.bin: empty file");
}

TEST(ReadCloud, ExplicitFormatIsObeyed) {
  EXPECT_THAT(error_of([] { read_cloud_from_memory("1 2 3\n", "a", CloudFormat::ply); }),
              StartsWith("a: line 1: not a PLY file"));
}

TEST(ReadCloud, RandomBytesNeverCrashAnyReader) {
  std::mt19937_64 rng(42);
  for (int round = 0; round < 300; ++round) {
    std::string b(static_cast<std::size_t>(rng() % 600), '\0');
    for (char& c : b) c = static_cast<char>(rng());
    // Give some inputs a real header so the data paths run too.
    static const char* prefixes[] = {"", "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                                         "property float x\nproperty float y\nproperty float z\nend_header\n",
                                     "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nDATA binary\n", "1 2 3\n"};
    b = prefixes[round % 4] + b;
    for (CloudFormat f : {CloudFormat::automatic, CloudFormat::ply, CloudFormat::pcd,
                          CloudFormat::xyz, CloudFormat::csv}) {
      try {
        const PointCloud c = read_cloud_from_memory(b, "r.bin", f);
        EXPECT_GT(c.size(), 0);
        EXPECT_TRUE(c.points.allFinite());
      } catch (const FormatError& e) {
        EXPECT_THAT(e.what(), StartsWith("r.bin: "));
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      }
    }
  }
}

class ReadCloudFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cloudrp_read_cloud_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ReadCloudFiles, ReadsAMappedFileAndNamesItInErrors) {
  const fs::path p = dir_ / "cloud.ply";
  write_ply(p, some_points());
  const PointCloud c = read_cloud(p);
  EXPECT_EQ(c.points, some_points());
  EXPECT_EQ(c.source, p.string());
  const fs::path missing = dir_ / "missing.ply";
  EXPECT_EQ(error_of([&] { read_cloud(missing); }),
            missing.string() + ": cannot open: No such file or directory");
  EXPECT_EQ(error_of([&] { read_cloud(dir_); }), dir_.string() + ": is a directory, not a cloud file");
  const fs::path empty = dir_ / "empty.ply";
  std::ofstream(empty).close();
  EXPECT_EQ(error_of([&] { read_cloud(empty); }), empty.string() + ": empty file");
}

}  // namespace
}  // namespace cloudrp
