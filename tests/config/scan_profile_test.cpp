// The `scan:` section of a machine profile (config/machine_profile.h): the shipped laser
// profile reads with the issue's figures; defaults; every bad value is one ConfigError
// naming scan.KEY.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "config/machine_profile.h"

namespace cloudrp::config {
namespace {

using ::testing::HasSubstr;

const std::string kBase = R"(name: laser
connection: tcp://127.0.0.1:1502
layers: {variable: true, min_thickness: 0.02, max_thickness: 0.2, step: 0.001}
build_envelope: [100, 100, 100]
)";

const std::string kScan = R"(scan:
  spot: 0.1
  hatch_spacing: 0.1
  reference_thickness: 0.04
  hatch: {power: 200, speed: 1000}
  laser: {min_power: 20, max_power: 400, min_speed: 100, max_speed: 4000}
)";

ConfigError error_of(const std::string& extra) {
  try {
    parse_profile(kBase + kScan + extra, "l.yaml");
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e;
  }
  ADD_FAILURE() << "no error for: " << extra;
  return ConfigError("", "", "");
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kBase + kScan;
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST(ScanProfile, ShippedLaserProfile) {
  const MachineProfile p =
      load_profile(std::string(CLOUDRP_SOURCE_DIR) + "/config/profiles/sim-laser.yaml");
  ASSERT_TRUE(p.scan.has_value());
  EXPECT_TRUE(p.scan_in_send);
  EXPECT_DOUBLE_EQ(p.scan->spot_mm, 0.1);
  EXPECT_DOUBLE_EQ(p.scan->hatch_spacing_mm, 0.1);
  EXPECT_DOUBLE_EQ(p.scan->rotation_deg, 67.0);
  EXPECT_DOUBLE_EQ(p.scan->hatch.power_w, 200.0);
  EXPECT_DOUBLE_EQ(p.scan->hatch.speed_mm_s, 1000.0);
  EXPECT_DOUBLE_EQ(p.scan->reference_thickness_mm, 0.04);
  EXPECT_TRUE(p.layers.variable);
}

TEST(ScanProfile, OptionalKeysDefault) {
  const MachineProfile p = parse_profile(kBase + kScan, "l.yaml");
  ASSERT_TRUE(p.scan.has_value());
  EXPECT_FALSE(p.scan_in_send);
  EXPECT_EQ(p.scan->contour_passes, 1);
  EXPECT_DOUBLE_EQ(p.scan->contour_spacing_mm, 0.1);  // = spot
  EXPECT_DOUBLE_EQ(p.scan->contour.power_w, 200.0);   // = hatch
  EXPECT_DOUBLE_EQ(p.scan->rotation_deg, 67.0);
  EXPECT_EQ(p.scan->strategy, HatchStrategy::meander);
  EXPECT_EQ(p.scan->adjust, ExposureAdjust::speed);
  EXPECT_FALSE(parse_profile(kBase, "l.yaml").scan.has_value());
}

TEST(ScanProfile, StripesNeedTheirWidth) {
  const MachineProfile p =
      parse_profile(kBase + kScan + "  strategy: stripes\n  stripe_width: 4\n", "l.yaml");
  EXPECT_EQ(p.scan->strategy, HatchStrategy::stripes);
  EXPECT_DOUBLE_EQ(p.scan->stripe_width_mm, 4.0);
  EXPECT_EQ(error_of("  strategy: stripes\n").key(), "scan.stripe_width");
  EXPECT_EQ(error_of("  stripe_width: 4\n").key(), "scan.stripe_width");
  EXPECT_EQ(error_of("  strategy: zigzag\n").key(), "scan.strategy");
}

TEST(ScanProfile, BadValuesNameTheKey) {
  EXPECT_EQ(error_of("  rotation: 180\n").key(), "scan.rotation");
  EXPECT_EQ(error_of("  contours: 0\n").key(), "scan.contours");
  EXPECT_EQ(error_of("  adjust: both\n").key(), "scan.adjust");
  EXPECT_EQ(error_of("  spotsize: 1\n").key(), "scan.spotsize");
  EXPECT_EQ(error_of("  jump_speed: -1\n").key(), "scan.jump_speed");
  EXPECT_EQ(error_of("  in_send: maybe\n").key(), "scan.in_send");
  const ConfigError hot = error_of("  contour: {power: 500, speed: 800}\n");
  EXPECT_EQ(hot.key(), "scan.contour.power");
  EXPECT_THAT(hot.what(), HasSubstr("outside the laser's [20, 400] W"));
}

TEST(ScanProfile, RequiredKeysAndLimits) {
  auto key_of = [](const std::string& yaml) {
    try {
      parse_profile(yaml, "l.yaml");
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(key_of(replaced("  spot: 0.1\n", "")), "scan.spot");
  EXPECT_EQ(key_of(replaced("  spot: 0.1\n", "  spot: 0\n")), "scan.spot");
  EXPECT_EQ(key_of(replaced("  hatch_spacing: 0.1\n", "")), "scan.hatch_spacing");
  EXPECT_EQ(key_of(replaced("{power: 200, speed: 1000}", "{power: 200}")), "scan.hatch.speed");
  EXPECT_EQ(key_of(replaced("speed: 1000}", "speed: 5000}")), "scan.hatch.speed");
  EXPECT_EQ(key_of(replaced("max_power: 400", "max_power: 10")), "scan.laser.max_power");
  EXPECT_EQ(key_of(replaced("  laser: {min_power: 20, max_power: 400, min_speed: 100, max_speed: 4000}\n", "")),
            "scan.laser");
  EXPECT_EQ(key_of(replaced("  reference_thickness: 0.04\n", "  reference_thickness: abc\n")),
            "scan.reference_thickness");
}

}  // namespace
}  // namespace cloudrp::config
