#include "slicer/cloud/read_pcd.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <sstream>

#include "slicer/cloud/write_cloud.h"
#include "tests/slicer/cloud/cloud_test_support.h"

namespace cloudrp {
namespace {

using test::error_of;
using test::put;
using ::testing::HasSubstr;
using ::testing::StartsWith;

PointCloud read(const std::string& s) { return read_pcd(s, "t.pcd"); }

const char* kAscii =
    "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\n"
    "SIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n";

TEST(ReadPcd, AsciiWithAnExtraField) {
  const PointCloud c = read(std::string(kAscii) + "1 2 3 4278190080\n-4.5 5 6e-1 0\n");
  ASSERT_EQ(c.size(), 2);
  EXPECT_EQ(c.points.row(0), Eigen::RowVector3d(1, 2, 3));
  EXPECT_EQ(c.points.row(1), Eigen::RowVector3d(-4.5, 5, 0.6));
  EXPECT_EQ(c.format, "pcd ascii");
}

TEST(ReadPcd, BinaryWithNormalsDoublesAndAMultiValueField) {
  std::string f =
      "VERSION .7\nFIELDS normal_x x y z hist intensity\nSIZE 4 8 8 8 2 1\nTYPE F F F F U U\n"
      "COUNT 1 1 1 1 3 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  for (int i = 0; i < 2; ++i) {
    put<float>(f, 0.5F);
    put<double>(f, 0.1 * (i + 1));
    put<double>(f, -2.0);
    put<double>(f, 3.0 + i);
    for (int k = 0; k < 3; ++k) put<std::uint16_t>(f, 7);
    put<std::uint8_t>(f, 200);
  }
  const PointCloud c = read(f);
  ASSERT_EQ(c.size(), 2);
  EXPECT_EQ(c.points.row(1), Eigen::RowVector3d(0.2, -2.0, 4.0));
  EXPECT_EQ(c.format, "pcd binary");
}

TEST(ReadPcd, WriterRoundTripsAsciiAndBinary) {
  CloudPoints p(3, 3);
  p << 1, 2, 3, 0.25, -0.5, 8, 1e3, 2e-3, -7;
  for (PcdEncoding e : {PcdEncoding::ascii, PcdEncoding::binary}) {
    std::ostringstream s;
    write_pcd(s, p, e);
    const PointCloud c = read(s.str());
    ASSERT_EQ(c.size(), 3);
    EXPECT_TRUE(c.points.isApprox(p, 1e-7));
  }
}

TEST(ReadPcd, OrganisedCloudWidthTimesHeight) {
  std::string f = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nDATA binary\n";
  for (int i = 0; i < 12; ++i) put<float>(f, static_cast<float>(i));
  EXPECT_EQ(read(f).size(), 4);
}

TEST(ReadPcdErrors, BinaryCompressedIsRefusedWithAWayOut) {
  EXPECT_THAT(error_of([] {
                read("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA binary_compressed\n");
              }),
              AllOf(StartsWith("t.pcd: line 6: DATA binary_compressed is not supported"),
                    HasSubstr("convert")));
}

TEST(ReadPcdErrors, PointsDisagreeWithWidthTimesHeight) {
  EXPECT_EQ(error_of([] {
              read("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n");
            }),
            "t.pcd: POINTS 5 disagrees with WIDTH 3 x HEIGHT 2");
}

TEST(ReadPcdErrors, TruncatedBinaryAndBillionsOfPoints) {
  const std::string h = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 3\nDATA binary\n";
  std::string f = h;
  for (int i = 0; i < 8; ++i) put<float>(f, 1.0F);
  EXPECT_EQ(error_of([&] { read(f); }),
            "t.pcd: byte " + std::to_string(h.size()) +
                ": header declares 3 points of 12 bytes, but only 32 bytes follow the header "
                "(truncated file or a wrong count)");
  std::string big = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 5000000000\nDATA binary\n";
  for (int i = 0; i < 9; ++i) put<float>(big, 1.0F);
  EXPECT_THAT(error_of([&] { read(big); }), HasSubstr("header declares 5000000000 points"));
  std::string big_ascii = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 5000000000\nDATA ascii\n1 2 3\n";
  EXPECT_THAT(error_of([&] { read(big_ascii); }), HasSubstr("header declares 5000000000 points"));
}

TEST(ReadPcdErrors, HeaderClaimsFewerPointsThanTheDataHolds) {
  const std::string h = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA binary\n";
  std::string f = h;
  for (int i = 0; i < 6; ++i) put<float>(f, 1.0F);
  EXPECT_THAT(error_of([&] { read(f); }),
              StartsWith("t.pcd: byte " + std::to_string(h.size() + 12) + ": 12 bytes after the last"));
  EXPECT_THAT(error_of([] { read(std::string(kAscii) + "1 2 3 0\n4 5 6 0\n7 8 9 0\n"); }),
              StartsWith("t.pcd: line 14: data after the last of 2 points"));
  EXPECT_EQ(error_of([] { read(std::string(kAscii) + "1.0 2.0 3.0 0.0\n"); }),
            "t.pcd: line 13: truncated: the file ends after 1 of 2 points");
}

TEST(ReadPcdErrors, MissingFieldUnknownTypeAndMismatchedLists) {
  EXPECT_EQ(error_of([] { read("FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n"); }),
            "t.pcd: line 1: FIELDS has no 'z' field");
  EXPECT_THAT(error_of([] { read("FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"); }),
              HasSubstr("field 'z': TYPE 'F' with SIZE 2 is not a PCD type"));
  EXPECT_THAT(error_of([] { read("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"); }),
              HasSubstr("FIELDS names 3 fields but SIZE has 2"));
  EXPECT_THAT(error_of([] { read("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nCOLOUR red\n"); }),
              StartsWith("t.pcd: line 5: unknown PCD header keyword 'COLOUR'"));
  EXPECT_EQ(error_of([] { read("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n"); }),
            "t.pcd: PCD header has no DATA line (not a PCD file, or truncated)");
}

TEST(ReadPcdErrors, NanGarbageAndWrongValueCounts) {
  EXPECT_EQ(error_of([] { read(std::string(kAscii) + "1 2 3 0\nnan nan nan 0\n"); }),
            "t.pcd: line 13: point index 1: non-finite coordinate (x = nan)");
  EXPECT_EQ(error_of([] { read(std::string(kAscii) + "1 2 3 0\n1 2 zz 0\n"); }),
            "t.pcd: line 13: point index 1: field 'z': expected a number, found 'zz'");
  EXPECT_THAT(error_of([] { read(std::string(kAscii) + "1 2 3 0 5\n1.0 2.0 3.0 0\n"); }),
              HasSubstr("line 12: point index 0: more than the 4 values"));
  std::string f = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA binary\n";
  put<float>(f, 1.0F);
  put<float>(f, std::numeric_limits<float>::quiet_NaN());
  put<float>(f, 1.0F);
  EXPECT_THAT(error_of([&] { read(f); }), HasSubstr("point index 0: non-finite coordinate (y = nan)"));
}

TEST(ReadPcdErrors, EmptyAndZeroPoints) {
  EXPECT_EQ(error_of([] { read(""); }), "t.pcd: empty file");
  EXPECT_EQ(error_of([] { read("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nDATA ascii\n"); }),
            "t.pcd: POINTS is 0: no points");
}

}  // namespace
}  // namespace cloudrp
