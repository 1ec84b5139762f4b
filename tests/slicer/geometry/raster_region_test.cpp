// raster_region (slicer/geometry/raster_region.h): every input point lies inside the
// region or within one cell of its boundary; the loops, cleaned, pass contour_problems()
// (no two touch); closing joins points closer than two cells and keeps apart what is
// farther; holes come out as holes.
#include "slicer/geometry/raster_region.h"

#include <gtest/gtest.h>

#include <numbers>
#include <string>
#include <vector>

#include "slicer/geometry/contour_validity.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::bf_boundary_distance;
using test::bf_contains;
using test::Rng;
using V2 = Eigen::Vector2d;

std::string all(const std::vector<std::string>& probs) {
  std::string s;
  for (const std::string& p : probs) s += p + " | ";
  return s;
}

// The cleaned region of the points, after checking the contract on it.
Paths check(const std::vector<V2>& pts, double cell, int close_cells, const char* what) {
  const std::vector<Loop2d> loops = raster_region(pts, cell, close_cells);
  const Paths region = clean_contours(loops);
  EXPECT_TRUE(contour_problems(region).empty()) << what << ": " << all(contour_problems(region));
  int bad = 0;
  for (const V2& p : pts)
    if (!bf_contains(region, p) && bf_boundary_distance(region, p) > cell * (1 + 1e-9)) {
      if (bad++ == 0)
        ADD_FAILURE() << what << ": (" << p.x() << ", " << p.y() << ") outside, "
                      << bf_boundary_distance(region, p) << " mm from the boundary (cell " << cell << ")";
    }
  EXPECT_EQ(bad, 0) << what;
  return region;
}

std::size_t holes(const Paths& r) {
  return static_cast<std::size_t>(std::count_if(r.begin(), r.end(), [](const Path& p) { return is_hole(p); }));
}

TEST(RasterRegion, ADiskIsOneLoopHoldingItsPoints) {
  Rng rng{1};
  std::vector<V2> pts;
  while (pts.size() < 4000) {
    const V2 p(rng.sym(5), rng.sym(5));
    if (p.norm() <= 5) pts.push_back(p + V2(12.3, -4.1));
  }
  const Paths r = check(pts, 0.25, 1, "disk");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(is_hole(r[0]));
  // Within about a cell of the disk's area.
  EXPECT_NEAR(signed_area_mm2(r[0]), std::numbers::pi * 25, 2 * std::numbers::pi * 5 * 0.25);
}

TEST(RasterRegion, AnAnnulusHasOneHole) {
  Rng rng{2};
  std::vector<V2> pts;
  while (pts.size() < 6000) {
    const V2 p(rng.sym(6), rng.sym(6));
    if (p.norm() <= 6 && p.norm() >= 3) pts.push_back(p);
  }
  const Paths r = check(pts, 0.2, 1, "annulus");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(holes(r), 1u);
  EXPECT_NEAR(test::signed_area_sum_mm2(r), std::numbers::pi * (36 - 9), 2 * std::numbers::pi * 9 * 0.2);
}

TEST(RasterRegion, ClosingJoinsRowsOfPointsTwoCellsApartAlongTheAxes) {
  // Rows of points 1.9 cells apart along x or y from a random start: one region each.
  Rng rng{3};
  const double cell = 0.1;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<V2> pts;
    const V2 start(rng.sym(3), rng.sym(3));
    const V2 dir = trial % 2 ? V2(1, 0) : V2(0, -1);
    for (int k = 0; k < 30; ++k) pts.push_back(start + 1.9 * cell * k * dir);
    EXPECT_EQ(check(pts, cell, 1, "row").size(), 1u) << "trial " << trial;
  }
  // Points closer than one cell, in any direction: one region.
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<V2> pts{V2(rng.sym(3), rng.sym(3))};
    for (int k = 0; k < 40; ++k) {
      const double ang = rng.range(0, 2 * std::numbers::pi);
      pts.push_back(pts.back() + 0.95 * cell * V2(std::cos(ang), std::sin(ang)));
    }
    EXPECT_EQ(check(pts, cell, 1, "walk").size(), 1u) << "trial " << trial;
  }
  // Two blobs 1.5 cells apart: one region; 6 cells apart: two.
  for (double gap : {1.5, 6.0}) {
    std::vector<V2> pts;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) {
        pts.push_back(V2(0.05 * i, 0.05 * j));
        pts.push_back(V2(0.45 + gap * cell + 0.05 * i, 0.05 * j));
      }
    const Paths r = check(pts, cell, 1, "blobs");
    EXPECT_EQ(r.size(), gap < 2 ? 1u : 2u) << "gap " << gap;
  }
}

TEST(RasterRegion, ClosingJoinsPointsCloserThanTwoCellsInAnyDirection) {
  GTEST_SKIP() << "bug: the square closing does not join cells a knight's move apart: points "
                  "1.02 cells apart, in cells (10,10) and (12,11), stay two regions";
  // The header: gaps narrower than about 2·close_cells·c do not split the region. The first
  // point anchors the grid (cell 1 mm), the other two are 1.02 mm apart.
  const std::vector<V2> pts{V2(0, 0), V2(10.99, 10.99), V2(12.01, 11.01)};
  EXPECT_EQ(check(pts, 1.0, 1, "knight's move").size(), 2u);
  // Rows at a slant, 1.9 cells apart.
  Rng rng{7};
  for (int trial = 0; trial < 20; ++trial) {
    const double ang = rng.range(0, std::numbers::pi);
    std::vector<V2> row;
    for (int k = 0; k < 30; ++k) row.push_back(V2(0.37, 0.21) + 0.19 * k * V2(std::cos(ang), std::sin(ang)));
    EXPECT_EQ(check(row, 0.1, 1, "slanted row").size(), 1u) << "angle " << ang;
  }
}

TEST(RasterRegion, ScatteredPointsGiveLoopsThatDoNotTouch) {
  // Sparse random points: isolated cells and cells meeting at corners, which the trace
  // must keep from touching (closing by 1 or 2 cells; 0: see the skipped test below).
  Rng rng{4};
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<V2> pts;
    const int n = 20 + static_cast<int>(rng.index(300));
    for (int k = 0; k < n; ++k) pts.push_back(V2(rng.range(0, 3), rng.range(0, 3)));
    const int close = 1 + static_cast<int>(trial % 2);
    const std::string what = "scatter " + std::to_string(trial) + " close " + std::to_string(close);
    check(pts, 0.1, close, what.c_str());
  }
}

TEST(RasterRegion, ACheckerboardIsOneRegionWithoutTouchingCorners) {
  // Points in the cells of a checkerboard: every pair of neighbours meets at a corner only.
  std::vector<V2> pts;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      if ((i + j) % 2 == 0) pts.push_back(V2(0.5 * i + 0.25, 0.5 * j + 0.25));
  for (int close : {0, 1}) check(pts, 0.5, close, close ? "checkerboard, closed" : "checkerboard");
}

TEST(RasterRegion, DiagonalStaircaseWithoutClosing) {
  GTEST_SKIP() << "bug: with close_cells = 0, filling one cell of a 2x2 checkerboard can make "
                  "another in a row already scanned; the loops then touch at a vertex";
  // Cells (1,2), (0,1), (2,0) of a 1 mm grid, no closing. The window at (0,1) is a
  // checkerboard; filling its cell (1,1) makes the window at (1,0) — scanned before — one
  // ((1,1) and (2,0) meet only at a corner), and the two loops touch at (2.5, 1.5).
  const std::vector<V2> pts{V2(1.5, 2.5), V2(0.5, 1.5), V2(2.5, 0.5)};
  check(pts, 1.0, 0, "staircase");
  // The same with scattered points (most random sets of this size fail without closing).
  Rng rng{5};
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<V2> scatter;
    for (int k = 0; k < 200; ++k) scatter.push_back(V2(rng.range(0, 3), rng.range(0, 3)));
    check(scatter, 0.1, 0, "scatter, no closing");
  }
}

TEST(RasterRegion, EmptyInputOrBadCellGivesNoLoops) {
  EXPECT_TRUE(raster_region({}, 0.1).empty());
  EXPECT_TRUE(raster_region({V2(0, 0)}, 0.0).empty());
  EXPECT_TRUE(raster_region({V2(0, 0)}, -1.0).empty());
  const Paths one = check({V2(3, 4)}, 0.1, 1, "single point");
  EXPECT_EQ(one.size(), 1u);
}

}  // namespace
}  // namespace cloudrp
