// band_walls (slicer/slicing/band_walls.h): the region a band of sparse, noisy wall
// points encloses — checked against exact shapes sampled as a hand-held scan samples them
// (random positions along the wall, a few points per millimetre, noise on both axes).
#include "slicer/slicing/band_walls.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "slicer/geometry/contour_validity.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {


using Points = std::vector<Eigen::Vector2d>;

// `n` points uniformly at random along a closed polyline, Gaussian noise σ on x and y.
Points sample_polyline(const std::vector<Eigen::Vector2d>& poly, int n, double sigma, std::mt19937& rng) {
  std::vector<double> cum{0.0};
  for (std::size_t i = 0; i < poly.size(); ++i) cum.push_back(cum.back() + (poly[(i + 1) % poly.size()] - poly[i]).norm());
  std::uniform_real_distribution<double> u(0.0, cum.back());
  std::normal_distribution<double> noise(0.0, sigma);
  Points out;
  for (int k = 0; k < n; ++k) {
    const double s = u(rng);
    std::size_t i = 0;
    while (cum[i + 1] < s) ++i;
    const double t = (s - cum[i]) / (cum[i + 1] - cum[i]);
    const Eigen::Vector2d p = poly[i] + t * (poly[(i + 1) % poly.size()] - poly[i]);
    out.push_back(p + Eigen::Vector2d(noise(rng), noise(rng)));
  }
  return out;
}

std::vector<Eigen::Vector2d> rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

std::vector<Eigen::Vector2d> circle(Eigen::Vector2d c, double r, int n) {
  std::vector<Eigen::Vector2d> v;
  for (int i = 0; i < n; ++i) v.push_back(c + r * Eigen::Vector2d(std::cos(2 * std::numbers::pi * i / n), std::sin(2 * std::numbers::pi * i / n)));
  return v;
}

// Distance from q to the nearest edge of the region's boundary, mm.
double distance_to_boundary(const Paths& region, const Eigen::Vector2d& q) {
  double best = INFINITY;
  for (const Path& p : region)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d a(to_mm(p[i].x), to_mm(p[i].y));
      const Eigen::Vector2d b(to_mm(p[(i + 1) % p.size()].x), to_mm(p[(i + 1) % p.size()].y));
      const Eigen::Vector2d d = b - a;
      const double t = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * d - q).norm());
    }
  return best;
}

constexpr double kTol = 0.1;  // ε, mm

TEST(BandWalls, APlateWithAHoleFromSparseNoisyWallPointsKeepsItsHoleAndItsCorners) {
  // A 40 × 30 mm plate with a 12 mm hole 1.5 mm from its front edge; 40 points per mm of
  // wall (a 0.7 mm slab of a 60 points/mm² scan), σ 0.01 mm.
  std::mt19937 rng(3);
  const auto outer = rectangle(0, 0, 40, 30);
  const auto hole = circle({20, 7.5}, 6, 720);
  Points pts = sample_polyline(outer, 40 * 140, 0.01, rng);
  const Points hole_pts = sample_polyline(hole, static_cast<int>(40 * 2 * std::numbers::pi * 6), 0.01, rng);
  pts.insert(pts.end(), hole_pts.begin(), hole_pts.end());
  const Paths region = band_walls(pts, {kTol});
  ASSERT_EQ(region.size(), 2u);
  EXPECT_TRUE(contour_problems(region, 1).empty());
  EXPECT_NEAR(test::signed_area_sum_mm2(region), 1200.0 - std::numbers::pi * 36.0, 0.1 * 170.0);  // within 0.1 mm over the walls' length
  for (const Eigen::Vector2d& corner : outer) EXPECT_LT(distance_to_boundary(region, corner), 0.5 * kTol);
  for (const Eigen::Vector2d& q : hole) EXPECT_LT(distance_to_boundary(region, q), kTol);
}

TEST(BandWalls, ARotatedSquareKeepsItsSampledCorners) {
  // A diagonal band is where a square structuring element fails to join points at all.
  // A corner is kept where the scan has a point near it (one is put at each corner; a
  // corner the points leave a gap around is cut by about that gap).
  std::mt19937 rng(5);
  std::vector<Eigen::Vector2d> sq;
  const double a = 30.0 * std::numbers::pi / 180.0;
  for (const Eigen::Vector2d& v : rectangle(-5, -5, 5, 5))
    sq.push_back({std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y()});
  Points pts = sample_polyline(sq, 40 * 40, 0.01, rng);
  pts.insert(pts.end(), sq.begin(), sq.end());
  const Paths region = band_walls(pts, {kTol});
  ASSERT_EQ(region.size(), 1u);
  EXPECT_NEAR(test::signed_area_sum_mm2(region), 100.0, 0.1 * 40.0);
  for (const Eigen::Vector2d& corner : sq) EXPECT_LT(distance_to_boundary(region, corner), 0.5 * kTol);
}

TEST(BandWalls, AThinSlabsFewPointsStillGiveThePlateAndItsHole) {
  // 12 points per mm of wall (a 0.2 mm slab): gaps up to half a millimetre; the corners
  // are cut where no point lies near them, but the plate and its hole are there.
  std::mt19937 rng(4);
  Points pts = sample_polyline(rectangle(0, 0, 40, 30), 12 * 140, 0.01, rng);
  const Points hole_pts = sample_polyline(circle({20, 7.5}, 6, 720), static_cast<int>(12 * 2 * std::numbers::pi * 6), 0.01, rng);
  pts.insert(pts.end(), hole_pts.begin(), hole_pts.end());
  const Paths region = band_walls(pts, {kTol});
  ASSERT_EQ(region.size(), 2u);
  EXPECT_NEAR(test::signed_area_sum_mm2(region), 1200.0 - std::numbers::pi * 36.0, 0.1 * 170.0);
}

TEST(BandWalls, TwoBodiesAMillimetreApartStayTwo) {
  std::mt19937 rng(7);
  Points pts = sample_polyline(rectangle(0, 0, 5, 5), 16 * 20, 0.01, rng);
  const Points right = sample_polyline(rectangle(6, 0, 11, 5), 16 * 20, 0.01, rng);
  pts.insert(pts.end(), right.begin(), right.end());
  const Paths region = band_walls(pts, {kTol});
  ASSERT_EQ(region.size(), 2u);
  EXPECT_NEAR(test::signed_area_sum_mm2(region), 50.0, 0.1 * 40.0);
}

TEST(BandWalls, AnOpenBandEnclosesNothing) {
  // Three sides of a square: no closed band, no material (the caller keeps its first reading).
  std::mt19937 rng(9);
  const std::vector<Eigen::Vector2d> three{{0, 10}, {0, 0}, {10, 0}, {10, 10}};
  Points pts;
  for (std::size_t i = 0; i + 1 < three.size(); ++i) {
    const Points side = sample_polyline({three[i], three[i + 1]}, 16 * 10, 0.01, rng);
    pts.insert(pts.end(), side.begin(), side.end());
  }
  EXPECT_TRUE(band_walls(pts, {kTol}).empty());
}

TEST(BandWalls, IsDeterministic) {
  std::mt19937 rng(11);
  const Points pts = sample_polyline(circle({0, 0}, 3, 360), 16 * 19, 0.01, rng);
  EXPECT_EQ(band_walls(pts, {kTol}), band_walls(pts, {kTol}));
}

}  // namespace
}  // namespace cloudrp
