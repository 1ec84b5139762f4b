// build_frame (slicer/slicing/build_frame.h): d = +z keeps x and y; any d maps to +z by a
// proper rotation (orthonormal, det 1); d = -z is a half turn about x; the lowest point
// along d lands on z = 0; bad directions throw.
#include "slicer/slicing/build_frame.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <stdexcept>

#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

using test::Rng;
using V3 = Eigen::Vector3d;

CloudPoints random_cloud(Rng& rng, int n) {
  CloudPoints p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) << rng.sym(50), rng.sym(50), rng.range(-20, 80);
  return p;
}

void expect_proper_rotation(const Eigen::Matrix3d& r) {
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

TEST(BuildFrame, PlusZKeepsXAndYAndLiftsTheLowestPointToZero) {
  Rng rng{1};
  const CloudPoints p = random_cloud(rng, 500);
  const BuildFrame f = build_frame(p, V3(0, 0, 1));
  EXPECT_TRUE(f.rotation.isIdentity(0.0));
  const CloudPoints b = f.apply(p);
  ASSERT_EQ(b.rows(), p.rows());
  EXPECT_TRUE(b.col(0) == p.col(0));
  EXPECT_TRUE(b.col(1) == p.col(1));
  EXPECT_DOUBLE_EQ(b.col(2).minCoeff(), 0.0);
  EXPECT_NEAR(f.z_shift, p.col(2).minCoeff(), 1e-12);
  // A non-unit direction is normalised first.
  EXPECT_TRUE(build_frame(p, V3(0, 0, 7.5)).rotation.isIdentity(0.0));
}

TEST(BuildFrame, AnyDirectionMapsToPlusZ) {
  Rng rng{2};
  const CloudPoints p = random_cloud(rng, 300);
  for (int trial = 0; trial < 200; ++trial) {
    V3 d(rng.normal(), rng.normal(), rng.normal());
    if (trial < 6) d = V3::Unit(trial % 3) * (trial < 3 ? 1 : -1);  // the axes, both ways
    if (trial == 6) d = V3(1e-9, 0, 1);                               // almost +z
    if (trial == 7) d = V3(1e-9, 0, -1);                              // almost -z
    const BuildFrame f = build_frame(p, d * rng.range(0.1, 10));
    expect_proper_rotation(f.rotation);
    // Within ~1.4e-6 rad of -z Eigen's FromTwoVectors takes the half turn that is exact for
    // -z itself, so d = (1e-9, 0, -1) lands 1e-9 off +z (0.1 nm at 100 mm): allowed here.
    const double angle_tol = trial == 7 ? 2e-9 : 1e-12;
    EXPECT_LT((f.rotation * d.normalized() - V3(0, 0, 1)).norm(), angle_tol) << d.transpose();
    // The lowest point along d is on the platform; every other point above it.
    const CloudPoints b = f.apply(p);
    EXPECT_NEAR(b.col(2).minCoeff(), 0.0, 1e-9) << d.transpose();
    Eigen::Index lowest = 0;
    for (Eigen::Index i = 1; i < p.rows(); ++i)
      if (p.row(i).dot(d.normalized()) < p.row(lowest).dot(d.normalized())) lowest = i;
    EXPECT_NEAR(b(lowest, 2), 0.0, 1e-6);
    // apply() on one point agrees with apply() on the cloud.
    for (Eigen::Index i = 0; i < 5; ++i)
      EXPECT_LT((f.apply(V3(p.row(i).transpose())) - V3(b.row(i).transpose())).norm(), 1e-12);
    // Distances are preserved.
    EXPECT_NEAR((b.row(0) - b.row(1)).norm(), (p.row(0) - p.row(1)).norm(), 1e-9);
  }
}

TEST(BuildFrame, MinusZIsAHalfTurnAboutX) {
  Rng rng{3};
  const CloudPoints p = random_cloud(rng, 100);
  const BuildFrame f = build_frame(p, V3(0, 0, -1));
  expect_proper_rotation(f.rotation);
  Eigen::Matrix3d half;
  half << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  EXPECT_LT((f.rotation - half).cwiseAbs().maxCoeff(), 1e-12);
  const CloudPoints b = f.apply(p);
  EXPECT_NEAR(b.col(2).minCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(f.z_shift, -p.col(2).maxCoeff(), 1e-12);  // the highest point becomes the lowest
}

TEST(BuildFrame, EmptyCloudAndBadDirections) {
  const BuildFrame f = build_frame(CloudPoints(0, 3), V3(1, 0, 0));
  EXPECT_EQ(f.z_shift, 0.0);
  EXPECT_EQ(f.apply(CloudPoints(0, 3)).rows(), 0);
  const CloudPoints one = (CloudPoints(1, 3) << 1, 2, 3).finished();
  EXPECT_THROW(build_frame(one, V3(0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(build_frame(one, V3(0, std::nan(""), 1)), std::invalid_argument);
  EXPECT_THROW(build_frame(one, V3(0, 0, std::numeric_limits<double>::infinity())), std::invalid_argument);
}

}  // namespace
}  // namespace cloudrp
