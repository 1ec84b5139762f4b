// measure_shape_error and store_shape_error (slicer/error/shape_error.h) against brute
// force: per-layer point counts by half-open slab (top closed), err_3d from the
// independent layered-solid distance (walls plus XOR caps), err_2d from the distance to
// every edge of the layer's own contours, overall maxima, the worst point, points outside
// the z range, and the count over a tolerance.
#include "slicer/error/shape_error.h"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::bf_boundary_distance;
using test::bf_solid_distance;
using test::circle_path;
using test::Rng;
using test::square_path;

constexpr double kTol = 1e-9;  // mm

bool same(double a, double b) { return a == b || std::fabs(a - b) <= kTol; }

// A stack of turned squares and disks shrinking upwards (a rough cone), with one empty
// layer and one zero-thickness layer.
LayerStack cone_stack(Rng& rng) {
  LayerStack s;
  s.z_platform = 0.0;
  double z = 0;
  for (int k = 0; k < 9; ++k) {
    z += k == 4 ? 0.0 : rng.range(0.2, 1.0);
    Layer l;
    l.z_top = z;
    const double r = 10.0 - k + rng.sym(0.3);
    if (k == 6) {
      // empty layer
    } else if (k % 2) {
      l.contours.push_back({square_path(rng.sym(0.5), rng.sym(0.5), r * 0.85, rng.range(0.05, 1.5)), 1});
    } else {
      l.contours.push_back({circle_path(rng.sym(0.5), rng.sym(0.5), r, 64, true, rng.uniform()), 1});
      if (k == 2) l.contours.push_back({circle_path(0, 0, 3, 40, false, 0.2), 1});  // a hole
    }
    s.layers.push_back(std::move(l));
  }
  return s;
}

// A cloud near the stack's surface, plus points below the platform and above the top.
CloudPoints cloud_around(const LayerStack& s, Rng& rng, int n) {
  CloudPoints pts(n, 3);
  const double top = s.layers.back().z_top;
  for (int i = 0; i < n; ++i) {
    const double z = i % 10 == 0 ? (i % 20 == 0 ? rng.range(-1, 0) : rng.range(top, top + 1)) : rng.range(0, top);
    const double ang = rng.range(0, 2 * std::numbers::pi), r = 10.0 - z + rng.sym(1.0);
    pts.row(i) << r * std::cos(ang), r * std::sin(ang), z;
  }
  // exactly on layer boundaries, the platform and the top
  pts.row(1) << 3, 0, s.layers[0].z_top;
  pts.row(2) << 0, 4, s.z_platform;
  pts.row(3) << 1, 1, top;
  return pts;
}

TEST(ShapeError, MatchesBruteForcePerLayerAndOverall) {
  Rng rng{1};
  for (int trial = 0; trial < 6; ++trial) {
    const LayerStack s = cone_stack(rng);
    const CloudPoints pts = cloud_around(s, rng, 400);
    const double tol = 0.5;
    const ShapeError e = measure_shape_error(s, pts, tol);

    std::vector<LayerShapeError> want(s.size());
    double max3 = 0, max2 = 0, max_out = 0;
    std::size_t worst = 0, outside = 0, over = 0;
    for (Eigen::Index i = 0; i < pts.rows(); ++i) {
      const Eigen::Vector3d p = pts.row(i).transpose();
      const double d3 = bf_solid_distance(s, p);
      if (d3 > max3) max3 = d3, worst = static_cast<std::size_t>(i);
      over += d3 > tol;
      std::size_t k = s.size();
      for (std::size_t j = 0; j < s.size(); ++j)
        if (s.z_bottom(j) <= p.z() && (p.z() < s.layers[j].z_top || (j + 1 == s.size() && p.z() <= s.layers[j].z_top))) {
          k = j;
          break;
        }
      if (k == s.size()) {
        ++outside;
        max_out = std::max(max_out, d3);
        continue;
      }
      const double d2 = bf_boundary_distance(test::layer_paths(s.layers[k]), {p.x(), p.y()});
      ++want[k].points;
      want[k].err_3d = std::max(want[k].err_3d, d3);
      want[k].err_2d = std::max(want[k].err_2d, d2);
      max2 = std::max(max2, d2);
    }
    ASSERT_EQ(e.layers.size(), s.size());
    for (std::size_t k = 0; k < s.size(); ++k) {
      EXPECT_EQ(e.layers[k].points, want[k].points) << "layer " << k;
      EXPECT_TRUE(same(e.layers[k].err_3d, want[k].err_3d)) << "layer " << k << ": " << e.layers[k].err_3d << " vs " << want[k].err_3d;
      EXPECT_TRUE(same(e.layers[k].err_2d, want[k].err_2d)) << "layer " << k << ": " << e.layers[k].err_2d << " vs " << want[k].err_2d;
    }
    EXPECT_EQ(e.layers[4].points, 0u);  // the zero-thickness layer holds no slab points
    EXPECT_EQ(e.points, static_cast<std::size_t>(pts.rows()));
    EXPECT_TRUE(same(e.max_3d, max3));
    EXPECT_TRUE(same(e.max_2d, max2)) << e.max_2d << " vs " << max2;
    EXPECT_EQ(e.worst_point, worst);
    EXPECT_EQ(e.outside, outside);
    EXPECT_GT(outside, 0u);
    EXPECT_TRUE(same(e.max_3d_outside, max_out));
    EXPECT_EQ(e.over_tol, over);
    EXPECT_GT(over, 0u);
    // Deterministic, whatever the thread schedule.
    const ShapeError again = measure_shape_error(s, pts, tol);
    EXPECT_EQ(again.max_3d, e.max_3d);
    EXPECT_EQ(again.worst_point, e.worst_point);
    for (std::size_t k = 0; k < s.size(); ++k) EXPECT_EQ(again.layers[k].err_3d, e.layers[k].err_3d);
    // Without a tolerance nothing is counted over it.
    EXPECT_EQ(measure_shape_error(s, pts).over_tol, 0u);
  }
}

TEST(ShapeError, EmptyStackOrCloud) {
  Rng rng{2};
  const LayerStack s = cone_stack(rng);
  const ShapeError no_points = measure_shape_error(s, CloudPoints(0, 3));
  EXPECT_EQ(no_points.layers.size(), s.size());
  EXPECT_EQ(no_points.points, 0u);
  EXPECT_EQ(no_points.max_3d, 0.0);
  const CloudPoints pts = cloud_around(s, rng, 20);
  const ShapeError no_layers = measure_shape_error(LayerStack{}, pts);
  EXPECT_TRUE(no_layers.layers.empty());
  EXPECT_EQ(no_layers.points, 20u);
}

TEST(ShapeError, StoreCopiesThePerLayerFigures) {
  Rng rng{3};
  LayerStack s = cone_stack(rng);
  const ShapeError e = measure_shape_error(s, cloud_around(s, rng, 300));
  EXPECT_TRUE(std::isnan(s.layers[0].err_3d));  // unknown before
  store_shape_error(s, e);
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_EQ(s.layers[k].err_3d, e.layers[k].err_3d);
    EXPECT_EQ(s.layers[k].err_2d, e.layers[k].err_2d);
    EXPECT_EQ(s.layers[k].points, e.layers[k].points);
  }
  // A shorter result leaves the other layers alone.
  ShapeError partial;
  partial.layers.resize(1);
  partial.layers[0].err_3d = 42;
  store_shape_error(s, partial);
  EXPECT_EQ(s.layers[0].err_3d, 42);
  EXPECT_EQ(s.layers[1].err_3d, e.layers[1].err_3d);
}

}  // namespace
}  // namespace cloudrp
