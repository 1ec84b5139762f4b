// slope_shift (slicer/slicing/slope_shift.h) with the normals of surface_normals
// (surface_slope.h): a sloped wall moves its points along its slope, a vertical wall
// sampled sparsely and noisily does not move them by chance, and a normal fitted across
// an edge moves nothing.
#include "slicer/slicing/slope_shift.h"

#include <gtest/gtest.h>

#include <cmath>

#include "slicer/slicing/surface_slope.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

// A plane through the y axis tilted by `tilt` (rad) from the vertical (x = z·tan tilt),
// sampled at random at `density` per mm² over 4 × 4 mm with Gaussian noise σ.
CloudPoints wall(double tilt, double density, double sigma, test::Rng& rng) {
  const int n = static_cast<int>(density * 16.0);
  CloudPoints c(n, 3);
  for (int i = 0; i < n; ++i) {
    const double y = rng.range(0, 4), z = rng.range(0, 4);
    c.row(i) << z * std::tan(tilt) + sigma * rng.normal(), y + sigma * rng.normal(), z + sigma * rng.normal();
  }
  return c;
}

TEST(SlopeShift, ASlopedWallMovesItsPointsAlongItsSlope) {
  test::Rng rng(1);
  const CloudPoints c = wall(0.5, 400, 0.002, rng);  // dense, little noise
  std::vector<float> var, sd;
  const auto normals = surface_normals(c, 0.1, &var, &sd);
  const auto shift = slope_shift(normals, var, 0.05, 0.3, 2.0, sd);
  // x = z tan θ: going up 1 mm moves the wall tan θ in x.
  int moved = 0;
  for (std::size_t i = 0; i < shift.size(); ++i)
    if (std::fabs(static_cast<double>(shift[i].x()) - std::tan(0.5)) < 0.05) ++moved;
  EXPECT_GT(moved, static_cast<int>(0.95 * static_cast<double>(shift.size())));
}

TEST(SlopeShift, ASparseNoisyVerticalWallIsNotMovedByChance) {
  // The block: 60 points per mm², σ 0.01, normals at ε = 0.1: a block of 3 × 3
  // × 3 voxels holds a handful of a wall's points, and their normal tilts by chance.
  test::Rng rng(2);
  const CloudPoints c = wall(0.0, 60, 0.01, rng);
  std::vector<float> var, sd;
  const auto normals = surface_normals(c, 0.1, &var, &sd);
  const auto noisy = slope_shift(normals, var, 0.05, 0.3, 2.0);
  const auto shift = slope_shift(normals, var, 0.05, 0.3, 2.0, sd);
  double worst_noisy = 0, worst = 0;
  for (std::size_t i = 0; i < shift.size(); ++i) {
    worst_noisy = std::max(worst_noisy, static_cast<double>(noisy[i].norm()));
    worst = std::max(worst, static_cast<double>(shift[i].norm()));
  }
  EXPECT_GT(worst_noisy, 0.1) << "without the standard error, chance tilts move the wall";
  EXPECT_LT(worst, 0.1);
}

TEST(SlopeShift, ANormalBlendedAcrossAnEdgeMovesNothing) {
  const std::vector<Eigen::Vector3f> normals{Eigen::Vector3f(0.7f, 0.0f, 0.7f)};
  EXPECT_EQ(slope_shift(normals, {0.2f})[0], Eigen::Vector2f::Zero());
  EXPECT_NE(slope_shift(normals, {0.01f})[0], Eigen::Vector2f::Zero());
}

}  // namespace
}  // namespace cloudrp
