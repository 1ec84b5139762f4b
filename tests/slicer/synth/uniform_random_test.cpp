#include "slicer/synth/uniform_random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cloudrp {
namespace {

TEST(UniformRandom, BuiltOnTheStandardFixedMt19937_64) {
  // The standard fixes mt19937_64's 10000th output for the default seed.
  std::mt19937_64 ref(5489u);
  ref.discard(9999);
  EXPECT_EQ(ref(), 9981545732273789042ull);
  UniformRandom a(5489u);
  std::mt19937_64 raw(5489u);
  EXPECT_EQ(a.unit(), static_cast<double>(raw() >> 11) * 0x1.0p-53);
}

TEST(UniformRandom, UnitIsInHalfOpenRangeAndUniform) {
  UniformRandom r(1);
  double sum = 0, lo = 1, hi = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.unit();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_LT(lo, 1e-4);
  EXPECT_GT(hi, 1 - 1e-4);
  for (int i = 0; i < 1000; ++i) {
    const double v = r.uniform(-0.01, 0.01);
    ASSERT_GE(v, -0.01);
    ASSERT_LT(v, 0.01);
  }
}

TEST(UniformRandom, NormalHasUnitVarianceAndBelowIsInRange) {
  UniformRandom r(2);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double g = r.normal();
    s += g;
    s2 += g * g;
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.02);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(r.below(7), 7u);
}

TEST(UniformRandom, SameSeedSameSequence) {
  UniformRandom a(77), b(77), c(78);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differs |= x != c.normal();
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace cloudrp
