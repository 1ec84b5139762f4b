// RegionIndex (slicer/geometry/region_index.h) against brute force: the distance to every
// edge, and exact even-odd point-in-polygon on integer (nm) query points, on real shapes —
// squares, circles, nested loops, disjoint loops, slivers — with queries on and near edges
// and vertices and far outside.
#include "slicer/geometry/region_index.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <numbers>
#include <string>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::bf_boundary_distance;
using test::bf_contains_exact;
using test::circle_path;
using test::mm_of;
using test::on_boundary;
using test::rect_path;
using test::Rng;
using test::square_path;
using V2 = Eigen::Vector2d;

constexpr double kTol = 1e-9;  // mm

// Query points for a shape: uniform over its box grown by `pad`, on the vertices, on the
// edges, 1 nm .. 1 um to either side of the edges, and a few far away. All on the nm grid
// so that the exact predicate is the reference.
std::vector<Point2> queries(const Paths& loops, Rng& rng, int n_uniform, double pad) {
  coord_t lox = loops[0][0].x, hix = lox, loy = loops[0][0].y, hiy = loy;
  for (const Path& p : loops)
    for (const Point2& v : p) {
      lox = std::min(lox, v.x), hix = std::max(hix, v.x);
      loy = std::min(loy, v.y), hiy = std::max(hiy, v.y);
    }
  const coord_t padn = to_coord(pad);
  std::vector<Point2> q;
  for (int i = 0; i < n_uniform; ++i)
    q.push_back({rng.integer(lox - padn, hix + padn), rng.integer(loy - padn, hiy + padn)});
  for (const Path& p : loops)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Point2 a = p[i], b = p[(i + 1) % p.size()];
      q.push_back(a);
      // a point on the edge (exact when the step divides), and offsets across it
      const double t = rng.uniform();
      const V2 m = mm_of(a) + t * (mm_of(b) - mm_of(a));
      V2 nrm(-(mm_of(b) - mm_of(a)).y(), (mm_of(b) - mm_of(a)).x());
      if (nrm.norm() > 0) nrm.normalize();
      q.push_back({(a.x + b.x) / 2, (a.y + b.y) / 2});
      for (double off : {1e-6, 3e-6, 1e-4, 1e-3}) {
        const V2 u = m + off * nrm, w = m - off * nrm;
        q.push_back(to_point(u.x(), u.y()));
        q.push_back(to_point(w.x(), w.y()));
      }
      // next to the vertex, in all four axis directions
      for (coord_t d : {coord_t{1}, coord_t{1000}})
        for (const Point2 o : {Point2{d, 0}, Point2{-d, 0}, Point2{0, d}, Point2{0, -d}})
          q.push_back({a.x + o.x, a.y + o.y});
    }
  for (double far : {1e3, 5e4})
    for (int k = 0; k < 4; ++k) {
      const double ang = 2 * std::numbers::pi * k / 4 + 0.1;
      q.push_back({(lox + hix) / 2 + to_coord(far * std::cos(ang)),
                   (loy + hiy) / 2 + to_coord(far * std::sin(ang))});
    }
  return q;
}

struct Mismatches {
  int contains = 0, distance = 0, cutoff = 0;
  std::string first;  // the first few, for the message
};

// Every query of one shape against brute force, with the automatic cell and given cells.
Mismatches check_shape(const Paths& loops, const std::vector<Point2>& qs, double cell_mm, Rng& rng) {
  const RegionIndex idx(loops, cell_mm);
  Mismatches m;
  auto note = [&](int& counter, const std::string& what) {
    if (counter++ < 6) m.first += what + "; ";
  };
  for (const Point2& qi : qs) {
    const V2 q = mm_of(qi);
    auto where = [&] { return fmt::format("({:.9f}, {:.9f}) cell {}", q.x(), q.y(), cell_mm); };
    const double want = bf_boundary_distance(loops, q);
    const double got = idx.boundary_distance(q);
    if (!(std::fabs(got - want) <= kTol)) note(m.distance, "distance at " + where());
    // With a cutoff: the distance when within it, +inf otherwise (margin for the tie).
    for (double cutoff : {0.0, 1e-6, 0.01, 0.3, 2.0, rng.range(0.0, 5.0)}) {
      const double c = idx.boundary_distance(q, cutoff);
      if (want <= cutoff - kTol) {
        if (!(std::fabs(c - want) <= kTol)) note(m.cutoff, fmt::format("cutoff {} at {}", cutoff, where()));
      } else if (want > cutoff + kTol) {
        if (c != RegionIndex::kInf) note(m.cutoff, fmt::format("cutoff {} at {}", cutoff, where()));
      }
    }
    if (!on_boundary(loops, qi) && idx.contains(q) != bf_contains_exact(loops, qi))
      note(m.contains, "contains at " + where());
  }
  return m;
}

void expect_matches(const Paths& loops, std::uint64_t seed, const char* name,
                    std::vector<double> cells = {0.0}) {
  Rng rng{seed};
  const std::vector<Point2> qs = queries(loops, rng, 1500, 3.0);
  for (double cell : cells) {
    const Mismatches m = check_shape(loops, qs, cell, rng);
    EXPECT_EQ(m.distance, 0) << name << ": first " << m.first;
    EXPECT_EQ(m.cutoff, 0) << name << ": first " << m.first;
    EXPECT_EQ(m.contains, 0) << name << ": first " << m.first;
  }
}

TEST(RegionIndex, EmptyRegionIsNowhereAndInfinitelyFar) {
  const RegionIndex idx(Paths{});
  EXPECT_TRUE(idx.empty());
  EXPECT_FALSE(idx.contains({0, 0}));
  EXPECT_EQ(idx.boundary_distance({0, 0}), RegionIndex::kInf);
  EXPECT_EQ(idx.boundary_distance({0, 0}, 1e9), RegionIndex::kInf);
}

TEST(RegionIndex, CircleMatchesBruteForce) {
  expect_matches({circle_path(0.37, -1.21, 8.0, 96)}, 11, "circle", {0.0, 0.1, 40.0});
}

TEST(RegionIndex, TurnedSquareMatchesBruteForce) {
  expect_matches({square_path(3.1, 2.2, 5.0, 0.3)}, 12, "turned square", {0.0, 0.7, 25.0});
}

TEST(RegionIndex, SquareWithOffCentreOriginMatchesBruteForce) {
  // An axis-aligned square whose corners do not fall on cell centres (the test below has
  // the case where one does).
  expect_matches({rect_path(0.123457, -2.718281, 10.123457, 7.281719)}, 13, "square", {0.7, 3.3});
}

TEST(RegionIndex, AxisAlignedSquareWithTheAutomaticCell) {
  // The automatic cell of a lone square of side s is 2s, and the grid origin is the lower
  // left corner minus one cell, so the centre of cell (1, 1) is exactly the upper right
  // corner (s, s): contains() must not depend on where the centre lies.
  const Paths sq{rect_path(0, 0, 10, 10)};
  const RegionIndex idx(sq);
  EXPECT_FALSE(idx.contains({15, 5}));
  EXPECT_FALSE(idx.contains({5, 15}));
  EXPECT_FALSE(idx.contains({19, 19}));
  EXPECT_TRUE(idx.contains({5, 5}));
  expect_matches(sq, 14, "square [0,10]^2");
}

TEST(RegionIndex, NestedOuterHoleIslandMatchesBruteForce) {
  // Phases keep the circles' vertices off round coordinates (the test below has them on).
  const Paths nest{circle_path(0, 0, 10, 80, true, 0.013), circle_path(0.5, 0, 6, 64, false, 0.021),
                   rect_path(-1.5, -2.05, 2.5, 1.95)};
  expect_matches(nest, 15, "outer/hole/island", {0.0, 0.4, 3.0});
}

TEST(RegionIndex, QueryInLineWithATangentVertex) {
  // Outer circle r 10, hole r 6 about (0.5, 0) with its rightmost vertex at (6.5, 0).
  // With 3 mm cells the grid origin is (-13, -13), so a column of cell centres runs along
  // x = 6.5: the vertical segment from the centre (6.5, 0.5) down to (6.5, -0.001) touches
  // the hole at that vertex, where the boundary turns back: both edges meeting there count,
  // or neither, never one.
  const Paths nest{circle_path(0, 0, 10, 80), circle_path(0.5, 0, 6, 64, false)};
  const RegionIndex idx(nest, 3.0);
  const Point2 q = to_point(6.5, -0.001);
  ASSERT_TRUE(bf_contains_exact(nest, q));  // inside the outer loop, outside the hole
  EXPECT_TRUE(idx.contains(mm_of(q)));
  EXPECT_TRUE(idx.contains({-5.5, -0.001}));
}

TEST(RegionIndex, SeveralDisjointLoopsMatchBruteForce) {
  Paths loops;
  Rng rng{16};
  for (int i = 0; i < 6; ++i) {
    const double cx = 25.0 * i + rng.sym(1), cy = rng.sym(10);
    loops.push_back(i % 2 ? circle_path(cx, cy, rng.range(1, 8), 40 + i, true, rng.uniform())
                          : square_path(cx, cy, rng.range(1, 8), rng.uniform()));
  }
  expect_matches(loops, 17, "disjoint loops", {0.0, 1.3});
}

TEST(RegionIndex, VeryThinSliversMatchBruteForce) {
  // A 10 mm needle 2 um wide at its base, and a rectangle 10 mm by 1 um.
  const Paths needle{Path{to_point(0, 0), to_point(10, 0.000001), to_point(0, 0.000002)}};
  expect_matches(needle, 18, "needle", {0.0, 0.05});
  const Paths strip{rect_path(-5.0000003, 1.0000004, 5.0000007, 1.0000014)};
  expect_matches(strip, 19, "strip", {0.0, 0.5});
}

TEST(RegionIndex, FarQueriesFindTheExactDistance) {
  const Paths sq{square_path(0, 0, 1.0, 0.2)};
  const RegionIndex idx(sq);
  for (const V2& q : {V2(1e5, 0), V2(-3e4, 7e4), V2(0, -9.99e5)}) {
    EXPECT_NEAR(idx.boundary_distance(q), bf_boundary_distance(sq, q), 1e-6) << q.transpose();
    EXPECT_FALSE(idx.contains(q));
    EXPECT_EQ(idx.boundary_distance(q, 10.0), RegionIndex::kInf);
  }
}

}  // namespace
}  // namespace cloudrp
