// wall_coverage (slicer/slicing/wall_coverage.h): the share of a ring's points its walls
// account for — the whole circle (all), a speck on the ring (a few), no walls (none).
#include "slicer/slicing/wall_coverage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "slicer/geometry/clean_contours.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::Rng;

Loop2d circle(Eigen::Vector2d c, double r, int n) {
  Loop2d l;
  for (int i = 0; i < n; ++i) l.push_back(c + r * Eigen::Vector2d(std::cos(2 * std::numbers::pi * i / n), std::sin(2 * std::numbers::pi * i / n)));
  return l;
}

// Points on a circle of radius 10 mm, ±0.05 mm of noise across it.
std::vector<Eigen::Vector2d> ring_points(Rng& rng) {
  std::vector<Eigen::Vector2d> v;
  for (int i = 0; i < 2000; ++i) {
    const double a = 2 * std::numbers::pi * rng.uniform(), r = 10.0 + rng.sym(0.05);
    v.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return v;
}

TEST(WallCoverage, TheWholeRingAccountsForAllItsPoints) {
  Rng rng(1);
  const std::vector<Eigen::Vector2d> pts = ring_points(rng);
  EXPECT_DOUBLE_EQ(wall_coverage(to_paths({circle({0, 0}, 10.0, 200)}), pts, 0.2), 1.0);
}

TEST(WallCoverage, ASpeckOnTheRingAccountsForAFew) {
  Rng rng(2);
  const std::vector<Eigen::Vector2d> pts = ring_points(rng);
  // A speck 0.5 mm across on the ring: about 1 mm of its 63 mm lies within 0.2 of it.
  const double c = wall_coverage(to_paths({circle({10.0, 0.0}, 0.25, 12)}), pts, 0.2);
  EXPECT_GT(c, 0.0);
  EXPECT_LT(c, 0.05);
}

TEST(WallCoverage, NoWallsAccountForNothingAndNoPointsNeedNothing) {
  Rng rng(3);
  EXPECT_EQ(wall_coverage({}, ring_points(rng), 0.2), 0.0);
  EXPECT_EQ(wall_coverage(to_paths({circle({0, 0}, 10.0, 200)}), {}, 0.2), 1.0);
}

TEST(WallCoverage, LooksAtAStridedSubsetOfManyPoints) {
  Rng rng(4);
  std::vector<Eigen::Vector2d> pts = ring_points(rng);
  // Half the points on a second ring that has no wall: the share is about a half
  // whether all points are looked at or every fourth.
  for (int i = 0; i < 2000; ++i) pts.push_back(pts[static_cast<std::size_t>(i)] * 0.5);
  const Paths walls = to_paths({circle({0, 0}, 10.0, 200)});
  EXPECT_NEAR(wall_coverage(walls, pts, 0.2, 100000), 0.5, 1e-12);
  EXPECT_NEAR(wall_coverage(walls, pts, 0.2, 1000), 0.5, 1e-12);
}

}  // namespace
}  // namespace cloudrp
