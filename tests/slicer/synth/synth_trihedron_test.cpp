#include "slicer/synth/synth_trihedron.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

namespace cloudrp {
namespace {

const Eigen::Vector3d A(0, -1.732, 1), B(-1.5, 0.866, 1), C(1.5, 0.866, 1), D(0, 0, 4.464);

// Distance from q to triangle (a, b, c), brute force on a fine barycentric grid is too
// slow; instead: distance to the plane when the projection falls inside, else to edges.
double dist_to_segment(const Eigen::Vector3d& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (q - (a + t * (b - a))).norm();
}
double dist_to_triangle(const Eigen::Vector3d& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  const Eigen::Vector3d pr = q - n.dot(q - a) * n;
  const auto side = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    return n.dot((v - u).cross(pr - u)) >= 0;
  };
  if (side(a, b) && side(b, c) && side(c, a)) return std::abs(n.dot(q - a));
  return std::min({dist_to_segment(q, a, b), dist_to_segment(q, b, c), dist_to_segment(q, c, a)});
}

TEST(SynthTrihedron, LiteralSamplingCounts) {
  // 210 x 315 on the patch, 347 planes x 3 x 101 on the trihedron.
  EXPECT_EQ(synth_trihedron().rows(), 210 * 315 + 347 * 303);
}

TEST(SynthTrihedron, PatchPointsOnTheSphereAndTrihedronPointsOnItsFaces) {
  const CloudPoints p = synth_trihedron();
  const Eigen::Index patch = 210 * 315;
  for (Eigen::Index k = 0; k < patch; ++k) {
    const Eigen::Vector3d q = p.row(k).transpose();
    ASSERT_NEAR(q.norm(), 2.0, std::sqrt(2.0) * 0.01 + 1e-9) << k;
    ASSERT_LE(q.z(), 1.0 + 1e-9) << k;  // β <= π/6
  }
  const double tol = std::sqrt(3.0) * 0.01 + 1e-9;
  // Every 3rd trihedron point (spread over all planes and segments), to stay fast in
  // the sanitizer build.
  for (Eigen::Index k = patch; k < p.rows(); k += 3) {
    const Eigen::Vector3d q = p.row(k).transpose();
    const double d = std::min({dist_to_triangle(q, D, A, B), dist_to_triangle(q, D, B, C),
                               dist_to_triangle(q, D, C, A)});
    ASSERT_LE(d, tol) << "trihedron point " << k << " (" << q.transpose() << ")";
  }
  EXPECT_NEAR(p.col(2).maxCoeff(), 4.464 - 0.004, 0.012);  // the last plane is t = 3.46
}

TEST(SynthTrihedron, TheBaseTriangleIsInscribedInThePatchRim) {
  for (const Eigen::Vector3d& v : {A, B, C}) {
    EXPECT_NEAR(std::hypot(v.x(), v.y()), 2 * std::cos(std::asin(0.5)), 1e-3);
    EXPECT_EQ(v.z(), 1.0);
  }
}

TEST(SynthTrihedron, Deterministic) {
  TrihedronParams a;
  EXPECT_EQ(synth_trihedron(a), synth_trihedron(a));
  TrihedronParams b;
  b.seed = 2;
  EXPECT_NE(synth_trihedron(a), synth_trihedron(b));
}

}  // namespace
}  // namespace cloudrp
