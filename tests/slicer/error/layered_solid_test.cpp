// LayeredSolid (slicer/error/layered_solid.h): the true 3D distance to a layer stack's
// surface against an independent brute force written from the header's definition (walls:
// every contour edge of every layer over its slab; caps: A_{i-1} XOR A_i on every layer
// boundary plane, by even-odd point-in-polygon over all edges), on thousands of points
// around random stacks of 1–12 layers of circles, squares and annuli of varying size,
// with empty and zero-thickness layers. Also the Horizon (layers 0..last, top cap only if
// top_cap), stop_below, distance_2d, layer_of and incremental construction.
#include "slicer/error/layered_solid.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::bf_boundary_distance;
using test::bf_solid_distance;
using test::circle_path;
using test::Rng;
using test::square_path;
using V3 = Eigen::Vector3d;

constexpr double kTol = 1e-9;  // mm

// One layer's contours: empty, a disk, a turned square, an annulus, a square with a square
// hole, or two disjoint pieces — centred near the origin with a random offset, so that
// neighbouring layers differ and their caps are real. Squares are turned by a random angle
// (an axis-aligned lone square trips a RegionIndex bug, see the skipped test below).
Paths random_layer(Rng& rng) {
  const double cx = rng.sym(3), cy = rng.sym(3), r = rng.range(1.5, 10);
  const double turn = rng.range(0.01, 1.5), phase = rng.uniform();
  const int n = 16 + static_cast<int>(rng.index(48));
  switch (rng.index(7)) {
    case 0: return {};
    case 1: return {circle_path(cx, cy, r, n, true, phase)};
    case 2: return {square_path(cx, cy, r, turn)};
    case 3: return {circle_path(cx, cy, r, n, true, phase), circle_path(cx, cy, rng.range(0.3, 0.8) * r, n, false, phase)};
    case 4: return {square_path(cx, cy, r, turn), square_path(cx + 0.1, cy, rng.range(0.2, 0.6) * r, turn + 0.3, false)};
    case 5: return {circle_path(cx - 8, cy, std::min(r, 3.5), n, true, phase), square_path(cx + 8, cy, std::min(r, 3.5) / 1.5, turn)};
    default: return {circle_path(cx, cy, r, n, true, phase), circle_path(cx, cy, 0.7 * r, n, false, phase),
                     circle_path(cx, cy, 0.4 * r, n, true, phase)};  // ring with an island
  }
}

LayerStack random_stack(Rng& rng) {
  LayerStack s;
  s.z_platform = rng.uniform() < 0.5 ? 0.0 : rng.range(-2, 2);
  const std::size_t n = 1 + rng.index(12);
  const std::size_t zero = rng.uniform() < 0.4 ? rng.index(n) : n;  // a zero-thickness layer
  double z = s.z_platform;
  for (std::size_t k = 0; k < n; ++k) {
    if (k != zero) z += rng.range(0.05, 1.5);
    Layer l;
    l.z_top = z;
    for (Path& p : random_layer(rng)) l.contours.push_back({std::move(p), 1});
    s.layers.push_back(std::move(l));
  }
  return s;
}

// Points around a stack: uniform in a box around it (above and below too), near each cap
// plane, near the rims (edge points at slab boundaries), inside slabs next to the walls,
// and far away.
std::vector<V3> probe_points(const LayerStack& s, Rng& rng, int count) {
  std::vector<V3> pts;
  const double zlo = s.z_platform, zhi = s.layers.back().z_top;
  auto plane = [&](std::size_t i) { return i == 0 ? s.z_platform : s.layers[i - 1].z_top; };
  auto edge_point = [&](V3& out) {
    const Layer& l = s.layers[rng.index(s.size())];
    if (l.contours.empty()) return false;
    const Path& p = l.contours[rng.index(l.contours.size())].points;
    const std::size_t i = rng.index(p.size());
    const Eigen::Vector2d a = test::mm_of(p[i]), b = test::mm_of(p[(i + 1) % p.size()]);
    const Eigen::Vector2d m = a + rng.uniform() * (b - a);
    out = V3(m.x(), m.y(), 0);
    return true;
  };
  while (static_cast<int>(pts.size()) < count) {
    const double kind = rng.uniform();
    V3 p(rng.sym(16), rng.sym(16), rng.range(zlo - 3, zhi + 3));
    if (kind < 0.25) {
      // uniform
    } else if (kind < 0.5) {  // near a cap plane
      const double off = std::pow(10.0, rng.range(-6, -0.5)) * (rng.uniform() < 0.5 ? -1 : 1);
      p.z() = plane(rng.index(s.size() + 1)) + off;
      p.x() = rng.sym(11), p.y() = rng.sym(11);
    } else if (kind < 0.75) {  // near a rim
      if (!edge_point(p)) continue;
      p.x() += std::pow(10.0, rng.range(-6, 0)) * rng.sym(1);
      p.y() += std::pow(10.0, rng.range(-6, 0)) * rng.sym(1);
      p.z() = plane(rng.index(s.size() + 1)) + std::pow(10.0, rng.range(-6, 0)) * rng.sym(1);
    } else if (kind < 0.95) {  // in a slab, next to a wall
      if (!edge_point(p)) continue;
      p.x() += rng.sym(0.5), p.y() += rng.sym(0.5);
      p.z() = rng.range(zlo, zhi);
    } else {  // far
      p = V3(rng.sym(300), rng.sym(300), rng.range(zlo - 200, zhi + 200));
    }
    pts.push_back(p);
  }
  return pts;
}

std::string where(const V3& p, std::size_t stack) {
  return "stack " + std::to_string(stack) + " p (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
         ", " + std::to_string(p.z()) + ")";
}

TEST(LayeredSolid, DistanceMatchesBruteForceOnRandomStacks) {
  Rng rng{1};
  int checked = 0, bad = 0;
  std::string first;
  for (std::size_t st = 0; st < 60; ++st) {
    const LayerStack s = random_stack(rng);
    const LayeredSolid solid(s);
    ASSERT_EQ(solid.size(), s.size());
    for (const V3& p : probe_points(s, rng, 200)) {
      const double want = bf_solid_distance(s, p), got = solid.distance(p);
      ++checked;
      if (!(std::fabs(got - want) <= kTol) && bad++ == 0)
        first = where(p, st) + ": got " + std::to_string(got) + " want " + std::to_string(want);
    }
  }
  EXPECT_EQ(bad, 0) << "of " << checked << "; first " << first;
}

TEST(LayeredSolid, HorizonLimitsTheLayersAndTheTopCap) {
  Rng rng{2};
  int bad = 0;
  std::string first;
  for (std::size_t st = 0; st < 30; ++st) {
    const LayerStack s = random_stack(rng);
    const LayeredSolid solid(s);
    for (const V3& p : probe_points(s, rng, 100)) {
      LayeredSolid::Horizon h;
      h.last = rng.index(s.size() + 2);  // beyond the top too: all layers
      h.top_cap = rng.uniform() < 0.5;
      const double want = bf_solid_distance(s, p, h.last, h.top_cap), got = solid.distance(p, h);
      if (!(std::fabs(got - want) <= kTol || (want == test::kInfinity && got == want)) && bad++ == 0)
        first = where(p, st) + " last " + std::to_string(h.last) + " top_cap " + std::to_string(h.top_cap) +
                ": got " + std::to_string(got) + " want " + std::to_string(want);
    }
  }
  EXPECT_EQ(bad, 0) << "first " << first;
}

TEST(LayeredSolid, StopBelowAnswersAtOrBelowTheBoundExactlyWhenTheDistanceIs) {
  Rng rng{3};
  int bad = 0, below = 0, above = 0;
  std::string first;
  for (std::size_t st = 0; st < 30; ++st) {
    const LayerStack s = random_stack(rng);
    const LayeredSolid solid(s);
    for (const V3& p : probe_points(s, rng, 100)) {
      LayeredSolid::Horizon h;
      if (rng.uniform() < 0.5) {
        h.last = rng.index(s.size());
        h.top_cap = rng.uniform() < 0.5;
      }
      const double truth = bf_solid_distance(s, p, h.last, h.top_cap);
      const double stop = std::pow(10.0, rng.range(-4, 0.7));
      if (std::fabs(truth - stop) <= kTol) continue;  // too close to call
      const double got = solid.distance(p, h, stop);
      bool ok;
      if (truth < stop)
        ok = got <= stop && got >= truth - kTol;  // some value within the bound, never below the truth
      else
        ok = got == truth || std::fabs(got - truth) <= kTol;  // the exact distance
      (truth < stop ? below : above)++;
      if (!ok && bad++ == 0)
        first = where(p, st) + " stop " + std::to_string(stop) + ": got " + std::to_string(got) + " true " +
                std::to_string(truth);
    }
  }
  EXPECT_EQ(bad, 0) << "first " << first;
  EXPECT_GT(below, 300);  // both sides of the bound are exercised
  EXPECT_GT(above, 300);
}

TEST(LayeredSolid, WithinIsTheBoundedDistanceWithinTheBound) {
  // within(p, h, tol) must answer exactly distance(p, h, tol) <= tol — bit for bit the
  // same decision (the thickness search's judge switched from one to the other without
  // a stack changing) — and agree with the brute force away from the bound; with an
  // extra layer on top too.
  Rng rng{5};
  int differ = 0, wrong = 0, in = 0, out = 0;
  std::string first;
  for (std::size_t st = 0; st < 30; ++st) {
    const LayerStack s = random_stack(rng);
    if (s.size() < 2) continue;
    // The stack less its top layer, and that layer as the extra one.
    LayerStack lower = s;
    lower.layers.pop_back();
    const LayeredSolid solid(lower);
    const RegionIndex top(contour_paths(s.layers.back()));
    const LayeredSolid::ExtraLayer extra{s.layers.back().z_top, &top};
    for (const V3& p : probe_points(s, rng, 100)) {
      LayeredSolid::Horizon h;
      if (rng.uniform() < 0.5) {
        h.last = rng.index(s.size());
        h.top_cap = rng.uniform() < 0.5;
      }
      const double tol = std::pow(10.0, rng.range(-3, 0.7));
      const bool got = solid.within(p, h, tol, &extra);
      if (got != (solid.distance(p, h, tol, &extra) <= tol) && differ++ == 0)
        first = where(p, st) + " tol " + std::to_string(tol);
      const double truth = bf_solid_distance(s, p, h.last, h.top_cap);
      if (std::fabs(truth - tol) > kTol && got != (truth <= tol)) ++wrong;
      (got ? in : out)++;
    }
  }
  EXPECT_EQ(differ, 0) << "first " << first;
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(in, 300);  // both answers are exercised
  EXPECT_GT(out, 300);
}

TEST(LayeredSolid, KnownDistancesOnAStepPyramid) {
  // Disk r 10 over [0, 1], disk r 5 over [1, 2] (concentric). Vertex counts high so that
  // the polygons are close to the circles; distances are checked against the polygons.
  LayerStack s;
  s.layers.resize(2);
  s.layers[0].z_top = 1;
  s.layers[0].contours.push_back({circle_path(0, 0, 10, 720, true, 0.001), 1});
  s.layers[1].z_top = 2;
  s.layers[1].contours.push_back({circle_path(0, 0, 5, 720, true, 0.001), 1});
  const LayeredSolid solid(s);
  // Above the step (annulus cap at z = 1): the cap, 0.25 below.
  EXPECT_NEAR(solid.distance(V3(7.5, 0, 1.25)), 0.25, kTol);
  // Inside the lower slab, centre: the platform cap 0.5 below, the step cap 0.5 above.
  EXPECT_NEAR(solid.distance(V3(0, 0, 0.5)), 0.5, kTol);
  // Inside both layers near the shared plane: no cap there (A0 XOR A1 is the annulus).
  EXPECT_NEAR(solid.distance(V3(0, 0, 1.001)), 0.999, kTol);
  // Beside the upper layer above the lower one's top: nearest is the step cap or wall.
  EXPECT_NEAR(solid.distance(V3(5.5, 0, 1.9)), bf_solid_distance(s, V3(5.5, 0, 1.9)), kTol);
  // Without the top cap (a layer may still come above): the top plane is no surface.
  LayeredSolid::Horizon open;
  open.top_cap = false;
  // Without the top cap, the nearest surface of (0, 0, 1.9) is the platform under both.
  EXPECT_NEAR(solid.distance(V3(0, 0, 1.9), open), 1.9, kTol);
  EXPECT_NEAR(solid.distance(V3(0, 0, 1.9)), 0.1, kTol);
  // Only layer 0, capped: its top is the cap.
  LayeredSolid::Horizon one;
  one.last = 0;
  EXPECT_NEAR(solid.distance(V3(0, 0, 1.9), one), 0.9, kTol);
  // Far below: straight up to the platform cap.
  EXPECT_NEAR(solid.distance(V3(1, 1, -40)), 40, kTol);
}

TEST(LayeredSolid, EmptyStacksAndEmptyLayers) {
  const LayeredSolid none{LayerStack{}};
  EXPECT_EQ(none.size(), 0u);
  EXPECT_EQ(none.distance(V3(0, 0, 0)), RegionIndex::kInf);
  LayerStack s;
  s.layers.resize(3);
  s.layers[0].z_top = 1;
  s.layers[1].z_top = 2;
  s.layers[2].z_top = 3;
  const LayeredSolid all_empty(s);
  EXPECT_EQ(all_empty.distance(V3(0, 0, 1.5)), RegionIndex::kInf);
  // An empty layer between two squares: both squares' caps face the gap.
  s.layers[0].contours.push_back({square_path(0, 0, 4, 0.2), 1});
  s.layers[2].contours.push_back({square_path(0, 0, 4, 0.2), 1});
  const LayeredSolid gap(s);
  EXPECT_NEAR(gap.distance(V3(0, 0, 1.3)), 0.3, kTol);
  EXPECT_NEAR(gap.distance(V3(0, 0, 1.8)), 0.2, kTol);
  for (const V3& p : {V3(0.5, -1, 1.5), V3(3.9, 0, 2.5), V3(7, 7, 0.5)})
    EXPECT_NEAR(gap.distance(p), bf_solid_distance(s, p), kTol) << p.transpose();
}

TEST(LayeredSolid, LayerOfFindsTheHalfOpenSlab) {
  Rng rng{4};
  for (int st = 0; st < 30; ++st) {
    const LayerStack s = random_stack(rng);
    const LayeredSolid solid(s);
    std::vector<double> zs{s.z_platform, s.layers.back().z_top, s.z_platform - 1e-12,
                           s.layers.back().z_top + 1e-12};
    for (const Layer& l : s.layers) zs.push_back(l.z_top);
    for (int k = 0; k < 50; ++k) zs.push_back(rng.range(s.z_platform - 1, s.layers.back().z_top + 1));
    for (double z : zs) {
      // brute force: the first layer with z_bottom <= z < z_top, the top slab closed
      std::size_t want = s.size();
      for (std::size_t k = 0; k < s.size(); ++k) {
        const bool top = k + 1 == s.size();
        if (s.z_bottom(k) <= z && (z < s.layers[k].z_top || (top && z <= s.layers[k].z_top))) {
          want = k;
          break;
        }
      }
      EXPECT_EQ(solid.layer_of(z), want) << "stack " << st << " z " << z;
      EXPECT_EQ(layer_at(s, z), want) << "stack " << st << " z " << z;
    }
  }
}

TEST(LayeredSolid, Distance2dIsTheDistanceToTheLayersOwnContours) {
  Rng rng{5};
  for (int st = 0; st < 10; ++st) {
    const LayerStack s = random_stack(rng);
    const LayeredSolid solid(s);
    for (const V3& p : probe_points(s, rng, 60))
      for (std::size_t k = 0; k < s.size(); ++k) {
        const double want = bf_boundary_distance(test::layer_paths(s.layers[k]), {p.x(), p.y()});
        const double got = solid.distance_2d(p, k);
        EXPECT_TRUE(std::fabs(got - want) <= kTol || (want == test::kInfinity && got == want))
            << "layer " << k << ": got " << got << " want " << want;
      }
    EXPECT_EQ(solid.distance_2d(V3(0, 0, 0), s.size()), RegionIndex::kInf);
  }
}

TEST(LayeredSolid, IncrementalConstructionEqualsTheStack) {
  Rng rng{6};
  for (int st = 0; st < 10; ++st) {
    const LayerStack s = random_stack(rng);
    LayeredSolid inc;
    inc.set_platform(s.z_platform);
    for (const Layer& l : s.layers) {
      // push a wrong guess, replace it, push and pop a spare: as the thickness search does
      inc.push_layer(l.z_top + 5, {square_path(0, 0, 1, 0.3)});
      inc.set_last_layer(l.z_top, test::layer_paths(l));
      inc.push_layer(l.z_top + 1, {square_path(0, 0, 2, 0.1)});
      inc.pop_layer();
    }
    const LayeredSolid whole(s);
    ASSERT_EQ(inc.size(), whole.size());
    for (std::size_t k = 0; k < s.size(); ++k) {
      EXPECT_EQ(inc.z_bottom(k), whole.z_bottom(k));
      EXPECT_EQ(inc.z_top(k), whole.z_top(k));
    }
    for (const V3& p : probe_points(s, rng, 60)) EXPECT_EQ(inc.distance(p), whole.distance(p));
  }
}

TEST(LayeredSolid, AxisAlignedSquareLayer) {
  // One layer: the square [0, 10]² over [0, 1]. The point (15, 5, 0.5) is 5 mm beside the
  // wall, not 0.5 above the platform (the index's cell centre falls on the corner).
  LayerStack s;
  s.layers.resize(1);
  s.layers[0].z_top = 1;
  s.layers[0].contours.push_back({test::rect_path(0, 0, 10, 10), 1});
  const LayeredSolid solid(s);
  EXPECT_NEAR(solid.distance(V3(15, 5, 0.5)), 5.0, kTol);
  EXPECT_NEAR(bf_solid_distance(s, V3(15, 5, 0.5)), 5.0, kTol);
}

}  // namespace
}  // namespace cloudrp
