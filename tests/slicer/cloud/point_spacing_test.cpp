#include "slicer/cloud/point_spacing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace cloudrp {
namespace {

CloudPoints random_cloud(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  CloudPoints p(n, 3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) p(i, a) = static_cast<double>(rng() >> 11) * 0x1.0p-53 * 10.0;
  return p;
}

double brute_force_spacing(const CloudPoints& p, std::size_t samples) {
  std::vector<double> d;
  for (Eigen::Index i : spacing_sample(p.rows(), samples)) {
    // Plain loops over the row-major data: fast in a Debug/sanitizer build too.
    const double* a = p.data() + 3 * i;
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < p.rows(); ++j) {
      if (j == i) continue;
      const double* b = p.data() + 3 * j;
      const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
      best = std::min(best, dx * dx + dy * dy + dz * dz);
    }
    d.push_back(std::sqrt(best));
  }
  return median_of(d);
}

TEST(PointSpacing, MatchesBruteForceOnRandomClouds) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const CloudPoints p = random_cloud(2500, seed);
    for (std::size_t samples : {std::size_t{7}, std::size_t{400}, std::size_t{10000}}) {
      SpacingParams sp;
      sp.samples = samples;
      EXPECT_DOUBLE_EQ(point_spacing(p, sp), brute_force_spacing(p, samples))
          << "seed " << seed << " samples " << samples;
    }
  }
}

TEST(PointSpacing, RegularGridGivesItsStep) {
  CloudPoints p(20 * 20 * 5, 3);
  Eigen::Index k = 0;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      for (int l = 0; l < 5; ++l) p.row(k++) << 0.3 * i, 0.3 * j, 0.3 * l;
  EXPECT_NEAR(point_spacing(p), 0.3, 1e-12);
}

TEST(PointSpacing, SampleIsDeterministicEvenlySpreadAndInRange) {
  const auto s = spacing_sample(1000000, 10000);
  ASSERT_EQ(s.size(), 10000u);
  EXPECT_EQ(s.front(), 50);
  EXPECT_EQ(s.back(), 999950);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_EQ(s[i] - s[i - 1], 100);
  EXPECT_EQ(spacing_sample(5, 10).size(), 5u);
  EXPECT_TRUE(spacing_sample(0, 10).empty());
}

TEST(PointSpacing, TinyCloudsAndDuplicates) {
  EXPECT_EQ(point_spacing(CloudPoints(1, 3)), 0.0);
  CloudPoints p(3, 3);
  p << 0, 0, 0, 0, 0, 0, 5, 0, 0;
  // Nearest-other distances 0, 0, 5: median 0.
  EXPECT_EQ(point_spacing(p), 0.0);
  EXPECT_EQ(median_of({3.0, 1.0, 2.0, 10.0}), 2.5);
}

}  // namespace
}  // namespace cloudrp
