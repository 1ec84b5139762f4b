#include "slicer/cloud/read_xyz.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/slicer/cloud/cloud_test_support.h"

namespace cloudrp {
namespace {

using test::error_of;
using ::testing::HasSubstr;
using ::testing::StartsWith;

PointCloud read(const std::string& s) { return read_xyz(s, "t.xyz"); }

TEST(ReadXyz, WhitespaceSeparatedWithExtraColumnsIgnored) {
  const PointCloud c = read("1 2 3\n4\t5\t6 0.1 0.2 0.3 255 0 0\n  -1.5e2   +2.5  .5  \n");
  ASSERT_EQ(c.size(), 3);
  EXPECT_EQ(c.points.row(0), Eigen::RowVector3d(1, 2, 3));
  EXPECT_EQ(c.points.row(1), Eigen::RowVector3d(4, 5, 6));
  EXPECT_EQ(c.points.row(2), Eigen::RowVector3d(-150, 2.5, 0.5));
  EXPECT_EQ(c.format, "xyz");
}

TEST(ReadXyz, CrlfCommentsBlankLinesAndNoFinalNewline) {
  const PointCloud c = read("# scanner export\r\n\r\n1 2 3 # first\r\n   \r\n# x y z\r\n4 5 6");
  ASSERT_EQ(c.size(), 2);
  EXPECT_EQ(c.points.row(1), Eigen::RowVector3d(4, 5, 6));
}

TEST(ReadXyz, DoublesRoundTripExactly) {
  const PointCloud c = read("0.1 0.2 0.30000000000000004\n");
  EXPECT_EQ(c.points(0, 0), 0.1);
  EXPECT_EQ(c.points(0, 2), 0.30000000000000004);
}

TEST(ReadXyzErrors, EmptyAndCommentsOnly) {
  EXPECT_EQ(error_of([] { read(""); }), "t.xyz: empty file");
  EXPECT_EQ(error_of([] { read("# nothing\n\n"); }),
            "t.xyz: no points: only blank or comment lines");
}

TEST(ReadXyzErrors, TooFewColumnsNamesTheLine) {
  EXPECT_EQ(error_of([] { read("1 2 3\n4 5\n"); }), "t.xyz: line 2: expected 3 numbers (x y z), found 2");
}

TEST(ReadXyzErrors, TextGarbage) {
  EXPECT_EQ(error_of([] { read("Hello, world\n"); }),
            "t.xyz: line 1: column 1: expected a number, found 'Hello,'");
  EXPECT_EQ(error_of([] { read("1 2 3\n1 2 3z\n"); }),
            "t.xyz: line 2: column 3: expected a number, found '3z'");
}

TEST(ReadXyzErrors, NanAndInfinityNameThePoint) {
  EXPECT_EQ(error_of([] { read("1 2 3\n4 5 6\nnan 1 1\n"); }),
            "t.xyz: line 3: point index 2: non-finite coordinate (x = nan)");
  EXPECT_EQ(error_of([] { read("# c\n1 -inf 3\n"); }),
            "t.xyz: line 2: point index 0: non-finite coordinate (y = -inf)");
}

TEST(ReadXyzErrors, OverflowingNumber) {
  EXPECT_EQ(error_of([] { read("1 2 1e999\n"); }), "t.xyz: line 1: column 3: number out of range: '1e999'");
}

TEST(ReadXyzErrors, AbsurdlyLongLine) {
  std::string s = "1 2 3\n";
  s.append(3u << 20, '7');
  EXPECT_THAT(error_of([&] { read(s); }), StartsWith("t.xyz: line 2: longer than 1048576 bytes"));
}

TEST(ReadXyzErrors, BinaryBytesGiveAOneLineMessage) {
  const std::string s("\x7f\x45\x4c\x46\x02\x01\x01\x00\n\x00\x00", 11);
  const std::string e = error_of([&] { read(s); });
  EXPECT_THAT(e, StartsWith("t.xyz: line 1: column 1: expected a number, found '\\x7fELF"));
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace cloudrp
