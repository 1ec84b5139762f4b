#include "slicer/was/wavelet_curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "core/coord.h"
#include "slicer/was/nearest_point.h"
#include "slicer/was/resample_loop.h"
#include "slicer/was/segment_grid.h"

namespace cloudrp {
namespace {

using Index = Eigen::Index;

// ---- independent measures (brute force) -------------------------------------------------
double brute_distance(const Eigen::Vector2d& p, const Eigen::MatrixX2d& poly) {
  double best = std::numeric_limits<double>::infinity();
  const Index n = poly.rows();
  for (Index e = 0; e < n; ++e) {  // plain scalars, written independently of segment_grid
    const double ax = poly(e, 0), ay = poly(e, 1);
    const double bx = poly((e + 1) % n, 0) - ax, by = poly((e + 1) % n, 1) - ay;
    const double px = p.x() - ax, py = p.y() - ay, l2 = bx * bx + by * by;
    const double t = l2 > 0 ? std::clamp((px * bx + py * by) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::sqrt((px - t * bx) * (px - t * bx) + (py - t * by) * (py - t * by)));
  }
  return best;
}

double brute_max_distance(const Eigen::MatrixX2d& data, const Eigen::MatrixX2d& poly) {
  double worst = 0.0;
  for (Index i = 0; i < data.rows(); ++i) worst = std::max(worst, brute_distance(data.row(i).transpose(), poly));
  return worst;
}

bool intersects(Point2 a, Point2 b, Point2 c, Point2 d) {
  const auto on = [](Point2 p, Point2 q, Point2 r) {
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
  };
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

std::vector<std::pair<Index, Index>> brute_crossings(const Eigen::MatrixX2d& poly) {
  std::vector<std::pair<Index, Index>> out;
  const Index n = poly.rows();
  std::vector<Point2> q;
  for (Index i = 0; i < n; ++i) q.push_back(to_point(poly(i, 0), poly(i, 1)));
  const auto P = [&](Index i) { return q[static_cast<std::size_t>(i % n)]; };
  for (Index a = 0; a < n; ++a)
    for (Index b = a + 2; b < n; ++b) {
      if (a == 0 && b == n - 1) continue;
      if (intersects(P(a), P(a + 1), P(b), P(b + 1))) out.emplace_back(a, b);
    }
  return out;
}

// ---- shapes -----------------------------------------------------------------------------
struct Loop {
  Eigen::MatrixX2d sorted, data;
};

// A closed polyline: the point at arc length s and the (left) unit normal there.
struct Polyline {
  std::vector<Eigen::Vector2d> v;
  std::vector<double> cum;  // cum[i]: arc length at vertex i; cum.back(): the perimeter
  void measure() {
    cum.assign(1, 0.0);
    for (std::size_t i = 0; i < v.size(); ++i) cum.push_back(cum.back() + (v[(i + 1) % v.size()] - v[i]).norm());
  }
  double length() const { return cum.back(); }
  std::pair<Eigen::Vector2d, Eigen::Vector2d> at(double s) const {
    const double L = length();
    s = std::fmod(std::fmod(s, L) + L, L);
    const std::size_t i = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin()) - 1, v.size() - 1);
    const Eigen::Vector2d a = v[i], b = v[(i + 1) % v.size()];
    const Eigen::Vector2d t = (b - a).normalized();
    return {a + (s - cum[i]) * t, Eigen::Vector2d(-t.y(), t.x())};
  }
};

// Sorted medial points every `spacing` (starting at `phase`) with noise ±medial_noise along
// the normal; data: `count` points uniform in arc length with a normal offset uniform in
// ±half_band.
Loop polyline_loop(Polyline shape, double spacing, double phase, double medial_noise,
                   Index count, double half_band, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s01(0.0, 1.0);
  shape.measure();
  const double L = shape.length();
  const Index ns = static_cast<Index>(std::floor(L / spacing));
  Loop loop;
  loop.sorted.resize(ns, 2);
  for (Index i = 0; i < ns; ++i) {
    const auto [p, nrm] = shape.at(phase + static_cast<double>(i) * L / static_cast<double>(ns));
    loop.sorted.row(i) = (p + medial_noise * u(rng) * nrm).transpose();
  }
  loop.data.resize(count, 2);
  for (Index i = 0; i < count; ++i) {
    const auto [p, nrm] = shape.at(s01(rng) * L);
    loop.data.row(i) = (p + half_band * u(rng) * nrm).transpose();
  }
  return loop;
}

Loop circle_loop(double radius, Index ns, Index nd, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s01(0.0, 1.0);
  Loop loop;
  loop.sorted.resize(ns, 2);
  for (Index i = 0; i < ns; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(ns), r = radius + noise * u(rng);
    loop.sorted.row(i) << r * std::cos(t), r * std::sin(t);
  }
  loop.data.resize(nd, 2);
  for (Index i = 0; i < nd; ++i) {
    const double t = 2 * std::numbers::pi * s01(rng), r = radius + noise * u(rng);
    loop.data.row(i) << r * std::cos(t), r * std::sin(t);
  }
  return loop;
}

Polyline star(int tips, double outer, double inner) {
  Polyline p;
  for (int k = 0; k < 2 * tips; ++k) {
    const double a = std::numbers::pi / 2 + std::numbers::pi * k / tips, r = k % 2 ? inner : outer;
    p.v.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return p;
}

// The checks every real shape must pass; returns the result for shape-specific checks.
WaveletCurve check_shape(const char* name, const Loop& loop, double tol) {
  const WaveletCurve wc = wavelet_curve(loop.sorted, loop.data, tol);
  const double worst = brute_max_distance(loop.data, wc.polygon);
  EXPECT_LE(worst, tol) << name << ": a data point is beyond ε";
  EXPECT_NEAR(wc.stats.max_distance, worst, 1e-12) << name;
  EXPECT_EQ(wc.stats.points_outside, 0) << name;
  EXPECT_TRUE(brute_crossings(wc.polygon).empty()) << name << ": polygon not simple";
  EXPECT_EQ(wc.stats.crossings, 0) << name;
  EXPECT_EQ(wc.stats.vertices, wc.polygon.rows());
  Index extracted = 0;
  for (const Index k : wc.stats.extracted_per_level) extracted += k;
  EXPECT_EQ(extracted, wc.stats.extracted_vertices) << name;
  // Orientation follows the input.
  Path in, outp;
  for (Index i = 0; i < loop.sorted.rows(); ++i) in.push_back(to_point(loop.sorted(i, 0), loop.sorted(i, 1)));
  for (Index i = 0; i < wc.polygon.rows(); ++i) outp.push_back(to_point(wc.polygon(i, 0), wc.polygon(i, 1)));
  EXPECT_EQ(is_hole(in), is_hole(outp)) << name;
  std::string levels;
  for (const Index k : wc.stats.extracted_per_level) levels.append(1, ' ').append(std::to_string(k));
  std::printf("[ %-12s] #S=%ld #D=%ld  r=%d J=%d  extracted/level:%s  lifts=%ld (+%ld vertices) "
              "rounds=%d  simplified=%ld  vertices=%ld  max dist=%.4f (ε=%.3f)\n",
              name, static_cast<long>(wc.stats.sorted_points), static_cast<long>(wc.stats.data_points),
              wc.stats.coarsest_level, wc.stats.finest_level, levels.c_str(), static_cast<long>(wc.stats.lifts),
              static_cast<long>(wc.stats.vertices_added), wc.stats.refinement_rounds,
              static_cast<long>(wc.stats.simplified_away), static_cast<long>(wc.stats.vertices), worst, tol);
  std::string property(name);
  property.append("_vertices");
  ::testing::Test::RecordProperty(property, static_cast<int>(wc.stats.vertices));
  return wc;
}

// ---- helpers' own checks -----------------------------------------------------------------
TEST(SegmentGrid, NearestAndWithinMatchBruteForce) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (const Index n : {1, 2, 3, 17, 300}) {
    Eigen::MatrixX2d poly(n, 2);
    for (Index i = 0; i < n; ++i) {
      const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
      poly.row(i) << (2 + 0.5 * std::sin(7 * t)) * std::cos(t), (2 + 0.5 * std::sin(7 * t)) * std::sin(t);
    }
    const SegmentGrid grid(poly, true);
    for (int q = 0; q < 500; ++q) {
      const Eigen::Vector2d p(u(rng), u(rng));
      const double brute = brute_distance(p, poly);
      const SegmentGrid::Nearest hit = grid.nearest(p);
      ASSERT_NEAR(hit.distance, brute, 1e-12) << "n=" << n;
      ASSERT_NEAR(grid.edge_distance(hit.edge, p), brute, 1e-12);
      const double radius = brute + 0.3;
      std::vector<Index> expect;
      for (Index e = 0; e < grid.edge_count(); ++e)
        if (grid.edge_distance(e, p) <= radius) expect.push_back(e);
      ASSERT_EQ(grid.edges_within(p, radius), expect);
    }
  }
  const SegmentGrid empty(Eigen::MatrixX2d(0, 2), true);
  EXPECT_EQ(empty.nearest(Eigen::Vector2d(1, 1)).edge, -1);
}

TEST(SegmentGrid, CrossingsMatchBruteForce) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (const Index n : {4, 12, 80}) {
    Eigen::MatrixX2d poly(n, 2);
    for (Index i = 0; i < n; ++i) poly.row(i) << u(rng), u(rng);
    EXPECT_EQ(SegmentGrid(poly, true).crossings(), brute_crossings(poly)) << "n=" << n;
  }
  Eigen::MatrixX2d square(4, 2);
  square << 0, 0, 1, 0, 1, 1, 0, 1;
  EXPECT_TRUE(SegmentGrid(square, true).crossings().empty());
  Eigen::MatrixX2d bowtie(4, 2);
  bowtie << 0, 0, 1, 1, 1, 0, 0, 1;
  EXPECT_EQ(SegmentGrid(bowtie, true).crossings().size(), 1u);
}

TEST(NearestPoint, MatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixX2d pts(500, 2);
  for (Index i = 0; i < pts.rows(); ++i) pts.row(i) << u(rng), u(rng);
  const NearestPoint index(pts);
  for (int q = 0; q < 1000; ++q) {
    const Eigen::Vector2d p(2 * u(rng), 2 * u(rng));
    Index best = 0;
    (pts.rowwise() - p.transpose()).rowwise().norm().minCoeff(&best);
    const NearestPoint::Hit hit = index.nearest(p);
    ASSERT_NEAR(hit.distance, (pts.row(best).transpose() - p).norm(), 1e-14);
  }
  EXPECT_EQ(NearestPoint(Eigen::MatrixX2d(0, 2)).nearest(Eigen::Vector2d(0, 0)).index, -1);
}

TEST(ResampleLoop, KeepsEveryVertexAndClosesTheLoop) {
  Eigen::MatrixX2d square(4, 2);
  square << 0, 0, 4, 0, 4, 1, 0, 1;
  const Eigen::MatrixX2d r = resample_closed_loop(square, 19);  // 18 intervals on perimeter 10
  ASSERT_EQ(r.rows(), 19);
  EXPECT_EQ(r.row(0), square.row(0));
  EXPECT_EQ(r.row(18), square.row(0));
  for (Index v = 0; v < 4; ++v) {
    bool found = false;
    for (Index i = 0; i < r.rows(); ++i) found |= r.row(i) == square.row(v);
    EXPECT_TRUE(found) << "vertex " << v << " lost";
  }
  double longest = 0, shortest = 1e9;
  for (Index i = 0; i + 1 < r.rows(); ++i) {
    const double l = (r.row(i + 1) - r.row(i)).norm();
    longest = std::max(longest, l), shortest = std::min(shortest, l);
  }
  EXPECT_LE(longest, 10.0 / 18.0 * 1.5);  // as even as the kept corners allow
  EXPECT_GE(shortest, 10.0 / 18.0 / 1.5);
  // Fewer samples than vertices: uniform arc length, still closed.
  const Eigen::MatrixX2d u = resample_closed_loop(square, 3);
  EXPECT_EQ(u.row(0), u.row(2));
  EXPECT_NEAR((u.row(1) - Eigen::RowVector2d(4, 1)).norm(), 0.0, 1e-12);  // half way round
}

// ---- the wavelet curve on real shapes ------------------------------------------------------
TEST(WaveletCurve, NoisyCircleIsWithinToleranceWithFewVertices) {
  const Loop loop = circle_loop(2.0, 600, 6000, 0.01, 11);
  const WaveletCurve wc = check_shape("circle", loop, 0.05);
  EXPECT_LT(wc.stats.vertices, loop.sorted.rows() / 8) << "not concise";
  EXPECT_GE(wc.stats.vertices, 16);  // a 2-mm circle needs ~20 edges at ε = 0.05
}

TEST(WaveletCurve, SquareKeepsItsSharpCorners) {
  const double tol = 0.05;
  Polyline sq;
  sq.v = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  const Loop loop = polyline_loop(sq, 0.02, 0.013, 0.1 * tol, 8000, 0.3 * tol, 21);
  const WaveletCurve wc = check_shape("square", loop, tol);
  for (const auto& c : sq.v) EXPECT_LE(brute_distance(c, wc.polygon), tol) << "corner " << c.transpose();
  EXPECT_LT(wc.stats.vertices, loop.sorted.rows() / 10);
}

TEST(WaveletCurve, LShapeKeepsConvexAndConcaveCorners) {
  const double tol = 0.05;
  Polyline l;
  l.v = {{0, 0}, {4, 0}, {4, 1.5}, {1.5, 1.5}, {1.5, 4}, {0, 4}};
  const Loop loop = polyline_loop(l, 0.02, 0.007, 0.1 * tol, 8000, 0.3 * tol, 31);
  const WaveletCurve wc = check_shape("L-shape", loop, tol);
  for (const auto& c : l.v) EXPECT_LE(brute_distance(c, wc.polygon), tol) << "corner " << c.transpose();
  EXPECT_LT(wc.stats.vertices, loop.sorted.rows() / 10);
}

TEST(WaveletCurve, StarKeepsItsFiveTips) {
  const double tol = 0.05;
  const Polyline s = star(5, 2.0, 0.8);
  const Loop loop = polyline_loop(s, 0.015, 0.004, 0.1 * tol, 8000, 0.3 * tol, 41);
  const WaveletCurve wc = check_shape("star", loop, tol);
  for (const auto& c : s.v) EXPECT_LE(brute_distance(c, wc.polygon), tol) << "tip/notch " << c.transpose();
  EXPECT_LT(wc.stats.vertices, loop.sorted.rows() / 5);
}

TEST(WaveletCurve, LoopOfTenPoints) {
  const Loop loop = circle_loop(1.0, 10, 400, 0.005, 51);
  // The data lie on the circle, the 10 points are its inscribed decagon: ε must cover the
  // sagitta 1 - cos(18°) ≈ 0.049 plus the noise.
  const WaveletCurve wc = check_shape("10 points", loop, 0.07);
  EXPECT_LE(wc.stats.vertices, 10);
  EXPECT_GE(wc.stats.vertices, 8);
}

TEST(WaveletCurve, BandOfWidthPoint8EpsilonAroundAFlower) {
  const double tol = 0.05;
  Polyline flower;
  for (int k = 0; k < 2000; ++k) {
    const double t = 2 * std::numbers::pi * k / 2000, r = 2.0 + 0.4 * std::cos(5 * t);
    flower.v.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  // Medial points in the middle of the band (no noise), data spread over ±0.4 ε.
  const Loop loop = polyline_loop(flower, 0.01, 0.0, 0.0, 12000, 0.4 * tol, 61);
  const WaveletCurve wc = check_shape("band 0.8ε", loop, tol);
  EXPECT_LT(wc.stats.vertices, loop.sorted.rows() / 10);
}

TEST(WaveletCurve, WiderFinishingStaysWithinToleranceWithFewerVertices) {
  // collinear_fraction = 1: any vertex within ε of its chord may go, still only while every
  // data point stays within ε and no crossing appears. It removes the zigzag that the
  // coefficients' ringing leaves beside sharp corners.
  const double tol = 0.05;
  Polyline sq, l;
  sq.v = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  l.v = {{0, 0}, {4, 0}, {4, 1.5}, {1.5, 1.5}, {1.5, 4}, {0, 4}};
  const Polyline st = star(5, 2.0, 0.8);
  const std::pair<const char*, Loop> cases[] = {
      {"circle", circle_loop(2.0, 600, 6000, 0.01, 11)},
      {"square", polyline_loop(sq, 0.02, 0.013, 0.1 * tol, 8000, 0.3 * tol, 21)},
      {"L-shape", polyline_loop(l, 0.02, 0.007, 0.1 * tol, 8000, 0.3 * tol, 31)},
      {"star", polyline_loop(st, 0.015, 0.004, 0.1 * tol, 8000, 0.3 * tol, 41)}};
  WaveletCurveParams wide;
  wide.collinear_fraction = 1.0;
  for (const auto& [name, loop] : cases) {
    const WaveletCurve narrow = wavelet_curve(loop.sorted, loop.data, tol);
    const WaveletCurve wc = wavelet_curve(loop.sorted, loop.data, tol, wide);
    std::printf("[ finishing  ] %-8s vertices: collinear_fraction 0.1 -> %ld, 1.0 -> %ld (max dist %.4f)\n", name,
                static_cast<long>(narrow.stats.vertices), static_cast<long>(wc.stats.vertices), wc.stats.max_distance);
    EXPECT_LE(brute_max_distance(loop.data, wc.polygon), tol) << name;
    EXPECT_TRUE(brute_crossings(wc.polygon).empty()) << name;
    EXPECT_LT(wc.stats.vertices, narrow.stats.vertices) << name;
  }
}

TEST(WaveletCurve, ClockwiseLoopStaysClockwise) {
  Loop loop = circle_loop(2.0, 300, 2000, 0.01, 71);
  loop.sorted = loop.sorted.colwise().reverse().eval();
  check_shape("circle CW", loop, 0.05);
}

TEST(WaveletCurve, VerificationRepairsWhatTheThesisAlgorithmLeaves) {
  // The thesis steps alone (departures 1-4 off), then the same steps with only the
  // verification pass added, on a star with needle-sharp tips in a band 1.7 ε wide (the
  // thesis allows bands up to 2 ε): the thesis steps leave points beyond ε ("divergence")
  // in some of these loops, the verification pass must bring every point within ε.
  const double tol = 0.05;
  WaveletCurveParams thesis;
  thesis.verify = thesis.repair_crossings = false;
  thesis.storable_near_data = thesis.check_fixed_neighbours = false;
  WaveletCurveParams verified = thesis;
  verified.verify = true;
  Index diverged = 0;
  for (unsigned seed = 0; seed < 6; ++seed) {
    const Loop loop = polyline_loop(star(7, 2.0, 0.3), 0.015, 0.0, 0.1 * tol, 8000, 0.85 * tol, 120 + seed);
    const WaveletCurve raw = wavelet_curve(loop.sorted, loop.data, tol, thesis);
    if (raw.stats.points_outside == 0) continue;
    ++diverged;
    const WaveletCurve fix = wavelet_curve(loop.sorted, loop.data, tol, verified);
    std::printf("[ divergence ] seed %u: thesis steps: max dist %.4f, %ld of %ld points beyond ε, %ld "
                "vertices; + verification: max %.4f, %ld lifts, %ld vertices\n",
                seed, raw.stats.max_distance, static_cast<long>(raw.stats.points_outside),
                static_cast<long>(loop.data.rows()), static_cast<long>(raw.stats.vertices),
                fix.stats.max_distance, static_cast<long>(fix.stats.lifts), static_cast<long>(fix.stats.vertices));
    EXPECT_GT(brute_max_distance(loop.data, raw.polygon), tol);  // the divergence is real
    EXPECT_LE(brute_max_distance(loop.data, fix.polygon), tol) << "seed " << seed;
    EXPECT_EQ(fix.stats.points_outside, 0);
  }
  EXPECT_GT(diverged, 0) << "no loop needed the verification pass: the test shows nothing";
}

TEST(WaveletCurve, ResidualIsReportedWhenTheMedialLineIsTooFar) {
  // Data 0.2 mm beside the medial line: no level can bring the polygon within ε = 0.05.
  Loop loop = circle_loop(2.0, 200, 500, 0.0, 91);
  loop.data *= 1.1;
  const WaveletCurve wc = wavelet_curve(loop.sorted, loop.data, 0.05);
  EXPECT_GT(wc.stats.points_outside, 0);
  EXPECT_NEAR(wc.stats.max_distance, brute_max_distance(loop.data, wc.polygon), 1e-12);
  EXPECT_GT(wc.stats.max_distance, 0.15);
}

TEST(WaveletCurve, DegenerateInputDoesNotCrash) {
  const Eigen::MatrixX2d none(0, 2);
  const WaveletCurve empty = wavelet_curve(none, none, 0.05);
  EXPECT_EQ(empty.polygon.rows(), 0);
  Eigen::MatrixX2d data(3, 2);
  data << 0, 0, 1, 0, 0, 1;
  const WaveletCurve nothing = wavelet_curve(none, data, 0.05);
  EXPECT_EQ(nothing.stats.points_outside, 3);
  EXPECT_TRUE(std::isinf(nothing.stats.max_distance));

  Eigen::MatrixX2d one(1, 2);
  one << 1, 2;
  EXPECT_EQ(wavelet_curve(one, none, 0.05).polygon.rows(), 1);

  Eigen::MatrixX2d same = Eigen::MatrixX2d::Constant(50, 2, 3.0);
  const WaveletCurve dot = wavelet_curve(same, none, 0.05);
  EXPECT_EQ(dot.polygon.rows(), 1);
  EXPECT_EQ(dot.stats.max_distance, 0.0);

  Eigen::MatrixX2d line(40, 2);  // a loop that is a line segment there and back
  for (Index i = 0; i < 40; ++i) line.row(i) << (i < 20 ? i : 40 - i) * 0.1, 0.0;
  const WaveletCurve flat = wavelet_curve(line, none, 0.05);
  EXPECT_LE(brute_max_distance(line, flat.polygon), 0.05);

  Eigen::MatrixX2d small(5, 2);  // tiny loop: the points themselves, collinear one dropped
  small << 0, 0, 1, 0, 2, 0, 2, 1, 0, 1;
  const WaveletCurve tiny = wavelet_curve(small, none, 0.05);
  EXPECT_EQ(tiny.polygon.rows(), 4);
  EXPECT_EQ(tiny.stats.finest_level, -1);

  Eigen::MatrixX2d bad = small;
  bad(2, 1) = std::nan("");
  EXPECT_THROW(wavelet_curve(bad, none, 0.05), std::invalid_argument);
  EXPECT_THROW(wavelet_curve(small, none, 0.0), std::invalid_argument);
  EXPECT_THROW(wavelet_curve(small, none, std::nan("")), std::invalid_argument);
}

TEST(WaveletCurve, IsDeterministic) {
  const Loop loop = circle_loop(2.0, 700, 5000, 0.01, 101);
  const WaveletCurve a = wavelet_curve(loop.sorted, loop.data, 0.05);
  const WaveletCurve b = wavelet_curve(loop.sorted, loop.data, 0.05);
  EXPECT_EQ(a.polygon, b.polygon);
}

TEST(WaveletCurve, LoopsInParallelThreadsGiveTheSequentialResults) {
  std::vector<Loop> loops;
  for (unsigned k = 0; k < 4; ++k) loops.push_back(circle_loop(1.0 + k, 200 + 150 * k, 2000, 0.01, 200 + k));
  std::vector<Eigen::MatrixX2d> parallel(loops.size());
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < loops.size(); ++k)
    threads.emplace_back([&, k] { parallel[k] = wavelet_curve(loops[k].sorted, loops[k].data, 0.05).polygon; });
  for (auto& t : threads) t.join();
  for (std::size_t k = 0; k < loops.size(); ++k)
    EXPECT_EQ(parallel[k], wavelet_curve(loops[k].sorted, loops[k].data, 0.05).polygon) << "loop " << k;
}

TEST(WaveletCurve, RepeatedFirstPointIsDropped) {
  Loop loop = circle_loop(2.0, 300, 2000, 0.01, 111);
  Eigen::MatrixX2d closed(loop.sorted.rows() + 1, 2);
  closed << loop.sorted, loop.sorted.row(0);
  EXPECT_EQ(wavelet_curve(closed, loop.data, 0.05).polygon, wavelet_curve(loop.sorted, loop.data, 0.05).polygon);
}

}  // namespace
}  // namespace cloudrp
