// PointGrid (slicer/geometry/point_grid.h) against brute force: nearest, any_within,
// for_each_within and for_each_any on random, clustered and dense point sets, with queries
// far outside the grid, radius 0, duplicate points and removed points.
#include "slicer/geometry/point_grid.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::Rng;
using V2 = Eigen::Vector2d;

// The reference: every live (or any) point with |p - q|² <= r², evaluated for every point
// (dx² + dy², the same rounding as Eigen's squaredNorm, in plain doubles so that the scan
// stays fast in unoptimised sanitizer builds).
struct Brute {
  const std::vector<V2>& pts;
  const std::vector<char>& alive;

  double d2(std::size_t i, const V2& q) const {
    const double dx = pts[i].x() - q.x(), dy = pts[i].y() - q.y();
    return dx * dx + dy * dy;
  }

  std::vector<int> within(const V2& q, double r, bool any) const {
    std::vector<int> out;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if ((any || alive[i]) && d2(i, q) <= r * r) out.push_back(static_cast<int>(i));
    return out;
  }
  int nearest(const V2& q, double r, double& best2) const {
    int best = -1;
    best2 = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double e = d2(i, q);
      if (alive[i] && e <= r * r && e < best2) {  // strict: the lowest index wins ties
        best2 = e;
        best = static_cast<int>(i);
      }
    }
    return best;
  }
};

// All four queries at q with radius r against the brute force; returns the number of
// disagreements (and records the first in `what`).
int compare(const PointGrid& grid, const Brute& bf, const V2& q, double r, std::string& what) {
  int bad = 0;
  auto fail = [&](const char* m) {
    if (bad++ == 0)
      what = fmt::format("{} at ({:.6f}, {:.6f}) r {}", m, q.x(), q.y(), r);
  };
  double want_d2 = 0, got_d2 = 0;
  const int want = bf.nearest(q, r, want_d2);
  const int got = grid.nearest(q, r, &got_d2);
  if (got != want) fail("nearest index");
  if (got_d2 != want_d2) fail("nearest dist2");
  const std::vector<int> live = bf.within(q, r, false), all = bf.within(q, r, true);
  if (grid.any_within(q, r) != !live.empty()) fail("any_within");
  std::vector<int> seen;
  grid.for_each_within(q, r, [&](int i) { seen.push_back(i); });
  std::sort(seen.begin(), seen.end());
  if (seen != live) fail("for_each_within");
  seen.clear();
  grid.for_each_any(q, r, [&](int i) { seen.push_back(i); });
  std::sort(seen.begin(), seen.end());
  if (seen != all) fail("for_each_any");
  return bad;
}

// Random queries over the set's box grown by 3 box sizes, some far outside, at radii from
// 0 to beyond the whole set, removing points as it goes.
void run(const std::vector<V2>& pts, double cell, std::uint64_t seed, int rounds) {
  Rng rng{seed};
  PointGrid grid(pts, cell);
  std::vector<char> alive(pts.size(), 1);
  const Brute bf{pts, alive};
  V2 lo = pts[0], hi = pts[0];
  for (const V2& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const V2 ext = (hi - lo).cwiseMax(V2(1e-3, 1e-3));
  int bad = 0;
  std::string first;
  for (int round = 0; round < rounds; ++round) {
    V2 q;
    switch (round % 4) {
      case 0: q = pts[rng.index(pts.size())]; break;  // on a point (radius 0 must find it)
      case 1: q = lo + V2(rng.uniform() * ext.x(), rng.uniform() * ext.y()); break;
      case 2: q = lo - 3 * ext + V2(rng.uniform() * 7 * ext.x(), rng.uniform() * 7 * ext.y()); break;
      default: q = lo + V2(rng.sym(1e4), rng.sym(1e4)); break;  // far outside
    }
    const double diag = ext.norm();
    for (double r : {0.0, 1e-9, rng.uniform() * cell, rng.uniform() * 3 * cell, rng.uniform() * diag,
                     (q - lo).norm() + diag, 2e4}) {
      std::string what;
      if (compare(grid, bf, q, r, what) && bad++ == 0) first = what;
    }
    if (round % 3 == 0) {  // remove a point (twice: idempotent) or an already removed one
      const std::size_t i = rng.index(pts.size());
      grid.remove(static_cast<int>(i));
      grid.remove(static_cast<int>(i));
      alive[i] = 0;
    }
  }
  EXPECT_EQ(bad, 0) << "first: " << first;
  EXPECT_EQ(grid.live(), static_cast<std::size_t>(std::count(alive.begin(), alive.end(), 1)));
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(grid.removed(static_cast<int>(i)), !alive[i]) << i;
}

TEST(PointGrid, UniformPointsMatchBruteForce) {
  Rng rng{1};
  std::vector<V2> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back(V2(rng.range(-5, 15), rng.range(2, 8)));
  run(pts, 0.4, 2, 150);
}

TEST(PointGrid, ClusteredPointsWithDuplicatesMatchBruteForce) {
  // Gaussian clusters of very different spread, every tenth point duplicated exactly.
  Rng rng{3};
  std::vector<V2> pts;
  for (int c = 0; c < 6; ++c) {
    const V2 centre(rng.range(-50, 50), rng.range(-50, 50));
    const double spread = std::pow(10.0, rng.range(-3, 0.5));
    for (int i = 0; i < 300; ++i) {
      pts.push_back(centre + spread * V2(rng.normal(), rng.normal()));
      if (i % 10 == 0) pts.push_back(pts.back());
    }
  }
  run(pts, 0.5, 4, 150);
}

TEST(PointGrid, DenseClusterThatRefinesTheCellMatchesBruteForce) {
  // 3000 points within 0.02 mm plus a sparse scatter, with a 1 mm cell: ~3000 points per
  // occupied cell, so the grid refines its cell.
  Rng rng{5};
  std::vector<V2> pts;
  for (int i = 0; i < 3000; ++i) pts.push_back(V2(3 + rng.sym(0.01), 4 + rng.sym(0.01)));
  for (int i = 0; i < 40; ++i) pts.push_back(V2(rng.range(0, 10), rng.range(0, 10)));
  run(pts, 1.0, 6, 120);
}

TEST(PointGrid, RadiusZeroFindsExactlyTheCoincidentPoints) {
  const std::vector<V2> pts{{1, 1}, {2, 2}, {1, 1}, {1, 1 + 1e-12}, {1, 1}};
  PointGrid grid(pts, 0.5);
  std::vector<int> seen;
  grid.for_each_within({1, 1}, 0.0, [&](int i) { seen.push_back(i); });
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<int>{0, 2, 4}));
  double d2 = -1;
  EXPECT_EQ(grid.nearest({1, 1}, 0.0, &d2), 0);  // lowest index among the duplicates
  EXPECT_EQ(d2, 0.0);
  grid.remove(0);
  EXPECT_EQ(grid.nearest({1, 1}, 0.0), 2);
  grid.remove(2);
  grid.remove(4);
  EXPECT_EQ(grid.nearest({1, 1}, 0.0, &d2), -1);
  EXPECT_EQ(d2, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(grid.any_within({1, 1}, 0.0));
  EXPECT_TRUE(grid.any_within({1, 1}, 2e-12));
  EXPECT_EQ(grid.live(), 2u);
  seen.clear();
  grid.for_each_any({1, 1}, 0.0, [&](int i) { seen.push_back(i); });
  EXPECT_EQ(seen.size(), 3u);  // removed points are still there for for_each_any
}

TEST(PointGrid, EmptyAndSinglePointGrids) {
  const std::vector<V2> none;
  const PointGrid empty(none, 1.0);
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_EQ(empty.nearest({0, 0}, 1e3), -1);
  EXPECT_FALSE(empty.any_within({0, 0}, 1e3));
  int calls = 0;
  empty.for_each_within({0, 0}, 1e3, [&](int) { ++calls; });
  empty.for_each_any({0, 0}, 1e3, [&](int) { ++calls; });
  EXPECT_EQ(calls, 0);

  const std::vector<V2> one{{7, -3}};
  const PointGrid g(one, 0.1);
  double d2 = 0;
  EXPECT_EQ(g.nearest({7 + 3e3, -3 + 4e3}, 5000.0, &d2), 0);  // 5 km away, just within
  EXPECT_NEAR(d2, 25e6, 1e-6);
  EXPECT_EQ(g.nearest({7 + 3e3, -3 + 4e3}, 4999.0), -1);
  EXPECT_TRUE(g.any_within({7 - 3e3, -3 - 4e3}, 5000.0 + 1e-9));
}

TEST(PointGrid, NearestWithAnUnboundedRadiusFindsTheNearestPoint) {
  const std::vector<V2> pts{{0, 0}, {1, 0}, {5, 5}};
  const PointGrid grid(pts, 0.01);
  EXPECT_EQ(grid.nearest({4, 4}, std::numeric_limits<double>::infinity()), 2);
  EXPECT_EQ(grid.nearest({0.9, 0}, 1e12), 1);
}

}  // namespace
}  // namespace cloudrp
