// Stray points end to end (issue 14), through the real `cloudrp` executable: the thesis
// sphere (at 20,000 points) with 14 isolated strays and a cluster of 30
// (tests/support/stray_points.h), against the same sphere clean.
//   slice: the same layers and loops as the clean sphere; one line says how many points
//     were left out; the report's `outliers` names every stray, its rule, coordinates
//     and distance to the part; the layer drawings and the error chart mark each stray.
//   check: measures the kept points (the promise holds for them) and lists the strays
//     apart; with --outliers off the strays are measured and fail it.
//   info: how many points auto leaves out; none for the clean sphere.
//   bad option values: one line, exit 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <unistd.h>

#include "slicer/cloud/write_cloud.h"
#include "slicer/synth/synth_shape.h"
#include "tests/app/run_cloudrp.h"
#include "tests/support/stray_points.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;
using test::line_count;
using test::run_cloudrp;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr std::size_t kStrays = test::kIsolatedStrays + test::kClusterStrays;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count_of(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + what.size())) ++n;
  return n;
}

// One directory per process: the two clouds, each sliced once (the slices are what most
// tests read).
class SliceOutliers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::setenv("SOURCE_DATE_EPOCH", "1765000000", 1);  // the CLI header's date: the same in every run
    // ctest runs each test in a process of its own, several at once: one directory each.
    dir_ = new fs::path(fs::temp_directory_path() / ("cloudrp_slice_outliers_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    SynthRequest r;
    r.points = 20000;
    const CloudPoints clean = synth_shape("sphere", r);
    clean_rows_ = static_cast<std::size_t>(clean.rows());
    strays_ = new CloudPoints(test::sphere_strays());
    write_cloud(at("clean.ply"), clean);
    write_cloud(at("strays.ply"), test::add_sphere_strays(clean));
    clean_run_ = new test::RunResult(run_cloudrp({"slice", at("clean.ply"), "-o", at("clean.cli"), "--tol", "0.1",
                                                  "--report", at("clean.json")}));
    strays_run_ = new test::RunResult(run_cloudrp({"slice", at("strays.ply"), "-o", at("strays.cli"), "--tol", "0.1",
                                                   "--report", at("strays.json"), "--svg", at("svg"), "--plots",
                                                   at("plots")}));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete clean_run_;
    delete strays_run_;
    delete strays_;
    delete dir_;
  }
  static std::string at(const std::string& name) { return (*dir_ / name).string(); }
  static nlohmann::json json_of(const std::string& name) { return nlohmann::json::parse(slurp(at(name))); }

  static fs::path* dir_;
  static CloudPoints* strays_;
  static std::size_t clean_rows_;
  static test::RunResult *clean_run_, *strays_run_;
};
fs::path* SliceOutliers::dir_ = nullptr;
CloudPoints* SliceOutliers::strays_ = nullptr;
std::size_t SliceOutliers::clean_rows_ = 0;
test::RunResult* SliceOutliers::clean_run_ = nullptr;
test::RunResult* SliceOutliers::strays_run_ = nullptr;

TEST_F(SliceOutliers, TheStraysChangeNoLayerAndNoLoop) {
  ASSERT_EQ(clean_run_->exit_code, 0) << clean_run_->err;
  ASSERT_EQ(strays_run_->exit_code, 0) << strays_run_->err;
  const nlohmann::json a = json_of("clean.json"), b = json_of("strays.json");
  EXPECT_EQ(a["totals"]["layers"], b["totals"]["layers"]);
  EXPECT_EQ(a["totals"]["loops"], b["totals"]["loops"]);
  ASSERT_EQ(a["layers"].size(), b["layers"].size());
  for (std::size_t k = 0; k < a["layers"].size(); ++k) {
    EXPECT_EQ(a["layers"][k]["loops"], b["layers"][k]["loops"]) << "layer " << k;
    EXPECT_EQ(a["layers"][k]["z_top"], b["layers"][k]["z_top"]) << "layer " << k;
  }
  EXPECT_EQ(slurp(at("clean.cli")), slurp(at("strays.cli")));  // the same part, byte for byte
  EXPECT_EQ(b["cloud"]["points"].get<std::size_t>(), clean_rows_ + kStrays);
  EXPECT_EQ(b["cloud"]["points_kept"].get<std::size_t>(), clean_rows_);
}

TEST_F(SliceOutliers, SliceSaysSoInOneLine) {
  EXPECT_THAT(clean_run_->out, Not(HasSubstr("left out")));
  std::istringstream lines(strays_run_->out);
  std::string line;
  std::size_t said = 0;
  while (std::getline(lines, line))
    if (line.find("left out") != std::string::npos) {
      ++said;
      EXPECT_EQ(line, "44 points left out as outliers (14 isolated, 30 in 1 small cluster), see the report " +
                          at("strays.json"));
    }
  EXPECT_EQ(said, 1u) << strays_run_->out;
}

TEST_F(SliceOutliers, TheReportNamesEveryStray) {
  const nlohmann::json o = json_of("strays.json")["outliers"];
  EXPECT_EQ(o["mode"], "auto");
  EXPECT_EQ(o["count"], kStrays);
  EXPECT_EQ(o["isolated"], 14);
  EXPECT_EQ(o["small_cluster"], 30);
  EXPECT_EQ(o["clusters"], 1);
  EXPECT_GT(o["rules"]["isolated_mm"].get<double>(), 0.0);
  EXPECT_GT(o["rules"]["link_mm"].get<double>(), 0.0);
  ASSERT_EQ(o["points"].size(), kStrays);
  for (std::size_t t = 0; t < kStrays; ++t) {
    const nlohmann::json& p = o["points"][t];
    EXPECT_EQ(p["index"].get<std::size_t>(), clean_rows_ + t);
    EXPECT_EQ(p["rule"], t < test::kIsolatedStrays ? "isolated" : "small_cluster") << t;
    for (int a = 0; a < 3; ++a)  // the file holds floats
      EXPECT_NEAR(p["xyz"][a].get<double>(), (*strays_)(static_cast<Eigen::Index>(t), a), 1e-6) << t;
    // Every stray is beyond ε of the part (that is why it would have been material).
    EXPECT_GT(p["distance_to_part_mm"].get<double>(), 0.1) << t;
  }
  EXPECT_EQ(json_of("clean.json")["outliers"]["count"], 0);
}

TEST_F(SliceOutliers, DrawingsMarkEveryStray) {
  std::size_t rings = 0;
  const std::regex path("<path class=\"outliers\" fill=\"none\" stroke=\"#d6249f\"[^>]* d=\"([^\"]*)\"");
  for (const auto& e : fs::directory_iterator(at("svg"))) {
    if (e.path().filename().string().rfind("layer-", 0) != 0) continue;
    const std::string svg = slurp(e.path());
    for (std::sregex_iterator m(svg.begin(), svg.end(), path), end; m != end; ++m) rings += count_of((*m)[1], "M");
  }
  EXPECT_EQ(rings, kStrays);  // one ring per stray, on the layer of its height
  const std::string chart = slurp(at("plots") + "/error.svg");
  const std::size_t g = chart.find("<g class=\"series\" fill=\"#d6249f\">");
  ASSERT_NE(g, std::string::npos);
  EXPECT_EQ(count_of(chart.substr(g, chart.find("</g>", g) - g), "<circle"), kStrays);
  EXPECT_THAT(chart, HasSubstr("left out as outliers"));
}

TEST_F(SliceOutliers, CheckMeasuresTheKeptPointsAndListsTheOthers) {
  const auto r = run_cloudrp({"check", at("strays.cli"), at("strays.ply"), "--tol", "0.1", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["points_in_file"].get<std::size_t>(), clean_rows_ + kStrays);
  EXPECT_EQ(j["points_measured"].get<std::size_t>(), clean_rows_);
  EXPECT_EQ(j["totals"]["points"].get<std::size_t>(), clean_rows_);
  EXPECT_EQ(j["totals"]["points_over_tol"], 0);
  EXPECT_EQ(j["outliers"]["count"], kStrays);
  ASSERT_EQ(j["outliers"]["points"].size(), kStrays);
  // The same figures as slice reported, for the same points.
  const nlohmann::json s = json_of("strays.json");
  EXPECT_EQ(j["totals"]["max_err_3d"], s["totals"]["max_err_3d"]);
  EXPECT_EQ(j["outliers"]["points"], s["outliers"]["points"]);

  const auto text = run_cloudrp({"check", at("strays.cli"), at("strays.ply"), "--tol", "0.1"});
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_THAT(text.out, HasSubstr("measured: " + std::to_string(clean_rows_) + " of " +
                                  std::to_string(clean_rows_ + kStrays) + " points"));
  EXPECT_THAT(text.out, HasSubstr("44 points left out as outliers (14 isolated, 30 in 1 small cluster)"));
  EXPECT_EQ(count_of(text.out, "mm from the part"), 20u);  // the first 20, then "... and 24 more"
  EXPECT_THAT(text.out, HasSubstr("and 24 more"));

  // Measured with the strays, the same part fails: they are beyond ε of it.
  const auto off = run_cloudrp({"check", at("strays.cli"), at("strays.ply"), "--tol", "0.1", "--json",
                                "--outliers", "off"});
  EXPECT_EQ(off.exit_code, 3);
  const nlohmann::json jo = nlohmann::json::parse(off.out);
  EXPECT_EQ(jo["points_measured"].get<std::size_t>(), clean_rows_ + kStrays);
  EXPECT_GE(jo["totals"]["points_over_tol"].get<std::size_t>(), 14u);
  EXPECT_EQ(jo["outliers"]["count"], 0);
}

TEST_F(SliceOutliers, InfoCountsWhatAutoLeavesOut) {
  const auto r = run_cloudrp({"info", at("strays.ply")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("outliers: 44 points (14 isolated, 30 in 1 small cluster): --outliers auto leaves them out\n"));
  const auto c = run_cloudrp({"info", at("clean.ply"), "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["outliers"]["count"], 0);
  // The thresholds apply to info too: a cluster limit under 30 keeps the cluster.
  const auto t = run_cloudrp({"info", at("strays.ply"), "--json", "--outlier-cluster", "29"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(nlohmann::json::parse(t.out)["outliers"]["count"], 14);
}

TEST_F(SliceOutliers, OnACleanCloudOffAndAutoMakeTheSamePart) {
  // (What off does to the sphere with strays — every stray material — is
  // bench/outliers.sh's; that slice is too slow for the sanitizer build.)
  const auto r = run_cloudrp({"slice", at("clean.ply"), "-o", at("off.cli"), "--tol", "0.1", "--report",
                              at("off.json"), "--outliers", "off"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, Not(HasSubstr("left out")));
  const nlohmann::json j = json_of("off.json");
  EXPECT_EQ(j["outliers"]["count"], 0);
  EXPECT_EQ(j["outliers"]["mode"], "off");
  EXPECT_EQ(j["cloud"]["points_kept"].get<std::size_t>(), clean_rows_);
  EXPECT_EQ(slurp(at("off.cli")), slurp(at("clean.cli")));
}

TEST_F(SliceOutliers, BadOptionValuesAreUsageErrors) {
  const std::vector<std::vector<std::string>> bad = {
      {"--outliers", "maybe"},       {"--outliers", ""},          {"--outlier-distance", "-1"},
      {"--outlier-distance", "0"},   {"--outlier-distance", "x"}, {"--outlier-link", "0"},
      {"--outlier-link", "nan"},     {"--outlier-link", "inf"},   {"--outlier-cluster", "0"},
      {"--outlier-cluster", "-3"},   {"--outlier-cluster", "2.5"}};
  for (const auto& opt : bad) {
    for (const std::string cmd : {"slice", "check", "info"}) {
      if (cmd == "info" && opt[0] == "--outliers") continue;  // info has no mode: it says what auto does
      std::vector<std::string> args;
      if (cmd == "slice") args = {"slice", at("clean.ply"), "-o", at("bad.cli"), "--tol", "0.1"};
      if (cmd == "check") args = {"check", at("clean.cli"), at("clean.ply"), "--tol", "0.1"};
      if (cmd == "info") args = {"info", at("clean.ply")};
      args.insert(args.end(), opt.begin(), opt.end());
      const auto r = run_cloudrp(args);
      EXPECT_EQ(r.exit_code, 2) << cmd << " " << opt[0] << " " << opt[1] << ": " << r.err;
      EXPECT_EQ(line_count(r.err), 1) << cmd << " " << opt[0] << " " << opt[1] << ": " << r.err;
      EXPECT_THAT(r.err, HasSubstr(opt[0])) << r.err;
      EXPECT_EQ(r.out, "") << cmd;
    }
  }
  EXPECT_FALSE(fs::exists(at("bad.cli")));
}

}  // namespace
}  // namespace cloudrp
