// The auto parameters: the noise and spacing estimates recover known values, and the
// derived rho bounds mean what they claim — a neighbourhood passes rho_low exactly when
// its points deviate from their fitted line by less than the budget within eps.
#include "slicer/ansas/ansas_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <vector>

#include "slicer/ansas/linearity.h"

#include "tests/support/brute_force_geometry.h"

namespace cloudrp::ansas {
namespace {

using test::Rng;  // splitmix64: the same numbers on every platform

// n points stratified along a circle of radius r, uniform normal offset in [-w, w].
std::vector<Vec2> ring(double r, int n, double w, std::uint64_t seed) {
  Rng rng{seed};
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + rng.uniform()) / n;
    p.push_back((r + rng.sym(w)) * Vec2(std::cos(a), std::sin(a)));
  }
  return p;
}

TEST(AnsasParams, NoiseEstimateRecoversTheBandHalfWidth) {
  for (double r : {0.5, 2.0, 20.0}) {      // curvature must not count as noise
    for (double w : {0.005, 0.02, 0.04}) {
      const int n = static_cast<int>(2.0 * std::numbers::pi * r / 0.003);
      const auto p = ring(r, n, w, 7);
      EXPECT_NEAR(estimate_band_half_width(p, 0.12), w, 0.15 * w + 0.001) << r << " " << w;
    }
  }
}

TEST(AnsasParams, SpacingEstimateRecoversTheSampling) {
  for (double sp : {0.002, 0.01, 0.05}) {
    const int n = static_cast<int>(2.0 * std::numbers::pi * 2.0 / sp);
    const auto p = ring(2.0, n, 0.0, 3);
    const AnsasResolved r = resolve_ansas_params(p, 0.08, 0.0, {});
    EXPECT_NEAR(r.spacing, sp, 0.2 * sp) << sp;
  }
}

TEST(AnsasParams, AutoBoundsAcceptAnArcExactlyWhenItFitsTheBudget) {
  // Arcs of chord half-length R = 0.3 with noise w: the normal deviation of the points
  // from their TLS line is 2s/3 + w (s the sagitta). rho_low must pass them when that is
  // below the budget 0.85 eps and fail them when it is clearly above.
  const double eps = 0.05, w = 0.01, R = 0.3;
  AnsasParams in;
  in.noise_half_width = w;  // the bounds as derived from eps and this band noise
  const AnsasResolved p = resolve_ansas_params(ring(2.0, 6000, w, 1), eps, 0.0, in);
  const double b = 0.85 * eps - w;  // the documented budget (ansas_params.h)
  int checked_pass = 0, checked_fail = 0;
  for (double dev = 0.2 * b; dev <= 2.5 * b; dev += 0.05 * b) {
    const double s = 1.5 * dev;           // sagitta giving max deviation 2s/3 = dev
    const double rc = R * R / (2.0 * s);  // arc radius for that sagitta
    Rng rng{static_cast<std::uint64_t>(dev * 1e6)};
    std::vector<Vec2> pts;
    for (int i = 0; i < 3000; ++i) {
      const double u = R * (2.0 * (i + rng.uniform()) / 3000 - 1.0);
      pts.push_back(Vec2(u, u * u / (2.0 * rc) + rng.sym(w)));
    }
    std::vector<int> idx(pts.size());
    std::iota(idx.begin(), idx.end(), 0);
    const Linearity lin = linearity(pts, idx);
    const bool pass = lin.rho_star >= p.rho_low_at(lin.lambda1);
    if (dev <= 0.9 * b) {
      EXPECT_TRUE(pass) << "deviation " << dev << " within budget " << b;
      ++checked_pass;
    } else if (dev >= 1.15 * b) {
      EXPECT_FALSE(pass) << "deviation " << dev << " beyond budget " << b;
      ++checked_fail;
    }
    // rho_high (grow) holds only well inside the budget.
    if (lin.rho_star > p.rho_high_at(lin.lambda1)) {
      EXPECT_LT(dev, 0.6 * b) << dev;
    }
  }
  EXPECT_GT(checked_pass, 10);
  EXPECT_GT(checked_fail, 10);
}

TEST(AnsasParams, AutoValuesFollowTheRules) {
  const auto p = ring(2.0, 4000, 0.01, 2);
  const AnsasResolved r = resolve_ansas_params(p, 0.08, 0.0, {});
  EXPECT_FALSE(r.fixed_bounds);
  EXPECT_GE(r.initial_radius, 2.5 * r.noise_half_width);
  EXPECT_GE(r.initial_radius, 2.5 * r.spacing);
  EXPECT_LE(r.min_radius, r.initial_radius);
  EXPECT_GE(r.max_radius, r.initial_radius);
  EXPECT_GE(r.min_points, 5);
  EXPECT_LE(r.min_points, 30);
  EXPECT_DOUBLE_EQ(r.accept_distance, 0.95 * 0.08);
  EXPECT_LT(r.rho_low_at(1.0), r.rho_high_at(1.0));
  EXPECT_GE(r.rho_low_at(1e-9), kRhoFloor);  // a tiny set is never "linear" by default
}

TEST(AnsasParams, GivenValuesAreKeptAndFixedBoundsAreConstants) {
  AnsasParams in;
  in.rho_low = 0.85;
  in.rho_high = 0.9;
  in.initial_radius = 0.1;
  in.min_points = 12;
  const AnsasResolved r = resolve_ansas_params(ring(2.0, 1000, 0.01, 4), 0.05, 0.01, in);
  EXPECT_TRUE(r.fixed_bounds);
  EXPECT_DOUBLE_EQ(r.rho_low_at(0.001), 0.85);
  EXPECT_DOUBLE_EQ(r.rho_high_at(100.0), 0.9);
  EXPECT_DOUBLE_EQ(r.initial_radius, 0.1);
  EXPECT_EQ(r.min_points, 12);
  EXPECT_DOUBLE_EQ(r.spacing, 0.01);
}

TEST(AnsasParams, RejectsInconsistentFields) {
  const auto p = ring(1.0, 100, 0.0, 5);
  AnsasParams a;
  a.rho_low = 0.95;
  a.rho_high = 0.9;
  EXPECT_THROW(resolve_ansas_params(p, 0.05, 0.0, a), std::invalid_argument);
  AnsasParams b;
  b.initial_radius = -1.0;
  EXPECT_THROW(resolve_ansas_params(p, 0.05, 0.0, b), std::invalid_argument);
  AnsasParams c;
  c.sweep_fraction = 0.99;  // above accept_fraction
  EXPECT_THROW(resolve_ansas_params(p, 0.05, 0.0, c), std::invalid_argument);
  EXPECT_THROW(resolve_ansas_params(p, -0.05, 0.0, {}), std::invalid_argument);
  EXPECT_THROW(resolve_ansas_params(p, 0.05, std::nan(""), {}), std::invalid_argument);
}

}  // namespace
}  // namespace cloudrp::ansas
