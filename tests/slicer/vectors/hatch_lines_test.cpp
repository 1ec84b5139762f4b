// hatch_lines (slicer/vectors/hatch_lines.h): a square at 0° gives exactly the lines of
// the grid, end to end, in meander order; at any angle every segment lies in the region
// (ends within the 1 nm grid, midpoints inside) and follows the direction; coverage by a
// raster of the region: every point at least one spacing from the boundary lies within
// half a spacing of a line, every point within one spacing; stripes cut the same lines
// into pieces no longer than the stripe width; the layer angle turns by 67° per layer.
#include "slicer/vectors/hatch_lines.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "slicer/geometry/region_ops.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::bf_boundary_distance;
using test::bf_contains;
using test::bf_segment_distance;
using test::circle_path;
using test::mm_of;
using test::rect_path;

double total_length(const std::vector<Point2>& e) {
  double len = 0;
  for (std::size_t k = 0; k + 1 < e.size(); k += 2)
    len += std::hypot(to_mm(e[k + 1].x - e[k].x), to_mm(e[k + 1].y - e[k].y));
  return len;
}

TEST(HatchLines, SquareAtZeroDegreesIsTheGridExactly) {
  const std::vector<Point2> e = hatch_lines({rect_path(0, 0, 10, 10)}, {0.0, 0.1});
  // Lines y = k·0.1 for k = 0..99: the bottom edge lies on a line (kept), the top edge on
  // line 100 (the half-open rule leaves it out: a line along an edge is taken once).
  ASSERT_EQ(e.size(), 200u);
  for (std::size_t k = 0; k < 100; ++k) {
    const Point2 a = e[2 * k], b = e[2 * k + 1];
    EXPECT_EQ(a.y, to_coord(0.1 * static_cast<double>(k))) << k;
    EXPECT_EQ(b.y, a.y) << k;
    const bool forward = k % 2 == 0;  // meander: alternate directions
    EXPECT_EQ(a.x, forward ? 0 : to_coord(10)) << k;
    EXPECT_EQ(b.x, forward ? to_coord(10) : 0) << k;
  }
}

struct Case {
  const char* name;
  Paths region;
  double angle;
};

std::vector<Case> cases() {
  return {
      {"square 67", {rect_path(0, 0, 10, 10)}, 67.0},
      {"square with hole 134", {rect_path(0, 0, 10, 10), rect_path(4, 4, 6, 6, false)}, 134.0},
      {"disc with hole 21", {circle_path(5, 5, 5, 180), circle_path(5, 5, 2, 90, false)}, 21.0},
      {"square 90", {rect_path(0, 0, 10, 10)}, 90.0},
  };
}

TEST(HatchLines, EverySegmentInsideTheRegionAlongTheDirection) {
  for (const Case& c : cases()) {
    const std::vector<Point2> e = hatch_lines(c.region, {c.angle, 0.1});
    ASSERT_GT(e.size(), 100u) << c.name;
    const double th = c.angle * std::numbers::pi / 180.0;
    for (std::size_t k = 0; k + 1 < e.size(); k += 2) {
      const Eigen::Vector2d a = mm_of(e[k]), b = mm_of(e[k + 1]);
      for (const Eigen::Vector2d& q : {a, b}) {
        if (!bf_contains(c.region, q)) {
          EXPECT_LE(bf_boundary_distance(c.region, q), 1e-6) << c.name << " seg " << k / 2;
        }
      }
      for (const double f : {0.25, 0.5, 0.75}) {
        const Eigen::Vector2d m = a + f * (b - a);
        EXPECT_TRUE(bf_contains(c.region, m) || bf_boundary_distance(c.region, m) <= 1e-6)
            << c.name << " seg " << k / 2;
      }
      const Eigen::Vector2d d = b - a;
      EXPECT_LE(std::fabs(d.x() * std::sin(th) - d.y() * std::cos(th)), 2e-6 * (1 + d.norm()))
          << c.name << " seg " << k / 2;
    }
  }
}

// A raster of the region at 0.07 mm (not a multiple of the spacing): nothing is farther
// from a line than the spacing allows.
TEST(HatchLines, RasterCoverageAtTheSpacing) {
  const double h = 0.1;
  for (const Case& c : cases()) {
    const std::vector<Point2> e = hatch_lines(c.region, {c.angle, h});
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segs;
    for (std::size_t k = 0; k + 1 < e.size(); k += 2) segs.push_back({mm_of(e[k]), mm_of(e[k + 1])});
    int tested = 0, deep = 0;
    double worst_deep = 0, worst = 0;
    for (double x = 0.013; x < 10; x += 0.07)
      for (double y = 0.013; y < 10; y += 0.07) {
        const Eigen::Vector2d q(x, y);
        if (!bf_contains(c.region, q)) continue;
        double best = 1e9;
        for (const auto& [a, b] : segs) {
          // only lines within one spacing can be nearest; cheap reject on the bbox
          if (std::min(a.x(), b.x()) > x + h || std::max(a.x(), b.x()) < x - h) continue;
          if (std::min(a.y(), b.y()) > y + h || std::max(a.y(), b.y()) < y - h) continue;
          best = std::min(best, bf_segment_distance(q, a, b));
        }
        ++tested;
        worst = std::max(worst, best);
        if (bf_boundary_distance(c.region, q) >= h) {
          ++deep;
          worst_deep = std::max(worst_deep, best);
        }
      }
    EXPECT_GT(tested, 5000) << c.name;
    EXPECT_GT(deep, 4000) << c.name;
    EXPECT_LE(worst_deep, h / 2 + 1e-6) << c.name;
    EXPECT_LE(worst, h) << c.name;
  }
}

TEST(HatchLines, StripesCutTheSameLinesIntoStripeWidthPieces) {
  for (const Case& c : cases()) {
    const std::vector<Point2> meander = hatch_lines(c.region, {c.angle, 0.1});
    const std::vector<Point2> stripes =
        hatch_lines(c.region, {c.angle, 0.1, HatchStrategy::stripes, 2.0});
    EXPECT_GT(stripes.size(), meander.size()) << c.name;
    EXPECT_NEAR(total_length(stripes), total_length(meander), 1e-5 * total_length(meander))
        << c.name;
    for (std::size_t k = 0; k + 1 < stripes.size(); k += 2)
      EXPECT_LE(std::hypot(to_mm(stripes[k + 1].x - stripes[k].x),
                           to_mm(stripes[k + 1].y - stripes[k].y)),
                2.0 + 1e-6)
          << c.name;
  }
}

TEST(HatchLines, LayerAngleTurnsBy67DegreesPerLayer) {
  ScanSettings s;
  s.rotation_deg = 67.0;
  EXPECT_DOUBLE_EQ(layer_hatch_angle(s, 0), 0.0);
  EXPECT_DOUBLE_EQ(layer_hatch_angle(s, 1), 67.0);
  EXPECT_DOUBLE_EQ(layer_hatch_angle(s, 2), 134.0);
  EXPECT_DOUBLE_EQ(layer_hatch_angle(s, 3), 21.0);   // 201 - 180
  EXPECT_DOUBLE_EQ(layer_hatch_angle(s, 180), 0.0);  // 67 · 180 = 67 half turns
  s.start_angle_deg = -10.0;
  EXPECT_DOUBLE_EQ(layer_hatch_angle(s, 0), 170.0);
}

TEST(HatchLines, EmptyRegionOrNoSpacingGivesNoLines) {
  EXPECT_TRUE(hatch_lines({}, {0.0, 0.1}).empty());
  EXPECT_TRUE(hatch_lines({rect_path(0, 0, 1, 1)}, {0.0, 0.0}).empty());
}

}  // namespace
}  // namespace cloudrp
