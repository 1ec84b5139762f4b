#include "slicer/cloud/read_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/slicer/cloud/cloud_test_support.h"

namespace cloudrp {
namespace {

using test::error_of;
using ::testing::HasSubstr;

PointCloud read(const std::string& s) { return read_csv(s, "t.csv"); }

TEST(ReadCsv, HeaderNamesTheColumnsInAnyOrderAndCase) {
  const PointCloud c = read("id,Z,label,X,Y\n7,3,left,1,2\n8,6,\"right, side\",4,5\n");
  ASSERT_EQ(c.size(), 2);
  EXPECT_EQ(c.points.row(0), Eigen::RowVector3d(1, 2, 3));
  EXPECT_EQ(c.points.row(1), Eigen::RowVector3d(4, 5, 6));
  EXPECT_EQ(c.format, "csv");
}

TEST(ReadCsv, WithoutHeaderTheFirstThreeColumns) {
  const PointCloud c = read("1,2,3,99\n4, 5 ,6,98\n");
  ASSERT_EQ(c.size(), 2);
  EXPECT_EQ(c.points.row(1), Eigen::RowVector3d(4, 5, 6));
}

TEST(ReadCsv, SemicolonsWithDecimalCommas) {
  const PointCloud c = read("x;y;z\r\n1,5;2;-3,25\r\n4;5;6\r\n");
  ASSERT_EQ(c.size(), 2);
  EXPECT_EQ(c.points.row(0), Eigen::RowVector3d(1.5, 2, -3.25));
}

TEST(ReadCsv, QuotedHeaderAndCloudCompareStyleHeader) {
  EXPECT_EQ(read("\"x\",\"y\",\"z\"\n1,2,3\n").points.row(0), Eigen::RowVector3d(1, 2, 3));
  EXPECT_EQ(read("//X,Y,Z,R,G,B\n1,2,3,255,0,0\n").points.row(0), Eigen::RowVector3d(1, 2, 3));
}

TEST(ReadCsv, CommentsAndBlankLinesAreSkipped) {
  EXPECT_EQ(read("# export\n\nx,y,z\n# a comment\n1,2,3\n\n").size(), 1);
}

TEST(ReadCsvErrors, HeaderWithoutZListsTheColumns) {
  EXPECT_EQ(error_of([] { read("x,y,height\n1,2,3\n"); }),
            "t.csv: line 1: header has no 'z' column (columns: 'x', 'y', 'height')");
}

TEST(ReadCsvErrors, RowWithTooFewFields) {
  EXPECT_EQ(error_of([] { read("x,y,z\n1,2,3\n4,5\n"); }),
            "t.csv: line 3: expected at least 3 fields separated by ',', found 2");
}

TEST(ReadCsvErrors, GarbageNanAndEmptyField) {
  EXPECT_EQ(error_of([] { read("1,2,3\n1,two,3\n"); }),
            "t.csv: line 2: column 2 (y): expected a number, found 'two'");
  EXPECT_EQ(error_of([] { read("1,2,3\n1,2,\n"); }),
            "t.csv: line 2: column 3 (z): expected a number, found ''");
  EXPECT_EQ(error_of([] { read("x,y,z\n1,2,3\n1,2,3\n1,inf,3\n"); }),
            "t.csv: line 4: point index 2: non-finite coordinate (y = inf)");
}

TEST(ReadCsvErrors, NoSeparatorHeaderOnlyEmpty) {
  EXPECT_THAT(error_of([] { read("1 2 3\n"); }), HasSubstr("t.csv: line 1: no ',' or ';' separator"));
  EXPECT_EQ(error_of([] { read("x,y,z\n"); }), "t.csv: no points: a header but no data lines");
  EXPECT_EQ(error_of([] { read(""); }), "t.csv: empty file");
}

}  // namespace
}  // namespace cloudrp
