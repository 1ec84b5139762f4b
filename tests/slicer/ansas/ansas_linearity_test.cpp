// rho* (rotation-invariant linearity), its band model, eq. 2.2 for comparison, and the
// total-least-squares line through a point (eq. 2.3 without the vertical-line failure).
#include "slicer/ansas/linearity.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <vector>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp::ansas {
namespace {

using test::Rng;  // splitmix64: the same numbers on every platform

// A straight band through the origin at angle deg: half-length r, half-width h, uniform.
std::vector<Vec2> band(double deg, double r, double h, int n, std::uint64_t seed) {
  Rng rng{seed};
  const double a = deg * std::numbers::pi / 180.0;
  const Vec2 t(std::cos(a), std::sin(a)), nrm(-t.y(), t.x());
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) p.push_back(rng.sym(r) * t + rng.sym(h) * nrm);
  return p;
}

std::vector<int> all(const std::vector<Vec2>& p) {
  std::vector<int> idx(p.size());
  std::iota(idx.begin(), idx.end(), 0);
  return idx;
}

TEST(AnsasLinearity, RhoStarIsRotationInvariant) {
  const auto base = band(0.0, 1.0, 0.05, 4000, 1);
  const double rho0 = linearity(base, all(base)).rho_star;
  for (double deg : {10.0, 30.0, 45.0, 60.0, 90.0, 135.0, 200.0}) {
    const double a = deg * std::numbers::pi / 180.0;
    std::vector<Vec2> rot;
    for (const auto& q : base)
      rot.push_back(Vec2(std::cos(a) * q.x() - std::sin(a) * q.y(),
                         std::sin(a) * q.x() + std::cos(a) * q.y()));
    EXPECT_NEAR(linearity(rot, all(rot)).rho_star, rho0, 1e-9) << deg;
  }
}

TEST(AnsasLinearity, EqualsThesisCorrelationForABandAt45Degrees) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto p = band(45.0, 1.0, 0.1 * static_cast<double>(seed), 2000, seed);
    // Exactly equal only if var x = var y, which a sample at 45 deg meets to sampling error.
    EXPECT_NEAR(linearity(p, all(p)).rho_star, thesis_correlation(p, all(p)), 0.02) << seed;
  }
}

TEST(AnsasLinearity, ThesisCorrelationRejectsAnAxisAlignedBandRhoStarDoesNot) {
  const auto p = band(0.0, 1.0, 0.01, 2000, 7);
  EXPECT_LT(thesis_correlation(p, all(p)), 0.1);       // eq. 2.2: "not linear"
  EXPECT_GT(linearity(p, all(p)).rho_star, 0.999);    // it is a straight line
}

TEST(AnsasLinearity, BandModelPredictsRhoStarOfAUniformBand) {
  for (double h : {0.02, 0.1, 0.3, 0.6}) {
    const auto p = band(17.0, 1.0, h, 20000, 3);
    EXPECT_NEAR(linearity(p, all(p)).rho_star, band_rho_star(1.0, h), 0.01) << h;
  }
  // The bound for a given normal variance reproduces the model at lambda1 = R^2 / 3.
  EXPECT_NEAR(rho_bound_for_variance(1.0 / 3.0, 0.04 / 3.0), band_rho_star(1.0, 0.2), 1e-12);
}

TEST(AnsasLinearity, ClosedFormEigenMatchesEigenSolver) {
  Rng rng{11};
  for (int k = 0; k < 200; ++k) {
    const double a = rng.sym(3.0) + 3.0, c = rng.sym(3.0) + 3.0, b = rng.sym(2.0);
    double l1 = 0, l2 = 0;
    Vec2 d;
    symmetric_eigen2(a, b, c, l1, l2, d);
    Eigen::Matrix2d m;
    m << a, b, b, c;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(m);
    EXPECT_NEAR(l1, es.eigenvalues()[1], 1e-12);
    EXPECT_NEAR(l2, es.eigenvalues()[0], 1e-12);
    EXPECT_NEAR((m * d - l1 * d).norm(), 0.0, 1e-12);
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  }
}

TEST(AnsasLinearity, LineThroughAPointHandlesVerticalLines) {
  // Points on x = 2 (a vertical line), the line forced through (2, 0): eq. 2.3's slope
  // a would be infinite; the TLS direction is (0, +-1).
  std::vector<Vec2> p;
  for (int i = -10; i <= 10; ++i) p.push_back(Vec2(2.0, 0.1 * i));
  const Vec2 d = line_direction_through(p, all(p), Vec2(2.0, 0.0));
  EXPECT_NEAR(std::fabs(d.y()), 1.0, 1e-12);
  EXPECT_NEAR(d.x(), 0.0, 1e-12);
}

TEST(AnsasLinearity, LineThroughAPointMinimisesTheOrthogonalResidual) {
  // Brute force over directions: no direction has a smaller sum of squared distances.
  const auto p = band(70.0, 1.0, 0.1, 300, 9);
  const Vec2 p0(0.3, -0.2);
  const Vec2 d = line_direction_through(p, all(p), p0);
  auto cost = [&](const Vec2& u) {
    double s = 0;
    for (const auto& q : p) {
      const Vec2 r = q - p0;
      const double c = r.x() * u.y() - r.y() * u.x();
      s += c * c;
    }
    return s;
  };
  const double best = cost(d);
  for (int k = 0; k < 3600; ++k) {
    const double a = std::numbers::pi * k / 3600.0;
    EXPECT_GE(cost(Vec2(std::cos(a), std::sin(a))), best - 1e-9);
  }
}

TEST(AnsasLinearity, EmptyAndDegenerateSets) {
  const std::vector<Vec2> p{{1, 1}, {1, 1}, {1, 1}};
  EXPECT_EQ(linearity(p, std::vector<int>{}).n, 0);
  const Linearity l = linearity(p, all(p));
  EXPECT_EQ(l.n, 3);
  EXPECT_EQ(l.rho_star, 0.0);
  EXPECT_EQ(thesis_correlation(p, all(p)), 0.0);
}

}  // namespace
}  // namespace cloudrp::ansas
