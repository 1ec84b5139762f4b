// contour_problems (slicer/geometry/contour_validity.h): exact cases (touching at a
// vertex, collinear overlap, folds, wrong orientation, a hole outside, valid nested sets),
// and the bucketed pair test against all pairs (test::bf_segments_intersect).
#include "slicer/geometry/contour_validity.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::rect_path;
using test::reversed;
using test::Rng;

Path ints(std::initializer_list<std::pair<coord_t, coord_t>> v, coord_t scale = 1000000) {
  Path p;
  for (auto [x, y] : v) p.push_back({x * scale, y * scale});
  return p;
}

bool has(const std::vector<std::string>& probs, const std::string& needle) {
  for (const std::string& s : probs)
    if (s.find(needle) != std::string::npos) return true;
  return false;
}

std::string all(const std::vector<std::string>& probs) {
  std::string s;
  for (const std::string& p : probs) s += p + " | ";
  return s;
}

TEST(ContourProblems, ValidNestedSetsHaveNone) {
  // Outer, hole, island in the hole, and a disjoint outer with its own hole.
  const Paths nest{rect_path(0, 0, 30, 30), rect_path(5, 5, 25, 25, false), rect_path(10, 10, 20, 20),
                   test::circle_path(50, 15, 10, 64), test::circle_path(50, 15, 5, 48, false)};
  EXPECT_TRUE(contour_problems(nest).empty()) << all(contour_problems(nest));
  // Contours 1 nm apart do not touch.
  const Paths close{rect_path(0, 0, 10, 10), Path{{10000001, 0}, {20000000, 0}, {20000000, 10000000}}};
  EXPECT_TRUE(contour_problems(close).empty()) << all(contour_problems(close));
  EXPECT_TRUE(contour_problems({}).empty());
}

TEST(ContourProblems, WrongOrientationIsReported) {
  const auto cw_outer = contour_problems({rect_path(0, 0, 10, 10, false)});
  ASSERT_EQ(cw_outer.size(), 1u) << all(cw_outer);
  EXPECT_TRUE(has(cw_outer, "contour 0 is clockwise but is an outer loop")) << all(cw_outer);
  const auto ccw_hole = contour_problems({rect_path(0, 0, 10, 10), rect_path(2, 2, 8, 8)});
  ASSERT_EQ(ccw_hole.size(), 1u) << all(ccw_hole);
  EXPECT_TRUE(has(ccw_hole, "contour 1 is counter-clockwise but is a hole (nesting depth 1)"))
      << all(ccw_hole);
  // The island in a hole is an outer loop again: clockwise there is wrong.
  const auto cw_island = contour_problems(
      {rect_path(0, 0, 10, 10), rect_path(2, 2, 8, 8, false), rect_path(4, 4, 6, 6, false)});
  ASSERT_EQ(cw_island.size(), 1u) << all(cw_island);
  EXPECT_TRUE(has(cw_island, "contour 2 is clockwise but is an outer loop (nesting depth 2)"));
}

TEST(ContourProblems, AHoleOutsideEveryOuterLoopIsReported) {
  const auto p = contour_problems({rect_path(0, 0, 10, 10), rect_path(20, 0, 30, 10, false)});
  ASSERT_EQ(p.size(), 1u) << all(p);
  EXPECT_TRUE(has(p, "contour 1 is clockwise but is an outer loop (nesting depth 0)")) << all(p);
}

TEST(ContourProblems, ContoursTouchingAtAVertexAreReported) {
  const auto p = contour_problems({rect_path(0, 0, 10, 10), rect_path(10, 10, 20, 20)});
  EXPECT_TRUE(has(p, "contours 0 and 1 touch or cross")) << all(p);
  // A vertex on the middle of another contour's edge.
  const auto t = contour_problems({rect_path(0, 0, 10, 10), ints({{10, 5}, {20, 0}, {20, 10}})});
  EXPECT_TRUE(has(t, "contours 0 and 1 touch or cross")) << all(t);
  // A hole touching its outer loop from inside at one vertex.
  const auto h = contour_problems({rect_path(0, 0, 10, 10), reversed(ints({{0, 5}, {5, 2}, {5, 8}}))});
  EXPECT_TRUE(has(h, "contours 0 and 1 touch or cross")) << all(h);
}

TEST(ContourProblems, CollinearOverlapAndCrossingAreReported) {
  const auto shared = contour_problems({rect_path(0, 0, 10, 10), rect_path(10, 5, 20, 15)});
  EXPECT_TRUE(has(shared, "contours 0 and 1 touch or cross")) << all(shared);
  const auto crossing = contour_problems({rect_path(0, 0, 10, 10), rect_path(5, 5, 15, 15)});
  EXPECT_TRUE(has(crossing, "contours 0 and 1 touch or cross")) << all(crossing);
}

TEST(ContourProblems, SelfTouchingAndSelfCrossingAreReported) {
  // Figure-eight: two squares traced as one loop through their shared corner (10, 10).
  const Path eight = ints({{0, 0}, {10, 0}, {10, 10}, {20, 10}, {20, 20}, {10, 20}, {10, 10}, {0, 10}});
  const auto e = contour_problems({eight});
  EXPECT_TRUE(has(e, "contour 0 crosses itself")) << all(e);
  // A bow-tie with unequal lobes (non-zero area).
  const auto b = contour_problems({ints({{0, 0}, {10, 10}, {10, 0}, {0, 20}})});
  EXPECT_TRUE(has(b, "contour 0 crosses itself")) << all(b);
  // A loop whose vertex touches one of its own edges.
  const auto v = contour_problems({ints({{0, 0}, {10, 0}, {10, 10}, {5, 0}, {0, 10}})});
  EXPECT_TRUE(has(v, "contour 0 crosses itself")) << all(v);
}

TEST(ContourProblems, FoldsAreReported) {
  // The edge (10,10) -> (10,5) runs back along (10,0) -> (10,10).
  const auto f = contour_problems({ints({{0, 0}, {10, 0}, {10, 10}, {10, 5}, {0, 10}})});
  EXPECT_TRUE(has(f, "contour 0 folds back on itself at (10.000000, 10.000000) mm")) << all(f);
  // Straight on through a collinear vertex is no fold, and no problem.
  EXPECT_TRUE(contour_problems({ints({{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}})}).empty());
}

TEST(ContourProblems, DegenerateContoursAreReported) {
  const auto two = contour_problems({Path{{0, 0}, {1000, 0}}});
  EXPECT_TRUE(has(two, "contour 0 is degenerate (2 vertices, zero area)")) << all(two);
  const auto flat = contour_problems({rect_path(0, 0, 10, 10), ints({{20, 0}, {25, 0}, {30, 0}})});
  EXPECT_TRUE(has(flat, "contour 1 is degenerate (3 vertices, zero area)")) << all(flat);
}

TEST(ContourProblems, StopsAtMaxProblems) {
  Paths crossing;
  for (int i = 0; i < 30; ++i) crossing.push_back(rect_path(i, 0, i + 1.5, 1));
  EXPECT_EQ(contour_problems(crossing).size(), 20u);
  EXPECT_EQ(contour_problems(crossing, 3).size(), 3u);
}

// Brute force over all edge pairs of different contours.
std::set<std::pair<int, int>> touching_pairs(const Paths& c) {
  std::set<std::pair<int, int>> out;
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      for (std::size_t e = 0; e < c[i].size(); ++e)
        for (std::size_t f = 0; f < c[j].size(); ++f)
          if (test::bf_segments_intersect(c[i][e], c[i][(e + 1) % c[i].size()], c[j][f], c[j][(f + 1) % c[j].size()]))
            out.insert({static_cast<int>(i), static_cast<int>(j)});
  return out;
}

TEST(ContourProblems, TouchingPairsMatchAllPairsBruteForce) {
  // Random counter-clockwise triangles on a coarse lattice (so exact touches are common),
  // spread over a wide area with a dense corner, so that the grid buckets matter.
  Rng rng{3};
  for (int set = 0; set < 40; ++set) {
    Paths tris;
    const int n = 20 + set * 3;
    for (int k = 0; k < n; ++k) {
      const bool dense = k % 2 == 0;
      const coord_t ox = dense ? 0 : rng.integer(0, 200), oy = dense ? 0 : rng.integer(0, 200);
      const coord_t span = dense ? 12 : 6;
      Path t;
      do {
        t.clear();
        for (int v = 0; v < 3; ++v)
          t.push_back({(ox + rng.integer(0, span)) * 250000, (oy + rng.integer(0, span)) * 250000});
      } while (signed_area2(t) == 0);
      if (signed_area2(t) < 0) t = reversed(t);
      tris.push_back(t);
    }
    std::set<std::pair<int, int>> got;
    for (const std::string& s : contour_problems(tris, 1u << 30)) {
      int i = 0, j = 0;
      if (std::sscanf(s.c_str(), "contours %d and %d touch or cross", &i, &j) == 2) got.insert({i, j});
      EXPECT_EQ(s.find("itself"), std::string::npos) << s;  // a triangle cannot
    }
    ASSERT_EQ(got, touching_pairs(tris)) << "set " << set;
  }
}

}  // namespace
}  // namespace cloudrp
