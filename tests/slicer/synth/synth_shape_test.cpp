#include "slicer/synth/synth_shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace cloudrp {
namespace {

// Different seeds may give different counts (hidden points depend on the noise).
bool same(const CloudPoints& a, const CloudPoints& b) { return a.rows() == b.rows() && a == b; }

TEST(SynthShape, EveryNameIsDeterministicAndSeedDependent) {
  for (const std::string& name : synth_shape_names()) {
    SynthRequest a;
    a.seed = 11;
    a.points = 3000;
    SynthRequest b = a;
    b.seed = 12;
    const CloudPoints pa = synth_shape(name, a);
    EXPECT_TRUE(same(pa, synth_shape(name, a))) << name;
    EXPECT_FALSE(same(pa, synth_shape(name, b))) << name;
    EXPECT_TRUE(pa.allFinite()) << name;
  }
}

TEST(SynthShape, PointsIsExactForOurShapesAndApproximateForTheThesisOnes) {
  for (const char* name : {"torus", "block", "scan", "cow"}) {
    SynthRequest r;
    r.points = 4321;
    EXPECT_EQ(synth_shape(name, r).rows(), 4321) << name;
  }
  for (const char* name : {"sphere", "four-spheres", "trihedron"}) {
    SynthRequest r;
    r.points = 20000;
    const auto n = static_cast<double>(synth_shape(name, r).rows());
    EXPECT_NEAR(n / 20000.0, 1.0, 0.06) << name;
  }
}

TEST(SynthShape, DefaultCounts) {
  EXPECT_EQ(synth_shape("sphere").rows(), 99225);
  EXPECT_EQ(synth_shape("four-spheres").rows(), 44162);
  EXPECT_EQ(synth_shape("trihedron").rows(), 171291);
  EXPECT_EQ(synth_shape("torus").rows(), 100000);
}

TEST(SynthShape, UnknownName) { EXPECT_THROW(synth_shape("teapot"), std::invalid_argument); }

}  // namespace
}  // namespace cloudrp
