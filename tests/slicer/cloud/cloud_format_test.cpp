#include "slicer/cloud/cloud_format.h"

#include <gtest/gtest.h>

namespace cloudrp {
namespace {

TEST(DetectCloudFormat, FromContent) {
  EXPECT_EQ(detect_cloud_format("ply\nformat ascii 1.0\n"), CloudFormat::ply);
  EXPECT_EQ(detect_cloud_format("ply\r\nformat ascii 1.0\r\n"), CloudFormat::ply);
  EXPECT_EQ(detect_cloud_format("# .PCD v0.7 - Point Cloud Data\nVERSION 0.7\n"), CloudFormat::pcd);
  EXPECT_EQ(detect_cloud_format("# exported\nVERSION .7\nFIELDS x y z\n"), CloudFormat::pcd);
  EXPECT_EQ(detect_cloud_format("FIELDS x y z\nSIZE 4 4 4\n"), CloudFormat::pcd);
  EXPECT_EQ(detect_cloud_format("x,y,z\n1,2,3\n"), CloudFormat::csv);
  EXPECT_EQ(detect_cloud_format("\n# c\n1;2;3\n"), CloudFormat::csv);
  EXPECT_EQ(detect_cloud_format("1 2 3\n"), CloudFormat::xyz);
  EXPECT_EQ(detect_cloud_format("  -1.5e3\t2\t3\r\n"), CloudFormat::xyz);
}

TEST(DetectCloudFormat, UnrecognisableContent) {
  EXPECT_EQ(detect_cloud_format(""), std::nullopt);
  EXPECT_EQ(detect_cloud_format("hello world\n"), std::nullopt);
  EXPECT_EQ(detect_cloud_format("plyx\n"), std::nullopt);
  EXPECT_EQ(detect_cloud_format(std::string_view("\x00\x01\x02\x03 1 2 3", 10)), std::nullopt);
  EXPECT_EQ(detect_cloud_format("# only a comment\n"), std::nullopt);
}

TEST(CloudFormatFromExtension, CaseInsensitive) {
  EXPECT_EQ(cloud_format_from_extension("a/b/scan.PLY"), CloudFormat::ply);
  EXPECT_EQ(cloud_format_from_extension("scan.pcd"), CloudFormat::pcd);
  EXPECT_EQ(cloud_format_from_extension("scan.Csv"), CloudFormat::csv);
  EXPECT_EQ(cloud_format_from_extension("scan.txt"), CloudFormat::xyz);
  EXPECT_EQ(cloud_format_from_extension("scan.xyz"), CloudFormat::xyz);
  EXPECT_EQ(cloud_format_from_extension("scan"), std::nullopt);
  EXPECT_EQ(cloud_format_from_extension("scan.stl"), std::nullopt);
}

}  // namespace
}  // namespace cloudrp
