// `cloudrp vectors` end to end: a vendor's sample with config/profiles/sim-laser.yaml
// writes standard CLI hatches ($$HATCHES in ASCII, command 132 in binary) that read back,
// an exposure sidecar whose every layer holds the reference E, the SVG drawings and the
// charts; a job with layers too thick for the laser's limits lists them with their E; a
// profile without a scan section is a one-line error naming it, with nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "slicer/layers/read_cli.h"
#include "slicer/layers/write_cli.h"
#include "tests/app/run_cloudrp.h"
#include "tests/support/brute_force_geometry.h"
#include "tests/support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace cloudrp;

const std::string kLaser = std::string(CLOUDRP_SOURCE_DIR) + "/config/profiles/sim-laser.yaml";
const std::string kSample = std::string(CLOUDRP_TEST_DATA_DIR) + "/cli-samples/VulcanFormsSamplePartD.cli";

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(CmdVectors, SampleGetsStandardHatchesAndConstantEnergy) {
  test::TempDir d("vectors");
  const fs::path out = d.path / "d.cli";
  const test::RunResult r =
      test::run_cloudrp({"vectors", kSample, "--profile", kLaser, "-o", out.string(), "--svg",
                         (d.path / "svg").string(), "--date", "191226"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("hatch segments"), std::string::npos) << r.out;
  std::ifstream text(out);
  const std::string cli((std::istreambuf_iterator<char>(text)), std::istreambuf_iterator<char>());
  EXPECT_NE(cli.find("$$HATCHES/"), std::string::npos);
  CliReadReport rep;
  const LayerStack back = read_cli(out, &rep);
  EXPECT_GT(rep.hatch_segments, 1000u);
  EXPECT_EQ(rep.warning_count, 0u);

  const nlohmann::json j = read_json(d.path / "d.exposure.json");
  EXPECT_EQ(j["format"], "cloudrp-exposure");
  ASSERT_EQ(j["layers"].size(), back.size());
  for (const nlohmann::json& l : j["layers"]) {
    EXPECT_NEAR(l["hatch"]["energy_j_mm3"].get<double>(), 50.0, 1e-9);
    EXPECT_TRUE(l["hatch"]["reached"].get<bool>());
  }
  EXPECT_TRUE(j["unreached"].empty());
  for (const char* f : {"layer-0000.svg", "contact-sheet.svg", "energy-per-layer.svg",
                        "scan-time-per-layer.svg"})
    EXPECT_TRUE(fs::exists(d.path / "svg" / f)) << f;

  // Binary: command 132 (hatches long), the same hatches.
  const fs::path bin = d.path / "d-bin.cli";
  ASSERT_EQ(test::run_cloudrp({"vectors", kSample, "--profile", kLaser, "-o", bin.string(),
                               "--binary", "--date", "191226"})
                .exit_code,
            0);
  CliReadReport brep;
  read_cli(bin, &brep);
  EXPECT_TRUE(brep.binary);
  EXPECT_EQ(brep.hatch_segments, rep.hatch_segments);
}

TEST(CmdVectors, LayersBeyondTheLaserLimitsAreListedWithTheirEnergy) {
  test::TempDir d("vectors-thick");
  LayerStack s;
  for (const double z : {0.04, 0.08, 1.08}) {  // 0.04, 0.04 and a 1 mm layer
    Layer l;
    l.z_top = z;
    l.contours.push_back({test::rect_path(0, 0, 5, 5), 1});
    s.layers.push_back(l);
  }
  const fs::path job = d.path / "thick.cli";
  write_cli(s, job);
  const test::RunResult r = test::run_cloudrp(
      {"vectors", job.string(), "--profile", kLaser, "-o", (d.path / "o.cli").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 layers cannot get the reference E"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("outside sim-laser's thickness range"), std::string::npos) << r.out;
  const nlohmann::json j = read_json(d.path / "o.exposure.json");
  ASSERT_EQ(j["unreached"].size(), 1u);
  EXPECT_EQ(j["unreached"][0]["index"], 2);
  // 400 W at 100 mm/s, h 0.1, t 1: 40 J/mm³ instead of 50.
  EXPECT_NEAR(j["unreached"][0]["hatch_energy_j_mm3"].get<double>(), 40.0, 1e-9);
}

TEST(CmdVectors, ProfileWithoutScanIsAnErrorAndWritesNothing) {
  test::TempDir d("vectors-noscan");
  const fs::path out = d.path / "o.cli";
  const test::RunResult r = test::run_cloudrp(
      {"vectors", kSample, "--profile",
       std::string(CLOUDRP_SOURCE_DIR) + "/config/profiles/sim-variable.yaml", "-o", out.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(test::line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("sim-variable.yaml: scan: missing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(d.path));
}

}  // namespace
