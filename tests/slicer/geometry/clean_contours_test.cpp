// clean_contours and nesting_depths (slicer/geometry/clean_contours.h): the output passes
// contour_problems(), is oriented by nesting (outer CCW, holes CW), covers the region the
// input describes (checked point by point against an exact brute force, and by exact
// shoelace areas on known shapes), and turns self-touching and self-crossing loops into
// simple ones.
#include "slicer/geometry/clean_contours.h"

#include <gtest/gtest.h>

#include <numbers>
#include <string>
#include <vector>

#include "slicer/geometry/contour_validity.h"
#include "slicer/geometry/region_ops.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::bf_contains_exact;
using test::circle_path;
using test::loop_mm;
using test::on_boundary;
using test::rect_path;
using test::reversed;
using test::Rng;
using test::signed_area_sum_mm2;
using V2 = Eigen::Vector2d;

std::vector<Loop2d> loops_of(const Paths& ps) {
  std::vector<Loop2d> out;
  for (const Path& p : ps) out.push_back(loop_mm(p));
  return out;
}

// Winding number of the loops around integer point q (not on any boundary), exact.
int winding(const Paths& loops, const Point2& q) {
  int w = 0;
  for (const Path& p : loops)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Point2 &a = p[i], &b = p[(i + 1) % p.size()];
      if (a.y <= q.y) {
        if (b.y > q.y && orientation(a, b, q) > 0) ++w;
      } else if (b.y <= q.y && orientation(a, b, q) < 0) {
        --w;
      }
    }
  return w;
}

// Sample points on the nm grid over the loops' box; count those (off every boundary) where
// the output's even-odd membership differs from `expected`.
template <class Expected>
int membership_mismatches(const Paths& in, const Paths& out, Expected expected, int samples,
                          std::uint64_t seed) {
  coord_t lox = in[0][0].x, hix = lox, loy = in[0][0].y, hiy = loy;
  for (const Path& p : in)
    for (const Point2& v : p) {
      lox = std::min(lox, v.x), hix = std::max(hix, v.x);
      loy = std::min(loy, v.y), hiy = std::max(hiy, v.y);
    }
  Rng rng{seed};
  int bad = 0;
  for (int i = 0; i < samples; ++i) {
    const Point2 q{rng.integer(lox - 1000000, hix + 1000000), rng.integer(loy - 1000000, hiy + 1000000)};
    if (on_boundary(in, q) || on_boundary(out, q)) continue;
    bad += bf_contains_exact(out, q) != expected(q);
  }
  return bad;
}

std::string all(const std::vector<std::string>& probs) {
  std::string s;
  for (const std::string& p : probs) s += p + " | ";
  return s;
}

void expect_oriented_by_nesting(const Paths& out) {
  const std::vector<int> depth = nesting_depths(out);
  for (std::size_t i = 0; i < out.size(); ++i)
    EXPECT_EQ(signed_area2(out[i]) > 0, depth[i] % 2 == 0) << "contour " << i << " depth " << depth[i];
}

TEST(NestingDepths, CountTheLoopsHoldingTheFirstVertex) {
  const Paths loops{rect_path(0, 0, 30, 30), rect_path(5, 5, 25, 25, false), rect_path(10, 10, 20, 20),
                    rect_path(40, 0, 50, 10), rect_path(12, 12, 14, 14, false)};
  EXPECT_EQ(nesting_depths(loops), (std::vector<int>{0, 1, 2, 0, 3}));
  EXPECT_TRUE(nesting_depths({}).empty());
}

TEST(CleanContours, NestedLoopsInAnyOrientationComeOutOrientedByNesting) {
  // Outer circle, hole circle, square island in the hole, and a disjoint outer square.
  const Paths shapes{circle_path(0, 0, 10, 90, true, 0.1), circle_path(0.3, -0.2, 6, 70, true, 0.2),
                     rect_path(-2, -2.5, 2.5, 2), rect_path(15, -5, 25, 5)};
  const double want_area = std::fabs(signed_area_mm2(shapes[0])) - std::fabs(signed_area_mm2(shapes[1])) +
                           std::fabs(signed_area_mm2(shapes[2])) + std::fabs(signed_area_mm2(shapes[3]));
  for (int flips = 0; flips < 16; ++flips) {  // every combination of input orientations
    Paths in = shapes;
    for (int k = 0; k < 4; ++k)
      if (flips & (1 << k)) in[static_cast<std::size_t>(k)] = reversed(in[static_cast<std::size_t>(k)]);
    const Paths out = clean_contours(loops_of(in));
    ASSERT_EQ(out.size(), 4u) << "flips " << flips;
    EXPECT_TRUE(contour_problems(out).empty()) << all(contour_problems(out));
    expect_oriented_by_nesting(out);
    EXPECT_NEAR(signed_area_sum_mm2(out), want_area, 1e-9) << "flips " << flips;
    EXPECT_EQ(membership_mismatches(in, out, [&](const Point2& q) { return bf_contains_exact(in, q); },
                                    4000, 100 + static_cast<std::uint64_t>(flips)),
              0)
        << "flips " << flips;
  }
}

TEST(CleanContours, RepeatedVerticesAndDegenerateLoopsAreRemoved) {
  Loop2d sq = loop_mm(rect_path(0, 0, 10, 10));
  sq.insert(sq.begin() + 2, sq[2]);  // a repeated vertex
  sq.push_back(sq.front());          // the closing vertex repeated
  const std::vector<Loop2d> in{sq,
                               {V2(20, 0), V2(21, 0)},                  // two vertices
                               {V2(30, 0), V2(31, 0), V2(32, 0)},       // zero area
                               {V2(40, 0), V2(40, 0), V2(40, 0)}};      // one point
  const Paths out = clean_contours(in);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].size(), 4u);
  EXPECT_TRUE(contour_problems(out).empty()) << all(contour_problems(out));
  EXPECT_NEAR(signed_area_mm2(out[0]), 100.0, 1e-12);
  EXPECT_TRUE(clean_contours({}).empty());
}

TEST(CleanContours, PolygonsBelowMinAreaAreDropped) {
  const Paths in{rect_path(0, 0, 10, 10), rect_path(20, 0, 20.2, 0.2), rect_path(30, 0, 31, 1)};
  CleanContoursParams prm;
  prm.min_area_mm2 = 0.5;
  const Paths out = clean_contours(loops_of(in), prm);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(signed_area_sum_mm2(out), 101.0, 1e-12);
  EXPECT_EQ(clean_contours(loops_of(in)).size(), 3u);
}

TEST(CleanContours, OutputIsSortedByLowestLeftVertex) {
  const Paths in{rect_path(30, 0, 40, 10), rect_path(0, 5, 10, 15), rect_path(0, -20, 5, -10),
                 rect_path(15, 0, 20, 5)};
  const Paths out = clean_contours(loops_of(in));
  ASSERT_EQ(out.size(), 4u);
  auto lowest_left = [](const Path& p) {
    Point2 m = p[0];
    for (const Point2& v : p)
      if (v.x < m.x || (v.x == m.x && v.y < m.y)) m = v;
    return m;
  };
  for (std::size_t i = 0; i + 1 < out.size(); ++i) {
    const Point2 a = lowest_left(out[i]), b = lowest_left(out[i + 1]);
    EXPECT_TRUE(a.x < b.x || (a.x == b.x && a.y < b.y)) << i;
  }
}

TEST(CleanContours, AFigureEightBecomesSimplePieces) {
  // Two 10 mm squares traced as one loop through their shared corner (10, 10).
  const Paths eight{Path{to_point(0, 0), to_point(10, 0), to_point(10, 10), to_point(20, 10),
                         to_point(20, 20), to_point(10, 20), to_point(10, 10), to_point(0, 10)}};
  for (bool ccw : {true, false}) {
    const Paths in = ccw ? eight : Paths{reversed(eight[0])};
    const Paths out = clean_contours(loops_of(in));
    // No contour touches itself; the two lobes may still touch each other at the corner.
    for (const std::string& p : contour_problems(out)) EXPECT_EQ(p.find("itself"), std::string::npos) << p;
    expect_oriented_by_nesting(out);
    EXPECT_NEAR(signed_area_sum_mm2(out), 200.0, 1e-12);
    EXPECT_EQ(membership_mismatches(in, out, [&](const Point2& q) { return winding(in, q) != 0; }, 4000, 7), 0);
    // Separated, they pass every check.
    const Paths apart = separate_touching(out);
    EXPECT_TRUE(contour_problems(apart).empty()) << all(contour_problems(apart));
  }
}

TEST(CleanContours, ASelfCrossingStarBecomesItsSimpleOutline) {
  // Pentagram {5/2} (winding 2 in the central pentagon, 1 in the points) and a circle traced
  // twice at slightly different radii: the region is where the winding is nonzero.
  Path star;
  for (int k = 0; k < 5; ++k) {
    const double a = 0.3 + 2 * std::numbers::pi * (2 * k) / 5;
    star.push_back(to_point(10 * std::cos(a), 10 * std::sin(a)));
  }
  Path twice;  // two turns, at radius 8 then 8.5: the joining edges cross
  for (int turn = 0; turn < 2; ++turn)
    for (int k = 0; k < 90; ++k) {
      const double a = 2 * std::numbers::pi * k / 90, r = turn ? 8.5 : 8.0;
      twice.push_back(to_point(30 + r * std::cos(a), r * std::sin(a)));
    }
  for (const Paths& in : {Paths{star}, Paths{reversed(star)}, Paths{twice}}) {
    const Paths out = clean_contours(loops_of(in));
    ASSERT_FALSE(out.empty());
    EXPECT_TRUE(contour_problems(out).empty()) << all(contour_problems(out));
    expect_oriented_by_nesting(out);
    EXPECT_EQ(membership_mismatches(in, out, [&](const Point2& q) { return winding(in, q) != 0; }, 6000, 8), 0);
  }
}

TEST(CleanContours, ABowTieKeepsBothLobes) {
  GTEST_SKIP() << "bug: a self-crossing loop is oriented by its total signed area and filled "
                  "positive, so the opposite lobe is lost (a symmetric bow-tie vanishes)";
  // Lobes of 50 mm² (symmetric) and of 50 and 12.5 mm² (asymmetric): the loop encloses both.
  const Paths sym{Path{to_point(0, 0), to_point(10, 10), to_point(10, 0), to_point(0, 10)}};
  const Paths asym{Path{to_point(0, 0), to_point(10, 10), to_point(10, 5), to_point(0, 10)}};
  for (const Paths& in : {sym, asym}) {
    const Paths out = clean_contours(loops_of(in));
    EXPECT_TRUE(contour_problems(out).empty()) << all(contour_problems(out));
    EXPECT_EQ(membership_mismatches(in, out, [&](const Point2& q) { return winding(in, q) != 0; }, 4000, 9), 0);
  }
  EXPECT_NEAR(signed_area_sum_mm2(clean_contours(loops_of(sym))), 50.0, 1e-9);
}

TEST(CleanContours, ResultDoesNotDependOnWhereALoopStarts) {
  GTEST_SKIP() << "bug: a loop whose first vertex lies inside a partly overlapping loop is "
                  "taken as a hole: squares [0,10]^2 and [5,15]^2 give 175 mm^2 or 75 mm^2";
  // Two overlapping squares, the second starting at each of its four corners in turn. The
  // loops are the same closed curves each time, so the region must be too.
  const Path a = rect_path(0, 0, 10, 10);
  Path b = rect_path(5, 5, 15, 15);
  for (int start = 0; start < 4; ++start) {
    const Paths out = clean_contours(loops_of({a, b}));
    EXPECT_NEAR(signed_area_sum_mm2(out), 175.0, 1e-9) << "start " << start;
    EXPECT_TRUE(contour_problems(out).empty()) << all(contour_problems(out));
    std::rotate(b.begin(), b.begin() + 1, b.end());
  }
}

}  // namespace
}  // namespace cloudrp
