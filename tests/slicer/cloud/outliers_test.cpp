// detect_outliers (slicer/cloud/outliers.h): the rule against a brute-force reference
// written from the header, and issue 14's cases — the thesis sphere with 14 isolated
// strays and a cluster of 30 slices into the same layers and loops as the clean sphere,
// every stray reported with its rule; no clean synthetic cloud loses a point; a thin
// real spike of 200 points is kept.
#include "slicer/cloud/outliers.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <string>
#include <vector>

#include "slicer/cloud/point_spacing.h"
#include "slicer/error/layered_solid.h"
#include "slicer/slicing/slice_cloud.h"
#include "slicer/synth/synth_shape.h"
#include "tests/support/brute_force_geometry.h"
#include "tests/support/stray_points.h"

namespace cloudrp {
namespace {

CloudPoints synth(const std::string& name, std::size_t points, std::uint64_t seed = 1) {
  SynthRequest r;
  r.seed = seed;
  r.points = points;
  return synth_shape(name, r);
}

std::vector<std::size_t> rows(std::size_t from, std::size_t count) {
  std::vector<std::size_t> v(count);
  std::iota(v.begin(), v.end(), from);
  return v;
}

// The rule of outliers.h, from its definitions, by brute force: 0 kept, 1 isolated,
// 2 small cluster.
std::vector<int> brute_force_rule(const CloudPoints& p, double spacing, const OutlierParams& o) {
  const auto n = static_cast<std::size_t>(p.rows());
  const std::size_t k = o.k;
  auto d2 = [&](std::size_t a, std::size_t b) {
    return (p.row(static_cast<Eigen::Index>(a)) - p.row(static_cast<Eigen::Index>(b))).squaredNorm();
  };
  std::vector<std::vector<std::size_t>> nbr(n);
  std::vector<double> mean(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::pair<double, std::size_t>> all;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) all.emplace_back(d2(i, j), j);
    std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end());
    double s = 0;
    for (std::size_t t = 0; t < k; ++t) {
      nbr[i].push_back(all[t].second);
      s += std::sqrt(all[t].first);
    }
    mean[i] = s / static_cast<double>(k);
  }
  const double med = median_of(mean);
  std::vector<double> dev(n);
  for (std::size_t i = 0; i < n; ++i) dev[i] = std::fabs(mean[i] - med);
  const double mad = median_of(dev);
  const double t_global =
      o.distance_mm > 0 ? o.distance_mm : std::max(med + o.mad_factor * 1.4826 * mad, o.median_factor * med);
  std::vector<int> flag(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> around;
    for (std::size_t j : nbr[i]) around.push_back(mean[j]);
    if (mean[i] > t_global && mean[i] > o.local_factor * median_of(around)) flag[i] = 1;
  }
  // Components of the radius graph over the points not isolated.
  const double link = o.link_mm > 0 ? o.link_mm : o.link_factor * spacing;
  const std::size_t c_max = o.cluster_points > 0 ? o.cluster_points : std::max<std::size_t>(100, n / 1000);
  std::vector<int> comp(n, -1);
  std::vector<std::size_t> size;
  for (std::size_t s = 0; s < n; ++s) {
    if (flag[s] || comp[s] >= 0) continue;
    const int id = static_cast<int>(size.size());
    size.push_back(0);
    std::queue<std::size_t> q;
    q.push(s);
    comp[s] = id;
    while (!q.empty()) {
      const std::size_t a = q.front();
      q.pop();
      ++size.back();
      for (std::size_t b = 0; b < n; ++b)
        if (!flag[b] && comp[b] < 0 && d2(a, b) <= link * link) {
          comp[b] = id;
          q.push(b);
        }
    }
  }
  const std::size_t largest = size.empty() ? 0 : *std::max_element(size.begin(), size.end());
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t s = flag[i] ? 0 : size[static_cast<std::size_t>(comp[i])];
    if (!flag[i] && s <= c_max && s < largest) flag[i] = 2;
  }
  return flag;
}

// A random surface (a lumpy ball of radius ~1.5 sampled uniformly at random) with
// strays at random and two detached clusters of 12 and 40 points.
CloudPoints random_scene(std::uint64_t seed) {
  test::Rng rng{seed};
  const int body = 1500, strays = 12;
  CloudPoints p(body + strays + 12 + 40, 3);
  int row = 0;
  for (int i = 0; i < body; ++i) {
    Eigen::Vector3d d(rng.sym(1), rng.sym(1), rng.sym(1));
    while (d.norm() < 1e-3 || d.norm() > 1) d = {rng.sym(1), rng.sym(1), rng.sym(1)};
    d.normalize();
    const double r = 1.5 + 0.2 * std::sin(3 * d.x()) + rng.sym(0.01);
    p.row(row++) = (r * d).transpose();
  }
  for (int i = 0; i < strays; ++i) {
    const Eigen::Vector3d d = test::spiral_direction(i, strays);
    p.row(row++) = ((2.2 + rng.range(0, 1.0)) * d).transpose();
  }
  for (const auto& [count, centre] : {std::pair{12, Eigen::Vector3d(3.5, 0, 0)}, std::pair{40, Eigen::Vector3d(0, -3.5, 1)}})
    for (int i = 0; i < count; ++i)
      p.row(row++) = (centre + 0.12 * std::cbrt(rng.uniform()) * test::spiral_direction(i, count)).transpose();
  return p;
}

TEST(DetectOutliers, MatchesTheBruteForceRule) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const CloudPoints p = random_scene(seed);
    const double spacing = point_spacing(p);
    OutlierParams small;  // clusters of at most 20: the 12 go, the 40 stay
    small.cluster_points = 20;
    OutlierParams fixed;  // thresholds in mm
    fixed.distance_mm = 0.5;
    fixed.link_mm = 0.3;
    for (const OutlierParams& o : {OutlierParams{}, small, fixed}) {
      const std::vector<int> want = brute_force_rule(p, spacing, o);
      const OutlierResult got = detect_outliers(p, o);
      std::vector<int> flag(static_cast<std::size_t>(p.rows()), 0);
      for (std::size_t t = 0; t < got.size(); ++t)
        flag[got.index[t]] = got.rule[t] == OutlierRule::isolated ? 1 : 2;
      std::size_t wrong = 0;
      for (std::size_t i = 0; i < flag.size(); ++i) wrong += flag[i] != want[i];
      EXPECT_EQ(wrong, 0u) << "seed " << seed << ": " << got.size() << " found, "
                           << std::count_if(want.begin(), want.end(), [](int f) { return f != 0; })
                           << " by brute force";
      EXPECT_TRUE(std::is_sorted(got.index.begin(), got.index.end()));
      EXPECT_EQ(got.isolated_count + got.cluster_count, got.size());
    }
    // The scene's own strays are what the defaults find: 12 isolated, 12 + 40 in clusters.
    const OutlierResult d = detect_outliers(p);
    EXPECT_EQ(d.isolated_count, 12u) << "seed " << seed;
    EXPECT_EQ(d.cluster_count, 52u) << "seed " << seed;
    EXPECT_EQ(d.clusters, 2u) << "seed " << seed;
  }
}

TEST(DetectOutliers, OffLeavesEveryPoint) {
  OutlierParams off;
  off.enabled = false;
  EXPECT_TRUE(detect_outliers(random_scene(1), off).empty());
}

TEST(DetectOutliers, SameResultWithOneAndTwoThreads) {
  const CloudPoints p = test::add_sphere_strays(synth("sphere", 20000));
  OutlierResult one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = detect_outliers(p);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = detect_outliers(p);
  }
  EXPECT_EQ(one.index, two.index);
  EXPECT_EQ(one.mean_knn_mm, two.mean_knn_mm);
}

TEST(DetectOutliers, BadParametersThrow) {
  OutlierParams p;
  p.k = 0;
  EXPECT_THROW(check_outlier_params(p), std::invalid_argument);
  p = {};
  p.distance_mm = -1;
  EXPECT_THROW(check_outlier_params(p), std::invalid_argument);
  p = {};
  p.link_mm = std::nan("");
  EXPECT_THROW(check_outlier_params(p), std::invalid_argument);
}

// Issue 14: every stray of the sphere reported, by the rule that fits it, and nothing else.
TEST(DetectOutliers, SphereStraysAreEveryOneReported) {
  for (std::size_t points : {std::size_t{20000}, std::size_t{0}}) {  // reduced and the thesis's density
    const CloudPoints clean = synth("sphere", points);
    const CloudPoints p = test::add_sphere_strays(clean);
    const auto n = static_cast<std::size_t>(clean.rows());
    const OutlierResult o = detect_outliers(p);
    std::vector<std::size_t> want = rows(n, test::kIsolatedStrays + test::kClusterStrays);
    EXPECT_EQ(o.index, want) << points << " points";
    ASSERT_EQ(o.size(), want.size());
    for (std::size_t t = 0; t < o.size(); ++t)
      EXPECT_EQ(o.rule[t], t < test::kIsolatedStrays ? OutlierRule::isolated : OutlierRule::small_cluster)
          << "stray " << t;
    EXPECT_EQ(o.clusters, 1u);
  }
}

// Issue 14: the part ignores the strays — the same layers, and the same loops in each,
// as the clean sphere (the stray-free rows are the clean cloud, so the part is that of
// the clean sphere). What --outliers off does to it is bench/outliers.sh's.
TEST(DetectOutliers, SphereWithStraysSlicesAsTheCleanSphere) {
  PointCloud clean, strays;
  clean.points = synth("sphere", 20000);
  strays.points = test::add_sphere_strays(clean.points);
  SliceParams sp;
  sp.tol = 0.08;
  sp.min_layer = 0.04;
  sp.measure = false;
  const SliceResult a = slice_cloud(clean, sp);
  const SliceResult b = slice_cloud(strays, sp);
  EXPECT_TRUE(a.outliers.empty());
  EXPECT_EQ(b.outliers.size(), 44u);
  ASSERT_EQ(a.stack.size(), b.stack.size());
  for (std::size_t k = 0; k < a.stack.size(); ++k) {
    const Layer &la = a.stack.layers[k], &lb = b.stack.layers[k];
    EXPECT_DOUBLE_EQ(la.z_top, lb.z_top) << "layer " << k;
    ASSERT_EQ(la.contours.size(), lb.contours.size()) << "layer " << k;
    for (std::size_t c = 0; c < la.contours.size(); ++c)
      EXPECT_EQ(la.contours[c].points.size(), lb.contours[c].points.size()) << "layer " << k << " loop " << c;
  }
  EXPECT_EQ(b.build_points.rows(), clean.points.rows());
  EXPECT_EQ(b.outlier_points.rows(), 44);
  // The comparison means something: every stray lies beyond ε of that part, so kept
  // it would have had to become material (each a speck, the layers around it thinner).
  const LayeredSolid solid(a.stack);
  for (Eigen::Index i = 0; i < b.outlier_points.rows(); ++i)
    EXPECT_GT(solid.distance(b.outlier_points.row(i).transpose()), sp.tol) << "stray " << i;
}

// Issue 14: the defaults never touch a clean cloud — every synthetic case, at two
// densities and two seeds.
TEST(DetectOutliers, CleanSynthCloudsLoseNoPoint) {
  for (const std::string& name : synth_shape_names())
    for (std::size_t points : {std::size_t{10000}, std::size_t{40000}})
      for (std::uint64_t seed : {1u, 7u}) {
        const OutlierResult o = detect_outliers(synth(name, points, seed));
        EXPECT_TRUE(o.empty()) << name << " " << points << " points, seed " << seed << ": "
                               << o.isolated_count << " isolated, " << o.cluster_count
                               << " in clusters (median d " << o.median_knn_mm << " mm, threshold "
                               << o.isolated_mm << " mm)";
      }
}

// Issue 14: a real feature is kept — a thin spike of 200 points on the sphere, one
// point wide or a thin tube, its points at half, once and twice the body's spacing. One
// point wide at twice the spacing, some of its points' mean distances are beyond the
// cloud's global threshold (a line's 8 nearest reach 4 steps away): the test against
// their neighbours' is what keeps them. (A spike sampled 4x sparser than the body, its
// first point 4 spacings off the surface, loses that first point: docs/slicing.md.)
TEST(DetectOutliers, ThinSpikeOf200PointsIsKept) {
  const CloudPoints body = synth("sphere", 20000);
  const double s = point_spacing(body);
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.5, 0.6).normalized();
  const Eigen::Vector3d foot = 2.0 * dir;
  for (double step : {0.5 * s, s, 2.0 * s})
    for (double ring : {0.0, 2.0 * s}) {
      const CloudPoints p = test::add_spike(body, foot, dir, 200, step, ring);
      const OutlierResult o = detect_outliers(p);
      if (ring == 0 && step >= 2.0 * s) {
        OutlierParams global_only;
        global_only.local_factor = 1e-9;
        EXPECT_GT(detect_outliers(p, global_only).isolated_count, 0u) << "step " << step;
      }
      EXPECT_TRUE(o.empty()) << "spike step " << step << " mm, tube radius " << ring << " mm: "
                             << o.size() << " left out, first row " << (o.empty() ? 0 : o.index[0]);
    }
}

// The thresholds do what they say: a larger link joins the cluster to the body, a
// smaller cluster limit keeps it, a fixed distance catches fewer isolated points.
TEST(DetectOutliers, ThresholdsInMillimetres) {
  const CloudPoints clean = synth("sphere", 20000);
  const CloudPoints p = test::add_sphere_strays(clean);
  OutlierParams o;
  o.link_mm = 1.2;  // the cluster is 1.0 mm off: now linked to the body
  EXPECT_EQ(detect_outliers(p, o).cluster_count, 0u);
  o = {};
  o.cluster_points = 29;  // a cluster of 30 is no longer small
  EXPECT_EQ(detect_outliers(p, o).cluster_count, 0u);
  o = {};
  o.distance_mm = 0.9;  // only the strays with a mean distance beyond 0.9 mm
  const OutlierResult r = detect_outliers(p, o);
  EXPECT_GT(r.isolated_count, 0u);
  EXPECT_LT(r.isolated_count, 14u);
  for (std::size_t t = 0; t < r.size(); ++t)
    if (r.rule[t] == OutlierRule::isolated) {
      EXPECT_GT(r.mean_knn_mm[t], 0.9) << "row " << r.index[t];
    }
}

TEST(DetectOutliers, TinyCloudsHaveNone) {
  CloudPoints p(5, 3);
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 100, 100, 100;
  EXPECT_TRUE(detect_outliers(p).empty());
}

TEST(DetectOutliers, KeptAndOutlierRowsPartitionTheCloud) {
  const CloudPoints p = random_scene(4);
  const OutlierResult o = detect_outliers(p);
  const CloudPoints kept = kept_points(p, o), out = outlier_points(p, o);
  ASSERT_EQ(kept.rows() + out.rows(), p.rows());
  const std::vector<std::uint8_t> mask = outlier_mask(o, static_cast<std::size_t>(p.rows()));
  Eigen::Index a = 0, b = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    if (mask[static_cast<std::size_t>(i)]) {
      EXPECT_EQ(out.row(b++), p.row(i));
    } else {
      EXPECT_EQ(kept.row(a++), p.row(i));
    }
  }
  // The spacing of the kept rows, through the tree over all rows, is that of the kept cloud.
  const CloudKdTree tree(p);
  EXPECT_DOUBLE_EQ(point_spacing(p, tree, &mask), point_spacing(kept));
}

}  // namespace
}  // namespace cloudrp
