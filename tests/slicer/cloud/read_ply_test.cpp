#include "slicer/cloud/read_ply.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "slicer/cloud/read_cloud.h"
#include "slicer/cloud/write_cloud.h"
#include "tests/slicer/cloud/cloud_test_support.h"

namespace cloudrp {
namespace {

using test::error_of;
using test::put;
using ::testing::HasSubstr;
using ::testing::StartsWith;

CloudPoints three_points() {
  CloudPoints p(3, 3);
  p << 1.5, -2.25, 3.0,  //
      0.125, 4.0, -1.0,  //
      -7.0, 0.5, 2.75;
  return p;
}

PointCloud read(const std::string& bytes) { return read_ply(bytes, "t.ply"); }

TEST(ReadPly, AsciiWithCommentsObjInfoNormalsColoursAndFacesAfter) {
  const std::string f =
      "ply\nformat ascii 1.0\ncomment made by hand\nobj_info scanner 42\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "1.5 -2.25 3 0 0 1 255 0 0\n0.125 4 -1 0 1 0 0 255 0\n-7 0.5 2.75 1 0 0 0 0 255\n"
      "3 0 1 2\n";
  const PointCloud c = read(f);
  EXPECT_EQ(c.points, three_points());
  EXPECT_EQ(c.format, "ply ascii");
  EXPECT_EQ(c.source, "t.ply");
}

TEST(ReadPly, BinaryLittleEndianFloatRoundTripsThroughTheWriter) {
  std::ostringstream s;
  write_ply(s, three_points());
  const PointCloud c = read(s.str());
  EXPECT_EQ(c.points, three_points());  // all values are exact in float
  EXPECT_EQ(c.format, "ply binary_little_endian");
}

TEST(ReadPly, BinaryBigEndianDoubleWithAnExtraProperty) {
  CloudPoints p = three_points();
  p(0, 0) = 0.1;  // not exact in float: double must keep it
  PlyWriteOptions o;
  o.encoding = PlyEncoding::binary_big_endian;
  o.double_precision = true;
  o.extra_name = "intensity";
  o.extra_values = Eigen::Vector3d(0.5, 0.25, 1.0);
  std::ostringstream s;
  write_ply(s, p, o);
  const PointCloud c = read(s.str());
  EXPECT_EQ(c.points, p);
  EXPECT_EQ(c.format, "ply binary_big_endian");
}

TEST(ReadPly, FacesAndEdgesBeforeTheVerticesAreSkippedByTheirListCounts) {
  std::string f =
      "ply\nformat binary_little_endian 1.0\n"
      "element face 2\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element material 1\nproperty list int float values\nend_header\n";
  put<std::uint8_t>(f, 3);
  for (int i : {0, 1, 2}) put<std::int32_t>(f, i);
  put<std::uint8_t>(f, 7);
  put<std::uint8_t>(f, 4);
  for (int i : {0, 1, 2, 0}) put<std::int32_t>(f, i);
  put<std::uint8_t>(f, 9);
  put<std::int32_t>(f, 0);
  put<std::int32_t>(f, 1);
  const CloudPoints p = three_points();
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a) put<float>(f, static_cast<float>(p(i, a)));
  put<std::int32_t>(f, 2);
  put<float>(f, 1.0F);
  put<float>(f, 2.0F);
  EXPECT_EQ(read(f).points, p);
}

TEST(ReadPly, AsciiFacesBeforeVertices) {
  const std::string f =
      "ply\nformat ascii 1.0\nelement face 2\nproperty list uchar int vertex_indices\n"
      "element vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "end_header\n3 0 1 2\n4 0 1 2 0\n1.5 -2.25 3\n0.125 4 -1\n-7 0.5 2.75\n";
  EXPECT_EQ(read(f).points, three_points());
}

TEST(ReadPly, IntegerCoordinateTypesWithEitherSpellingAndBigEndian) {
  std::string f =
      "ply\nformat binary_big_endian 1.0\nelement vertex 2\n"
      "property int16 x\nproperty uint8 y\nproperty int z\nproperty ushort tag\n"
      "property char c\nproperty uint32 u\nproperty float32 f\nproperty float64 d\n"
      "end_header\n";
  for (int i = 0; i < 2; ++i) {
    put<std::int16_t>(f, static_cast<std::int16_t>(-300 - i), true);
    put<std::uint8_t>(f, static_cast<std::uint8_t>(200 + i));
    put<std::int32_t>(f, -70000 * (i + 1), true);
    put<std::uint16_t>(f, 1, true);
    put<std::int8_t>(f, -1);
    put<std::uint32_t>(f, 5, true);
    put<float>(f, 1.0F, true);
    put<double>(f, 2.0, true);
  }
  const PointCloud c = read(f);
  ASSERT_EQ(c.size(), 2);
  EXPECT_EQ(c.points(0, 0), -300);
  EXPECT_EQ(c.points(1, 1), 201);
  EXPECT_EQ(c.points(1, 2), -140000);
}

TEST(ReadPly, ListPropertyInsideTheVertexElement) {
  std::string f =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
      "property list ushort double neighbours\nproperty float y\nproperty float z\nend_header\n";
  put<float>(f, 1.0F);
  put<std::uint16_t>(f, 2);
  put<double>(f, 9.0);
  put<double>(f, 9.0);
  put<float>(f, 2.0F);
  put<float>(f, 3.0F);
  put<float>(f, 4.0F);
  put<std::uint16_t>(f, 0);
  put<float>(f, 5.0F);
  put<float>(f, 6.0F);
  const PointCloud c = read(f);
  ASSERT_EQ(c.size(), 2);
  EXPECT_EQ(c.points.row(0), Eigen::RowVector3d(1, 2, 3));
  EXPECT_EQ(c.points.row(1), Eigen::RowVector3d(4, 5, 6));
}

TEST(ReadPly, CrlfHeaderAndAsciiData) {
  const std::string f =
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nend_header\r\n1.5 -2.25 3\r\n0.125 4 -1\r\n-7 0.5 2.75\r\n";
  EXPECT_EQ(read(f).points, three_points());
}

TEST(ReadPly, CrlfHeaderBeforeBinaryData) {
  std::string f =
      "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 1\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nend_header\r\n";
  put<float>(f, 10.0F);  // 10.0f begins with no '\r' or '\n' byte issue either way
  put<float>(f, 13.0F);
  put<float>(f, 0.5F);
  EXPECT_EQ(read(f).points.row(0), Eigen::RowVector3d(10, 13, 0.5));
}

// ---- bad input: each a one-line FormatError naming the file and the problem ----

const char* kHeader3 =
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
    "property float y\nproperty float z\nend_header\n";

TEST(ReadPlyErrors, EmptyFile) { EXPECT_EQ(error_of([] { read(""); }), "t.ply: empty file"); }

TEST(ReadPlyErrors, NoMagic) {
  EXPECT_THAT(error_of([] { read("plx\nformat ascii 1.0\n"); }),
              StartsWith("t.ply: line 1: not a PLY file"));
}

TEST(ReadPlyErrors, HeaderWithoutEndHeader) {
  EXPECT_THAT(error_of([] { read("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"); }),
              HasSubstr("t.ply: PLY header has no 'end_header' line"));
}

TEST(ReadPlyErrors, HeaderOnlyWithNoData) {
  EXPECT_THAT(error_of([] { read(kHeader3); }),
              AllOf(StartsWith("t.ply: byte " + std::to_string(std::strlen(kHeader3)) +
                               ": header declares 3 'vertex' elements"),
                    HasSubstr("truncated")));
}

TEST(ReadPlyErrors, TruncatedBinaryData) {
  std::string f = kHeader3;
  for (int i = 0; i < 7; ++i) put<float>(f, 1.0F);  // 7 of 9 floats
  EXPECT_THAT(error_of([&] { read(f); }), HasSubstr("header declares 3 'vertex' elements"));
}

TEST(ReadPlyErrors, HeaderClaimsFewerVerticesThanTheBinaryDataHolds) {
  std::string f =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  for (int i = 0; i < 9; ++i) put<float>(f, 1.0F);
  EXPECT_THAT(error_of([&] { read(f); }),
              AllOf(HasSubstr("t.ply: byte " + std::to_string(std::strlen(kHeader3) + 24) +
                              ": 12 bytes after the last element"),
                    HasSubstr("fewer elements")));
}

TEST(ReadPlyErrors, AsciiHeaderClaimsMoreVerticesThanThereAreLines) {
  const std::string f =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1.000000 2.000000 3.000000\n4.000000 5.000000 6.000000\n";
  EXPECT_EQ(error_of([&] { read(f); }),
            "t.ply: line 10: truncated: the file ends after 2 of 5 'vertex' elements");
}

TEST(ReadPlyErrors, AsciiHeaderClaimsFewerVerticesThanThereAreLines) {
  const std::string f =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 5 6\n";
  EXPECT_THAT(error_of([&] { read(f); }),
              StartsWith("t.ply: line 9: data after the last element"));
}

TEST(ReadPlyErrors, ACountOfBillionsIsRefusedBeforeAnyAllocation) {
  std::string f =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  for (int i = 0; i < 9; ++i) put<float>(f, 1.0F);
  EXPECT_THAT(error_of([&] { read(f); }), HasSubstr("header declares 4000000000 'vertex'"));
  std::string a =
      "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n1 2 3\n";
  EXPECT_THAT(error_of([&] { read(a); }), HasSubstr("header declares 4000000000 'vertex'"));
  // And a face count that would overflow 64 bits when multiplied by its record size.
  std::string o =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nelement face 18446744073709551615\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 3; ++i) put<float>(o, 1.0F);
  EXPECT_THAT(error_of([&] { read(o); }), HasSubstr("header declares 18446744073709551615 'face'"));
}

TEST(ReadPlyErrors, ListCountBeyondTheFile) {
  std::string f =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uint int vertex_indices\nend_header\n";
  for (int i = 0; i < 3; ++i) put<float>(f, 1.0F);
  put<std::uint32_t>(f, 1000000000u);
  put<std::int32_t>(f, 0);
  EXPECT_THAT(error_of([&] { read(f); }),
              HasSubstr("truncated: 'face' element 0 of 1: list 'vertex_indices' claims 1000000000 items"));
}

// Found by fuzz_ply: lists before the vertices take more than their minimum size, so the
// fixed-size vertices after them ran past the end of the buffer.
TEST(ReadPlyErrors, FixedElementAfterLongListsIsCheckedAgainstWhatIsLeft) {
  std::string f =
      "ply\nformat binary_little_endian 1.0\nelement face 1\n"
      "property list uchar uint vertex_indices\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  put<std::uint8_t>(f, 8);
  for (int i = 0; i < 8; ++i) put<std::uint32_t>(f, 0);  // 33 bytes of face
  for (int i = 0; i < 3; ++i) put<float>(f, 1.0F);       // 12 of the 36 vertex bytes
  EXPECT_THAT(error_of([&] { read(f); }),
              HasSubstr("truncated: 3 'vertex' elements of 12 bytes need more than the 12 bytes left"));
}

TEST(ReadPlyErrors, NegativeListCount) {
  std::string f =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list char int vertex_indices\nend_header\n";
  for (int i = 0; i < 3; ++i) put<float>(f, 1.0F);
  put<std::int8_t>(f, -3);
  EXPECT_THAT(error_of([&] { read(f); }), HasSubstr("negative count"));
}

TEST(ReadPlyErrors, UnknownFormatAndPropertyType) {
  EXPECT_THAT(error_of([] { read("ply\nformat binary_middle_endian 1.0\nend_header\n"); }),
              StartsWith("t.ply: line 2: unknown PLY format 'binary_middle_endian'"));
  EXPECT_THAT(error_of([] {
                read("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n");
              }),
              StartsWith("t.ply: line 4: unknown property type 'float128'"));
  EXPECT_THAT(error_of([] { read("ply\nformat ascii 1.0\nvertices 3\nend_header\n"); }),
              StartsWith("t.ply: line 3: unknown PLY header keyword 'vertices'"));
}

TEST(ReadPlyErrors, MissingCoordinateProperty) {
  EXPECT_EQ(error_of([] {
              read("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                   "property float intensity\nend_header\n1 2 3\n");
            }),
            "t.ply: line 3: 'vertex' element has no 'z' property");
  EXPECT_EQ(error_of([] { read("ply\nformat ascii 1.0\nelement face 0\nend_header\n"); }),
            "t.ply: PLY header declares no 'vertex' element");
}

TEST(ReadPlyErrors, NanInAsciiNamesTheVertexAndLine) {
  const std::string f =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 nan 6\n7 8 9\n";
  EXPECT_EQ(error_of([&] { read(f); }),
            "t.ply: line 9: vertex index 1: non-finite coordinate (y = nan)");
}

TEST(ReadPlyErrors, InfinityInBinaryNamesTheVertexAndByte) {
  std::string f = kHeader3;
  for (int i = 0; i < 8; ++i) put<float>(f, 1.0F);
  put<float>(f, std::numeric_limits<float>::infinity());
  // Vertex 2 starts 2 * 12 bytes after the header.
  EXPECT_EQ(error_of([&] { read(f); }),
            "t.ply: byte " + std::to_string(std::strlen(kHeader3) + 24) +
                ": vertex index 2: non-finite coordinate (z = inf)");
}

TEST(ReadPlyErrors, TextGarbageInAsciiData) {
  const std::string f =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 five 6\n";
  EXPECT_EQ(error_of([&] { read(f); }),
            "t.ply: line 9: 'vertex' element 1: property 'y': expected a number, found 'five'");
}

TEST(ReadPlyErrors, AsciiRowWithTooFewOrTooManyValues) {
  const std::string h =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1.0 2.0 3.0\n";
  EXPECT_THAT(error_of([&] { read(h + "4.0 5.0\n"); }),
              HasSubstr("line 9: 'vertex' element 1: missing value for property 'z'"));
  EXPECT_THAT(error_of([&] { read(h + "4 5 6 7\n"); }),
              HasSubstr("line 9: 'vertex' element 1: more values than the 3 properties"));
}

TEST(ReadPlyErrors, AbsurdlyLongHeaderLine) {
  std::string f = "ply\nformat ascii 1.0\ncomment ";
  f.append(2u << 20, 'a');
  EXPECT_THAT(error_of([&] { read(f); }), StartsWith("t.ply: line 3: longer than 1048576 bytes"));
}

TEST(ReadPlyErrors, ZeroVertices) {
  EXPECT_EQ(error_of([] {
              read("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                   "property float z\nend_header\n");
            }),
            "t.ply: line 3: the 'vertex' element count is 0: no points");
}

TEST(ReadPlyErrors, EveryMessageIsOneLine) {
  std::string f = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                  "property float z\nend_header\n1 \n\n\x01\x02 3\n";
  const std::string e = error_of([&] { read(f); });
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_THAT(e, StartsWith("t.ply: "));
}

}  // namespace
}  // namespace cloudrp
