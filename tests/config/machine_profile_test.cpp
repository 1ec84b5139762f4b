#include "config/machine_profile.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace cloudrp::config {
namespace {

using ::testing::HasSubstr;

const std::string kGood = R"(name: test-machine
connection: tcp://127.0.0.1:1502
timeouts: {response_ms: 500, retries: 2}
layers:
  variable: true
  min_thickness: 0.05
  max_thickness: 0.5
  step: 0.005
build_envelope: [100, 120, 80]
)";

// Replace the first occurrence of `from` in kGood by `to`.
std::string edit(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  return s;
}

// The ConfigError a text raises (fails the test when it raises none).
ConfigError error_of(const std::string& yaml) {
  try {
    parse_profile(yaml, "m.yaml");
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return ConfigError("", "", "");
}

TEST(MachineProfile, ReadsEveryKey) {
  const MachineProfile p = parse_profile(kGood, "m.yaml");
  EXPECT_EQ(p.name, "test-machine");
  EXPECT_EQ(p.uri.scheme, protocol::UriScheme::tcp);
  EXPECT_EQ(p.uri.port, 1502);
  EXPECT_EQ(p.timeouts.response_ms, 500);
  EXPECT_EQ(p.timeouts.retries, 2);
  EXPECT_TRUE(p.layers.variable);
  EXPECT_DOUBLE_EQ(p.layers.min_thickness_mm, 0.05);
  EXPECT_DOUBLE_EQ(p.layers.max_thickness_mm, 0.5);
  EXPECT_DOUBLE_EQ(p.layers.step_mm, 0.005);
  EXPECT_DOUBLE_EQ(p.build_envelope_mm[1], 120.0);
  EXPECT_EQ(to_um(p.layers.min_thickness_mm), 50u);
}

TEST(MachineProfile, TimeoutsAndStepAreOptional) {
  const MachineProfile p =
      parse_profile(edit("timeouts: {response_ms: 500, retries: 2}\n", ""), "m.yaml");
  EXPECT_EQ(p.timeouts.response_ms, 1000);
  EXPECT_EQ(p.timeouts.retries, 3);
  std::string no_step = kGood;
  no_step.erase(no_step.find("  step: 0.005\n"), 14);
  EXPECT_DOUBLE_EQ(parse_profile(no_step, "m.yaml").layers.step_mm, 0.0);
}

TEST(MachineProfile, ShippedProfilesLoad) {
  const auto dir = std::filesystem::path(CLOUDRP_SOURCE_DIR) / "config" / "profiles";
  const MachineProfile v = load_profile(dir / "sim-variable.yaml");
  EXPECT_TRUE(v.layers.variable);
  EXPECT_LT(v.layers.min_thickness_mm, v.layers.max_thickness_mm);
  const MachineProfile f = load_profile(dir / "sim-fixed.yaml");
  EXPECT_FALSE(f.layers.variable);
  EXPECT_DOUBLE_EQ(f.layers.min_thickness_mm, 0.2);
  EXPECT_DOUBLE_EQ(f.layers.max_thickness_mm, 0.2);
  // Both ship build-time figures, so the planner assumes nothing for them.
  for (const MachineProfile* p : {&v, &f}) {
    ASSERT_TRUE(p->timing.has_value()) << p->name;
    EXPECT_GT(p->timing->layer_s, 0.0) << p->name;
    EXPECT_GT(p->timing->area_s_per_mm2, 0.0) << p->name;
    EXPECT_GT(p->timing->contour_s_per_mm, 0.0) << p->name;
  }
}

TEST(MachineProfile, TimingIsOptionalAndReadWhenGiven) {
  EXPECT_FALSE(parse_profile(kGood, "m.yaml").timing.has_value());
  const MachineProfile p = parse_profile(
      kGood + "timing: {layer_s: 12.5, area_s_per_mm2: 0.004, contour_s_per_mm: 0.002}\n", "m.yaml");
  ASSERT_TRUE(p.timing.has_value());
  EXPECT_DOUBLE_EQ(p.timing->layer_s, 12.5);
  EXPECT_DOUBLE_EQ(p.timing->area_s_per_mm2, 0.004);
  EXPECT_DOUBLE_EQ(p.timing->contour_s_per_mm, 0.002);
  // The per-area and per-contour terms default to nothing.
  const MachineProfile q = parse_profile(kGood + "timing:\n  layer_s: 30\n", "m.yaml");
  ASSERT_TRUE(q.timing.has_value());
  EXPECT_DOUBLE_EQ(q.timing->layer_s, 30.0);
  EXPECT_EQ(q.timing->area_s_per_mm2, 0.0);
  EXPECT_EQ(q.timing->contour_s_per_mm, 0.0);
}

TEST(MachineProfile, TimingErrorsNameTheKeyAndTheValue) {
  const auto with = [](const std::string& timing) { return kGood + "timing: " + timing + "\n"; };
  ConfigError e = error_of(with("{layer_s: 9, layer_time: 3}"));
  EXPECT_EQ(e.key(), "timing.layer_time");
  EXPECT_THAT(e.what(), HasSubstr("unknown key"));
  EXPECT_THAT(e.what(), HasSubstr("contour_s_per_mm"));  // lists what is known
  e = error_of(with("{area_s_per_mm2: 0.01}"));
  EXPECT_EQ(e.key(), "timing.layer_s");
  EXPECT_THAT(e.what(), HasSubstr("missing"));
  e = error_of(with("{layer_s: 0}"));  // every layer takes some time
  EXPECT_EQ(e.key(), "timing.layer_s");
  EXPECT_THAT(e.what(), HasSubstr("got 0"));
  EXPECT_EQ(error_of(with("{layer_s: 4000}")).key(), "timing.layer_s");
  e = error_of(with("{layer_s: fast}"));
  EXPECT_EQ(e.key(), "timing.layer_s");
  EXPECT_THAT(e.what(), HasSubstr("'fast'"));
  e = error_of(with("{layer_s: 9, area_s_per_mm2: -0.01}"));
  EXPECT_EQ(e.key(), "timing.area_s_per_mm2");
  EXPECT_THAT(e.what(), HasSubstr("-0.01"));
  EXPECT_EQ(error_of(with("{layer_s: 9, contour_s_per_mm: 11}")).key(), "timing.contour_s_per_mm");
  EXPECT_EQ(error_of(with("{layer_s: 9, contour_s_per_mm: [1]}")).key(), "timing.contour_s_per_mm");
  EXPECT_EQ(error_of(with("{layer_s: .nan}")).key(), "timing.layer_s");
  e = error_of(with("12"));
  EXPECT_EQ(e.key(), "timing");
  EXPECT_THAT(e.what(), HasSubstr("mapping"));
}

TEST(MachineProfile, SyntaxErrorNamesFileAndLine) {
  const ConfigError e = error_of("name: a\nlayers: [1, 2\nconnection: x\n");
  EXPECT_EQ(e.file(), "m.yaml");
  EXPECT_THAT(e.what(), HasSubstr("m.yaml: line "));
  EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
  const ConfigError tab = error_of("name: a\n\tconnection: b\n");
  EXPECT_THAT(tab.what(), HasSubstr("line 2"));
}

TEST(MachineProfile, UnknownKeysAreRejectedWithTheirPath) {
  EXPECT_EQ(error_of(kGood + "colour: red\n").key(), "colour");
  const ConfigError e = error_of(edit("retries: 2", "retrys: 2"));
  EXPECT_EQ(e.key(), "timeouts.retrys");
  EXPECT_THAT(e.what(), HasSubstr("unknown key"));
  EXPECT_THAT(e.what(), HasSubstr("retries"));  // lists what is known
  EXPECT_EQ(error_of(edit("  step:", "  stepp:")).key(), "layers.stepp");
}

TEST(MachineProfile, MissingKeysAreNamed) {
  EXPECT_EQ(error_of(edit("name: test-machine\n", "")).key(), "name");
  EXPECT_EQ(error_of(edit("connection: tcp://127.0.0.1:1502\n", "")).key(), "connection");
  EXPECT_EQ(error_of(edit("  min_thickness: 0.05\n", "")).key(), "layers.min_thickness");
  EXPECT_EQ(error_of(edit("  variable: true\n", "")).key(), "layers.variable");
  EXPECT_EQ(error_of(edit("build_envelope: [100, 120, 80]\n", "")).key(), "build_envelope");
  EXPECT_THAT(error_of(edit("name: test-machine\n", "")).what(), HasSubstr("missing"));
}

TEST(MachineProfile, WrongTypesAreNamedWithTheValue) {
  const ConfigError e = error_of(edit("min_thickness: 0.05", "min_thickness: thin"));
  EXPECT_EQ(e.key(), "layers.min_thickness");
  EXPECT_THAT(e.what(), HasSubstr("'thin'"));
  EXPECT_EQ(error_of(edit("variable: true", "variable: maybe")).key(), "layers.variable");
  EXPECT_EQ(error_of(edit("response_ms: 500", "response_ms: 0.5")).key(),
            "timeouts.response_ms");
  EXPECT_EQ(error_of(edit("layers:\n", "layers: 3\nx:\n")).key(), "x");
  EXPECT_EQ(error_of(edit("[100, 120, 80]", "{x: 1}")).key(), "build_envelope");
  EXPECT_EQ(error_of(edit("name: test-machine", "name: [a, b]")).key(), "name");
  EXPECT_THAT(error_of("- just\n- a list\n").what(), HasSubstr("expected a mapping"));
}

TEST(MachineProfile, OutOfRangeValuesAreNamed) {
  ConfigError e = error_of(edit("min_thickness: 0.05", "min_thickness: -0.05"));
  EXPECT_EQ(e.key(), "layers.min_thickness");
  EXPECT_THAT(e.what(), HasSubstr("-0.05"));
  EXPECT_EQ(error_of(edit("max_thickness: 0.5", "max_thickness: 0.04")).key(),
            "layers.max_thickness");  // below min
  EXPECT_EQ(error_of(edit("retries: 2", "retries: 1000")).key(), "timeouts.retries");
  EXPECT_EQ(error_of(edit("response_ms: 500", "response_ms: -1")).key(), "timeouts.response_ms");
  EXPECT_EQ(error_of(edit("[100, 120, 80]", "[100, 0, 80]")).key(), "build_envelope[1] (y)");
  EXPECT_EQ(error_of(edit("[100, 120, 80]", "[100, 120, 5000]")).key(), "build_envelope[2] (z)");
  EXPECT_EQ(error_of(edit("[100, 120, 80]", "[100, 120]")).key(), "build_envelope");
  EXPECT_EQ(error_of(edit("min_thickness: 0.05", "min_thickness: 0.0505")).key(),
            "layers.min_thickness");  // not whole micrometres
  EXPECT_EQ(error_of(edit("name: test-machine", "name: ''")).key(), "name");
}

TEST(MachineProfile, ConsistencyChecks) {
  // A fixed machine builds one thickness.
  ConfigError e = error_of(edit("variable: true", "variable: false"));
  EXPECT_EQ(e.key(), "layers.max_thickness");
  EXPECT_THAT(e.what(), HasSubstr("fixed-thickness"));
  // The step must divide the range.
  e = error_of(edit("step: 0.005", "step: 0.007"));
  EXPECT_EQ(e.key(), "layers.step");
  EXPECT_THAT(e.what(), HasSubstr("does not divide"));
  EXPECT_EQ(error_of(edit("step: 0.005", "step: -0.005")).key(), "layers.step");
  // The connection must parse.
  e = error_of(edit("tcp://127.0.0.1:1502", "tcp://127.0.0.1:99999"));
  EXPECT_EQ(e.key(), "connection");
  EXPECT_THAT(e.what(), HasSubstr("99999"));
  EXPECT_EQ(error_of(edit("tcp://127.0.0.1:1502", "udp://x:1")).key(), "connection");
}

TEST(MachineProfile, FilesThatCannotBeReadAreNamed) {
  try {
    load_profile("/nonexistent/dir/p.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/p.yaml"));
  }
  const auto path = std::filesystem::temp_directory_path() / "cloudrp_profile_test_bad.yaml";
  std::ofstream(path) << "name: a\nlayers: {variable: true, min_thickness: 0.1, max_thickness: 0.1}\n"
                         "connection: serial:///dev/null?baud=7\nbuild_envelope: [1,1,1]\n";
  try {
    load_profile(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.key(), "connection");
    EXPECT_THAT(e.what(), HasSubstr("baud"));
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cloudrp::config
