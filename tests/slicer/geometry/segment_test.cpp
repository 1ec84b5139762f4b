// segment.h (slicer/geometry/segment.h): point on segment and segment intersection,
// exact on nm, against the rational check from the definition (a small lattice full of
// collinear, touching and degenerate cases; the full coordinate range with near-touching
// ends), the named cases (crossing, shared end, T, collinear overlap and gap, parallel,
// a point); the mm version agreeing with the exact one where doubles are exact and on a
// square's own edges and diagonals; the distance against the long-double brute force,
// its two roundings within a few ulps of each other, and known values on real shapes.
#include "slicer/geometry/segment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::Rng;
using V = Eigen::Vector2d;

TEST(SegmentsIntersect, MatchesTheRationalCheckOnASmallLattice) {
  // Coordinates from {-3..3}: many collinear, touching and degenerate configurations.
  Rng rng{1};
  int hits = 0;
  for (int i = 0; i < 200000; ++i) {
    auto pt = [&] { return Point2{rng.integer(-3, 3), rng.integer(-3, 3)}; };
    const Point2 a = pt(), b = pt(), c = pt(), d = pt();
    const bool want = test::bf_segments_intersect(a, b, c, d);
    hits += want;
    ASSERT_EQ(segments_intersect(a, b, c, d), want)
        << a.x << "," << a.y << " " << b.x << "," << b.y << " / " << c.x << "," << c.y << " "
        << d.x << "," << d.y;
  }
  EXPECT_GT(hits, 20000);  // both answers well represented
  EXPECT_LT(hits, 180000);
}

TEST(SegmentsIntersect, MatchesTheRationalCheckAtFullCoordinateRange) {
  // |coordinate| up to kMaxCoordMm (1e12 nm), with near-touching configurations made by
  // putting c on ab (rounded) and nudging it by a few nm.
  Rng rng{2};
  const coord_t big = to_coord(kMaxCoordMm);
  for (int i = 0; i < 50000; ++i) {
    auto pt = [&] { return Point2{rng.integer(-big, big), rng.integer(-big, big)}; };
    const Point2 a = pt(), b = pt(), d = pt();
    Point2 c = pt();
    if (i % 2) {
      const double t = rng.uniform();
      c = {a.x + static_cast<coord_t>(t * static_cast<double>(b.x - a.x)) + rng.integer(-2, 2),
           a.y + static_cast<coord_t>(t * static_cast<double>(b.y - a.y)) + rng.integer(-2, 2)};
    }
    ASSERT_EQ(segments_intersect(a, b, c, d), test::bf_segments_intersect(a, b, c, d)) << i;
    ASSERT_EQ(segments_intersect(c, d, a, b), test::bf_segments_intersect(a, b, c, d)) << i;
  }
}

TEST(SegmentsIntersect, ExactCases) {
  const Point2 o{0, 0}, x{10, 0}, y{0, 10}, xy{10, 10};
  EXPECT_TRUE(segments_intersect(o, xy, x, y));                 // proper crossing
  EXPECT_TRUE(segments_intersect(o, x, x, xy));                 // shared end point
  EXPECT_TRUE(segments_intersect(o, x, {5, 0}, {5, 5}));        // T: end on the interior
  EXPECT_TRUE(segments_intersect(o, x, {5, 0}, {15, 0}));       // collinear overlap
  EXPECT_TRUE(segments_intersect(o, x, {10, 0}, {15, 0}));      // collinear, touching ends
  EXPECT_FALSE(segments_intersect(o, x, {11, 0}, {15, 0}));     // collinear, 1 nm gap
  EXPECT_FALSE(segments_intersect(o, x, {0, 1}, {10, 1}));      // parallel, 1 nm apart
  EXPECT_FALSE(segments_intersect(o, x, {5, 1}, {5, 10}));      // T stopping 1 nm short
  EXPECT_TRUE(segments_intersect({3, 0}, {3, 0}, o, x));        // a point on the segment
  EXPECT_FALSE(segments_intersect({3, 1}, {3, 1}, o, x));
}

TEST(PointOnSegment, MatchesTheDefinitionOnASmallLattice) {
  Rng rng{4};
  int hits = 0;
  for (int i = 0; i < 200000; ++i) {
    auto pt = [&] { return Point2{rng.integer(-4, 4), rng.integer(-4, 4)}; };
    const Point2 a = pt(), b = pt(), p = pt();
    const bool want = test::bf_point_on_segment(p, a, b);
    hits += want;
    ASSERT_EQ(point_on_segment(a, b, p), want) << a.x << "," << a.y << " " << b.x << "," << b.y << " " << p.x
                                               << "," << p.y;
  }
  EXPECT_GT(hits, 5000);
}

TEST(PointOnSegment, ExactCases) {
  const Point2 o{0, 0}, x{to_coord(10.0), 0};
  EXPECT_TRUE(point_on_segment(o, x, o));                          // an end
  EXPECT_TRUE(point_on_segment(o, x, {to_coord(3.0), 0}));         // inside
  EXPECT_FALSE(point_on_segment(o, x, {to_coord(3.0), 1}));        // 1 nm off the line
  EXPECT_FALSE(point_on_segment(o, x, {to_coord(10.0) + 1, 0}));   // collinear, 1 nm beyond
  EXPECT_TRUE(point_on_segment({7, 7}, {7, 7}, {7, 7}));           // degenerate: the point
  EXPECT_FALSE(point_on_segment({7, 7}, {7, 7}, {7, 8}));
  // A long diagonal: (1e6 k, 3e6 k) lies on it exactly, one nm sideways does not.
  const Point2 a{0, 0}, b{to_coord(400.0), to_coord(1200.0)};
  EXPECT_TRUE(point_on_segment(a, b, {to_coord(123.0), to_coord(369.0)}));
  EXPECT_FALSE(point_on_segment(a, b, {to_coord(123.0) + 1, to_coord(369.0)}));
}

// The mm version rounds to the nm grid and decides there: on whole-mm coordinates it
// answers as the exact test does, collinear and touching cases included.
TEST(SegmentsIntersectMm, AgreesWithTheExactTestWhereDoublesAreExact) {
  Rng rng{5};
  for (int i = 0; i < 200000; ++i) {
    const std::int64_t span = i % 2 ? 3 : 1000;
    auto pt = [&] { return Point2{rng.integer(-span, span), rng.integer(-span, span)}; };
    const Point2 a = pt(), b = pt(), c = pt(), d = pt();
    auto mm = [](const Point2& p) { return V(static_cast<double>(p.x), static_cast<double>(p.y)); };
    ASSERT_EQ(segments_intersect_mm(mm(a), mm(b), mm(c), mm(d)), segments_intersect(a, b, c, d)) << i;
  }
}

TEST(SegmentsIntersectMm, ASquaresEdgesAndDiagonals) {
  const std::vector<V> sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const bool neighbours = (i + 1) % 4 == j || (j + 1) % 4 == i;
      EXPECT_EQ(segments_intersect_mm(sq[i], sq[(i + 1) % 4], sq[j], sq[(j + 1) % 4]), i == j || neighbours)
          << i << " " << j;  // opposite edges are parallel and apart; neighbours share a corner
    }
  EXPECT_TRUE(segments_intersect_mm(sq[0], sq[2], sq[1], sq[3]));         // the diagonals cross
  EXPECT_TRUE(segments_intersect_mm(sq[0], sq[1], {5, 0}, {15, 0}));      // collinear overlap
  EXPECT_FALSE(segments_intersect_mm(sq[0], sq[1], {10.5, 0}, {15, 0}));  // collinear, apart
  EXPECT_FALSE(segments_intersect_mm(sq[0], sq[1], {0, 0.5}, {10, 0.5})); // parallel
  EXPECT_TRUE(segments_intersect_mm(sq[0], sq[1], {5, 0}, {5, 5}));       // T
}

TEST(PointSegmentDistance, MatchesTheBruteForceBothWays) {
  Rng rng{6};
  for (int i = 0; i < 100000; ++i) {
    const V a(rng.sym(50), rng.sym(50)), q(rng.sym(60), rng.sym(60));
    const V b = i % 10 == 0 ? a : V(rng.sym(50), rng.sym(50));  // some degenerate segments
    const double want = test::bf_segment_distance(q, a, b);
    for (const DistanceRounding r : {DistanceRounding::from_start, DistanceRounding::via_closest}) {
      const double d = point_segment_distance(q, a, b, r);
      ASSERT_NEAR(d, want, 1e-12 * (1.0 + want) + 1e-13) << i;
      ASSERT_EQ(d, std::sqrt(point_segment_distance2(q, a, b, r)));
      ASSERT_NEAR(point_segment_distance2(q, a, b, r), want * want, 1e-10 * (1.0 + want * want)) << i;
    }
  }
}

TEST(PointSegmentDistance, KnownValuesOnRealShapes) {
  for (const DistanceRounding r : {DistanceRounding::from_start, DistanceRounding::via_closest}) {
    // A 3-4-5 triangle: the foot of the perpendicular from the right angle, and the ends.
    EXPECT_NEAR(point_segment_distance({0, 0}, {3, 0}, {0, 4}, r), 12.0 / 5.0, 1e-15);
    EXPECT_DOUBLE_EQ(point_segment_distance({6, 0}, {3, 0}, {0, 4}, r), 3.0);   // beyond a: to a
    EXPECT_DOUBLE_EQ(point_segment_distance({0, 7}, {3, 0}, {0, 4}, r), 3.0);   // beyond b: to b
    EXPECT_EQ(point_segment_distance({1, 1}, {1, 1}, {1, 1}, r), 0.0);          // q on a point
    EXPECT_DOUBLE_EQ(point_segment_distance({4, 5}, {1, 1}, {1, 1}, r), 5.0);
    // A square's centre is half a side from every edge; a regular 64-gon's vertices lie
    // on its circumcircle, its edges' midpoints at r cos(pi / 64) from the centre.
    const std::vector<V> sq{{0, 0}, {8, 0}, {8, 8}, {0, 8}};
    for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(point_segment_distance({4, 4}, sq[k], sq[(k + 1) % 4], r), 4.0);
    const int n = 64;
    for (int k = 0; k < n; ++k) {
      const double t0 = 2 * std::numbers::pi * k / n, t1 = 2 * std::numbers::pi * (k + 1) / n;
      const V a(5 * std::cos(t0), 5 * std::sin(t0)), b(5 * std::cos(t1), 5 * std::sin(t1));
      EXPECT_NEAR(point_segment_distance({0, 0}, a, b, r), 5 * std::cos(std::numbers::pi / n), 1e-12) << k;
    }
  }
}

TEST(PointSegmentDistance, TheTwoRoundingsDifferOnlyInTheLastBits) {
  Rng rng{7};
  int differ = 0;
  for (int i = 0; i < 100000; ++i) {
    const V a(rng.range(900, 1000), rng.sym(1000)), b(rng.range(900, 1000), rng.sym(1000)),
        q(rng.range(900, 1000), rng.sym(1000));
    const double s = point_segment_distance(q, a, b, DistanceRounding::from_start);
    const double c = point_segment_distance(q, a, b, DistanceRounding::via_closest);
    differ += s != c;
    ASSERT_NEAR(s, c, 1e-12 * (1.0 + s)) << i;
  }
  EXPECT_GT(differ, 0);  // why both exist: the callers' outputs depend on the bits
}

}  // namespace
}  // namespace cloudrp
