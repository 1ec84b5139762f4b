// contour_passes (slicer/vectors/contour_passes.h), exact cases: a square's pass is the
// square moved in by half the spot (area and vertices exact); extra passes at the
// spacing; a square with a hole has its hole moved out; a wall narrower than the spot
// gets one centre pass inside it instead of nothing; a fin too thin for the offset on a
// thick square keeps its own centre pass; so does a speck far below the spot.
#include "slicer/vectors/contour_passes.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "slicer/geometry/contour_validity.h"
#include "slicer/geometry/region_ops.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::bf_contains;
using test::mm_of;
using test::rect_path;

ScanSettings settings(int passes = 1) {
  ScanSettings s;
  s.spot_mm = 0.1;
  s.contour_passes = passes;
  s.contour_spacing_mm = 0.1;
  return s;
}

bool same_loop(const Path& a, const Path& b) {  // same cyclic sequence of vertices
  if (a.size() != b.size()) return false;
  for (std::size_t r = 0; r < a.size(); ++r) {
    bool eq = true;
    for (std::size_t i = 0; i < a.size() && eq; ++i) eq = a[i] == b[(i + r) % b.size()];
    if (eq) return true;
  }
  return false;
}

TEST(ContourPasses, SquareMovesInByHalfTheSpot) {
  const ContourPasses cp = contour_passes({rect_path(0, 0, 10, 10)}, settings());
  ASSERT_EQ(cp.passes.size(), 1u);
  ASSERT_EQ(cp.passes[0].size(), 1u);
  EXPECT_TRUE(same_loop(cp.passes[0][0], rect_path(0.05, 0.05, 9.95, 9.95)));
  EXPECT_DOUBLE_EQ(signed_area_mm2(cp.passes[0][0]), 9.9 * 9.9);
  EXPECT_TRUE(cp.centre.empty());
  EXPECT_EQ(cp.thin_pieces, 0u);
  EXPECT_EQ(cp.lost_pieces, 0u);
  ASSERT_EQ(cp.hatch_region.size(), 1u);
  EXPECT_TRUE(same_loop(cp.hatch_region[0], rect_path(0.05, 0.05, 9.95, 9.95)));
}

TEST(ContourPasses, ExtraPassesAtTheSpacingAndHatchesInsideTheLast) {
  ScanSettings s = settings(3);
  s.hatch_contour_gap_mm = 0.02;
  const ContourPasses cp = contour_passes({rect_path(0, 0, 10, 10)}, s);
  ASSERT_EQ(cp.passes.size(), 3u);
  EXPECT_TRUE(same_loop(cp.passes[1][0], rect_path(0.15, 0.15, 9.85, 9.85)));
  EXPECT_TRUE(same_loop(cp.passes[2][0], rect_path(0.25, 0.25, 9.75, 9.75)));
  ASSERT_EQ(cp.hatch_region.size(), 1u);
  EXPECT_TRUE(same_loop(cp.hatch_region[0], rect_path(0.27, 0.27, 9.73, 9.73)));
}

TEST(ContourPasses, HoleMovesOutward) {
  const Paths region{rect_path(0, 0, 10, 10), rect_path(4, 4, 6, 6, false)};
  const ContourPasses cp = contour_passes(region, settings());
  ASSERT_EQ(cp.passes.size(), 1u);
  ASSERT_EQ(cp.passes[0].size(), 2u);
  const Path& outer = is_hole(cp.passes[0][0]) ? cp.passes[0][1] : cp.passes[0][0];
  const Path& hole = is_hole(cp.passes[0][0]) ? cp.passes[0][0] : cp.passes[0][1];
  EXPECT_TRUE(same_loop(outer, rect_path(0.05, 0.05, 9.95, 9.95)));
  EXPECT_TRUE(same_loop(hole, rect_path(3.95, 3.95, 6.05, 6.05, false)));
  EXPECT_DOUBLE_EQ(signed_area_mm2(hole), -2.1 * 2.1);
  EXPECT_EQ(cp.thin_pieces, 0u);
  EXPECT_EQ(cp.lost_pieces, 0u);
}

// A wall 0.06 mm wide: the 0.05 mm offset of a 0.1 mm spot leaves nothing of it.
TEST(ContourPasses, WallNarrowerThanTheOffsetKeepsOneCentrePass) {
  const Path wall = rect_path(0, 0, 0.06, 10);
  const ContourPasses cp = contour_passes({wall}, settings());
  EXPECT_TRUE(cp.passes.empty());
  EXPECT_TRUE(cp.hatch_region.empty());
  EXPECT_EQ(cp.thin_pieces, 1u);
  EXPECT_EQ(cp.lost_pieces, 0u);
  ASSERT_FALSE(cp.centre.empty());
  EXPECT_TRUE(contour_problems(cp.centre).empty());
  for (const Path& p : cp.centre)
    for (const Point2& v : p) {
      EXPECT_TRUE(bf_contains({wall}, mm_of(v)));
      EXPECT_NEAR(to_mm(v.x), 0.03, 0.03 * 0.45 + 1e-6);  // along the middle of the wall
    }
  EXPECT_GT(loops_length_mm(cp.centre), 2 * 9.9);  // runs (both ways) along the wall's length
}

TEST(ContourPasses, ThinFinOnAThickSquareKeepsItsCentrePass) {
  const Paths region = region_union({rect_path(0, 0, 10, 10)}, {rect_path(10, 4, 13, 4.06)});
  const ContourPasses cp = contour_passes(region, settings());
  ASSERT_EQ(cp.passes.size(), 1u);
  EXPECT_EQ(cp.thin_pieces, 1u);
  EXPECT_EQ(cp.lost_pieces, 0u);
  ASSERT_FALSE(cp.centre.empty());
  coord_t max_x = 0;
  for (const Path& p : cp.centre)
    for (const Point2& v : p) {
      EXPECT_TRUE(bf_contains(region, mm_of(v)));
      max_x = std::max(max_x, v.x);
    }
  EXPECT_GT(to_mm(max_x), 12.9);  // reaches the fin's far end
}

// A 3 µm speck: far below the spot, still material; it keeps a pass inside it.
TEST(ContourPasses, SpeckBelowTheSpotKeepsAPassInsideIt) {
  const Path speck = rect_path(0, 0, 0.003, 0.003);
  const ContourPasses cp = contour_passes({speck}, settings());
  EXPECT_TRUE(cp.passes.empty());
  EXPECT_EQ(cp.thin_pieces, 1u);
  EXPECT_EQ(cp.lost_pieces, 0u);
  ASSERT_FALSE(cp.centre.empty());
  for (const Path& p : cp.centre)
    for (const Point2& v : p) EXPECT_TRUE(bf_contains({speck}, mm_of(v)));
}

TEST(ContourPasses, EmptyRegionGivesNothing) {
  const ContourPasses cp = contour_passes({}, settings());
  EXPECT_TRUE(cp.passes.empty());
  EXPECT_TRUE(cp.hatch_region.empty());
  EXPECT_EQ(cp.lost_pieces, 0u);
}

}  // namespace
}  // namespace cloudrp
