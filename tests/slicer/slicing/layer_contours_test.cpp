// build_layer_contours and add_cap_regions: one slab's contours from its half-slabs, by
// both methods, on a real shape — a tube (outer radius 5, bore 2 mm) sampled in rings —
// and the caps' demands added to and cut from a wall region.
#include "slicer/slicing/layer_contours.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "slicer/geometry/contour_validity.h"
#include "slicer/geometry/region_index.h"
#include "slicer/slicing/z_sorted_cloud.h"
#include "tests/support/brute_force_geometry.h"
#include "tests/support/sampled_shapes.h"

namespace cloudrp {
namespace {

constexpr double kOuter = 5.0, kBore = 2.0, kTol = 0.05;

// Rings every 0.02 mm of height, a point every 0.05 mm along each circle.
CloudPoints tube() {
  std::vector<Eigen::Vector3d> v;
  for (double z = 0.0; z <= 1.0 + 1e-9; z += 0.02)
    for (const double r : {kOuter, kBore}) {
      const int n = static_cast<int>(std::ceil(2 * std::numbers::pi * r / 0.05));
      for (int i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * (i + 0.5 * (static_cast<int>(z / 0.02) % 2)) / n;
        v.emplace_back(r * std::cos(a), r * std::sin(a), z);
      }
    }
  return test::to_cloud(v);
}

// Every vertex of a loop at distance r from the axis, within tol.
void expect_circle(const Path& loop, double r, double tol) {
  for (const Point2& p : loop) EXPECT_NEAR(std::hypot(to_mm(p.x), to_mm(p.y)), r, tol);
}

void expect_tube_section(ContourMethod method) {
  const ZSortedCloud cloud(tube());
  HalfSlabParams hp;
  hp.band_tol = kTol;
  hp.cap_tol = kTol;
  const HalfSlabs slab = analyse_half_slabs(cloud, 0.4, 0.6, false, hp);
  ASSERT_FALSE(slab.fit.empty());
  LayerContourParams cp;
  cp.method = method;
  cp.tol = kTol;
  cp.sort_radius = 0.3;
  cp.spacing = 0.05;
  const LayerContours lc = build_layer_contours(slab, cp);
  EXPECT_FALSE(lc.fallback);
  ASSERT_EQ(lc.contours.size(), 2u) << to_string(method);
  EXPECT_TRUE(contour_problems(lc.contours).empty());
  int outers = 0, holes = 0;
  for (const Path& loop : lc.contours) {
    if (is_hole(loop)) {
      ++holes;
      expect_circle(loop, kBore, kTol);
    } else {
      ++outers;
      expect_circle(loop, kOuter, kTol);
    }
  }
  EXPECT_EQ(outers, 1);
  EXPECT_EQ(holes, 1);
  // The region is the annulus: its area within the polygons' chord error of π(R² − r²).
  const double annulus = std::numbers::pi * (kOuter * kOuter - kBore * kBore);
  EXPECT_NEAR(test::signed_area_sum_mm2(lc.contours), annulus, 0.02 * annulus);
}

TEST(LayerContours, ATubesSlabIsAnOuterLoopAndAHoleByWas) { expect_tube_section(ContourMethod::was); }

TEST(LayerContours, ATubesSlabIsAnOuterLoopAndAHoleByAnsas) { expect_tube_section(ContourMethod::ansas); }

TEST(LayerContours, AnEmptySlabHasNoContours) {
  const LayerContours lc = build_layer_contours(HalfSlabs{}, LayerContourParams{});
  EXPECT_TRUE(lc.contours.empty());
}

// A 10 mm square of wall, caps demanding material at (15, 5) and none at its centre.
TEST(LayerContours, CapDemandsAddMaterialInsideAndCutItOutside) {
  const Path square{{0, 0}, {to_coord(10.0), 0}, {to_coord(10.0), to_coord(10.0)}, {0, to_coord(10.0)}};
  CapDemands caps;
  for (double x = 14.0; x <= 16.0; x += 0.1)
    for (double y = 4.0; y <= 6.0; y += 0.1) caps.inside.emplace_back(x, y);
  for (double x = 4.0; x <= 6.0; x += 0.1)
    for (double y = 4.0; y <= 6.0; y += 0.1) caps.outside.emplace_back(x, y);
  LayerContourParams cp;
  cp.cap_cell = 0.1;
  const Paths region = add_cap_regions({square}, caps, cp);
  EXPECT_TRUE(contour_problems(region).empty());
  const RegionIndex index(region);
  EXPECT_TRUE(index.contains({15.0, 5.0}));   // added
  EXPECT_FALSE(index.contains({5.0, 5.0}));   // cut out
  EXPECT_TRUE(index.contains({1.0, 1.0}));    // the walls' region stays
  EXPECT_FALSE(index.contains({12.0, 9.0}));  // nothing asked for there
}

}  // namespace
}  // namespace cloudrp
