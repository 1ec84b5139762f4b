// ScanSurface (slicer/error/scan_surface.h): the local-plane model against exact
// distances — a noisy plane, a sphere, a box edge (point distance, never an
// underestimate), and the boundary of an open patch.
#include "slicer/error/scan_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::kPi;
using test::Rng;

CloudPoints grid_plane(double half, double step, double noise, Rng& rng) {
  std::vector<Eigen::Vector3d> v;
  for (double x = -half; x <= half; x += step)
    for (double y = -half; y <= half; y += step) v.emplace_back(x, y, rng.sym(noise));
  CloudPoints c(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return c;
}

TEST(ScanSurface, NoisyPlaneDistanceIsTheHeight) {
  Rng rng(3);
  const CloudPoints pts = grid_plane(2.0, 0.05, 0.01, rng);
  const ScanSurface s(pts);
  for (int i = 0; i < 200; ++i) {
    const double x = rng.sym(1.5), y = rng.sym(1.5), z = rng.sym(0.2);
    // The plane averages 16 points of uniform noise ±0.01: within a few µm of |z|.
    EXPECT_NEAR(s.distance({x, y, z}), std::fabs(z), 0.006) << x << " " << y << " " << z;
    EXPECT_FALSE(s.sample({x, y, z}).unscanned);
  }
}

TEST(ScanSurface, SphereDistanceIsRadial) {
  std::vector<Eigen::Vector3d> v;
  const double R = 2.0;
  for (int i = 0; i < 120; ++i)
    for (int j = 0; j < 240; ++j) {
      const double b = -kPi / 2 + kPi * (i + 0.5) / 120, a = 2 * kPi * j / 240;
      v.emplace_back(R * std::cos(b) * std::cos(a), R * std::cos(b) * std::sin(a), R * std::sin(b));
    }
  CloudPoints pts(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) pts.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  const ScanSurface s(pts);
  Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d d(rng.sym(1), rng.sym(1), rng.sym(1));
    if (d.norm() < 0.1) continue;
    d.normalize();
    const double r = R + rng.sym(0.1);
    EXPECT_NEAR(s.distance(r * d), std::fabs(r - R), 0.005);
  }
}

TEST(ScanSurface, AtASharpEdgeThePointDistanceIsUsed) {
  // Two faces of a box meeting at the x axis: z = 0 for y >= 0, y = 0 for z <= 0.
  std::vector<Eigen::Vector3d> v;
  for (double x = -1; x <= 1; x += 0.05)
    for (double t = 0; t <= 1; t += 0.05) {
      v.emplace_back(x, t, 0.0);
      if (t > 0) v.emplace_back(x, 0.0, -t);
    }
  CloudPoints pts(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) pts.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  const ScanSurface s(pts);
  // Off the edge, outside the solid: the true distance is the distance to the edge.
  for (double d : {0.05, 0.1, 0.3}) {
    const Eigen::Vector3d q(0.0, -d / std::sqrt(2.0), d / std::sqrt(2.0));
    EXPECT_GE(s.distance(q), d - 1e-9);      // never less than the truth
    EXPECT_LE(s.distance(q), d + 0.05);      // more by at most the spacing
  }
}

TEST(ScanSurface, BeyondTheBoundaryOfAnOpenPatchIsUnscanned) {
  Rng rng(7);
  const CloudPoints pts = grid_plane(1.0, 0.05, 0.0, rng);  // the square [-1, 1]²
  const ScanSurface s(pts);
  EXPECT_TRUE(s.sample({1.5, 0.0, 0.0}).unscanned);     // in the plane, past the edge
  EXPECT_TRUE(s.sample({0.0, -1.4, 0.2}).unscanned);
  EXPECT_FALSE(s.sample({0.0, 0.0, 0.5}).unscanned);    // above the middle: measured
  EXPECT_NEAR(s.distance({0.0, 0.0, 0.5}), 0.5, 1e-9);
  EXPECT_FALSE(s.sample({0.9, 0.0, 0.01}).unscanned);   // near the edge, over the patch
}

}  // namespace
}  // namespace cloudrp
