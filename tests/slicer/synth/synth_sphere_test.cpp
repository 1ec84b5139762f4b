#include "slicer/synth/synth_sphere.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cloudrp {
namespace {

TEST(SynthSphere, LiteralThesisSamplingGives315By315Points) {
  EXPECT_EQ(synth_sphere().rows(), 315 * 315);
}

TEST(SynthSphere, EveryPointFollowsTheThesisEquations) {
  const CloudPoints p = synth_sphere();
  const double pi = std::numbers::pi;
  double max_tau = 0, sum_tau = 0;
  for (Eigen::Index k = 0; k < p.rows(); ++k) {
    const double beta = -pi / 2 + static_cast<double>(k / 315) * 0.01;
    const double alpha = static_cast<double>(k % 315) * 0.02;
    // z carries no noise; x and y each a τ in [-0.01, 0.01].
    ASSERT_EQ(p(k, 2), 2 * std::sin(beta));
    const double tx = p(k, 0) - 2 * std::cos(beta) * std::cos(alpha);
    const double ty = p(k, 1) - 2 * std::cos(beta) * std::sin(alpha);
    ASSERT_LE(std::abs(tx), 0.01 + 1e-12);
    ASSERT_LE(std::abs(ty), 0.01 + 1e-12);
    max_tau = std::max({max_tau, std::abs(tx), std::abs(ty)});
    sum_tau += tx + ty;
  }
  EXPECT_GT(max_tau, 0.0099);                                   // the noise is really there
  EXPECT_NEAR(sum_tau / (2.0 * static_cast<double>(p.rows())), 0.0, 2e-4);  // and centred
}

TEST(SynthSphere, PointsLieAtRadiusTwoWithinTheNoise) {
  const CloudPoints p = synth_sphere();
  const Eigen::VectorXd r = p.rowwise().norm();
  EXPECT_LE((r.array() - 2.0).abs().maxCoeff(), std::sqrt(2.0) * 0.01 + 1e-9);
  EXPECT_NEAR(p.col(2).minCoeff(), -2.0, 1e-12);
  EXPECT_GT(p.col(2).maxCoeff(), 2 * std::sin(std::numbers::pi / 2 - 0.01));
}

TEST(SynthSphere, DeterministicForASeedAndDifferentAcrossSeeds) {
  SphereParams a;
  a.seed = 5;
  EXPECT_EQ(synth_sphere(a), synth_sphere(a));
  SphereParams b = a;
  b.seed = 6;
  EXPECT_NE(synth_sphere(a), synth_sphere(b));
}

}  // namespace
}  // namespace cloudrp
