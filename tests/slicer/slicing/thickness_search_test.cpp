// ThicknessSearch: each layer as thick as both halves of the tolerance allow, on shapes
// whose answer is known. A vertical wall holds at any thickness: every layer is the
// maximum. A 45° cone's wall over a slab of thickness t lies at best t / (2√2) from the
// surface at the slab's edges (the wall at the surface's mid-height crossing; points
// along the slope are 1/√2 of the horizontal offset away): no layer thicker than 2√2 ε
// holds, and a good search comes near it.
#include "slicer/slicing/thickness_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "slicer/error/part_surface_error.h"
#include "slicer/error/shape_error.h"
#include "slicer/slicing/z_sorted_cloud.h"
#include "tests/support/sampled_shapes.h"

namespace cloudrp {
namespace {

constexpr double kTol = 0.05, kSpacing = 0.05;

// A ring of radius r at height z, a point every kSpacing, staggered by `phase` (0..1).
void ring(std::vector<Eigen::Vector3d>& v, double r, double z, double phase) {
  const int n = std::max(8, static_cast<int>(std::ceil(2 * std::numbers::pi * r / kSpacing)));
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i + phase) / n;
    v.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
}

// A truncated cone (radius 5 at z 0, slope 45°, up to z 2), closed: its flat top and
// bottom discs scanned too.
struct Cone {
  CloudPoints points;
  std::vector<std::uint8_t> level;  // per input row: on the top disc
};
Cone cone() {
  std::vector<Eigen::Vector3d> v;
  int k = 0;
  for (double z = 0.0; z <= 2.0 + 1e-9; z += kSpacing / std::numbers::sqrt2, ++k) ring(v, 5.0 - z, z, 0.5 * (k % 2));
  const std::size_t wall = v.size();
  for (const double z : {0.0, 2.0}) {
    for (double r = 5.0 - z - kSpacing; r > 0.5 * kSpacing; r -= kSpacing) ring(v, r, z, 0.0);
    v.emplace_back(0.0, 0.0, z);
  }
  Cone c{test::to_cloud(v), std::vector<std::uint8_t>(v.size(), 0)};
  std::fill(c.level.begin() + static_cast<std::ptrdiff_t>(wall), c.level.end(), 1);
  return c;
}

CloudPoints tube() {
  std::vector<Eigen::Vector3d> v;
  int k = 0;
  for (double z = 0.0; z <= 3.0 + 1e-9; z += kSpacing, ++k) ring(v, 4.0, z, 0.5 * (k % 2));
  return test::to_cloud(v);
}

ThicknessSearchParams params(const ScanSurface& scan, double max_layer) {
  ThicknessSearchParams p;
  p.tol = kTol;
  p.min_layer = 0.02;
  p.max_layer = max_layer;
  p.band_tol = kTol;
  p.cap_tol = kTol;
  p.contour_window = std::max(kTol, 4 * kSpacing);
  p.contour.tol = kTol;
  p.contour.curve_tol = 0.5 * kTol;
  p.contour.sort_radius = std::max(kTol, 3 * kSpacing);
  p.contour.spacing = kSpacing;
  p.contour.cap_cell = 0.5 * kTol;
  p.contour.cap_close_cells = 3;
  p.scan = &scan;
  p.sliver_width = 0.5 * kTol;
  return p;
}

std::vector<std::uint8_t> sorted_mask(const ZSortedCloud& cloud, const std::vector<std::uint8_t>& by_row) {
  std::vector<std::uint8_t> m(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) m[i] = by_row[cloud.original_index(i)];
  return m;
}

// The stack of the choices, and both halves of the tolerance measured on it.
LayerStack stack_of(const std::vector<LayerChoice>& choices) {
  LayerStack s;
  for (const LayerChoice& c : choices) {
    Layer l;
    l.z_top = c.z_top;
    for (const Path& p : c.contours) l.contours.push_back(Contour{p, 1});
    s.layers.push_back(std::move(l));
  }
  return s;
}

void expect_both_halves(const std::vector<LayerChoice>& choices, const CloudPoints& points, const ScanSurface& scan) {
  for (std::size_t k = 0; k < choices.size(); ++k) EXPECT_TRUE(choices[k].within_tol) << "layer " << k;
  const LayerStack s = stack_of(choices);
  EXPECT_LE(measure_shape_error(s, points, kTol).max_3d, kTol);
  const PartSurfaceError e = measure_part_surface_error(s, scan, report_surface_params(kTol));
  EXPECT_LE(e.total.worst, kTol) << "layer " << e.worst_layer << " at " << e.total.where.transpose();
}

TEST(ThicknessSearch, AVerticalWallHoldsAtTheMaximumThickness) {
  const CloudPoints pts = tube();
  const ScanSurface scan(pts, judge_scan_params(kTol));
  const ZSortedCloud cloud(pts);
  ThicknessSearch search(cloud, {}, params(scan, 1.0), 0.0);
  const std::vector<LayerChoice> c = search.run();
  ASSERT_GE(c.size(), 3u);
  for (std::size_t k = 0; k + 1 < c.size(); ++k)
    EXPECT_NEAR(c[k].z_top - c[k].z_bottom, 1.0, 1e-9) << "layer " << k;
  EXPECT_NEAR(c.back().z_top, 3.0, 1e-9);
  // The tube is open at both ends: its layers are rings the scan faces, no caps judged.
  for (const LayerChoice& l : c) EXPECT_TRUE(l.within_tol);
}

TEST(ThicknessSearch, ACone45LayersAreNearTheirBoundAndHoldBothWays) {
  const Cone cn = cone();
  const ScanSurface scan(cn.points, judge_scan_params(kTol));
  const ZSortedCloud cloud(cn.points);
  ThicknessSearch search(cloud, sorted_mask(cloud, cn.level), params(scan, 1.0), 0.0);
  const std::vector<LayerChoice> c = search.run();
  ASSERT_GE(c.size(), 5u);
  expect_both_halves(c, cn.points, scan);
  const double bound = 2.0 * std::numbers::sqrt2 * kTol;  // 0.141 mm
  std::vector<double> t;
  for (std::size_t k = 0; k + 1 < c.size(); ++k) {
    t.push_back(c[k].z_top - c[k].z_bottom);
    EXPECT_LE(t.back(), 1.1 * bound) << "layer " << k;  // the model's planes are fits, not the cone
  }
  std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2), t.end());
  EXPECT_GE(t[t.size() / 2], 0.85 * bound) << "median thickness";  // 0.137 of 0.141 when written
}

TEST(ThicknessSearch, TheSameCloudGivesTheSameLayers) {
  const Cone cn = cone();
  const ScanSurface scan(cn.points, judge_scan_params(kTol));
  const ZSortedCloud cloud(cn.points);
  ThicknessSearch a(cloud, sorted_mask(cloud, cn.level), params(scan, 1.0), 0.0);
  ThicknessSearch b(cloud, sorted_mask(cloud, cn.level), params(scan, 1.0), 0.0);
  const std::vector<LayerChoice> ca = a.run(), cb = b.run();
  ASSERT_EQ(ca.size(), cb.size());
  for (std::size_t k = 0; k < ca.size(); ++k) {
    EXPECT_EQ(ca[k].z_top, cb[k].z_top);
    EXPECT_EQ(ca[k].contours, cb[k].contours);
  }
}

}  // namespace
}  // namespace cloudrp
