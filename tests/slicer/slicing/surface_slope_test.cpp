// surface_slope (slicer/slicing/surface_slope.h): |n_z| of noisy planes at known tilts
// (0°, 30°, 60°, 90°) is cos(tilt) within 0.03; on a sphere the poles read near 1 and the
// equator near 0; points without neighbours read 0.
#include "slicer/slicing/surface_slope.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::Rng;
using V3 = Eigen::Vector3d;

// n points on a 12 mm square patch of the plane through (3, -2, 5) whose normal is tilted
// by `tilt` from +z about the y axis, then turned about z by `yaw`; Gaussian noise along
// the normal.
CloudPoints tilted_plane(double tilt, double yaw, int n, double noise, Rng& rng) {
  const V3 nrm(std::sin(tilt) * std::cos(yaw), std::sin(tilt) * std::sin(yaw), std::cos(tilt));
  const V3 u = (std::fabs(nrm.z()) < 0.9 ? V3(0, 0, 1) : V3(1, 0, 0)).cross(nrm).normalized();
  const V3 v = nrm.cross(u);
  CloudPoints p(n, 3);
  for (int i = 0; i < n; ++i)
    p.row(i) = (V3(3, -2, 5) + rng.sym(6) * u + rng.sym(6) * v + noise * rng.normal() * nrm).transpose();
  return p;
}

TEST(SurfaceSlope, PlanesAtKnownTiltsGiveCosTilt) {
  Rng rng{1};
  const double h = 0.5;
  for (double deg : {0.0, 30.0, 60.0, 90.0}) {
    for (double yaw : {0.0, 0.7}) {
      const double tilt = deg * std::numbers::pi / 180;
      const CloudPoints p = tilted_plane(tilt, yaw, 20000, 0.01, rng);
      const std::vector<float> nz = surface_slope(p, h);
      ASSERT_EQ(nz.size(), static_cast<std::size_t>(p.rows()));
      double worst = 0;
      for (float f : nz) worst = std::max(worst, std::fabs(static_cast<double>(f) - std::cos(tilt)));
      EXPECT_LT(worst, 0.03) << deg << " deg, yaw " << yaw;
    }
  }
}

TEST(SurfaceSlope, SpherePolesNearOneAndEquatorNearZero) {
  Rng rng{2};
  const double R = 10;
  const int n = 40000;
  CloudPoints p(n, 3);
  for (int i = 0; i < n; ++i) {
    const V3 d = V3(rng.normal(), rng.normal(), rng.normal()).normalized();
    p.row(i) = (R * d + V3(0, 0, R)).transpose();
  }
  const std::vector<float> nz = surface_slope(p, 0.6);
  int poles = 0, equator = 0;
  for (int i = 0; i < n; ++i) {
    const double c = (p(i, 2) - R) / R;  // cos of the polar angle = the true |n_z|
    const double f = static_cast<double>(nz[static_cast<std::size_t>(i)]);
    if (std::fabs(c) > 0.98) {
      ++poles;
      EXPECT_GT(f, 0.95) << "pole point " << i;
    } else if (std::fabs(c) < 0.02) {
      ++equator;
      EXPECT_LT(f, 0.08) << "equator point " << i;
    }
    EXPECT_NEAR(f, std::fabs(c), 0.06) << "point " << i;  // everywhere close to the truth
  }
  EXPECT_GT(poles, 500);
  EXPECT_GT(equator, 500);
}

TEST(SurfaceSlope, PointsWithoutNeighboursReadZero) {
  // A dense flat patch and three isolated points far away (fewer than 4 in their block).
  Rng rng{3};
  CloudPoints p = tilted_plane(0.0, 0.0, 5000, 0.0, rng);
  p.conservativeResize(p.rows() + 3, 3);
  p.row(p.rows() - 3) << 100, 100, 100;
  p.row(p.rows() - 2) << 100.1, 100, 100;
  p.row(p.rows() - 1) << -50, 20, 0;
  const std::vector<float> nz = surface_slope(p, 0.5);
  EXPECT_EQ(nz[nz.size() - 3], 0.0f);
  EXPECT_EQ(nz[nz.size() - 2], 0.0f);
  EXPECT_EQ(nz[nz.size() - 1], 0.0f);
  EXPECT_GT(nz[0], 0.99f);
  EXPECT_TRUE(surface_slope(CloudPoints(0, 3), 0.5).empty());
}

TEST(SurfaceSlope, Deterministic) {
  Rng rng{4};
  const CloudPoints p = tilted_plane(0.5, 0.2, 8000, 0.02, rng);
  EXPECT_EQ(surface_slope(p, 0.4), surface_slope(p, 0.4));
}

}  // namespace
}  // namespace cloudrp
