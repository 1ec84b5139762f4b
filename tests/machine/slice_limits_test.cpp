// limit_to_machine: the operator's thickness limits narrowed to what the machine builds.
#include "machine/slice_limits.h"

#include <gtest/gtest.h>

#include <string>

#include "config/machine_profile.h"

namespace cloudrp::machine {
namespace {

config::MachineProfile profile(const std::string& layers) {
  return config::parse_profile("name: m\nconnection: tcp://127.0.0.1:1502\nlayers: " + layers +
                                   "\nbuild_envelope: [250, 250, 250]\n",
                               "m.yaml");
}

TEST(SliceLimits, AVariableMachineRaisesTheMinimumLowersTheMaximumAndSetsItsStep) {
  SliceParams p;
  p.min_layer = 0.02;  // below the machine's 0.05
  p.max_layer = 2.0;   // above its 0.5
  limit_to_machine(p, profile("{variable: true, min_thickness: 0.05, max_thickness: 0.5, step: 0.01}"));
  EXPECT_DOUBLE_EQ(p.min_layer, 0.05);
  EXPECT_DOUBLE_EQ(p.max_layer, 0.5);
  EXPECT_DOUBLE_EQ(p.step, 0.01);
}

TEST(SliceLimits, TheOperatorsNarrowerLimitsStand) {
  SliceParams p;
  p.min_layer = 0.1;
  p.max_layer = 0.3;
  limit_to_machine(p, profile("{variable: true, min_thickness: 0.05, max_thickness: 0.5}"));
  EXPECT_DOUBLE_EQ(p.min_layer, 0.1);
  EXPECT_DOUBLE_EQ(p.max_layer, 0.3);
  EXPECT_DOUBLE_EQ(p.step, 0.0);
}

TEST(SliceLimits, AFixedMachineGetsItsOneThicknessAndNoStep) {
  SliceParams p;
  p.min_layer = 0.02;
  limit_to_machine(p, profile("{variable: false, min_thickness: 0.2, max_thickness: 0.2}"));
  EXPECT_DOUBLE_EQ(p.min_layer, 0.2);
  EXPECT_DOUBLE_EQ(p.max_layer, 0.2);
  EXPECT_DOUBLE_EQ(p.step, 0.0);
}

TEST(SliceLimits, AMinimumAboveTheMachinesMaximumIsAnErrorNamingTheProfile) {
  SliceParams p;
  p.min_layer = 0.8;
  try {
    limit_to_machine(p, profile("{variable: true, min_thickness: 0.05, max_thickness: 0.5}"));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cloudrp::machine
