#include "slicer/synth/synth_torus.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cloudrp {
namespace {

TEST(SynthTorus, PointsAreAtTheTubeRadiusFromTheCoreCircle) {
  const CloudPoints p = synth_torus();
  ASSERT_EQ(p.rows(), 100000);
  const double tol = std::sqrt(3.0) * 0.01 + 1e-9;
  for (Eigen::Index k = 0; k < p.rows(); ++k) {
    const double rho = std::hypot(p(k, 0), p(k, 1));
    const double d = std::hypot(rho - 2.0, p(k, 2));  // distance to the core circle
    ASSERT_NEAR(d, 0.6, tol) << k;
  }
}

TEST(SynthTorus, UniformByAreaTheOuterHalfHoldsMorePoints) {
  TorusParams t;
  t.points = 40000;
  t.noise = 0;
  const CloudPoints p = synth_torus(t);
  // Outer half (cos v > 0) has area (πR + 2r) / (2πR) of the total.
  int outer = 0;
  for (Eigen::Index k = 0; k < p.rows(); ++k) outer += std::hypot(p(k, 0), p(k, 1)) > 2.0;
  const double expected = 0.5 + 0.6 / (std::numbers::pi * 2.0);
  EXPECT_NEAR(outer / 40000.0, expected, 0.01);
  // And the middle layer has a hole: nothing within 1.4 mm of the axis.
  for (Eigen::Index k = 0; k < p.rows(); ++k) ASSERT_GE(std::hypot(p(k, 0), p(k, 1)), 1.4 - 1e-9);
}

TEST(SynthTorus, ExactCountAndDeterminism) {
  TorusParams a;
  a.points = 1234;
  a.seed = 9;
  EXPECT_EQ(synth_torus(a).rows(), 1234);
  EXPECT_EQ(synth_torus(a), synth_torus(a));
  TorusParams b = a;
  b.seed = 10;
  EXPECT_NE(synth_torus(a), synth_torus(b));
}

}  // namespace
}  // namespace cloudrp
