// `cloudrp resample` reads a job's z values as `send` does (machine/layer_reading.h): the
// vendors' files whose first layer lies at z = 0 with geometry (nTop box, VulcanForms D,
// E, H) are slice heights, each layer building from its z up to the next. The uniform
// stack resample writes is then the one `send` builds on a fixed-thickness machine, layer
// for layer, and the first file layer's geometry is in it (it was dropped, read as a layer
// of zero thickness at the platform).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "config/machine_profile.h"
#include "machine/build_plan.h"
#include "machine/layer_reading.h"
#include "machine/spec_from_profile.h"
#include "slicer/layers/read_cli.h"
#include "tests/app/run_cloudrp.h"
#include "tests/support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace cloudrp;

fs::path sample(const std::string& name) { return fs::path(CLOUDRP_TEST_DATA_DIR) / "cli-samples" / name; }

std::string fixed_profile() { return std::string(CLOUDRP_SOURCE_DIR) + "/config/profiles/sim-fixed.yaml"; }

std::size_t vertices(const Layer& l) {
  std::size_t n = 0;
  for (const auto& c : l.contours) n += c.points.size();
  return n;
}

class ResampleVendorFile : public ::testing::TestWithParam<std::string> {};

TEST_P(ResampleVendorFile, WritesTheStackSendBuildsOnAFixedThicknessMachine) {
  const cloudrp::test::TempDir s("resample");
  const machine::MachineSpec spec = machine::spec_from_profile(config::load_profile(fixed_profile()));
  ASSERT_FALSE(spec.variable_thickness);
  const double t = spec.fixed_thickness_mm;
  const fs::path out = s.path / "uniform.cli";
  const auto r = test::run_cloudrp({"resample", sample(GetParam()).string(), "--thickness",
                                    std::to_string(t), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("reading: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("slice"), std::string::npos) << "the reading is not slice heights: " << r.out;

  // What send builds: the file read the same way, planned for the fixed machine.
  LayerStack job = read_cli(sample(GetParam()));
  ASSERT_FALSE(job.layers.front().contours.empty());  // at z = 0, with geometry
  const double file_top = job.layers.back().z_top;
  const machine::LayerReading reading = machine::apply_layer_reading(job);
  ASSERT_EQ(reading.kind, machine::LayerReading::Kind::slice_heights);
  ASSERT_GT(reading.spacing_mm, 0.0);
  const machine::BuildPlan plan = machine::build_plan(job, spec);
  ASSERT_EQ(plan.mode, machine::BuildPlan::Mode::resampled);

  // What resample wrote, read back as send would read it.
  LayerStack written = read_cli(out);
  EXPECT_EQ(machine::apply_layer_reading(written).kind, machine::LayerReading::Kind::tops);
  ASSERT_EQ(written.size(), plan.layers.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    EXPECT_NEAR(written.layers[i].z_top, plan.layers.layers[i].z_top, 1e-4) << "layer " << i;
    EXPECT_NEAR(written.thickness(i), t, 1e-4) << "layer " << i;
    EXPECT_EQ(written.layers[i].contours.size(), plan.layers.layers[i].contours.size()) << "layer " << i;
    EXPECT_EQ(vertices(written.layers[i]), vertices(plan.layers.layers[i])) << "layer " << i;
  }
  // The part stands on the platform and reaches one spacing above the file's top z: the
  // last file layer builds from its z up (read as tops, the stack ended at that z, and the
  // first layer, at z = 0, had no thickness).
  ASSERT_FALSE(written.empty());
  EXPECT_NEAR(written.z_bottom(0), 0.0, 1e-9);
  EXPECT_GE(written.layers.back().z_top, file_top + reading.spacing_mm - 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Samples, ResampleVendorFile,
                         ::testing::Values("box_cli_ascii.cli", "box_cli_bin.cli", "VulcanFormsSamplePartD.cli",
                                           "VulcanFormsSamplePartE.cli", "VulcanFormsSamplePartH.cli"),
                         [](const auto& p) {
                           std::string n = p.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
