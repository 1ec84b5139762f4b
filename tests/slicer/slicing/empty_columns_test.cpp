// empty_columns (slicer/slicing/empty_columns.h): the through-holes of a cloud, built
// from real shapes sampled at random — a tube (its bore is a hole), a solid cylinder
// and a dome open at the bottom (no hole, whatever the gaps of random sampling), and a
// cloud's outside (never returned).
#include "slicer/slicing/empty_columns.h"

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

// A wall of radius r over z in [0, h], `per_mm2` random points per mm².
void wall(std::vector<Eigen::Vector3d>& v, double r, double h, double per_mm2, Rng& rng) {
  const int n = static_cast<int>(2 * std::numbers::pi * r * h * per_mm2);
  for (int i = 0; i < n; ++i) {
    const double a = rng.range(0, 2 * std::numbers::pi);
    v.emplace_back(r * std::cos(a), r * std::sin(a), rng.range(0, h));
  }
}
// An annulus r_in..r_out at height z, uniform by area.
void annulus(std::vector<Eigen::Vector3d>& v, double r_in, double r_out, double z, double per_mm2, Rng& rng) {
  const int n = static_cast<int>(std::numbers::pi * (r_out * r_out - r_in * r_in) * per_mm2);
  for (int i = 0; i < n; ++i) {
    const double a = rng.range(0, 2 * std::numbers::pi), r = std::sqrt(rng.range(r_in * r_in, r_out * r_out));
    v.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
}

// Spacing s = 0.1 mm at 60 points per mm² (median nearest neighbour of random points:
// about 0.5/√60 ≈ 0.065 mm); the slicer's reach is 4 spacings.
constexpr double kDensity = 60.0, kReach = 0.26, kCell = 0.05;

TEST(EmptyColumns, TheBoreOfATubeIsAHole) {
  Rng rng(1);
  std::vector<Eigen::Vector3d> v;
  wall(v, 5.0, 3.0, kDensity, rng);
  wall(v, 2.0, 3.0, kDensity, rng);
  annulus(v, 2.0, 5.0, 0.0, kDensity, rng);
  annulus(v, 2.0, 5.0, 3.0, kDensity, rng);
  const Paths holes = empty_columns(ZSortedCloud(to_cloud(v)), kCell, kReach);
  ASSERT_EQ(holes.size(), 1u);
  const RegionIndex h(holes);
  EXPECT_TRUE(h.contains({0.0, 0.0}));
  // Its boundary lies within about a cell of the bore's wall, inside it.
  for (const Point2& p : holes[0]) {
    const double r = std::hypot(to_mm(p.x), to_mm(p.y));
    EXPECT_LT(r, 2.0);
    EXPECT_GT(r, 2.0 - 3 * kCell);
  }
  // Nothing of the tube's material is in it.
  for (const double r : {2.1, 3.0, 4.9})
    for (int k = 0; k < 16; ++k)
      EXPECT_FALSE(h.contains({r * std::cos(k * std::numbers::pi / 8), r * std::sin(k * std::numbers::pi / 8)})) << r << " " << k;
}

TEST(EmptyColumns, ASolidCylinderHasNone) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Rng rng(seed);
    std::vector<Eigen::Vector3d> v;
    wall(v, 5.0, 3.0, kDensity, rng);
    annulus(v, 0.0, 5.0, 0.0, kDensity, rng);
    annulus(v, 0.0, 5.0, 3.0, kDensity, rng);
    EXPECT_TRUE(empty_columns(ZSortedCloud(to_cloud(v)), kCell, kReach).empty()) << seed;
  }
}

TEST(EmptyColumns, ADomeOpenAtTheBottomHasNone) {
  // One face over every column (a scan of a part standing on the table), sampled at
  // random: its gaps are no holes.
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Rng rng(seed);
    std::vector<Eigen::Vector3d> v;
    const int n = static_cast<int>(2 * std::numbers::pi * 25.0 * kDensity);  // a hemisphere of radius 5
    for (int i = 0; i < n; ++i) {
      const double z = rng.range(0, 5.0), a = rng.range(0, 2 * std::numbers::pi), r = std::sqrt(25.0 - z * z);
      v.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
    EXPECT_TRUE(empty_columns(ZSortedCloud(to_cloud(v)), kCell, kReach).empty()) << seed;
  }
}

TEST(EmptyColumns, AHoleNarrowerThanTwiceTheReachIsNotFound) {
  Rng rng(3);
  std::vector<Eigen::Vector3d> v;
  wall(v, 5.0, 3.0, kDensity, rng);
  wall(v, 0.2, 3.0, 4 * kDensity, rng);
  annulus(v, 0.2, 5.0, 0.0, kDensity, rng);
  annulus(v, 0.2, 5.0, 3.0, kDensity, rng);
  EXPECT_TRUE(empty_columns(ZSortedCloud(to_cloud(v)), kCell, kReach).empty());
}

}  // namespace
}  // namespace cloudrp
