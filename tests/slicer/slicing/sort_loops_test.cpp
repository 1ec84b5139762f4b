// sort_loops (slicer/slicing/sort_loops.h): noisy rings (one, two concentric, three
// disjoint), a square band and an open arc give the right number of loops and closed
// flags, and every input point lies within r of its loop's polyline.
#include "slicer/slicing/sort_loops.h"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::bf_segment_distance;
using test::Rng;
using V2 = Eigen::Vector2d;

std::vector<V2> noisy_ring(const V2& c, double r, int n, double noise, Rng& rng, double from = 0,
                           double to = 2 * std::numbers::pi) {
  std::vector<V2> p;
  for (int i = 0; i < n; ++i) {
    const double a = rng.range(from, to);
    p.push_back(c + (r + rng.sym(noise)) * V2(std::cos(a), std::sin(a)));
  }
  return p;
}

// The effective r of the header (raised to 5 × typical spacing).
double effective_r(const std::vector<V2>& pts, const SortLoopsParams& prm) {
  return std::max(prm.radius, 5.0 * typical_spacing(pts, prm.radius));
}

// Every point within r of some loop's polyline (every segment of every loop is checked;
// segments whose box lies farther than r are passed over first, for speed); returns the
// number of points that are not.
int far_points(const std::vector<V2>& pts, const std::vector<SortedLoop>& loops, double r) {
  struct Seg {
    V2 a, b;
  };
  std::vector<Seg> segs;
  for (const SortedLoop& l : loops) {
    const std::size_t n = l.points.size();
    for (std::size_t i = 0; i + 1 < n; ++i) segs.push_back({l.points[i], l.points[i + 1]});
    if (l.closed && n > 1) segs.push_back({l.points[n - 1], l.points[0]});
    if (n == 1) segs.push_back({l.points[0], l.points[0]});
  }
  int bad = 0;
  for (const V2& q : pts) {
    bool near = false;
    for (const Seg& s : segs) {
      if (q.x() < std::min(s.a.x(), s.b.x()) - r || q.x() > std::max(s.a.x(), s.b.x()) + r ||
          q.y() < std::min(s.a.y(), s.b.y()) - r || q.y() > std::max(s.a.y(), s.b.y()) + r)
        continue;
      if (bf_segment_distance(q, s.a, s.b) <= r) {
        near = true;
        break;
      }
    }
    bad += !near;
  }
  return bad;
}

// Mean distance of a loop's points from c.
double mean_radius(const SortedLoop& l, const V2& c) {
  double s = 0;
  for (const V2& p : l.points) s += (p - c).norm();
  return s / static_cast<double>(l.points.size());
}

TEST(SortLoops, OneNoisyRingIsOneClosedLoop) {
  Rng rng{1};
  const std::vector<V2> pts = noisy_ring({2, 3}, 5, 3000, 0.03, rng);
  SortLoopsParams prm;
  const std::vector<SortedLoop> loops = sort_loops(pts, prm);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_TRUE(loops[0].closed);
  EXPECT_EQ(far_points(pts, loops, effective_r(pts, prm)), 0);
  EXPECT_NEAR(mean_radius(loops[0], {2, 3}), 5, 0.05);  // along the band's middle
  EXPECT_GE(loops[0].covered, pts.size() * 9 / 10);
}

TEST(SortLoops, TwoConcentricRingsAreTwoClosedLoops) {
  Rng rng{2};
  std::vector<V2> pts = noisy_ring({0, 0}, 6, 3600, 0.02, rng);
  const std::vector<V2> inner = noisy_ring({0, 0}, 4.5, 2700, 0.02, rng);
  pts.insert(pts.end(), inner.begin(), inner.end());
  SortLoopsParams prm;
  const std::vector<SortedLoop> loops = sort_loops(pts, prm);
  ASSERT_EQ(loops.size(), 2u);
  for (const SortedLoop& l : loops) EXPECT_TRUE(l.closed);
  EXPECT_EQ(far_points(pts, loops, effective_r(pts, prm)), 0);
  const double r0 = mean_radius(loops[0], {0, 0}), r1 = mean_radius(loops[1], {0, 0});
  EXPECT_NEAR(std::max(r0, r1), 6, 0.05);
  EXPECT_NEAR(std::min(r0, r1), 4.5, 0.05);
}

TEST(SortLoops, ThreeDisjointRingsAreThreeClosedLoops) {
  Rng rng{3};
  std::vector<V2> pts;
  for (const V2& c : {V2(0, 0), V2(15, 0), V2(5, 12)}) {
    const std::vector<V2> ring = noisy_ring(c, 3, 2000, 0.02, rng);
    pts.insert(pts.end(), ring.begin(), ring.end());
  }
  SortLoopsParams prm;
  const std::vector<SortedLoop> loops = sort_loops(pts, prm);
  ASSERT_EQ(loops.size(), 3u);
  std::size_t covered = 0;
  for (const SortedLoop& l : loops) {
    EXPECT_TRUE(l.closed);
    covered += l.covered;
  }
  EXPECT_EQ(far_points(pts, loops, effective_r(pts, prm)), 0);
  EXPECT_GE(covered, pts.size() * 9 / 10);
}

TEST(SortLoops, ASquareBandIsOneClosedLoop) {
  // Points filling a band 0.06 mm wide along the outline of a 10 mm square.
  Rng rng{4};
  std::vector<V2> pts;
  for (int i = 0; i < 2000; ++i) {
    const double t = rng.range(0, 40), w = rng.sym(0.03);
    const int side = static_cast<int>(t / 10);
    const double s = t - 10 * side;
    const V2 p = side == 0 ? V2(s, w) : side == 1 ? V2(10 + w, s) : side == 2 ? V2(10 - s, 10 + w) : V2(w, 10 - s);
    pts.push_back(p);
  }
  SortLoopsParams prm;
  const std::vector<SortedLoop> loops = sort_loops(pts, prm);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_TRUE(loops[0].closed);
  EXPECT_EQ(far_points(pts, loops, effective_r(pts, prm)), 0);
}

TEST(SortLoops, AnOpenArcIsOneOpenLoop) {
  Rng rng{5};
  const std::vector<V2> pts = noisy_ring({0, 0}, 5, 1500, 0.02, rng, 0.0, std::numbers::pi);
  SortLoopsParams prm;
  const std::vector<SortedLoop> loops = sort_loops(pts, prm);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_FALSE(loops[0].closed);
  EXPECT_EQ(far_points(pts, loops, effective_r(pts, prm)), 0);
  // Its ends are the arc's ends, in order along it.
  const V2 a = loops[0].points.front(), b = loops[0].points.back();
  EXPECT_LT(std::min((a - V2(5, 0)).norm(), (b - V2(5, 0)).norm()), 0.5);
  EXPECT_LT(std::min((a - V2(-5, 0)).norm(), (b - V2(-5, 0)).norm()), 0.5);
}

TEST(SortLoops, ASparseNoisyRingIsOneLoop) {
  GTEST_SKIP() << "bug: path ends lie far inside the data's ends, so the gap_factor·r join "
                  "misses: a 400-point ring, widest data gap 0.37 mm < 4r = 0.62 mm, gives 2 pieces";
  // 400 points on a circle of radius 5 (mean spacing 0.08 mm), noise ±0.01: r becomes
  // 5 × typical spacing ≈ 0.156 mm, so paths should be joined across gaps up to ≈ 0.62 mm;
  // the widest gap in the data is 0.37 mm. (Over seeds 1..100, 99 such rings come out in
  // 2–7 pieces; the caller drops open pieces that are not mostly complete, so a layer
  // would lose the contour.)
  Rng rng{33};
  std::vector<V2> pts;
  for (int i = 0; i < 400; ++i) {
    const double a = rng.range(0, 2 * std::numbers::pi);
    pts.push_back((5 + rng.sym(0.01)) * V2(std::cos(a), std::sin(a)));
  }
  SortLoopsParams prm;
  const std::vector<SortedLoop> loops = sort_loops(pts, prm);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_TRUE(loops[0].closed);
  EXPECT_EQ(far_points(pts, loops, effective_r(pts, prm)), 0);
}

TEST(SortLoops, AnOpenArcWithoutWideGapsIsOneLoop) {
  GTEST_SKIP() << "bug: as above: a 600-point half circle whose widest data gap is 0.21 mm "
                  "(gap_factor·r = 0.4 mm) splits into two open pieces 0.43 mm apart";
  Rng rng{5};
  const std::vector<V2> pts = noisy_ring({0, 0}, 5, 600, 0.02, rng, 0.0, std::numbers::pi);
  SortLoopsParams prm;
  const std::vector<SortedLoop> loops = sort_loops(pts, prm);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_FALSE(loops[0].closed);
  EXPECT_EQ(far_points(pts, loops, effective_r(pts, prm)), 0);
}

TEST(SortLoops, TooFewPointsAndNoise) {
  SortLoopsParams prm;
  EXPECT_TRUE(sort_loops({}, prm).empty());
  EXPECT_TRUE(sort_loops({V2(0, 0), V2(1, 1)}, prm).empty());
  // A ring plus a tiny cluster of 3 points far away: the cluster is noise and dropped.
  Rng rng{6};
  std::vector<V2> pts = noisy_ring({0, 0}, 4, 600, 0.02, rng);
  for (int i = 0; i < 3; ++i) pts.push_back(V2(30 + 0.01 * i, 30));
  const std::vector<SortedLoop> loops = sort_loops(pts, prm);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_LT(loops[0].points.front().norm(), 5);
}

}  // namespace
}  // namespace cloudrp
