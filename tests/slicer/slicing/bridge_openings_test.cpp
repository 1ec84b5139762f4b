// bridge_openings (slicer/slicing/bridge_openings.h): a bite that an opening of the scan
// left in a layer's region is closed within the layer below; a notch the scan saw stays.
// Built from real shapes sampled at random: a cylinder (radius 5 mm, 3 mm tall, closed
// at the top, open at the bottom) with an occluded patch on its side, and the same
// cylinder with a scanned notch cut into its side.
#include "slicer/slicing/bridge_openings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "slicer/geometry/region_ops.h"
#include "tests/support/brute_force_geometry.h"
#include "tests/support/sampled_shapes.h"

namespace cloudrp {
namespace {

using test::Rng;
using test::to_cloud;

constexpr double kR = 5.0, kH = 3.0, kPerMm2 = 60.0;

// Points of the cylinder's side and top, `per_mm2` random points per mm², where keep().
template <class Keep>
std::vector<Eigen::Vector3d> cylinder(Rng& rng, Keep keep) {
  std::vector<Eigen::Vector3d> v;
  const int side = static_cast<int>(2 * std::numbers::pi * kR * kH * kPerMm2);
  for (int i = 0; i < side; ++i) {
    const double a = rng.range(0, 2 * std::numbers::pi);
    const Eigen::Vector3d p(kR * std::cos(a), kR * std::sin(a), rng.range(0, kH));
    if (keep(p)) v.push_back(p);
  }
  const int top = static_cast<int>(std::numbers::pi * kR * kR * kPerMm2);
  for (int i = 0; i < top; ++i) {
    const double r = kR * std::sqrt(rng.uniform()), a = rng.range(0, 2 * std::numbers::pi);
    const Eigen::Vector3d p(r * std::cos(a), r * std::sin(a), kH);
    if (keep(p)) v.push_back(p);
  }
  return v;
}

TEST(BridgeOpenings, ABiteAtAnOccludedPatchIsClosedWithinTheLayerBelow) {
  // The patch: no points within 1.2 mm of (5, 0, 1.5). A shadow-like region bitten there
  // (the disc minus a disc of radius 1 about the patch's centre) is closed up to the
  // layer below (the whole disc).
  Rng rng(7);
  const Eigen::Vector3d patch(kR, 0, 1.5);
  const ScanSurface scan(to_cloud(cylinder(rng, [&](const Eigen::Vector3d& p) { return (p - patch).norm() > 1.2; })));
  const Paths below{test::circle_path(0, 0, kR, 256)};
  const Paths bitten = region_difference(below, {test::circle_path(kR, 0, 1.0, 64)});
  const Paths out = bridge_openings(bitten, below, 1.5, scan, 0.05, 3, 0.1);
  EXPECT_TRUE(test::bf_contains(out, {4.5, 0.0}));
  EXPECT_TRUE(test::bf_contains(out, {4.9, 0.0}));
  EXPECT_TRUE(test::bf_contains(out, {4.3, 0.5}));
  // Within the layer below, and nearly all of the bite filled.
  EXPECT_LE(region_area_mm2(region_difference(out, below)), 1e-9);
  const double bite = region_area_mm2(below) - region_area_mm2(bitten);
  EXPECT_GT(region_area_mm2(out) - region_area_mm2(bitten), 0.9 * bite) << "bite " << bite;
}

TEST(BridgeOpenings, ANotchTheScanSawStays) {
  // The notch: x > 4, |y| < 1 cut out of the cylinder; its walls (y = ±1) and floor
  // (x = 4) are scanned like the rest. The layer below is the whole disc; the region is
  // the disc minus the notch, and stays so.
  Rng rng(8);
  auto in_notch = [](const Eigen::Vector3d& p) { return p.x() > 4.0 && std::fabs(p.y()) < 1.0; };
  std::vector<Eigen::Vector3d> v = cylinder(rng, [&](const Eigen::Vector3d& p) { return !in_notch(p); });
  const double x1 = std::sqrt(kR * kR - 1.0);
  for (int i = 0; i < static_cast<int>(2 * (x1 - 4.0) * kH * kPerMm2); ++i)
    v.emplace_back(rng.range(4.0, x1), i % 2 ? 1.0 : -1.0, rng.range(0, kH));
  for (int i = 0; i < static_cast<int>(2.0 * kH * kPerMm2); ++i) v.emplace_back(4.0, rng.range(-1.0, 1.0), rng.range(0, kH));
  const ScanSurface scan(to_cloud(v));
  const Paths below{test::circle_path(0, 0, kR, 256)};
  const Paths notched = region_difference(below, {test::rect_path(4.0, -1.0, 6.0, 1.0)});
  const Paths out = bridge_openings(notched, below, 1.5, scan, 0.05, 3, 0.1);
  EXPECT_FALSE(test::bf_contains(out, {4.5, 0.0}));
  EXPECT_NEAR(region_area_mm2(out), region_area_mm2(notched), 1e-6);
}

TEST(BridgeOpenings, NothingToBridgeLeavesTheRegion) {
  Rng rng(9);
  const ScanSurface scan(to_cloud(cylinder(rng, [](const Eigen::Vector3d&) { return true; })));
  const Paths below{test::circle_path(0, 0, kR, 256)};
  // A dome's ring: the region a thin band inside the layer below, narrower than min_width.
  const Paths region{test::circle_path(0, 0, kR - 0.04, 256)};
  EXPECT_EQ(bridge_openings(region, below, 1.5, scan, 0.05, 3, 0.1), region);
  EXPECT_EQ(bridge_openings(region, {}, 1.5, scan, 0.05, 3, 0.1), region);
}

}  // namespace
}  // namespace cloudrp
