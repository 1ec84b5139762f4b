#include "slicer/synth/synth_four_spheres.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

namespace cloudrp {
namespace {

// Different seeds may give different counts (hidden points depend on the noise).
bool same(const CloudPoints& a, const CloudPoints& b) { return a.rows() == b.rows() && a == b; }

struct Domes {
  std::array<Eigen::Vector3d, 3> centre, axis;
  Domes() {
    const double angles[3] = {0.0, -60.0, 120.0};
    for (int d = 0; d < 3; ++d) {
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(angles[d] * std::numbers::pi / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
      centre[d] = R * Eigen::Vector3d(0, 0, 1.732);
      axis[d] = R * Eigen::Vector3d::UnitZ();
    }
  }
};

TEST(SynthFourSpheres, EveryPointIsOnTheBigSphereOrOnADome) {
  const CloudPoints p = synth_four_spheres();
  const Domes domes;
  std::array<int, 4> on{};
  for (Eigen::Index k = 0; k < p.rows(); ++k) {
    const Eigen::Vector3d q = p.row(k).transpose();
    if (std::abs(q.norm() - 2.0) <= std::sqrt(2.0) * 0.01 + 1e-9) {
      ++on[0];
      continue;
    }
    bool found = false;
    for (int d = 0; d < 3 && !found; ++d) {
      const Eigen::Vector3d r = q - domes.centre[d];
      if (std::abs(r.norm() - 1.0) <= 0.0015 && r.dot(domes.axis[d]) >= -0.0015) {
        ++on[d + 1];
        found = true;
      }
    }
    ASSERT_TRUE(found) << "point " << k << " (" << q.transpose() << ") is on no surface";
  }
  for (int s = 0; s < 4; ++s) EXPECT_GT(on[s], 5000) << "surface " << s;
}

TEST(SynthFourSpheres, HiddenPointsAreRemoved) {
  const CloudPoints p = synth_four_spheres();
  const Domes domes;
  for (Eigen::Index k = 0; k < p.rows(); ++k) {
    const Eigen::Vector3d q = p.row(k).transpose();
    // Nothing deep inside the big ball (dome points near their base may dip by the noise)...
    ASSERT_GT(q.norm(), 2.0 - 0.0151) << k;
    // ... and nothing deep inside a dome's half-ball.
    for (int d = 0; d < 3; ++d) {
      const Eigen::Vector3d r = q - domes.centre[d];
      const bool deep = r.norm() < 1.0 - 0.0151 && r.dot(domes.axis[d]) > 0.0151;
      ASSERT_FALSE(deep) << "point " << k << " inside dome " << d;
    }
  }
  // The literal sampling has 49,770 samples; the hidden ones are gone.
  EXPECT_LT(p.rows(), 158 * 126 + 3 * 79 * 126);
  EXPECT_EQ(p.rows(), 44162);
}

TEST(SynthFourSpheres, TheDomesSitOnTheSphereAsInFigure43) {
  const CloudPoints p = synth_four_spheres();
  const Domes domes;
  for (int d = 0; d < 3; ++d) {
    // The dome's apex (centre + axis) is sampled: a bump 1 mm above the sphere's 1.732.
    const Eigen::Vector3d apex = domes.centre[d] + domes.axis[d];
    double best = 1e9;
    for (Eigen::Index k = 0; k < p.rows(); ++k) best = std::min(best, (p.row(k).transpose() - apex).norm());
    EXPECT_LT(best, 0.01) << "dome " << d;
  }
  EXPECT_NEAR(p.col(2).maxCoeff(), 2.732, 0.002);
}

TEST(SynthFourSpheres, Deterministic) {
  FourSpheresParams a;
  a.seed = 3;
  EXPECT_TRUE(same(synth_four_spheres(a), synth_four_spheres(a)));
  FourSpheresParams b = a;
  b.seed = 4;
  EXPECT_FALSE(same(synth_four_spheres(a), synth_four_spheres(b)));
}

}  // namespace
}  // namespace cloudrp
