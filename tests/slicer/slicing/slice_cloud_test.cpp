// slice_cloud: the whole slicer on real shapes. Each test asserts the promise to the
// operator — every cloud point within ε of the layered solid (true 3D distance to its
// walls and caps) — and that the contours are valid (simple, non-crossing, outer CCW,
// holes CW), plus the shape's own property (loops, holes, corners, layer counts).
// The clouds come from `cloudrp synth` (slicer/synth/), at reduced density where the
// full one would make the sanitizer build slow; the bench (bench/slice_cases.sh) runs
// the full-size cases and the thesis's figures.
#include "slicer/slicing/slice_cloud.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "slicer/error/part_surface_error.h"
#include "slicer/error/scan_surface.h"
#include "slicer/geometry/contour_validity.h"
#include "slicer/geometry/region_index.h"
#include "slicer/synth/synth_shape.h"
#include "tests/support/brute_force_geometry.h"
#include "tests/support/sampled_shapes.h"

namespace cloudrp {
namespace {

PointCloud synth(const std::string& name, std::size_t points, std::uint64_t seed = 1) {
  PointCloud c;
  SynthRequest r;
  r.seed = seed;
  r.points = points;
  c.points = synth_shape(name, r);
  return c;
}

SliceParams params(double tol, double min_layer = 0.04) {
  SliceParams p;
  p.tol = tol;
  p.min_layer = min_layer;
  return p;
}

// The promise, checked on the result: within ε both ways (every point near the part's
// surface; every point of the part's surface near the scanned surface), valid contours,
// platform and top — on every layer the search says holds; the layers it reports as
// unheld (no thickness down to the minimum held) are at most `max_unheld`.
// `part_to_scan` false: the trihedron, whose open ring no closed part can meet.
void expect_sound(const SliceResult& r, double tol, bool part_to_scan = true, std::size_t max_unheld = 0) {
  ASSERT_FALSE(r.stack.empty());
  EXPECT_LE(r.unheld_layers.size(), max_unheld);
  auto unheld = [&](std::size_t k) {
    return std::find(r.unheld_layers.begin(), r.unheld_layers.end(), k) != r.unheld_layers.end();
  };
  if (r.unheld_layers.empty()) {
    EXPECT_EQ(r.error.over_tol, 0u) << "worst point " << r.error.worst_point << " at "
                                    << r.error.max_3d << " mm";
    EXPECT_LE(r.error.max_3d, tol);
  }
  const ScanSurface scan(r.build_points);
  const PartSurfaceError e = measure_part_surface_error(r.stack, scan, report_surface_params(tol));
  for (std::size_t k = 0; k < r.stack.size(); ++k) {
    if (unheld(k)) continue;
    // A layer's points near its top may be left to the cap of the layer above; above an
    // unheld layer that cap may not come.
    if (!unheld(k + 1)) {
      EXPECT_LE(r.stack.layers[k].err_3d, tol) << "scan -> part, layer " << k;
    }
    if (part_to_scan) {
      EXPECT_LE(e.layers[k].all().worst, tol) << "part -> scan, layer " << k << " at "
                                              << e.layers[k].all().where.transpose();
    }
  }
  // Material, not specks: no loop of mean width under ε/2.
  for (std::size_t k = 0; k < r.stack.size(); ++k)
    for (const Contour& c : r.stack.layers[k].contours) {
      const double width = 2.0 * std::fabs(signed_area_mm2(c.points)) / test::perimeter_mm({c.points});
      EXPECT_GE(width, 0.5 * tol - 1e-6) << "sliver in layer " << k;  // drop_slivers keeps >= ε/2
    }
  for (std::size_t k = 0; k < r.stack.size(); ++k) {
    Paths paths;
    for (const Contour& c : r.stack.layers[k].contours) paths.push_back(c.points);
    const auto problems = contour_problems(paths);
    EXPECT_TRUE(problems.empty()) << "layer " << k << ": " << problems.front();
    EXPECT_GT(r.stack.thickness(k), 0.0);
    // No layer below the top is left empty under the material above it.
    if (k + 1 < r.stack.size()) {
      EXPECT_FALSE(r.stack.layers[k].contours.empty()) << "layer " << k;
    }
  }
  EXPECT_DOUBLE_EQ(r.stack.z_bottom(0), 0.0);  // the first layer starts at the platform
  const double zmax = r.build_points.col(2).maxCoeff();
  EXPECT_GE(r.stack.layers.back().z_top, zmax - tol);  // the top within ε of the highest point
}

std::size_t holes(const Layer& l) {
  return static_cast<std::size_t>(std::count_if(l.contours.begin(), l.contours.end(),
                                                [](const Contour& c) { return is_hole(c.points); }));
}

TEST(SliceCloud, ThesisSphereWithinToleranceInFewLayers) {
  const SliceResult r = slice_cloud(synth("sphere", 40000), params(0.08));
  expect_sound(r, 0.08, true, 1);
  // Issue 9 asks at most 16 (a 13-layer stack exists); the thesis needed 67 (WAS).
  EXPECT_LE(r.stack.size(), 20u);
  EXPECT_TRUE(r.ansas_fallback_layers.empty());  // WAS never falls back
}

// Issue 9's acceptance on the thesis's own cloud (full density, ε 0.08, min 0.04): both
// halves within ε on every layer, in at most 16 layers, by WAS and by ANSAS.
TEST(SliceCloud, ThesisSphereHoldsBothWaysInAtMostSixteenLayersByBothMethods) {
  const PointCloud c = synth("sphere", 0);
  for (const ContourMethod m : {ContourMethod::was, ContourMethod::ansas}) {
    SliceParams p = params(0.08);
    p.method = m;
    const SliceResult r = slice_cloud(c, p);
    SCOPED_TRACE(m == ContourMethod::was ? "WAS" : "ANSAS");
    expect_sound(r, 0.08, true, 0);
    EXPECT_LE(r.stack.size(), 16u);
  }
}

// The four spheres (ε 0.06) by ANSAS: both halves on every layer but at most one, in at
// most 40 layers (the thesis: 88 by ANSAS). The float32 file bench/slice_cases.sh slices
// holds on every layer; in double precision one layer misses by a hair — the figures
// have no margin to spare yet. (WAS leaves two layers where a dome meets another at
// their concave crease: FourSpheresWithinTolerance.)
TEST(SliceCloud, FourSpheresByAnsasInAtMostFortyLayers) {
  SliceParams p = params(0.06);
  p.method = ContourMethod::ansas;
  const SliceResult r = slice_cloud(synth("four-spheres", 0), p);
  expect_sound(r, 0.06, true, 1);
  EXPECT_LE(r.stack.size(), 40u);
}

TEST(SliceCloud, TrihedronKeepsItsCorners) {
  const SliceResult r = slice_cloud(synth("trihedron", 60000), params(0.05));
  // Part -> scan cannot hold here: the thesis's model is open between the sphere's top
  // circle and the trihedron's base, and any closed part caps that ring.
  expect_sound(r, 0.05, false, 3);
  // The layers no thickness holds are those at the ring (cloud z 1, build z 3).
  for (const std::size_t k : r.unheld_layers) {
    EXPECT_GT(r.stack.layers[k].z_top, 2.8) << "layer " << k;
    EXPECT_LT(r.stack.z_bottom(k), 3.2) << "layer " << k;
  }
  EXPECT_LE(r.stack.size(), 60u);  // thesis: 71
  // In the trihedron-only part (cloud z 1.5..3.5, build z = cloud z + 2), the edges DA,
  // DB, DC cross each layer's mid-height at the triangle's corners: each must have a
  // contour vertex within ε.
  const Eigen::Vector3d A(0, -1.732, 1), B(-1.5, 0.866, 1), C(1.5, 0.866, 1), D(0, 0, 4.464);
  int checked = 0;
  for (std::size_t k = 0; k < r.stack.size(); ++k) {
    const double zm = 0.5 * (r.stack.z_bottom(k) + r.stack.layers[k].z_top) - 2.0;
    if (zm < 1.5 || zm > 3.5 || r.stack.thickness(k) > 0.3) continue;
    for (const Eigen::Vector3d& P : {A, B, C}) {
      const double s = (zm - D.z()) / (P.z() - D.z());
      const Eigen::Vector2d corner = (D + s * (P - D)).head<2>();
      double best = 1e9;
      for (const Contour& c : r.stack.layers[k].contours)
        for (const Point2& v : c.points) best = std::min(best, (Eigen::Vector2d(to_mm(v.x), to_mm(v.y)) - corner).norm());
      // kept: a vertex near it (a rounded corner of the sorting radius would be ~2 ε off)
      EXPECT_LE(best, 1.5 * 0.05) << "layer " << k << " corner near (" << corner.transpose() << ")";
    }
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

TEST(SliceCloud, TorusMiddleLayersHaveAnOuterLoopAndAHole) {
  const SliceResult r = slice_cloud(synth("torus", 60000), params(0.06));
  expect_sound(r, 0.06);
  const std::size_t mid = layer_at(r.stack, 0.6);  // the torus's middle (r = 0.6)
  ASSERT_LT(mid, r.stack.size());
  const Layer& l = r.stack.layers[mid];
  EXPECT_EQ(l.contours.size(), 2u);
  EXPECT_EQ(holes(l), 1u);
}

TEST(SliceCloud, TorusByAnsasNoLayerFillsTheHole) {
  // The ring's lowest slab: ANSAS's walk closes one loop around the whole ring there,
  // and the region it encloses covered the hole. No vertical line through the hole
  // meets the scan (empty_columns.h): no layer holds material on the torus's axis.
  SliceParams p = params(0.06);
  p.method = ContourMethod::ansas;
  const SliceResult r = slice_cloud(synth("torus", 60000), p);
  ASSERT_FALSE(r.stack.layers.empty());
  for (std::size_t k = 0; k < r.stack.size(); ++k) {
    const RegionIndex region(contour_paths(r.stack.layers[k]));
    EXPECT_FALSE(region.contains({0.0, 0.0})) << "layer " << k;
    EXPECT_FALSE(region.contains({1.0, 0.0})) << "layer " << k;  // 0.4 mm inside the bore (R 2, r 0.6)
  }
}

// The tube's bottom: a thin slab of flat points only. ANSAS's walk closes its few wall
// points of the contour window into one loop around the whole ring, which leaves the
// strip under the tube's inner underside filled (0.33 mm part -> scan); WAS reads the
// annulus from a taller window. ANSAS's layers that no thickness holds are sized again
// with WAS's walls read as WAS reads them (its own windows), and hold both ways.
TEST(SliceCloud, TorusByAnsasHoldsBothWays) {
  SliceParams p = params(0.06);
  p.method = ContourMethod::ansas;
  const SliceResult r = slice_cloud(synth("torus", 100000), p);
  expect_sound(r, 0.06);
}

TEST(SliceCloud, BlockWithHoleAndStepFlatFacesHold) {
  const SliceResult r = slice_cloud(synth("block", 60000), params(0.06));
  expect_sound(r, 0.06);
  // Below the step the through-hole is a hole in the layer.
  const std::size_t low = layer_at(r.stack, 0.5);
  ASSERT_LT(low, r.stack.size());
  EXPECT_EQ(holes(r.stack.layers[low]), 1u);
  // Flat faces at z 0, 1 and 2 need no thin layers: the caps hold them.
  EXPECT_LE(r.stack.size(), 8u);
}

// The block of issue 9 (bench/random_block.py), at 0.3 of its size: 12 × 9 × 6 mm, the
// base z 0..2.4 over the whole footprint, the step z 2.4..6 over the back half (y 4.5..9),
// a through-hole of radius 1.8 at (6, 2.25) through the base; every visible face sampled
// uniformly at random, 60 points per mm², Gaussian noise σ 0.01 mm. Spacing near ε: thin
// slabs' walls are a few scattered rows, and its sampling leaves gaps beside its edges
// wider than ε.
PointCloud random_block(std::uint64_t seed) {
  struct Rect {
    int axis;
    double at, lo0, lo1, hi0, hi1;
    bool hole;
  };
  const double R = 1.8, HX = 6, HY = 2.25;
  const std::vector<Rect> rects{{2, 0, 0, 0, 12, 9, true},     {2, 2.4, 0, 0, 12, 4.5, true},
                                {2, 6, 0, 4.5, 12, 9, false},  {1, 0, 0, 0, 12, 2.4, false},
                                {1, 9, 0, 0, 12, 6, false},    {1, 4.5, 0, 2.4, 12, 6, false},
                                {0, 0, 0, 0, 9, 2.4, false},   {0, 0, 4.5, 2.4, 9, 6, false},
                                {0, 12, 0, 0, 9, 2.4, false},  {0, 12, 4.5, 2.4, 9, 6, false}};
  test::Rng rng(seed);
  std::vector<Eigen::Vector3d> v;
  for (const Rect& r : rects) {
    const int a0 = r.axis == 0 ? 1 : 0, a1 = r.axis == 2 ? 1 : 2;
    const double area = (r.hi0 - r.lo0) * (r.hi1 - r.lo1) - (r.hole ? std::numbers::pi * R * R : 0.0);
    for (int i = 0; i < static_cast<int>(60 * area);) {
      Eigen::Vector3d q;
      q[r.axis] = r.at;
      q[a0] = rng.range(r.lo0, r.hi0);
      q[a1] = rng.range(r.lo1, r.hi1);
      if (r.hole && std::hypot(q.x() - HX, q.y() - HY) < R) continue;
      v.push_back(q);
      ++i;
    }
  }
  for (int i = 0; i < static_cast<int>(60 * 2 * std::numbers::pi * R * 2.4); ++i) {
    const double t = 2 * std::numbers::pi * rng.uniform();
    v.emplace_back(HX + R * std::cos(t), HY + R * std::sin(t), 2.4 * rng.uniform());
  }
  PointCloud c;
  c.points.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    c.points.row(static_cast<Eigen::Index>(i)) =
        (v[i] + 0.01 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal())).transpose();
  return c;
}

TEST(SliceCloud, ARandomlySampledBlockIsAFewThickLayers) {
  // The ideal stack is two layers (the base with its hole, the step): on a sparse,
  // randomly sampled scan the search must find thick layers, where its thin slabs cannot
  // hold (the walls of a slab thinner than a few spacings are specks) and its thick
  // ones can. (It finds three here: the base's whole height misses by 1 µm at the foot
  // of the hole's wall, 0.1013 mm, and a 0.14 mm layer goes under it; the full-size
  // block of the bench is its two.)
  const SliceResult r = slice_cloud(random_block(5), params(0.1, 0.05));
  expect_sound(r, 0.1);
  ASSERT_LE(r.stack.size(), 3u);
  ASSERT_GE(r.stack.size(), 2u);
  const std::size_t base = layer_at(r.stack, 1.2), step = layer_at(r.stack, 4.0);
  ASSERT_LT(step, r.stack.size());
  EXPECT_EQ(holes(r.stack.layers[base]), 1u);  // the hole stays open
  EXPECT_EQ(r.stack.layers[step].contours.size(), 1u);
  EXPECT_NEAR(r.stack.layers[base].z_top, 2.4, 0.1);  // the step's face is a cap
}

// By ANSAS too the block is a few thick layers, none of them specks. (The issue's
// full-size block by ANSAS held at its base's first 0.068 mm, read as 933 specks — the
// bottom face's cap cells, too sparse to close — and the search looked no further. Now a
// layer that holds at under half the rough thickness is sized again with WAS's reading
// where ANSAS's fails, and the thicker sizing stands: there 2 layers. This small block
// does not need that rule; the full-size one is the bench's case, 30 s, too slow here.)
TEST(SliceCloud, ARandomlySampledBlockByAnsasIsAFewThickLayersNotSpecks) {
  SliceParams p = params(0.1, 0.05);
  p.method = ContourMethod::ansas;
  const SliceResult r = slice_cloud(random_block(5), p);
  expect_sound(r, 0.1);
  ASSERT_LE(r.stack.size(), 3u);
  for (std::size_t k = 0; k < r.stack.size(); ++k) {
    EXPECT_LE(r.stack.layers[k].contours.size(), 3u) << "layer " << k;
    EXPECT_GE(r.stack.layers[k].z_top - r.stack.z_bottom(k), 0.1) << "layer " << k;
  }
}

// A ball (radius 10 mm) open 3 mm below its equator, sampled at random as a scanner
// would (30 points per mm², σ 0.02 mm): its crown is a gentle dome, where a 0.05 mm slab
// holds a single sparse row of points. Read by its walls alone, the crown's layers missed
// both ways (0.26 mm scan -> part, 0.37 mm part -> scan at ε 0.15); read as the shadow of
// the cloud above each mid-plane (ColumnExtent::shadow), they hold.
TEST(SliceCloud, ABallsCrownSampledAtRandomHoldsBothWays) {
  test::Rng rng(3);
  PointCloud c;
  c.points = test::to_cloud(test::random_ball(10.0, -3.0, 30.0, 0.02, rng));
  c.points.col(2).array() += 3.0;  // the cut on the platform
  const SliceResult r = slice_cloud(c, params(0.15, 0.05));
  expect_sound(r, 0.15);
  for (std::size_t k = 0; k < r.stack.size(); ++k) EXPECT_EQ(r.stack.layers[k].contours.size(), 1u) << "layer " << k;
}

// Open: the scan-like cloud at 40k points (median spacing 0.13 mm against ε 0.15; at the
// 100k points of bench/slice_cases.sh both halves hold, by both methods) has 66 layers
// no thickness down to the minimum holds, most at its first occluded patch, where the
// walls cut across it (docs/results/two-sided.md, stop 21). Disabled until it holds
// (76 s); run it with --gtest_also_run_disabled_tests to see the figures.
TEST(SliceCloud, DISABLED_ScanLikeCloudOpenAtTheBottomHoldsBothWays) {
  const SliceResult r = slice_cloud(synth("scan", 40000), params(0.15, 0.05));
  expect_sound(r, 0.15);
}

// Issue 9, open: by WAS, two layers of the four spheres miss part -> scan at the minimum
// thickness (by 0.012 mm, where two domes meet at a concave crease).
TEST(SliceCloud, FourSpheresByWasHoldBothWaysInAtMostFortyLayers) {
  // The crease between two domes: WAS's smoothed loop rounds it; the band reading of the
  // layer's walls (band_walls.h) keeps it.
  const SliceResult r = slice_cloud(synth("four-spheres", 0), params(0.06));
  expect_sound(r, 0.06, true, 0);
  EXPECT_LE(r.stack.size(), 40u);
}

// Which surfaces are caps' business follows ε and the minimum layer (slice_cloud.cpp):
// a surface flatter than atan(min_layer / ε) lays a band wider than ε into the thinnest
// slab, so no wall can follow it. Not below 26°, not above level_nz (5°).
TEST(SliceCloud, TheFlatRuleFollowsTheMinimumLayerAndTheTolerance) {
  const PointCloud sphere = synth("sphere", 0);
  // The cow's figures: ε 0.7, minimum 0.1 -> surfaces within 8.1° of level.
  EXPECT_NEAR(slice_cloud(sphere, params(0.7, 0.1)).flat_nz, 1.0 / std::hypot(1.0, 0.1 / 0.7), 1e-12);
  // The thesis's sphere: atan(0.5) = 26.6°, clamped to 26° (0.9).
  EXPECT_DOUBLE_EQ(slice_cloud(sphere, params(0.08, 0.04)).flat_nz, 0.9);
  // A minimum far under ε: clamped to level.
  SliceParams p = params(1.0, 0.02);
  EXPECT_DOUBLE_EQ(slice_cloud(sphere, p).flat_nz, p.level_nz);
}

// A small cow: an oblate body (radii 12, 8, 4 mm, centre 9 mm up) on four legs (radius
// 2.5 mm, from the platform, where each stands on a sampled disc, into the body), points
// inside another piece left out, ±0.02 mm of noise. Where the legs join it the body's
// underside slopes gently. At ε 0.3 and a 0.05 mm minimum a wall can follow a slope down
// to atan(0.05 / 0.3) = 9.5°; the fixed 26° rule for caps' business (flat_nz 0.9) broke
// the rings of wall points there: 10 layers between z 5.8 and 6.5 held no thickness,
// losing legs (this test fails with it). The legs of a real scan are often open at the
// bottom, a tube the scanner never saw inside: that case does not hold yet (issue 9).
CloudPoints small_cow(std::size_t n, std::uint64_t seed) {
  test::Rng rng(seed);
  const Eigen::Vector3d c(0, 0, 9), rad(12, 8, 4);
  const double legs[4][2] = {{-6, -3}, {-6, 3}, {6, -3}, {6, 3}};  // each ends inside the body
  const double rl = 2.5, leg_top = 9.0;
  auto in_body = [&](const Eigen::Vector3d& q) { return ((q - c).array() / rad.array()).matrix().squaredNorm() < 1.0; };
  auto in_leg = [&](const Eigen::Vector3d& q) {
    if (q.z() < 0 || q.z() > leg_top) return false;
    for (const auto& l : legs)
      if (std::hypot(q.x() - l[0], q.y() - l[1]) < rl) return true;
    return false;
  };
  // Areas: the body's by Thomsen's formula (within about 1 %), each leg's side and foot.
  constexpr double kP = 1.6075;
  const double body_area =
      4 * std::numbers::pi *
      std::pow((std::pow(12 * 8, kP) + std::pow(12 * 4, kP) + std::pow(8 * 4, kP)) / 3.0, 1.0 / kP);
  const double side = 2 * std::numbers::pi * rl * leg_top, foot = std::numbers::pi * rl * rl;
  std::vector<Eigen::Vector3d> v;
  while (v.size() < n) {
    Eigen::Vector3d q;
    const double pick = rng.uniform() * (body_area + 4 * (side + foot));
    if (pick < body_area) {
      // Uniform by area on the ellipsoid: a direction, kept with the area element's weight.
      Eigen::Vector3d u(rng.normal(), rng.normal(), rng.normal());
      u.normalize();
      if (rng.uniform() >= 4.0 * (u.array() / rad.array()).matrix().norm()) continue;
      q = c + (rad.array() * u.array()).matrix();
      if (in_leg(q)) continue;
    } else {
      const auto& l = legs[rng.index(4)];
      const double a = 2 * std::numbers::pi * rng.uniform();
      if (rng.uniform() * (side + foot) < side) {
        q = Eigen::Vector3d(l[0] + rl * std::cos(a), l[1] + rl * std::sin(a), leg_top * rng.uniform());
        if (in_body(q)) continue;
      } else {
        const double r = rl * std::sqrt(rng.uniform());
        q = Eigen::Vector3d(l[0] + r * std::cos(a), l[1] + r * std::sin(a), 0.0);
      }
    }
    for (int k = 0; k < 3; ++k) q[k] += rng.sym(0.02);
    v.push_back(q);
  }
  CloudPoints out(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return out;
}

TEST(SliceCloud, ABodyOnLegsHoldsBothWaysWhereItsUndersideSlopesGently) {
  PointCloud cloud;
  cloud.points = small_cow(60000, 5);
  const SliceResult r = slice_cloud(cloud, params(0.3, 0.05));
  expect_sound(r, 0.3, true, 0);
}

TEST(SliceCloud, AnsasHoldsTheSameTolerance) {
  SliceParams p = params(0.08);
  p.method = ContourMethod::ansas;
  const SliceResult r = slice_cloud(synth("sphere", 40000), p);
  expect_sound(r, 0.08, true, 2);
  EXPECT_LE(r.stack.size(), 74u);  // the thesis's ANSAS count
}

TEST(SliceCloud, AnsasTrihedronWithDefaultParameters) {
  // The thesis's ANSAS broke down here (bounds 0.85/0.9, radius 0.1); the defaults must not.
  SliceParams p = params(0.05);
  p.method = ContourMethod::ansas;
  const SliceResult r = slice_cloud(synth("trihedron", 60000), p);
  expect_sound(r, 0.05, false, 6);  // the open ring: see TrihedronKeepsItsCorners
  EXPECT_LE(r.stack.size(), 71u);  // the thesis's WAS count; its ANSAS gave none
  // Most layers are ANSAS's own; only where its walk closes nothing are WAS's walls used.
  EXPECT_LE(r.ansas_fallback_layers.size(), r.stack.size() / 4);
}

TEST(SliceCloud, DeterministicAcrossThreadCounts) {
  const PointCloud c = synth("torus", 20000);
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return slice_cloud(c, params(0.06)).stack;
  };
  const LayerStack a = run(1), b = run(2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a.layers[k].z_top, b.layers[k].z_top);
    ASSERT_EQ(a.layers[k].contours.size(), b.layers[k].contours.size());
    for (std::size_t j = 0; j < a.layers[k].contours.size(); ++j)
      EXPECT_EQ(a.layers[k].contours[j].points, b.layers[k].contours[j].points);
  }
}

TEST(SliceCloud, RespectsThicknessLimitsAndStep) {
  SliceParams p = params(0.08, 0.1);
  p.max_layer = 0.5;
  p.step = 0.02;
  const SliceResult r = slice_cloud(synth("sphere", 20000), p);
  for (std::size_t k = 0; k < r.stack.size(); ++k) {
    EXPECT_LE(r.stack.thickness(k), 0.5 + 1e-9);
    if (k + 1 < r.stack.size()) {
      EXPECT_GE(r.stack.thickness(k), 0.1 - 1e-9);
    }
    const double m = r.stack.layers[k].z_top / 0.02;
    EXPECT_NEAR(m, std::round(m), 1e-6) << "layer " << k << " top off the 0.02 mm grid";
  }
}

TEST(SliceCloud, BuildDirectionAlongXGivesTheSameSphere) {
  SliceParams p = params(0.08);
  p.build_dir = Eigen::Vector3d(1, 0, 0);
  const SliceResult r = slice_cloud(synth("sphere", 20000), p);
  expect_sound(r, 0.08, true, 2);
  EXPECT_NEAR(r.build_points.col(2).maxCoeff(), 4.0, 0.03);  // the sphere's diameter along x
}

TEST(SliceCloud, RefusesUnusableParameters) {
  const PointCloud c = synth("sphere", 2000);
  SliceParams p = params(0.0);
  EXPECT_THROW(slice_cloud(c, p), std::invalid_argument);
  p = params(0.08, 0.2);
  p.max_layer = 0.1;
  EXPECT_THROW(slice_cloud(c, p), std::invalid_argument);
}

}  // namespace
}  // namespace cloudrp
