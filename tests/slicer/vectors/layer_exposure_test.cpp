// layer_exposure (slicer/vectors/layer_exposure.h): E = P/(v·h·t) stays at the reference
// value when the speed (or the power) follows the thickness; limits clamp, and a layer
// the limits cannot serve is marked with the E it gets.
#include "slicer/vectors/layer_exposure.h"

#include <gtest/gtest.h>

namespace cloudrp {
namespace {

ScanSettings laser() {
  ScanSettings s;
  s.hatch_spacing_mm = 0.1;
  s.reference_thickness_mm = 0.04;
  s.hatch = {200.0, 1000.0};
  s.min_power_w = 20.0;
  s.max_power_w = 400.0;
  s.min_speed_mm_s = 100.0;
  s.max_speed_mm_s = 4000.0;
  return s;
}

TEST(LayerExposure, ReferenceThicknessGivesTheReference) {
  const LayerExposure e = layer_exposure(laser().hatch, laser(), 0.04);
  EXPECT_DOUBLE_EQ(e.power_w, 200.0);
  EXPECT_DOUBLE_EQ(e.speed_mm_s, 1000.0);
  EXPECT_DOUBLE_EQ(e.reference_j_mm3, 50.0);  // 200 / (1000 · 0.1 · 0.04)
  EXPECT_DOUBLE_EQ(e.energy_j_mm3, 50.0);
  EXPECT_TRUE(e.reached);
}

TEST(LayerExposure, SpeedFollowsTheThicknessAndEnergyStays) {
  const ScanSettings s = laser();
  for (const double t : {0.02, 0.03, 0.05, 0.08, 0.1, 0.2, 0.4}) {
    const LayerExposure e = layer_exposure(s.hatch, s, t);
    EXPECT_NEAR(e.speed_mm_s, 1000.0 * 0.04 / t, 1e-9) << t;
    EXPECT_NEAR(e.power_w, 200.0, 1e-9) << t;
    EXPECT_NEAR(e.energy_j_mm3, 50.0, 1e-9) << t;
    EXPECT_TRUE(e.reached) << t;
  }
}

TEST(LayerExposure, PowerRisesOnceTheSpeedIsAtItsLimit) {
  const ScanSettings s = laser();
  const LayerExposure e = layer_exposure(s.hatch, s, 0.6);  // v would be 66.7 < 100
  EXPECT_DOUBLE_EQ(e.speed_mm_s, 100.0);
  EXPECT_NEAR(e.power_w, 50.0 * 100.0 * 0.1 * 0.6, 1e-9);  // 300 W
  EXPECT_NEAR(e.energy_j_mm3, 50.0, 1e-9);
  EXPECT_TRUE(e.reached);
}

TEST(LayerExposure, BeyondBothLimitsTheLayerIsMarkedWithItsEnergy) {
  const ScanSettings s = laser();
  const LayerExposure thick = layer_exposure(s.hatch, s, 1.0);  // needs 500 W at 100 mm/s
  EXPECT_FALSE(thick.reached);
  EXPECT_DOUBLE_EQ(thick.power_w, 400.0);
  EXPECT_DOUBLE_EQ(thick.speed_mm_s, 100.0);
  EXPECT_NEAR(thick.energy_j_mm3, 400.0 / (100.0 * 0.1 * 1.0), 1e-9);  // 40 J/mm³
  const LayerExposure thin = layer_exposure(s.hatch, s, 0.005);  // needs 8000 mm/s
  EXPECT_TRUE(thin.reached);                                      // power falls instead
  EXPECT_DOUBLE_EQ(thin.speed_mm_s, 4000.0);
  EXPECT_NEAR(thin.power_w, 50.0 * 4000.0 * 0.1 * 0.005, 1e-9);  // 100 W
  const LayerExposure thinnest = layer_exposure(s.hatch, s, 0.0005);  // needs 10 W < 20 W
  EXPECT_FALSE(thinnest.reached);
  EXPECT_DOUBLE_EQ(thinnest.power_w, 20.0);
  EXPECT_NEAR(thinnest.energy_j_mm3, 20.0 / (4000.0 * 0.1 * 0.0005), 1e-9);  // 100 J/mm³
}

TEST(LayerExposure, PowerFirstKeepsTheSpeed) {
  ScanSettings s = laser();
  s.adjust = ExposureAdjust::power;
  const LayerExposure e = layer_exposure(s.hatch, s, 0.08);
  EXPECT_NEAR(e.power_w, 400.0, 1e-9);
  EXPECT_DOUBLE_EQ(e.speed_mm_s, 1000.0);
  EXPECT_TRUE(e.reached);
  const LayerExposure f = layer_exposure(s.hatch, s, 0.16);  // 800 W: speed halves instead
  EXPECT_DOUBLE_EQ(f.power_w, 400.0);
  EXPECT_NEAR(f.speed_mm_s, 500.0, 1e-9);
  EXPECT_NEAR(f.energy_j_mm3, 50.0, 1e-9);
}

}  // namespace
}  // namespace cloudrp
