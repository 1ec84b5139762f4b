// triangulate_contours: the triangles tile the polygon — areas sum exactly to the
// polygon's, every triangle is counter-clockwise, every ring edge is covered once in its
// own direction and every inner edge once each way — on hand-made and random shapes.
#include "slicer/layers/triangulate_contours.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>

namespace cloudrp {
namespace {

using Edge = std::pair<std::pair<coord_t, coord_t>, std::pair<coord_t, coord_t>>;
Edge edge(const Point2& a, const Point2& b) { return {{a.x, a.y}, {b.x, b.y}}; }

Path ring_mm(std::initializer_list<std::pair<double, double>> pts) {
  Path p;
  for (auto [x, y] : pts) p.push_back(to_point(x, y));
  return p;
}

Path circle(double cx, double cy, double r, int n, bool ccw) {
  Path p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n * (ccw ? 1 : -1);
    p.push_back(to_point(cx + r * std::cos(a), cy + r * std::sin(a)));
  }
  return p;
}

// Checks the tiling properties; returns the number of triangles.
std::size_t expect_tiles(const PolygonWithHoles& poly) {
  const Triangulation t = triangulate(poly);
  int128_t want = signed_area2(poly.outer), got = 0;
  for (const Path& h : poly.holes) want += signed_area2(h);
  std::map<Edge, int> count;
  for (const auto& tri : t.triangles) {
    const Point2 &a = t.vertices.at(tri[0]), &b = t.vertices.at(tri[1]), &c = t.vertices.at(tri[2]);
    const int128_t a2 = signed_area2(Path{a, b, c});
    EXPECT_GT(a2, 0) << "triangle not counter-clockwise or degenerate";
    got += a2;
    ++count[edge(a, b)];
    ++count[edge(b, c)];
    ++count[edge(c, a)];
  }
  EXPECT_TRUE(got == want) << "triangle areas " << static_cast<double>(got) << " vs polygon "
                           << static_cast<double>(want);
  std::map<Edge, bool> on_ring;
  auto add_ring = [&](const Path& r) {
    for (std::size_t i = 0; i < r.size(); ++i) on_ring[edge(r[i], r[(i + 1) % r.size()])] = true;
  };
  add_ring(poly.outer);
  for (const Path& h : poly.holes) add_ring(h);
  for (const auto& [e, on] : on_ring) {
    EXPECT_EQ(count[e], 1) << "ring edge covered " << count[e] << " times";
    const Edge rev{e.second, e.first};
    EXPECT_EQ(count.count(rev) ? count[rev] : 0, 0) << "ring edge covered from outside";
  }
  for (const auto& [e, n] : count) {
    if (on_ring.count(e)) continue;
    const Edge rev{e.second, e.first};
    EXPECT_EQ(n, 1) << "inner edge used twice in one direction";
    EXPECT_EQ(count.count(rev) ? count.at(rev) : 0, 1) << "inner edge without its twin";
  }
  return t.triangles.size();
}

TEST(Triangulate, SquareIsTwoTriangles) {
  EXPECT_EQ(expect_tiles({ring_mm({{0, 0}, {1, 0}, {1, 1}, {0, 1}}), {}}), 2u);
}

TEST(Triangulate, SquareWithASquareHole) {
  // n vertices + 2 per bridge - 2 triangles
  EXPECT_EQ(expect_tiles({ring_mm({{0, 0}, {10, 0}, {10, 10}, {0, 10}}),
                          {ring_mm({{3, 3}, {3, 7}, {7, 7}, {7, 3}})}}),
            8u);
}

TEST(Triangulate, SeveralHolesInAConcaveOuter) {
  const Path outer = ring_mm({{0, 0}, {30, 0}, {30, 20}, {20, 20}, {20, 8}, {10, 8}, {10, 20}, {0, 20}});
  const Paths holes = {ring_mm({{2, 2}, {2, 6}, {6, 6}, {6, 2}}),
                       ring_mm({{12, 2}, {12, 6}, {18, 6}, {18, 2}}),
                       ring_mm({{22, 10}, {22, 18}, {28, 18}, {28, 10}}),
                       circle(5, 14, 3, 40, false)};
  expect_tiles({outer, holes});
}

TEST(Triangulate, CollinearVerticesAreKeptAndCovered) {
  // Points on every edge, and a hole whose leftmost vertex lines up with outer vertices.
  const Path outer = ring_mm({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {3, 2}, {3, 3}, {2, 3},
                              {1, 3}, {0, 3}, {0, 2}, {0, 1}});
  const Paths holes = {ring_mm({{1, 1}, {1, 2}, {2, 2}, {2, 1.5}, {2, 1}, {1.5, 1}})};
  expect_tiles({outer, holes});
}

TEST(Triangulate, CombWithManyReflexVertices) {
  Path p = {to_point(0, 0), to_point(41, 0)};
  for (int k = 20; k >= 0; --k) {
    p.push_back(to_point(2 * k + 1, 10));
    p.push_back(to_point(2 * k + 1, 1 + (k % 3)));  // teeth of varying depth
    if (k > 0) {
      p.push_back(to_point(2 * k, 1 + (k % 3)));
      p.push_back(to_point(2 * k, 10));
    }
  }
  p.push_back(to_point(0, 10));
  PolygonWithHoles poly{clean_ring(p), {}};
  ASSERT_GT(signed_area2(poly.outer), 0);
  expect_tiles(poly);
}

TEST(Triangulate, RandomStarsWithHoles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> r01(0, 1);
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE(trial);
    const int n = 5 + static_cast<int>(r01(rng) * 200);
    Path outer;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      const double r = 20 + 30 * r01(rng);  // star-shaped around 0: simple
      outer.push_back(to_point(r * std::cos(a), r * std::sin(a)));
    }
    Paths holes;
    const int nh = trial % 4;
    for (int k = 0; k < nh; ++k) {
      const double a = 2 * std::numbers::pi * k / std::max(nh, 1);
      holes.push_back(circle(10 * std::cos(a), 10 * std::sin(a), 3 + 2 * r01(rng),
                             3 + static_cast<int>(r01(rng) * 30), false));
    }
    PolygonWithHoles poly{clean_ring(outer), {}};
    for (const Path& h : holes) poly.holes.push_back(clean_ring(h));
    expect_tiles(poly);
  }
}

TEST(Triangulate, LargeRingWithAHole) {
  // 4000 vertices + 2 bridge copies -> 4000 triangles
  EXPECT_EQ(expect_tiles({circle(0, 0, 100, 3000, true), {circle(0, 0, 50, 1000, false)}}),
            4000u);
}

TEST(CleanRing, DropsDuplicatesCollinearPointsAndSpikes) {
  const Path raw = ring_mm({{0, 0}, {0, 0}, {1, 0}, {2, 0}, {2, 2}, {2, 3}, {2, 2}, {0, 2}, {0, 0}});
  EXPECT_EQ(clean_ring(raw), ring_mm({{0, 0}, {2, 0}, {2, 2}, {0, 2}}));
  EXPECT_LT(clean_ring(ring_mm({{0, 0}, {1, 1}, {2, 2}})).size(), 3u);
}

TEST(GroupContours, HolesGoToTheSmallestOuterHoldingThem) {
  std::vector<Contour> cs;
  cs.push_back({ring_mm({{0, 0}, {100, 0}, {100, 100}, {0, 100}}), 1});  // big outer
  cs.push_back({ring_mm({{10, 10}, {10, 90}, {90, 90}, {90, 10}}), 1});  // its hole
  cs.push_back({ring_mm({{20, 20}, {80, 20}, {80, 80}, {20, 80}}), 1});  // island in the hole
  cs.push_back({ring_mm({{40, 40}, {40, 60}, {60, 60}, {60, 40}}), 1});  // hole of the island
  cs.push_back({ring_mm({{200, 0}, {200, 5}, {205, 5}, {205, 0}}), 1});  // hole outside all
  cs.push_back({ring_mm({{0, 0}, {1, 1}, {2, 2}}), 1});                  // no area
  std::size_t orphans = 0;
  const auto groups = group_contours(cs, &orphans);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(orphans, 1u);
  EXPECT_EQ(groups[0].holes.size(), 1u);
  EXPECT_EQ(groups[0].holes[0], cs[1].points);
  EXPECT_EQ(groups[1].holes.size(), 1u);
  EXPECT_EQ(groups[1].holes[0], cs[3].points);
  for (const auto& g : groups) expect_tiles(g);
}

}  // namespace
}  // namespace cloudrp
