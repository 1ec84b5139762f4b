#include "slicer/cloud/validate_for_slicing.h"

#include <gtest/gtest.h>

#include "tests/slicer/cloud/cloud_test_support.h"

namespace cloudrp {
namespace {

using test::error_of;

PointCloud cloud_of(CloudPoints p) {
  PointCloud c;
  c.points = std::move(p);
  c.source = "c.ply";
  return c;
}

TEST(ValidateForSlicing, OnePointIsNothingToSlice) {
  CloudPoints p(1, 3);
  p << 1, 2, 3;
  EXPECT_EQ(error_of([&] { validate_for_slicing(cloud_of(p)); }),
            "c.ply: cloud has 1 point: nothing to slice");
  EXPECT_EQ(error_of([&] { validate_for_slicing(cloud_of(CloudPoints(0, 3))); }),
            "c.ply: cloud has 0 points: nothing to slice");
}

TEST(ValidateForSlicing, AllPointsAtOneHeight) {
  CloudPoints p(3, 3);
  p << 0, 0, 1.5, 1, 0, 1.5, 0, 1, 1.5;
  EXPECT_EQ(error_of([&] { validate_for_slicing(cloud_of(p)); }),
            "c.ply: cloud has no height along z (all points at z = 1.5)");
}

TEST(ValidateForSlicing, AnyHeightAboveOneNanometreIsFine) {
  CloudPoints p(2, 3);
  p << 0, 0, 1.5, 0, 0, 1.5 + 1e-5;
  EXPECT_NO_THROW(validate_for_slicing(cloud_of(p)));
}

}  // namespace
}  // namespace cloudrp
