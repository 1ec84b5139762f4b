// LoopWalk (slicer/ansas/loop_walk.h) on its own: one walk from one initial point over
// real shapes with noise (deterministic seeds). Each test checks, independently of the
// code under test (brute-force point-to-segment distances): the walk ends closed with one
// edge per vertex, every point it assigned to an edge lies within accept_distance of that
// edge and is removed from the grid, every data point of the shape lies within eps of
// the loop, and the loop has the shape's size. An open arc still ends closed (counted as
// an open chain closed); a cluster of a few points is not a loop.
#include "slicer/ansas/loop_walk.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "slicer/ansas/chain_labels.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp::ansas {
namespace {

using test::Rng;  // splitmix64: the same numbers on every platform

double seg_dist(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((q - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (q - a - t * ab).norm();
}

double loop_distance(const Vec2& q, const std::vector<Vec2>& v) {
  double best = 1e300;
  for (std::size_t j = 0; j < v.size(); ++j) best = std::min(best, seg_dist(q, v[j], v[(j + 1) % v.size()]));
  return best;
}

double area(const std::vector<Vec2>& v) {
  double a2 = 0;
  for (std::size_t j = 0; j < v.size(); ++j) {
    const Vec2& a = v[j];
    const Vec2& b = v[(j + 1) % v.size()];
    a2 += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * std::fabs(a2);
}

// Points every `sp` mm along the polyline (closed: back to its first vertex), with noise
// uniform in [-w, w] in x and y.
std::vector<Vec2> sample(const std::vector<Vec2>& poly, bool closed, double sp, double w,
                         std::uint64_t seed) {
  Rng rng{seed};
  std::vector<Vec2> p;
  const std::size_t edges = closed ? poly.size() : poly.size() - 1;
  for (std::size_t k = 0; k < edges; ++k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % poly.size()];
    const double len = (b - a).norm();
    for (double s = 0; s < len; s += sp) p.push_back(a + (s / len) * (b - a) + Vec2(rng.sym(w), rng.sym(w)));
  }
  return p;
}

std::vector<Vec2> arc(double r, double from_deg, double to_deg, int m) {
  std::vector<Vec2> v;
  for (int i = 0; i <= m; ++i) {
    const double a = (from_deg + (to_deg - from_deg) * i / m) * std::numbers::pi / 180.0;
    v.push_back(r * Vec2(std::cos(a), std::sin(a)));
  }
  return v;
}

// One walk, set up the way ansas_contours.cpp sets up each of its walks.
struct Walk {
  std::vector<Vec2> pts;
  AnsasResolved p;
  PointGrid grid;
  std::vector<int> chain;
  AnsasStats stats;
  SearchCounters search;
  RemainingSet c;  // the walk keeps a reference to it
  LoopWalk walk;

  Walk(std::vector<Vec2> q, double eps, std::size_t start)
      : pts(std::move(q)),
        p(resolve_ansas_params(pts, eps, 0.0, {})),
        grid(pts, 1.5 * p.initial_radius),
        chain(chain_labels(pts, p.link_distance)),
        c{pts, grid, chain, chain[start]},
        walk(c, grid, p, stats, search) {
    walk.run(pts[start]);
  }

  // Every assigned point within accept_distance of its own edge and off the grid; returns
  // how many points the edges hold.
  std::size_t check_edges() const {
    const auto& v = walk.vertices();
    const auto& e = walk.edges();
    EXPECT_EQ(e.size(), v.size()) << "a closed walk has one edge per vertex";
    std::size_t n = 0;
    for (std::size_t j = 0; j < e.size() && j < v.size(); ++j) {
      for (int i : e[j]) {
        const Vec2& q = pts[static_cast<std::size_t>(i)];
        EXPECT_LE(seg_dist(q, v[j], v[(j + 1) % v.size()]), p.accept_distance + 1e-12)
            << "point " << i << " on edge " << j;
        EXPECT_TRUE(grid.removed(i)) << "point " << i << " assigned but still live";
        ++n;
      }
    }
    return n;
  }
  double worst_distance() const {
    double worst = 0;
    for (const Vec2& q : pts) worst = std::max(worst, loop_distance(q, walk.vertices()));
    return worst;
  }
};

TEST(LoopWalk, ACircleRingIsWalkedIntoOneClosedLoopWithinEps) {
  const double eps = 0.05, r = 2.0;
  Walk w(sample(arc(r, 0, 360, 720), true, 0.004, 0.01, 1), eps, 0);
  ASSERT_TRUE(w.walk.is_loop());
  w.walk.sweep_covered();
  const std::size_t assigned = w.check_edges();
  EXPECT_GE(assigned, w.pts.size() * 95 / 100);
  EXPECT_LE(w.worst_distance(), eps);
  // Not a polygon cutting corners off the circle: its area is the circle's within the
  // band eps either side.
  const double a = area(w.walk.vertices());
  EXPECT_GT(a, std::numbers::pi * (r - eps) * (r - eps));
  EXPECT_LT(a, std::numbers::pi * (r + eps) * (r + eps));
  EXPECT_EQ(w.stats.open_chains_closed, 0);
  EXPECT_GT(w.stats.segments, 0);
}

TEST(LoopWalk, ASquareRingGetsItsFourCornersWithinEps) {
  const double eps = 0.05, h = 2.0;
  const std::vector<Vec2> sq = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  Walk w(sample(sq, true, 0.004, 0.01, 2), eps, 17);
  ASSERT_TRUE(w.walk.is_loop());
  w.walk.sweep_covered();
  w.check_edges();
  EXPECT_LE(w.worst_distance(), eps);
  // Every vertex lies on the square's boundary (within eps), and every corner of the
  // square has a vertex near it: the corners are kept, not rounded off.
  const auto& v = w.walk.vertices();
  for (const Vec2& q : v) EXPECT_LE(loop_distance(q, sq), eps) << q.transpose();
  for (const Vec2& c : sq) {
    double nearest = 1e300;
    for (const Vec2& q : v) nearest = std::min(nearest, (q - c).norm());
    EXPECT_LE(nearest, 2 * eps) << "corner " << c.transpose();
  }
  EXPECT_NEAR(area(v), 4 * h * h, 4 * 2 * h * eps);
}

TEST(LoopWalk, AnOpenArcEndsClosedAndCoversTheArc) {
  const double eps = 0.05, r = 2.0;
  Walk w(sample(arc(r, 0, 180, 360), false, 0.004, 0.01, 3), eps, 250);
  // The walk always ends closed: having run out of points at both ends, it closes
  // straight across, and counts it.
  ASSERT_FALSE(w.walk.vertices().empty());
  EXPECT_EQ(w.walk.edges().size(), w.walk.vertices().size());
  EXPECT_GE(w.stats.open_chains_closed, 1);
  w.walk.sweep_covered();
  w.check_edges();
  EXPECT_LE(w.worst_distance(), eps);
  // The vertices follow the arc: none strays off it by more than eps.
  for (const Vec2& q : w.walk.vertices()) EXPECT_NEAR(q.norm(), r, eps) << q.transpose();
}

TEST(LoopWalk, AFewClusteredPointsAreNotALoop) {
  Rng rng{4};
  std::vector<Vec2> pts;
  for (int i = 0; i < 12; ++i) pts.push_back(Vec2(rng.sym(0.01), rng.sym(0.01)));
  // Walk over the cluster with the parameters of a real ring (a cluster alone would
  // resolve to parameters of its own size).
  std::vector<Vec2> with_ring = sample(arc(2.0, 0, 360, 720), true, 0.004, 0.01, 5);
  const std::size_t start = with_ring.size();
  with_ring.insert(with_ring.end(), pts.begin(), pts.end());
  Walk w(with_ring, 0.05, start);
  EXPECT_FALSE(w.walk.is_loop());
  // It never took a point of the ring (another chain).
  for (std::size_t i = 0; i < start; ++i) EXPECT_FALSE(w.grid.removed(static_cast<int>(i))) << i;
}

}  // namespace
}  // namespace cloudrp::ansas
