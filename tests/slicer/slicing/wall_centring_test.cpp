// centre_walls (slicer/slicing/wall_centring.h): each wall to its minimax place against
// the scanned surface over the slab's height — checked against exact geometry.
#include "slicer/slicing/wall_centring.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {


CloudPoints to_cloud(const std::vector<Eigen::Vector3d>& v) {
  CloudPoints c(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return c;
}

CloudPoints sphere_cloud(double R, int rings, int per_ring) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < per_ring; ++j) {
      const double b = -std::numbers::pi / 2 + std::numbers::pi * (i + 0.5) / rings, a = 2 * std::numbers::pi * (j + 0.5 * (i % 2)) / per_ring;
      v.emplace_back(R * std::cos(b) * std::cos(a), R * std::cos(b) * std::sin(a), R * std::sin(b));
    }
  return to_cloud(v);
}

// The centring's parameters (mm): max_move, reach, height_step, spacing, simplify_tol.
WallCentringParams centring(double max_move, double reach, double height_step, double spacing, double simplify) {
  WallCentringParams wp;
  wp.max_move = max_move;
  wp.reach = reach;
  wp.height_step = height_step;
  wp.spacing = spacing;
  wp.simplify_tol = simplify;
  return wp;
}

Paths circle(double r, int n) {
  Path p;
  for (int i = 0; i < n; ++i) p.push_back(to_point(r * std::cos(2 * std::numbers::pi * i / n), r * std::sin(2 * std::numbers::pi * i / n)));
  return {p};
}

// The worst distance from the wall of `region` over [z0, z1] to the sphere of radius R
// about the origin, sampled densely along the loops (edges included) and in height.
double worst_wall_distance(const Paths& region, double z0, double z1, double R) {
  double w = 0;
  for (const Path& p : region)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d a(to_mm(p[i].x), to_mm(p[i].y));
      const Eigen::Vector2d b(to_mm(p[(i + 1) % p.size()].x), to_mm(p[(i + 1) % p.size()].y));
      for (int s = 0; s < 8; ++s) {
        const Eigen::Vector2d q = a + (b - a) * (s / 8.0);
        for (int k = 0; k <= 40; ++k) {
          const double z = z0 + (z1 - z0) * k / 40.0;
          w = std::max(w, std::fabs(std::sqrt(q.squaredNorm() + z * z) - R));
        }
      }
    }
  return w;
}

TEST(CentreWalls, ASphereSlabsWallMovesToTheMinimaxRadius) {
  // The slab the issue names for the thesis sphere (R 2, ε 0.08): tops 0.988 and 1.345
  // above its bottom, i.e. z from -1.012 to -0.655 about its centre. Its wall at the
  // mid-height crossing (r 1.818) misses ε at the bottom edge; the minimax radius is
  // where the bottom and top edges lie equally far from the sphere.
  const double R = 2.0, z0 = -1.012, z1 = -0.655, zm = 0.5 * (z0 + z1);
  const CloudPoints pts = sphere_cloud(R, 200, 400);
  const ScanSurface scan(pts);
  const Paths start = circle(std::sqrt(R * R - zm * zm), 120);
  // Exact minimax: sqrt(r² + z0²) − R = R − sqrt(r² + z1²).
  double lo = 1.7, hi = 1.9;
  for (int i = 0; i < 100; ++i) {
    const double r = 0.5 * (lo + hi);
    (std::sqrt(r * r + z0 * z0) - R > R - std::sqrt(r * r + z1 * z1) ? hi : lo) = r;
  }
  const double best = std::sqrt(lo * lo + z0 * z0) - R;
  const Paths moved = centre_walls(start, z0, z1, scan, centring(0.04, 0.24, 0.04, 0.08, 0.005));
  ASSERT_EQ(moved.size(), 1u);
  const double before = worst_wall_distance(start, z0, z1, R), after = worst_wall_distance(moved, z0, z1, R);
  EXPECT_GT(before, 0.08);
  EXPECT_LT(after, 0.08);
  // Within a few µm of the exact optimum (the planes are tangent-plane approximations of
  // the sphere, and the loop is a polygon simplified to 5 µm).
  EXPECT_NEAR(after, best, 0.004) << "before " << before << " optimum " << best;
}

TEST(CentreWalls, AWallSidewaysOfAGentleSlopeMovesOntoIt) {
  // A cone 20° from level (z = (R0 − r) tan 20°), its wall 0.2 mm outside the slab's
  // mid-height crossing: 0.2 sin 20° = 0.068 mm too far at mid-height. The planes'
  // normals have a horizontal part sin 20° = 0.34, so the limit on the distance's change
  // (max_move 0.075) allows 0.22 mm sideways; the best wall of a 0.05 mm slab there lies
  // (t/2) cos 20° = 0.023 mm from the cone at its edges.
  const double R0 = 3.0, alpha = 20.0 * std::numbers::pi / 180.0, z0 = 0.35, z1 = 0.40;
  std::vector<Eigen::Vector3d> v;
  for (double r = 1.0; r <= 3.0; r += 0.02) {
    const int n = static_cast<int>(2 * std::numbers::pi * r / 0.02);
    for (int j = 0; j < n; ++j) {
      const double a = 2 * std::numbers::pi * j / n;
      v.emplace_back(r * std::cos(a), r * std::sin(a), (R0 - r) * std::tan(alpha));
    }
  }
  const ScanSurface scan(to_cloud(v));
  const double rm = R0 - 0.5 * (z0 + z1) / std::tan(alpha);
  const Paths start = circle(rm + 0.2, 200);
  auto worst = [&](const Paths& region) {  // exact distance to the cone's side
    double w = 0;
    for (const Point2& q : region[0])
      for (int k = 0; k <= 20; ++k) {
        const double r = std::hypot(to_mm(q.x), to_mm(q.y)), z = z0 + (z1 - z0) * k / 20.0;
        w = std::max(w, std::fabs((r - R0) * std::sin(alpha) + z * std::cos(alpha)));
      }
    return w;
  };
  const Paths moved = centre_walls(start, z0, z1, scan, centring(0.075, 0.45, 0.025, 0.15, 0.002));
  ASSERT_EQ(moved.size(), 1u);
  const double best = 0.5 * (z1 - z0) * std::cos(alpha);
  EXPECT_GT(worst(start), 0.085);
  EXPECT_NEAR(worst(moved), best, 0.003) << "before " << worst(start);
}

TEST(CentreWalls, AWallOnAVerticalCylinderStaysWhereItIs) {
  std::vector<Eigen::Vector3d> v;
  const double r = 1.5;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 300; ++j)
      v.emplace_back(r * std::cos(2 * std::numbers::pi * j / 300), r * std::sin(2 * std::numbers::pi * j / 300), 0.02 * i);
  const CloudPoints pts = to_cloud(v);
  const ScanSurface scan(pts);
  const Paths start = circle(r, 200);
  WallCentringParams wp;
  wp.max_move = 0.05;
  wp.reach = 0.3;
  wp.simplify_tol = 0.002;
  const Paths moved = centre_walls(start, 0.3, 0.7, scan, wp);
  ASSERT_EQ(moved.size(), 1u);
  for (const Point2& q : moved[0]) EXPECT_NEAR(std::hypot(to_mm(q.x), to_mm(q.y)), r, 0.003);
}

TEST(CentreWalls, ALoopOverAHorizontalFaceIsLeftToTheCaps) {
  // Points on the plane z = 0.5 only: a wall cannot stand for them (caps do), so no
  // vertex moves, whatever the plane's distance says.
  std::vector<Eigen::Vector3d> v;
  for (int i = -60; i <= 60; ++i)
    for (int j = -60; j <= 60; ++j) v.emplace_back(0.05 * i, 0.05 * j, 0.5);
  const CloudPoints pts = to_cloud(v);
  const ScanSurface scan(pts);
  const Paths start = circle(1.0, 64);
  WallCentringParams wp;
  wp.simplify_tol = 0;
  wp.spacing = 10;  // no vertices added
  const Paths moved = centre_walls(start, 0.45, 0.55, scan, wp);
  ASSERT_EQ(moved.size(), 1u);
  ASSERT_EQ(moved[0].size(), start[0].size());
  std::vector<Point2> a = start[0], b = moved[0];
  auto less = [](const Point2& p, const Point2& q) { return p.x != q.x ? p.x < q.x : p.y < q.y; };
  std::sort(a.begin(), a.end(), less);
  std::sort(b.begin(), b.end(), less);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace cloudrp
