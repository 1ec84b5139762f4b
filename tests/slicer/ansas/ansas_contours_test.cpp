// ANSAS contour construction on real shapes with noise (deterministic seeds). Every test
// checks, independently of the code under test: every data point within eps of the loops
// (brute-force point-to-segment distance), the loop count, and that the loops are simple
// and mutually disjoint (brute-force segment intersection of every pair of edges).
#include "slicer/ansas/ansas_contours.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp::ansas {
namespace {

using V2 = Eigen::Vector2d;
using Loops = std::vector<std::vector<V2>>;
using test::Rng;  // splitmix64: the same numbers on every platform

// n points along a closed polygon (or a fine polygon approximating a curve), stratified
// in arc length as a scanner samples (one point per cell of length L/n, jittered), with
// the thesis's noise: tau uniform in [-xy, xy] added to x and to y, plus a uniform normal
// offset in [-normal, normal] (a band of that half-width).
std::vector<V2> sample_closed(const std::vector<V2>& poly, int n, double xy, double normal,
                              Rng& rng) {
  std::vector<double> cum{0.0};
  for (std::size_t i = 0; i < poly.size(); ++i)
    cum.push_back(cum.back() + (poly[(i + 1) % poly.size()] - poly[i]).norm());
  const double total = cum.back();
  std::vector<V2> out;
  std::size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double s = (k + rng.uniform()) / n * total;
    while (seg + 1 < poly.size() && cum[seg + 1] < s) ++seg;
    const V2 a = poly[seg], b = poly[(seg + 1) % poly.size()];
    const V2 t = (b - a).normalized();
    const V2 nrm(-t.y(), t.x());
    const V2 p = a + (s - cum[seg]) * t + rng.sym(normal) * nrm + V2(rng.sym(xy), rng.sym(xy));
    out.push_back(p);
  }
  return out;
}

std::vector<V2> circle_poly(const V2& c, double r, int m = 2048) {
  std::vector<V2> p;
  for (int i = 0; i < m; ++i) {
    const double a = 2.0 * std::numbers::pi * i / m;
    p.push_back(c + r * V2(std::cos(a), std::sin(a)));
  }
  return p;
}

std::vector<V2> rotated(std::vector<V2> p, double deg) {
  const double a = deg * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
  for (auto& q : p) q = V2(c * q.x() - s * q.y(), s * q.x() + c * q.y());
  return p;
}

double seg_dist(const V2& q, const V2& a, const V2& b) {
  const V2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((q - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (q - a - t * ab).norm();
}

double distance_to_loops(const V2& q, const Loops& loops) {
  double best = 1e300;
  for (const auto& l : loops)
    for (std::size_t j = 0; j < l.size(); ++j)
      best = std::min(best, seg_dist(q, l[j], l[(j + 1) % l.size()]));
  return best;
}

double worst_distance(const std::vector<V2>& pts, const Loops& loops) {
  double worst = 0.0;
  for (const auto& q : pts) worst = std::max(worst, distance_to_loops(q, loops));
  return worst;
}

double cross(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }

bool proper_or_touching(const V2& a, const V2& b, const V2& c, const V2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
      d4 != 0)
    return true;
  auto on = [](const V2& p, const V2& q, const V2& r) {  // r on [p, q], given collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  return (d1 == 0 && on(a, b, c)) || (d2 == 0 && on(a, b, d)) || (d3 == 0 && on(c, d, a)) ||
         (d4 == 0 && on(c, d, b));
}

// Number of intersecting pairs of edges that should not meet: non-adjacent edges of a loop,
// adjacent edges folding back onto each other, and any edges of two different loops.
int crossings(const Loops& loops) {
  int bad = 0;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto& p = loops[l];
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      const V2 a = p[i], b = p[(i + 1) % n], c = p[(i + 2) % n];
      if (n >= 3 && (b - a).normalized().dot((c - b).normalized()) < -0.99999) ++bad;
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j == n - 1) continue;  // adjacent through the closing vertex
        if (proper_or_touching(a, b, p[j], p[(j + 1) % n])) ++bad;
      }
    }
    for (std::size_t m = l + 1; m < loops.size(); ++m) {
      const auto& q = loops[m];
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < q.size(); ++j)
          if (proper_or_touching(p[i], p[(i + 1) % n], q[j], q[(j + 1) % q.size()])) ++bad;
    }
  }
  return bad;
}

// One line: loops, vertex counts, statistics, resolved parameters. (snprintf rather than
// string concatenation: GCC 12 warns falsely on the latter at -O2 -Werror=restrict.)
std::string describe(const AnsasContours& r) {
  std::string s = "vertices";
  char buf[512];
  for (const auto& l : r.loops) {
    std::snprintf(buf, sizeof buf, " %zu", l.size());
    s.append(buf);
  }
  const AnsasStats& t = r.stats;
  std::snprintf(buf, sizeof buf,
                " | segments %d grows %d shrinks %d bisect %d fb-shrink %d fb-split %d "
                "corners %d+%d merged %d inadmissible %d caps %d ip %d rejected %d open %d "
                "unassigned %d | w %.4f R0 %.4f Rmin %.4f nmin %d sp %.4f",
                t.segments, t.radius_grows, t.radius_shrinks, t.bisections, t.fallback_shrinks,
                t.fallback_splits, t.corners, t.corner_merges, t.vertices_merged, t.inadmissible,
                t.iteration_caps,
                t.ip_attempts, t.loops_rejected, t.open_chains_closed, t.points_unassigned,
                r.params.noise_half_width, r.params.initial_radius, r.params.min_radius,
                r.params.min_points, r.params.spacing);
  s.append(buf);
  return s;
}

// The three properties every shape must have.
void expect_tolerance_count_simple(const char* name, const std::vector<V2>& pts, double eps,
                                   const AnsasContours& r, std::size_t loops) {
  const double worst = worst_distance(pts, r.loops);
  std::printf("[ %s ] %s | worst %.4f (eps %.3f)\n", name, describe(r).c_str(), worst, eps);
  EXPECT_EQ(r.loops.size(), loops) << name;
  EXPECT_LE(worst, eps) << name;
  EXPECT_EQ(crossings(r.loops), 0) << name;
  EXPECT_EQ(r.stats.points_unassigned, 0) << name;
  // The per-point claim holds: a point assigned to loop l lies within accept_distance of l.
  ASSERT_EQ(r.point_loop.size(), pts.size());
  int wrong = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int l = r.point_loop[i];
    if (l < 0) continue;
    const Loops one{r.loops[static_cast<std::size_t>(l)]};
    wrong += distance_to_loops(pts[i], one) > r.params.accept_distance;
  }
  EXPECT_EQ(wrong, 0) << name;
}

// Some vertex of the loops within tol of q.
double nearest_vertex(const V2& q, const Loops& loops) {
  double best = 1e300;
  for (const auto& l : loops)
    for (const auto& v : l) best = std::min(best, (v - q).norm());
  return best;
}

TEST(AnsasContours, NoisyCircleRadius2) {
  Rng rng{11};
  const double eps = 0.08;
  const auto pts = sample_closed(circle_poly({0, 0}, 2.0), 3000, 0.01, 0.0, rng);
  const auto r = ansas_contours(pts, eps, 4.0 * std::numbers::pi / 3000);
  expect_tolerance_count_simple("circle r2", pts, eps, r, 1);
  // A circle needs no corner handling and no splitting fallback.
  EXPECT_EQ(r.stats.fallback_splits, 0);
  for (const auto& v : r.loops.at(0)) EXPECT_NEAR(v.norm(), 2.0, eps);
}

TEST(AnsasContours, AxisAlignedSquareKeepsItsCorners) {
  Rng rng{12};
  const double eps = 0.05;
  const std::vector<V2> sq{{0, 0}, {3, 0}, {3, 3}, {0, 3}};
  const auto pts = sample_closed(sq, 3000, 0.01, 0.0, rng);
  const auto r = ansas_contours(pts, eps, 12.0 / 3000);
  expect_tolerance_count_simple("square 3x3", pts, eps, r, 1);
  for (const auto& c : sq) EXPECT_LE(nearest_vertex(c, r.loops), eps) << c.transpose();
}

TEST(AnsasContours, TrihedronSectionWithDefaultParameters) {
  // The thesis's §4.2.3 layer: a triangle inscribed in radius ~1, noise +-0.01, eps 0.05,
  // ~2500 points; ANSAS with fixed bounds zigzagged and self-intersected here (Fig. 4.18).
  Rng rng{13};
  const double eps = 0.05;
  std::vector<V2> tri;
  for (int k = 0; k < 3; ++k) {
    const double a = std::numbers::pi / 2 + 2.0 * std::numbers::pi * k / 3;
    tri.push_back(V2(std::cos(a), std::sin(a)));
  }
  const auto pts = sample_closed(tri, 2510, 0.01, 0.0, rng);
  const auto r = ansas_contours(pts, eps, 0.0);  // everything auto, spacing estimated
  expect_tolerance_count_simple("trihedron", pts, eps, r, 1);
  for (const auto& c : tri) EXPECT_LE(nearest_vertex(c, r.loops), eps) << c.transpose();
}

TEST(AnsasContours, ConcentricCirclesGiveOuterLoopAndHole) {
  // The gap (0.4) is smaller than the neighbourhood diameter on a radius-2 circle.
  Rng rng{14};
  const double eps = 0.08;
  auto pts = sample_closed(circle_poly({0, 0}, 2.0), 3000, 0.01, 0.0, rng);
  const auto inner = sample_closed(circle_poly({0, 0}, 1.6), 2400, 0.01, 0.0, rng);
  pts.insert(pts.end(), inner.begin(), inner.end());
  const auto r = ansas_contours(pts, eps, 4.0 * std::numbers::pi / 3000);
  expect_tolerance_count_simple("concentric", pts, eps, r, 2);
  // No loop jumps between the two: each lies wholly on one circle.
  for (const auto& l : r.loops) {
    const double r0 = l.front().norm() > 1.8 ? 2.0 : 1.6;
    for (const auto& v : l) EXPECT_NEAR(v.norm(), r0, eps);
  }
}

TEST(AnsasContours, ThreeSeparateDisks) {
  Rng rng{15};
  const double eps = 0.05;
  const std::vector<V2> centres{{0, 0}, {2.2, 0}, {1.1, 1.9}};
  std::vector<V2> pts;
  for (const auto& c : centres) {
    const auto p = sample_closed(circle_poly(c, 0.8), 1500, 0.01, 0.0, rng);
    pts.insert(pts.end(), p.begin(), p.end());
  }
  const auto r = ansas_contours(pts, eps, 2.0 * std::numbers::pi * 0.8 / 1500);
  expect_tolerance_count_simple("three disks", pts, eps, r, 3);
  for (const auto& l : r.loops) {
    V2 m = V2::Zero();
    for (const auto& v : l) m += v;
    m /= static_cast<double>(l.size());
    double best = 1e300;
    for (const auto& c : centres) best = std::min(best, (m - c).norm());
    EXPECT_LT(best, 0.1);
  }
}

// A thin band: the outline of a 4 x 0.5 slab, at 0 and 45 degrees. With eq. 2.2 the
// axis-aligned one has rho ~ 0 everywhere; with rho* both behave alike.
AnsasContours thin_band(double deg, std::vector<V2>& pts) {
  Rng rng{16};
  const std::vector<V2> slab{{-2, -0.25}, {2, -0.25}, {2, 0.25}, {-2, 0.25}};
  pts = sample_closed(rotated(slab, deg), 2700, 0.01, 0.0, rng);
  return ansas_contours(pts, 0.05, 9.0 / 2700);
}

TEST(AnsasContours, ThinBandAt45Degrees) {
  std::vector<V2> pts;
  const auto r = thin_band(45.0, pts);
  expect_tolerance_count_simple("band 45deg", pts, 0.05, r, 1);
}

TEST(AnsasContours, ThinBandAlongXAxisBehavesLikeTheRotatedOne) {
  std::vector<V2> pts, pts45;
  const auto r = thin_band(0.0, pts);
  expect_tolerance_count_simple("band 0deg", pts, 0.05, r, 1);
  const auto r45 = thin_band(45.0, pts45);
  ASSERT_EQ(r45.loops.size(), 1u);
  ASSERT_EQ(r.loops.size(), 1u);
  // Rotation invariance of the construction: the same shape needs about as many vertices.
  const double n0 = static_cast<double>(r.loops[0].size());
  const double n45 = static_cast<double>(r45.loops[0].size());
  EXPECT_LE(std::max(n0, n45) / std::min(n0, n45), 1.5) << n0 << " vs " << n45;
}

TEST(AnsasContours, SparseLoopWithSpacingComparableToTolerance) {
  Rng rng{17};
  const double eps = 0.08;
  const int n = static_cast<int>(2.0 * std::numbers::pi * 2.0 / eps);  // spacing = eps
  const auto pts = sample_closed(circle_poly({0, 0}, 2.0), n, 0.005, 0.0, rng);
  const auto r = ansas_contours(pts, eps, 2.0 * std::numbers::pi * 2.0 / n);
  expect_tolerance_count_simple("sparse", pts, eps, r, 1);
}

TEST(AnsasContours, DenseNoisyBandOfHalfWidthPoint4Eps) {
  Rng rng{18};
  const double eps = 0.08;
  // An ellipse-like curve (varying curvature) as a band of half-width 0.4 eps.
  std::vector<V2> curve;
  for (int i = 0; i < 2048; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 2048;
    curve.push_back(V2(2.5 * std::cos(a), 1.5 * std::sin(a)));
  }
  const auto pts = sample_closed(curve, 10000, 0.0, 0.4 * eps, rng);
  const auto r = ansas_contours(pts, eps, 0.0);
  expect_tolerance_count_simple("dense band", pts, eps, r, 1);
  EXPECT_NEAR(r.params.noise_half_width, 0.4 * eps, 0.1 * eps);  // the estimate finds it
}

TEST(AnsasContours, IsolatedNoisePointsAreReportedNotLooped) {
  Rng rng{19};
  const double eps = 0.08;
  auto pts = sample_closed(circle_poly({0, 0}, 2.0), 3000, 0.01, 0.0, rng);
  const std::size_t on_curve = pts.size();
  for (int k = 0; k < 25; ++k) pts.push_back(V2(rng.sym(1.4), rng.sym(1.4)));  // inside
  for (int k = 0; k < 6; ++k) pts.push_back(V2(3.0 + rng.uniform(), rng.sym(3.0)));  // outside
  for (int k = 0; k < 60; ++k)  // a straight scratch: linear, but no loop
    pts.push_back(V2(-0.5 + 0.005 * k, 0.3 + rng.sym(0.005)));
  const auto r = ansas_contours(pts, eps, 4.0 * std::numbers::pi / 3000);
  ASSERT_EQ(r.loops.size(), 1u) << describe(r);
  const std::vector<V2> curve_pts(pts.begin(), pts.begin() + static_cast<long>(on_curve));
  EXPECT_LE(worst_distance(curve_pts, r.loops), eps);
  int far = 0;
  for (const auto& q : pts) far += distance_to_loops(q, r.loops) > r.params.accept_distance;
  EXPECT_EQ(r.stats.points_unassigned, far);
  EXPECT_GE(far, 25 + 60);
  std::printf("[ strays ] %s\n", describe(r).c_str());
}

std::vector<V2> trihedron_points(std::uint64_t seed, std::vector<V2>* corners = nullptr) {
  Rng rng{seed};
  std::vector<V2> tri;
  for (int k = 0; k < 3; ++k) {
    const double a = std::numbers::pi / 2 + 2.0 * std::numbers::pi * k / 3;
    tri.push_back(V2(std::cos(a), std::sin(a)));
  }
  if (corners) *corners = tri;
  return sample_closed(tri, 2510, 0.01, 0.0, rng);
}

TEST(AnsasContours, TrihedronOverTenSeeds) {
  for (std::uint64_t seed = 100; seed < 110; ++seed) {
    std::vector<V2> tri;
    const auto pts = trihedron_points(seed, &tri);
    const auto r = ansas_contours(pts, 0.05, 0.0);
    ASSERT_EQ(r.loops.size(), 1u) << seed;
    EXPECT_LE(worst_distance(pts, r.loops), 0.05) << seed;
    EXPECT_EQ(crossings(r.loops), 0) << seed;
    for (const auto& c : tri) EXPECT_LE(nearest_vertex(c, r.loops), 0.05) << seed;
  }
}

TEST(AnsasContours, TrihedronWithTheThesisBoundsAndRadius) {
  // §4.2.3: bounds 0.85 / 0.9, radius 0.05 (Fig. 4.18) and 0.1 (Fig. 4.14) broke the
  // thesis's ANSAS; with the fallbacks and corner rule the fixed bounds work too.
  for (double r0 : {0.05, 0.1}) {
    AnsasParams prm;
    prm.rho_low = 0.85;
    prm.rho_high = 0.9;
    prm.initial_radius = r0;
    const auto pts = trihedron_points(13);
    const auto r = ansas_contours(pts, 0.05, 0.0, prm);
    expect_tolerance_count_simple(r0 < 0.07 ? "trihedron thesis R0.05" : "trihedron thesis R0.1",
                                  pts, 0.05, r, 1);
  }
}

TEST(AnsasContours, StarWithAcuteConvexAndConcaveCorners) {
  Rng rng{30};
  std::vector<V2> star;
  for (int k = 0; k < 10; ++k) {
    const double a = std::numbers::pi / 2 + 2.0 * std::numbers::pi * k / 10;
    star.push_back((k % 2 ? 0.8 : 2.0) * V2(std::cos(a), std::sin(a)));
  }
  const auto pts = sample_closed(star, 6000, 0.01, 0.0, rng);
  const auto r = ansas_contours(pts, 0.05, 0.0);
  expect_tolerance_count_simple("star", pts, 0.05, r, 1);
  for (const auto& c : star) EXPECT_LE(nearest_vertex(c, r.loops), 0.05) << c.transpose();
}

TEST(AnsasContours, SlotNarrowerThanTheNeighbourhoodIsNotBridged) {
  // A 0.3 wide slot 2.5 deep: the circles on one side reach the other side.
  Rng rng{31};
  const std::vector<V2> part{{0, 0}, {3, 0}, {3, 0.6}, {0.5, 0.6}, {0.5, 0.9}, {3, 0.9},
                             {3, 1.5}, {0, 1.5}};
  const auto pts = sample_closed(part, 5000, 0.01, 0.0, rng);
  const auto r = ansas_contours(pts, 0.05, 0.0);
  expect_tolerance_count_simple("slot", pts, 0.05, r, 1);
  for (const auto& c : part) EXPECT_LE(nearest_vertex(c, r.loops), 0.05) << c.transpose();
}

TEST(AnsasContours, DensityDroppingTo15PercentOverHalfTheLoop) {
  Rng rng{32};
  std::vector<V2> pts;
  for (const auto& q : sample_closed(circle_poly({0, 0}, 2.0), 4000, 0.01, 0.0, rng))
    if (q.x() > 0.0 || rng.uniform() < 0.15) pts.push_back(q);
  const auto r = ansas_contours(pts, 0.08, 0.0);
  expect_tolerance_count_simple("non-uniform", pts, 0.08, r, 1);
}

TEST(AnsasContours, ScanGapIsClosedAcrossNotLeftOpen) {
  // A 0.3 long stretch of the loop has no points (occlusion): the walk runs out there.
  Rng rng{33};
  std::vector<V2> pts;
  for (const auto& q : sample_closed(circle_poly({0, 0}, 2.0), 3000, 0.01, 0.0, rng))
    if (!(q.x() > 1.8 && std::fabs(q.y()) < 0.15)) pts.push_back(q);
  const auto r = ansas_contours(pts, 0.08, 0.0);
  expect_tolerance_count_simple("scan gap", pts, 0.08, r, 1);
}

TEST(AnsasContours, SameInputSameOutput) {
  Rng rng{20};
  const auto pts = sample_closed(circle_poly({0, 0}, 2.0), 2000, 0.01, 0.0, rng);
  const auto a = ansas_contours(pts, 0.08, 0.0);
  const auto b = ansas_contours(pts, 0.08, 0.0);
  EXPECT_EQ(a.loops, b.loops);
  EXPECT_EQ(a.point_loop, b.point_loop);
}

TEST(AnsasContours, MatrixInputMatchesVectorInput) {
  Rng rng{21};
  const auto pts = sample_closed(circle_poly({1, 2}, 1.0), 800, 0.01, 0.0, rng);
  Eigen::Matrix<double, Eigen::Dynamic, 2> m(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = pts[i];
  EXPECT_EQ(ansas_contours(m, 0.05, 0.0).loops, ansas_contours(pts, 0.05, 0.0).loops);
}

TEST(AnsasContours, RejectsBadInput) {
  std::vector<V2> pts{{0, 0}, {1, 0}, {std::nan(""), 0}};
  EXPECT_THROW(ansas_contours(pts, 0.05, 0.0), std::invalid_argument);
  pts.pop_back();
  EXPECT_THROW(ansas_contours(pts, 0.0, 0.0), std::invalid_argument);
  AnsasParams p;
  p.rho_low = 0.9;  // rho_high missing
  EXPECT_THROW(ansas_contours(pts, 0.05, 0.0, p), std::invalid_argument);
  EXPECT_TRUE(ansas_contours(std::vector<V2>{}, 0.05, 0.0).loops.empty());
}

}  // namespace
}  // namespace cloudrp::ansas
