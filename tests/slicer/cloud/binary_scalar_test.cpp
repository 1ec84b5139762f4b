#include "slicer/cloud/binary_scalar.h"

#include <gtest/gtest.h>

#include "tests/slicer/cloud/cloud_test_support.h"

namespace cloudrp {
namespace {

TEST(BinaryScalar, PlyNamesBothSpellings) {
  const std::pair<const char*, const char*> pairs[] = {
      {"char", "int8"},   {"uchar", "uint8"}, {"short", "int16"},   {"ushort", "uint16"},
      {"int", "int32"},   {"uint", "uint32"}, {"float", "float32"}, {"double", "float64"}};
  std::size_t sizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
  for (std::size_t i = 0; i < 8; ++i) {
    ASSERT_TRUE(ply_scalar_type(pairs[i].first));
    EXPECT_EQ(ply_scalar_type(pairs[i].first), ply_scalar_type(pairs[i].second));
    EXPECT_EQ(scalar_size(*ply_scalar_type(pairs[i].first)), sizes[i]);
    EXPECT_EQ(scalar_name(*ply_scalar_type(pairs[i].second)), pairs[i].first);
  }
  EXPECT_FALSE(ply_scalar_type("float16"));
  EXPECT_FALSE(ply_scalar_type("int64"));
}

TEST(BinaryScalar, PcdTypeLettersAndSizes) {
  EXPECT_EQ(pcd_scalar_type('F', 4), ScalarType::float32);
  EXPECT_EQ(pcd_scalar_type('F', 8), ScalarType::float64);
  EXPECT_EQ(pcd_scalar_type('I', 2), ScalarType::int16);
  EXPECT_EQ(pcd_scalar_type('U', 8), ScalarType::uint64);
  EXPECT_FALSE(pcd_scalar_type('F', 2));
  EXPECT_FALSE(pcd_scalar_type('X', 4));
}

TEST(BinaryScalar, DecodesBothByteOrders) {
  for (bool be : {false, true}) {
    std::string s;
    test::put<std::int16_t>(s, -12345, be);
    test::put<std::uint32_t>(s, 4000000000u, be);
    test::put<float>(s, -0.375F, be);
    test::put<double>(s, 1e-300, be);
    test::put<std::int64_t>(s, -(std::int64_t{1} << 40), be);
    const auto* p = reinterpret_cast<const unsigned char*>(s.data());
    EXPECT_EQ(read_scalar(p, ScalarType::int16, be), -12345);
    EXPECT_EQ(read_scalar(p + 2, ScalarType::uint32, be), 4000000000.0);
    EXPECT_EQ(read_scalar(p + 6, ScalarType::float32, be), -0.375);
    EXPECT_EQ(read_scalar(p + 10, ScalarType::float64, be), 1e-300);
    EXPECT_EQ(read_scalar(p + 18, ScalarType::int64, be), -1099511627776.0);
  }
  const unsigned char b[] = {0xff};
  EXPECT_EQ(read_scalar(b, ScalarType::int8, false), -1);
  EXPECT_EQ(read_scalar(b, ScalarType::uint8, false), 255);
}

}  // namespace
}  // namespace cloudrp
