#include "slicer/synth/synth_block.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cloudrp {
namespace {

bool in_hole(double x, double y, double grow = 0) {
  return std::hypot(x - kBlockHoleX, y - kBlockHoleY) < kBlockHoleRadius + grow;
}

// Which visible face an exact (noise-free) sample lies on; -1 if none.
int face_of(double x, double y, double z) {
  const double e = 1e-12;
  const auto in = [&](double v, double lo, double hi) { return v >= lo - e && v <= hi + e; };
  if (std::abs(z) < e && in(x, 0, 4) && in(y, 0, 3) && !in_hole(x, y, -1e-9)) return 0;        // bottom
  if (std::abs(z - 1) < e && in(x, 0, 4) && in(y, 0, 1.5) && !in_hole(x, y, -1e-9)) return 1;  // step
  if (std::abs(z - 2) < e && in(x, 0, 4) && in(y, 1.5, 3)) return 2;                            // top
  if (std::abs(y) < e && in(x, 0, 4) && in(z, 0, 1)) return 3;                                  // front
  if (std::abs(y - 3) < e && in(x, 0, 4) && in(z, 0, 2)) return 4;                              // back
  if (std::abs(y - 1.5) < e && in(x, 0, 4) && in(z, 1, 2)) return 5;                            // riser
  const bool side_region = (in(y, 0, 3) && in(z, 0, 1)) || (in(y, 1.5, 3) && in(z, 1, 2));
  if ((std::abs(x) < e || std::abs(x - 4) < e) && side_region) return 6;                        // sides
  if (std::abs(std::hypot(x - kBlockHoleX, y - kBlockHoleY) - kBlockHoleRadius) < 1e-9 && in(z, 0, 1))
    return 7;                                                                                   // hole wall
  return -1;
}

TEST(SynthBlock, EveryExactSampleIsOnAVisibleFaceInProportionToItsArea) {
  BlockParams b;
  b.noise = 0;
  b.points = 60000;
  const CloudPoints p = synth_block(b);
  std::array<int, 8> count{};
  for (Eigen::Index k = 0; k < p.rows(); ++k) {
    const int f = face_of(p(k, 0), p(k, 1), p(k, 2));
    ASSERT_GE(f, 0) << "sample " << k << " (" << p.row(k) << ") is on no visible face";
    ++count[static_cast<std::size_t>(f)];
  }
  const double r2 = std::numbers::pi * kBlockHoleRadius * kBlockHoleRadius;
  const double areas[8] = {12 - r2, 6 - r2, 6, 4, 8, 4, 9, 2 * std::numbers::pi * kBlockHoleRadius};
  double total = 0;
  for (double a : areas) total += a;
  for (int f = 0; f < 8; ++f)
    EXPECT_NEAR(count[static_cast<std::size_t>(f)] / 60000.0, areas[f] / total, 0.006) << "face " << f;
}

TEST(SynthBlock, NoSampleInsideTheSolidOrOnTheHiddenInterface) {
  BlockParams b;
  b.noise = 0;
  b.points = 60000;
  const CloudPoints p = synth_block(b);
  for (Eigen::Index k = 0; k < p.rows(); ++k) {
    const double x = p(k, 0), y = p(k, 1), z = p(k, 2), e = 1e-9;
    const bool inside_base = x > e && x < 4 - e && y > e && y < 3 - e && z > e && z < 1 - e &&
                             !in_hole(x, y, 1e-9);
    const bool inside_step = x > e && x < 4 - e && y > 1.5 + e && y < 3 - e && z > 1 - e && z < 2 - e;
    ASSERT_FALSE(inside_base || inside_step) << k;
  }
}

TEST(SynthBlock, NoisyPointsStayWithinTheNoiseOfTheirFace) {
  const CloudPoints p = synth_block();
  ASSERT_EQ(p.rows(), 100000);
  EXPECT_NEAR(p.col(0).minCoeff(), 0.0, 0.0101);
  EXPECT_NEAR(p.col(2).maxCoeff(), 2.0, 0.0101);
  BlockParams exact;
  exact.noise = 0;
  const CloudPoints q = synth_block(exact);
  // Same seed: the noise only moves each sample by up to 0.01 per coordinate.
  EXPECT_LE((p - q).cwiseAbs().maxCoeff(), 0.01 + 1e-12);
}

}  // namespace
}  // namespace cloudrp
