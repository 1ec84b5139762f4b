#include "slicer/synth/synth_cow.h"

#include <gtest/gtest.h>

namespace cloudrp {
namespace {

TEST(SynthCow, ThesisScaleBoundingBox) {
  CowParams c;
  c.points = 30000;
  const CloudPoints p = synth_cow(c);
  ASSERT_EQ(p.rows(), 30000);
  const Eigen::Vector3d lo = p.colwise().minCoeff(), hi = p.colwise().maxCoeff();
  const Eigen::Vector3d ext = hi - lo;
  EXPECT_NEAR(ext.x(), 150, 5);
  EXPECT_NEAR(ext.y(), 90, 5);
  EXPECT_NEAR(ext.z(), 120, 5);
  EXPECT_NEAR(lo.z(), 0.0, 0.2);  // hooves on the platform
}

TEST(SynthCow, OnlyTheUnionsOuterSurfaceIsSampled) {
  CowParams c;
  c.points = 20000;
  c.noise = 0;
  const CloudPoints p = synth_cow(c);
  for (Eigen::Index k = 0; k < p.rows(); ++k) {
    const Eigen::Vector3d q = p.row(k).transpose();
    // Not inside the solid by more than a micrometre...
    ASSERT_FALSE(inside_cow(q, 1e-3)) << "sample " << k << " (" << q.transpose() << ") is inside";
  }
  // ...and on it: stepping 0.05 mm inwards along any axis enters the solid for most points.
  int entered = 0;
  for (Eigen::Index k = 0; k < p.rows(); k += 10) {
    const Eigen::Vector3d q = p.row(k).transpose();
    bool in = false;
    for (int a = 0; a < 3 && !in; ++a)
      for (double s : {-0.05, 0.05}) in |= inside_cow(q + s * Eigen::Vector3d::Unit(a));
    entered += in;
  }
  EXPECT_EQ(entered, 2000);
}

TEST(SynthCow, DefaultIsTheThesisPointCountScale) {
  EXPECT_EQ(CowParams{}.points, 1100000u);
}

TEST(SynthCow, Deterministic) {
  CowParams a;
  a.points = 3000;
  EXPECT_EQ(synth_cow(a), synth_cow(a));
  CowParams b = a;
  b.seed = 3;
  EXPECT_NE(synth_cow(a), synth_cow(b));
}

}  // namespace
}  // namespace cloudrp
