// column_extent (slicer/slicing/column_extent.h): the shadow of a cloud above (or below)
// a height, built from real shapes sampled at random — a ball's crown (its shadow is the
// disc of its cross-section, no pinhole, a round outline), a torus's upper half (an
// annulus: its hole stays a hole), a ball's underside open at the bottom (the ring of its
// side, filled: the disc).
#include "slicer/slicing/column_extent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "slicer/geometry/region_index.h"
#include "tests/support/brute_force_geometry.h"
#include "tests/support/sampled_shapes.h"

namespace cloudrp {
namespace {

using test::Rng;
using test::to_cloud;

// Scan density of the scan-like body: 30 points per mm² (spacing ~0.1 mm), σ 0.02 mm;
// the slicer's cap cell at ε 0.15 and its closing, 2.7 spacings.
constexpr double kDensity = 30.0, kSigma = 0.02, kCell = 0.075;
constexpr int kClose = 7;

TEST(ColumnExtent, ABallsShadowIsItsCrossSectionWithoutPinholes) {
  Rng rng(3);
  const ZSortedCloud cloud(to_cloud(test::random_ball(10.0, -3.0, kDensity, kSigma, rng)));
  const ColumnExtent columns(cloud, kCell);
  for (const double z : {2.0, 6.0, 9.0, 9.6}) {
    const Paths shadow = clean_contours(columns.shadow(z, kClose));
    ASSERT_EQ(shadow.size(), 1u) << "z " << z << ": one disc, no pinhole";
    // The cross-section's radius; the outline runs along the outermost points above z,
    // so within a spacing or two inside it and a cell outside.
    const double rho = std::sqrt(100.0 - z * z);
    const RegionIndex region(shadow);
    for (const Point2& p : shadow[0]) {
      const double d = std::hypot(to_mm(p.x), to_mm(p.y));
      EXPECT_LE(d, rho + kCell + 4 * kSigma) << "z " << z;  // a cell and the noise
      EXPECT_GE(d, rho - 0.35) << "z " << z;
    }
    EXPECT_NEAR(test::signed_area_sum_mm2(shadow), std::numbers::pi * rho * rho, 2 * std::numbers::pi * rho * 0.15) << "z " << z;
  }
}

TEST(ColumnExtent, ATorussShadowKeepsItsHole) {
  // The upper half of a torus (R 5, r 1.5): at height z its cross-section is the annulus
  // R ± sqrt(r² - z²); everything above it lies over that annulus, nothing over the hole.
  Rng rng(4);
  std::vector<Eigen::Vector3d> v;
  const double big = 5.0, small = 1.5;
  const int n = static_cast<int>(2 * std::numbers::pi * big * std::numbers::pi * small * kDensity);  // the upper half's area
  for (int i = 0; i < n; ++i) {
    const double a = rng.range(0, 2 * std::numbers::pi), b = rng.range(0, std::numbers::pi);
    const double rr = big + small * std::cos(b);
    if (rng.range(0, big + small) > rr) continue;  // uniform by area (the outer side is larger)
    v.emplace_back(rr * std::cos(a), rr * std::sin(a), small * std::sin(b));
  }
  const ZSortedCloud cloud(to_cloud(v));
  const ColumnExtent columns(cloud, kCell);
  const Paths shadow = clean_contours(columns.shadow(0.75, kClose));
  ASSERT_EQ(shadow.size(), 2u);
  const RegionIndex region(shadow);
  EXPECT_FALSE(region.contains({0.0, 0.0}));
  const double w = std::sqrt(small * small - 0.75 * 0.75);
  EXPECT_TRUE(region.contains({big, 0.0}));
  EXPECT_FALSE(region.contains({big - w - 0.3, 0.0}));
  EXPECT_FALSE(region.contains({big + w + 0.3, 0.0}));
}

TEST(ColumnExtent, AnUndersidesShadowBelowIsItsCrossSectionFilled) {
  // A ball open 3 mm below its equator (its bottom never scanned): below z = -1 only the
  // ring of its side was seen, radii 9.54 to 9.95; the cross-section there is the disc.
  Rng rng(6);
  const ZSortedCloud cloud(to_cloud(test::random_ball(10.0, -3.0, kDensity, kSigma, rng)));
  const ColumnExtent columns(cloud, kCell);
  const Paths shadow = clean_contours(columns.shadow(-1.0, kClose, ColumnExtent::Side::below));
  ASSERT_EQ(shadow.size(), 1u);
  const RegionIndex region(shadow);
  EXPECT_TRUE(region.contains({0.0, 0.0}));
  const double rho = std::sqrt(100.0 - 1.0);
  EXPECT_NEAR(test::signed_area_sum_mm2(shadow), std::numbers::pi * rho * rho, 2 * std::numbers::pi * rho * 0.15);
  // Above the equator the side below z is the whole lower half: the disc of the equator.
  const Paths above_equator = clean_contours(columns.shadow(5.0, kClose, ColumnExtent::Side::below));
  ASSERT_EQ(above_equator.size(), 1u);
  EXPECT_NEAR(test::signed_area_sum_mm2(above_equator), std::numbers::pi * 100.0, 2 * std::numbers::pi * 10.0 * 0.15);
}

TEST(ColumnExtent, NoPointAboveGivesNoShadow) {
  Rng rng(5);
  const ZSortedCloud cloud(to_cloud(test::random_ball(5.0, 0.0, kDensity, 0.0, rng)));
  const ColumnExtent columns(cloud, kCell);
  EXPECT_TRUE(columns.shadow(5.5, kClose).empty());
  EXPECT_TRUE(ColumnExtent().shadow(0.0, kClose).empty());
}

}  // namespace
}  // namespace cloudrp
