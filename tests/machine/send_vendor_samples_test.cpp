// Vendors' CLI files, sent as a new user would (`send --dry-run`): the ones whose first
// layer lies at z = 0 with geometry are built with the slice-height reading the plan
// states; a file really out of order is still refused, in one line.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "machine/layer_reading.h"
#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine::testing;

namespace {
const std::string kSamples = std::string(CLOUDRP_TEST_DATA_DIR) + "/cli-samples/";
}

TEST(SendVendorSamples, EverySampleIsBuiltAndThePlanSaysHowItsZWasRead) {
  TempDir d("vendor");
  for (const char* name : {"VulcanFormsSamplePartB.cli", "VulcanFormsSamplePartD.cli",
                           "VulcanFormsSamplePartE.cli", "VulcanFormsSamplePartH.cli",
                           "box_cli_ascii.cli", "box_cli_bin.cli"}) {
    SCOPED_TRACE(name);
    LayerStack file = read_cli(kSamples + name);
    const std::size_t file_layers = file.size();
    const bool at_platform = !file.layers.empty() && file.layers[0].z_top == 0.0 &&
                             !file.layers[0].contours.empty();
    const auto r = run_cloudrp({"send", kSamples + name, "--profile", shipped_profile("sim-variable"),
                                "--dry-run"}, d.path);
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("  reading: "), std::string::npos) << r.out;
    if (at_platform) {
      EXPECT_NE(r.out.find("read as the height of the slice a layer starts at"), std::string::npos) << r.out;
      // every layer of the file is built, none dropped
      EXPECT_NE(r.out.find(fmt::format("the machine built all {}", file_layers)), std::string::npos) << r.out;
    } else {
      EXPECT_NE(r.out.find("read as its top"), std::string::npos) << r.out;
    }
  }
}

TEST(SendVendorSamples, FiveOfTheSixStartAtThePlatform) {
  // The count: if the samples change, the test above no longer proves the case.
  int n = 0;
  for (const char* name : {"VulcanFormsSamplePartB.cli", "VulcanFormsSamplePartD.cli",
                           "VulcanFormsSamplePartE.cli", "VulcanFormsSamplePartH.cli",
                           "box_cli_ascii.cli", "box_cli_bin.cli"}) {
    LayerStack s = read_cli(kSamples + name);
    n += machine::apply_layer_reading(s).kind == machine::LayerReading::Kind::slice_heights;
  }
  EXPECT_EQ(n, 5);
}

TEST(SendVendorSamples, AFileReallyOutOfOrderIsStillRefused) {
  TempDir d("vendor-bad");
  const std::string square = "$$POLYLINE/1,1,4,0,0,10,0,10,10,0,0\n";
  const std::string head = "$$HEADERSTART\n$$ASCII\n$$UNITS/1\n$$VERSION/200\n$$LAYERS/3\n"
                           "$$HEADEREND\n$$GEOMETRYSTART\n";
  // Layer 2 below layer 1, and layer 2 at layer 1's height: both start at the platform
  // with geometry, as the vendors' files do, and neither has a reading that builds it.
  for (const char* z2 : {"0.05", "0.1"}) {
    SCOPED_TRACE(z2);
    const fs::path job = write_text(d.path / "bad.cli", head + "$$LAYER/0\n" + square +
                                                            "$$LAYER/0.1\n" + square + "$$LAYER/" +
                                                            z2 + "\n" + square + "$$GEOMETRYEND\n");
    const auto r = run_cloudrp({"send", job.string(), "--profile", shipped_profile("sim-variable"),
                                "--dry-run"}, d.path);
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("layer 2"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_EQ(r.out.find("done"), std::string::npos) << r.out;
  }
}
