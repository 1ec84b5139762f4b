// part → scan (slicer/error/part_surface_error.h) on exact geometry: clouds sampled on
// cylinders and a tube, stacks built by hand. Each wrong part below is one the
// scan → part measure alone lets through (every point within ε of the part's surface);
// the part → scan measure must fail it. And a brute-force reference: the adaptive
// sampler finds the worst a dense uniform sampling of the same surface finds.
#include "slicer/error/part_surface_error.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "slicer/error/sample_cache.h"
#include "slicer/error/scan_surface.h"
#include "slicer/error/shape_error.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::circle_path;
using test::reversed;

constexpr double kEps = 0.1;     // ε, mm
constexpr double kStep = 0.08;   // cloud sampling, mm
constexpr double kR = 5.0, kH = 4.0;

void add(std::vector<Eigen::Vector3d>& v, double x, double y, double z) { v.emplace_back(x, y, z); }

// Points on the wall of radius r over [0, h], and on the discs / annuli r_in..r_out at
// z = 0 and z = h (top only if `top`).
void cylinder(std::vector<Eigen::Vector3d>& v, double r, double h) {
  const int na = static_cast<int>(std::ceil(2 * std::numbers::pi * r / kStep));
  for (int j = 0; j <= static_cast<int>(h / kStep); ++j)
    for (int i = 0; i < na; ++i) {
      const double a = 2 * std::numbers::pi * (i + 0.5 * (j % 2)) / na;
      add(v, r * std::cos(a), r * std::sin(a), j * kStep);
    }
}
void annulus(std::vector<Eigen::Vector3d>& v, double r_in, double r_out, double z) {
  for (double r = r_in + 0.5 * kStep; r < r_out; r += kStep) {
    const int na = std::max(6, static_cast<int>(std::ceil(2 * std::numbers::pi * r / kStep)));
    for (int i = 0; i < na; ++i) add(v, r * std::cos(2 * std::numbers::pi * i / na), r * std::sin(2 * std::numbers::pi * i / na), z);
  }
}
CloudPoints to_cloud(const std::vector<Eigen::Vector3d>& v) {
  CloudPoints c(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return c;
}

// A closed cylinder: radius 5, height h (4).
CloudPoints closed_cylinder(bool top = true, double h = kH) {
  std::vector<Eigen::Vector3d> v;
  cylinder(v, kR, h);
  annulus(v, 0.0, kR, 0.0);
  if (top) annulus(v, 0.0, kR, h);
  return to_cloud(v);
}

// A tube: radius 5 outside, 2 inside, height 4, closed by annuli.
CloudPoints tube() {
  std::vector<Eigen::Vector3d> v;
  cylinder(v, kR, kH);
  cylinder(v, 2.0, kH);
  annulus(v, 2.0, kR, 0.0);
  annulus(v, 2.0, kR, kH);
  return to_cloud(v);
}

Layer layer(double z_top, Paths loops = {}) {
  Layer l;
  l.z_top = z_top;
  for (Path& p : loops) l.contours.push_back({std::move(p), 1});
  return l;
}
Path disc(double r) { return circle_path(0, 0, r, 512); }

LayerStack stack_of(std::vector<Layer> layers) {
  LayerStack s;
  s.layers = std::move(layers);
  return s;
}

PartSurfaceParams params() { return report_surface_params(kEps); }

TEST(PartSurfaceError, TheTruePartHoldsBothWays) {
  const CloudPoints pts = closed_cylinder();
  const ScanSurface scan(pts);
  const LayerStack s = stack_of({layer(kH, {disc(kR)})});
  const PartSurfaceError e = measure_part_surface_error(s, scan, params());
  // At the rims (sharp edges) the model takes the point distance: at most the spacing.
  EXPECT_LE(e.total.worst, kStep);
  EXPECT_EQ(e.total.area_over, 0.0);
  // Walls 2π·5·4, platform and top π·25 each: all of it sampled.
  EXPECT_NEAR(e.total.area, 2 * std::numbers::pi * kR * kH + 2 * std::numbers::pi * kR * kR, 2.0);
  EXPECT_EQ(measure_shape_error(s, pts, kEps).over_tol, 0u);
}

TEST(PartSurfaceError, AnEmptyMiddleLayerFails) {
  const CloudPoints pts = closed_cylinder();
  const ScanSurface scan(pts);
  const LayerStack s = stack_of({layer(1.95, {disc(kR)}), layer(2.05), layer(kH, {disc(kR)})});
  // Scan → part alone holds: every wall point of the empty slab is within 0.05 of a cap.
  EXPECT_EQ(measure_shape_error(s, pts, kEps).over_tol, 0u);
  const PartSurfaceError e = measure_part_surface_error(s, scan, params());
  EXPECT_GT(e.total.worst, 1.0);  // the caps at 1.95 and 2.05 run across the inside
  EXPECT_GT(e.layers[1].all().area_over, 50.0);
  EXPECT_GT(e.layers[2].all().area_over, 50.0);
  EXPECT_EQ(e.layers[0].all().area_over, 0.0);
}

TEST(PartSurfaceError, AFilledHoleFails) {
  const CloudPoints pts = tube();
  const ScanSurface scan(pts);
  const Paths ring{disc(kR), reversed(disc(2.0))};
  const LayerStack s = stack_of({layer(1.95, ring), layer(2.05, {disc(kR)}), layer(kH, ring)});
  EXPECT_EQ(measure_shape_error(s, pts, kEps).over_tol, 0u);
  const PartSurfaceError e = measure_part_surface_error(s, scan, params());
  EXPECT_GT(e.total.worst, 1.5);  // the hole's centre lies 2 mm from its wall
  EXPECT_GT(e.layers[1].bottom_cap.area_over, 5.0);
  EXPECT_EQ(e.total.area_unscanned, 0.0);  // the hole's wall is scanned: no excuse
}

TEST(PartSurfaceError, HalfACrossSectionMissingFails) {
  const CloudPoints pts = closed_cylinder();
  const ScanSurface scan(pts);
  Path half;
  for (int i = 0; i <= 256; ++i) {
    const double a = -std::numbers::pi / 2 + std::numbers::pi * i / 256;
    half.push_back(to_point(kR * std::cos(a), kR * std::sin(a)));
  }
  const LayerStack s = stack_of({layer(1.95, {disc(kR)}), layer(2.05, {half}), layer(kH, {disc(kR)})});
  EXPECT_EQ(measure_shape_error(s, pts, kEps).over_tol, 0u);
  const PartSurfaceError e = measure_part_surface_error(s, scan, params());
  EXPECT_GT(e.total.worst, 1.0);
  EXPECT_GT(e.layers[1].bottom_cap.area_over, 10.0);
}

TEST(PartSurfaceError, AStepDeeperThanEpsFails) {
  // A flange 0.3 mm wide and 0.1 mm tall on a plain cylinder: every point is within
  // 0.05 of its caps, but its rim stands 0.3 mm off the scanned wall.
  const CloudPoints pts = closed_cylinder();
  const ScanSurface scan(pts);
  const LayerStack s = stack_of({layer(2.0, {disc(kR)}), layer(2.1, {disc(kR + 0.3)}), layer(kH, {disc(kR)})});
  EXPECT_EQ(measure_shape_error(s, pts, kEps).over_tol, 0u);
  const PartSurfaceError e = measure_part_surface_error(s, scan, params());
  EXPECT_NEAR(e.layers[1].walls.worst, 0.3, 0.02);
  EXPECT_NEAR(e.layers[1].walls.area_over, 2 * std::numbers::pi * (kR + 0.3) * 0.1, 0.3);  // all of the rim
  EXPECT_GT(e.layers[1].bottom_cap.worst, kEps);  // the flange's underside, 0.3 wide
  EXPECT_EQ(e.layers[0].walls.area_over, 0.0);
  EXPECT_EQ(e.layers[2].walls.area_over, 0.0);
}

TEST(PartSurfaceError, AWallOffByLessThanEpsHolds) {
  const CloudPoints pts = closed_cylinder();
  const ScanSurface scan(pts);
  const LayerStack s = stack_of({layer(kH, {disc(kR - 0.06)})});
  const PartSurfaceError e = measure_part_surface_error(s, scan, params());
  EXPECT_EQ(e.total.area_over, 0.0);
  EXPECT_LE(e.total.worst, kEps);
}

// Brute force: the part's surface sampled uniformly at ε/16 (walls by arc length and
// height, caps on a square grid inside the XOR region), each sample measured by the same
// scan model. The adaptive sampler's worst lies within its finest cell's reach of it.
double brute_force_worst(const LayerStack& s, const ScanSurface& scan) {
  const double h = kEps / 16;
  double worst = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Paths region = test::layer_paths(s.layers[k]);
    for (const Path& p : region) {
      const std::vector<Eigen::Vector2d> v = test::loop_mm(p);
      for (std::size_t i = 0; i < v.size(); ++i) {
        const Eigen::Vector2d a = v[i], b = v[(i + 1) % v.size()];
        const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / h)));
        for (int u = 0; u < n; ++u)
          for (double z = s.z_bottom(k) + 0.5 * h; z < s.layers[k].z_top; z += h) {
            const Eigen::Vector2d q = a + (b - a) * (u + 0.5) / n;
            worst = std::max(worst, scan.distance({q.x(), q.y(), z}));
          }
      }
    }
    // Caps: the bottom plane of every layer and the top of the last.
    for (int side = 0; side < (k + 1 == s.size() ? 2 : 1); ++side) {
      const double z = side == 0 ? s.z_bottom(k) : s.layers[k].z_top;
      const Layer* below = side == 0 ? (k > 0 ? &s.layers[k - 1] : nullptr) : &s.layers[k];
      const Layer* above = side == 0 ? &s.layers[k] : nullptr;
      for (double x = -6.0; x <= 6.0; x += 4 * h)
        for (double y = -6.0; y <= 6.0; y += 4 * h) {
          const bool in_b = below && test::bf_layer_contains(*below, {x, y});
          const bool in_a = above && test::bf_layer_contains(*above, {x, y});
          if (in_b != in_a) worst = std::max(worst, scan.distance({x, y, z}));
        }
    }
  }
  return worst;
}

TEST(PartSurfaceError, AgreesWithBruteForce) {
  const CloudPoints pts = closed_cylinder();
  const ScanSurface scan(pts);
  for (const LayerStack& s : {stack_of({layer(2.0, {disc(kR)}), layer(2.1, {disc(kR + 0.3)}), layer(kH, {disc(kR)})}),
                              stack_of({layer(1.0, {disc(kR - 0.15)}), layer(kH, {disc(kR)})})}) {
    const PartSurfaceError e = measure_part_surface_error(s, scan, params());
    const double bf = brute_force_worst(s, scan);
    EXPECT_GT(bf, kEps);
    // Where the surface is beyond ε the sampler works at ε/4: its worst is within a
    // finest cell's half-diagonal of the dense maximum, and never above it by more.
    EXPECT_NEAR(e.total.worst, bf, 0.25 * kEps * std::sqrt(0.5));
  }
}

// A sloping wall is farthest from the surface at its rim, and the rim is surface too
// (the cap beside it starts there). A cone r(z) = 5 − z (45°) and a wall of radius
// 3.9626 over z 1–1.2: its top rim lies 0.115 mm from the cone (> ε), its finest cells'
// centres (sampled here at cells of ε, 0.05 mm below the rim) at most 0.08 mm. The
// measure finds the rim.
TEST(PartSurfaceError, ASlopingWallIsMeasuredAtItsRim) {
  std::vector<Eigen::Vector3d> v;
  for (double z = 0; z <= 2.0 + 1e-9; z += 0.04) {
    const double r = 5.0 - z;
    const int na = static_cast<int>(std::ceil(2 * std::numbers::pi * r / 0.04));
    for (int i = 0; i < na; ++i) add(v, r * std::cos(2 * std::numbers::pi * i / na), r * std::sin(2 * std::numbers::pi * i / na), z);
  }
  const ScanSurface scan(to_cloud(v));
  const double rw = 3.8 + 0.115 * std::sqrt(2.0);
  PartSurfaceParams p;
  p.tol = kEps;
  p.finest = kEps;
  p.refine_above = kEps;
  const SurfacePatchError e = wall_error({circle_path(0, 0, rw, 2048)}, 1.0, 1.2, scan, p);
  EXPECT_NEAR(e.worst, 0.115, 0.005);
  EXPECT_NEAR(e.where.z(), 1.2, 1e-9);
  EXPECT_GT(e.area_over, 0.0);
  // Its bottom rim lies inside the cone, 0.026 mm off: within ε.
  const SurfacePatchError low = wall_error({circle_path(0, 0, rw, 2048)}, 1.0, 1.1, scan, p);
  EXPECT_LT(low.worst, kEps);
}

TEST(PartSurfaceError, OpeningsOfTheScanAreCountedApart) {
  // A tall cylinder scanned without its top: the part's top cap faces no data (its
  // nearest scanned points are the open rim's). (Were the far side of the part nearer
  // than the rim — a short cylinder — the cap would be measured against it and fail:
  // an opening can be taken for an error, never an error for an opening.)
  const CloudPoints pts = closed_cylinder(false, 12.0);
  const ScanSurface scan(pts);
  const LayerStack s = stack_of({layer(12.0, {disc(kR)})});
  const PartSurfaceError e = measure_part_surface_error(s, scan, params());
  EXPECT_GT(e.layers[0].top_cap.area_unscanned, 0.8 * std::numbers::pi * kR * kR);
  // A band along the open rim, within the rim points' neighbourhood, is measured against
  // the wall's plane (locally a sample there cannot be told from a wall standing off
  // the surface): at most a neighbourhood's width, and no error elsewhere.
  EXPECT_LT(e.total.area_over, 2 * std::numbers::pi * kR * 0.3);
  EXPECT_LT(e.total.worst, 0.3);
  EXPECT_EQ(e.layers[0].walls.area_over, 0.0);
}

// A plate scanned standing on a table (radius 5, 1 mm thick, its bottom never seen):
// the platform's middle lies nearer the plate's own top (1 mm) than its rim. It is no
// error: the scan holds no level face at the platform, so nothing measured says where
// the bottom is. It is counted apart; the walls and the top are judged as ever.
CloudPoints open_plate(double r_hole = 0.0) {
  std::vector<Eigen::Vector3d> v;
  cylinder(v, kR, 1.0);
  if (r_hole > 0) cylinder(v, r_hole, 1.0);
  annulus(v, r_hole, kR, 1.0);
  return to_cloud(v);
}

TEST(PartSurfaceError, APlatformTheScanNeverSawIsCountedApart) {
  const ScanSurface scan(open_plate());
  const PartSurfaceError e = measure_part_surface_error(stack_of({layer(1.0, {disc(kR)})}), scan, params());
  EXPECT_GT(e.layers[0].bottom_cap.area_unscanned, 0.9 * std::numbers::pi * kR * kR);
  EXPECT_LE(e.total.worst, kStep);
  EXPECT_EQ(e.total.area_over, 0.0);
}

TEST(PartSurfaceError, AHoleFilledDownToAnUnseenPlatformStillFails) {
  // The plate with a 2 mm bore, the stack's disc filling it: the platform under the
  // bore is not judged (unseen), the top over it is, 2 mm from the bore's wall.
  const ScanSurface scan(open_plate(2.0));
  const PartSurfaceError e = measure_part_surface_error(stack_of({layer(1.0, {disc(kR)})}), scan, params());
  EXPECT_GT(e.layers[0].top_cap.worst, 1.5);
  EXPECT_GT(e.layers[0].top_cap.area_over, 5.0);
}

TEST(PartSurfaceError, AScannedPlatformIsJudged) {
  // The same plate with its bottom scanned: the platform is measured, none of it apart.
  std::vector<Eigen::Vector3d> v;
  cylinder(v, kR, 1.0);
  annulus(v, 0.0, kR, 0.0);
  annulus(v, 0.0, kR, 1.0);
  const ScanSurface scan(to_cloud(v));
  const PartSurfaceError e = measure_part_surface_error(stack_of({layer(1.0, {disc(kR)})}), scan, params());
  EXPECT_EQ(e.layers[0].bottom_cap.area_unscanned, 0.0);
  EXPECT_NEAR(e.layers[0].bottom_cap.area, std::numbers::pi * kR * kR, 1.0);
  EXPECT_LE(e.total.worst, kStep);
}

TEST(PartSurfaceError, StopAtFirstStillFails) {
  const CloudPoints pts = closed_cylinder();
  const ScanSurface scan(pts);
  PartSurfaceParams p = params();
  p.stop_at_first = true;
  const LayerSurfaceError e =
      layer_surface_error({disc(kR)}, {disc(kR + 0.3)}, 2.0, 2.1, false, scan, p);
  EXPECT_FALSE(e.all().holds(kEps));
  const LayerSurfaceError ok = layer_surface_error({disc(kR)}, {disc(kR)}, 2.0, 2.1, false, scan, p);
  EXPECT_TRUE(ok.all().holds(kEps));
}

// The thickness search keeps the cap samples of a plane (SampleCache) for the next
// candidate of the same layer: caps of different regions on one plane share the grid, so
// the second cap is served partly from the first's samples, and every figure is what the
// sampler finds without the cache.
TEST(PartSurfaceError, KeptCapSamplesGiveTheSameFigures) {
  const CloudPoints pts = tube();
  const ScanSurface scan(pts);
  const PartSurfaceParams plain = params();
  SampleCache cache;
  PartSurfaceParams kept = plain;
  kept.cap_cache = &cache;
  const Paths ring{disc(kR), reversed(disc(2.0))};
  const Paths wider{disc(kR + 0.3), reversed(disc(2.0))}, filled{disc(kR)};
  // Two planes through one cache: the bottom (z 0) and mid-height (z 2, no scan there),
  // so a sample kept on one plane must not answer for the other.
  for (const double z : {0.0, 2.0, 0.0})
  for (const Paths* region : {&ring, &wider, &filled, &ring}) {
    const SurfacePatchError a = cap_error({}, *region, z, scan, plain);
    const SurfacePatchError b = cap_error({}, *region, z, scan, kept);
    EXPECT_EQ(a.worst, b.worst);
    EXPECT_EQ(a.where, b.where);
    EXPECT_EQ(a.area, b.area);
    EXPECT_EQ(a.area_over, b.area_over);
    EXPECT_EQ(a.area_unscanned, b.area_unscanned);
    EXPECT_EQ(a.samples, b.samples);
  }
  EXPECT_GT(cache.size(), 0u);
}

// The search moves a wall by where the first failing sample lies, so which sample that is
// must not depend on the threads: a wall 0.3 mm out everywhere and a cap beyond ε over a
// ring give the same first failure, figure for figure, on one thread and on four, run
// after run.
TEST(PartSurfaceError, StopAtFirstFindsTheSameSampleWhateverTheThreads) {
  const CloudPoints pts = closed_cylinder();
  const ScanSurface scan(pts);
  PartSurfaceParams p = params();
  p.stop_at_first = true;
  auto run = [&](int threads, const Paths& below, const Paths& region) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return layer_surface_error(below, region, 2.0, 2.1, false, scan, p);
  };
  const Paths inside{disc(kR - 0.3)}, outside{disc(kR + 0.3)}, exact{disc(kR)};
  for (const auto& [below, region] : {std::pair{exact, outside}, std::pair{inside, exact}}) {
    const LayerSurfaceError one = run(1, below, region);
    ASSERT_FALSE(one.all().holds(kEps));
    for (int k = 0; k < 5; ++k) {
      const LayerSurfaceError four = run(4, below, region);
      EXPECT_EQ(four.all().worst, one.all().worst);
      EXPECT_EQ(four.all().where, one.all().where);
      EXPECT_EQ(four.all().area, one.all().area);
      EXPECT_EQ(four.all().area_over, one.all().area_over);
    }
  }
}

}  // namespace
}  // namespace cloudrp
