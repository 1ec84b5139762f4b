// A cloud uploaded with slicing settings is sliced in the background for its machine,
// with progress, then planned; its charts and drawings come from the slice. The thesis
// sphere at the thesis's settings (tol 0.08, min layer 0.04).
#include <gtest/gtest.h>

#include "tests/console/console_harness.h"

namespace cloudrp::console::testing {
namespace {

TEST(ConsoleSlice, TheSphereIsSlicedInTheBackgroundPlannedAndBuilt) {
  TempDir dir("console-slice");
  const auto synth = cloudrp::testing::run_cloudrp({"synth", "sphere", "-o", (dir.path / "sphere.ply").string()}, dir.path);
  ASSERT_EQ(synth.code, 0) << synth.err;
  Server s(dir.path / "state", 20);
  ASSERT_TRUE(s.ready()) << s.err();
  // A bad setting is refused before anything is stored.
  EXPECT_EQ(s.upload("sphere.ply", cloudrp::testing::read_text(dir.path / "sphere.ply"), "sim-variable",
                     {{"tol", "-1"}}).status, 400);
  const Reply up = s.upload("sphere.ply", cloudrp::testing::read_text(dir.path / "sphere.ply"), "sim-variable",
                            {{"tol", "0.08"}, {"min_layer", "0.04"}, {"method", "was"}, {"build_dir", "0,0,1"}});
  ASSERT_EQ(up.status, 201) << up.text;
  const std::int64_t id = up.body["id"];
  EXPECT_EQ(s.job(id)["kind"], "cloud");
  json j = s.wait_state(id, "ready", 300s);
  ASSERT_EQ(j["state"], "ready") << j;
  // The thesis sphere holds ε in at most 16 layers (tests/slicer: issue 9's acceptance).
  EXPECT_LE(j["layers"].get<int>(), 16);
  EXPECT_GE(j["layers"].get<int>(), 8);
  EXPECT_LE(j["slice"]["max_error_mm"].get<double>(), 0.08 + 1e-9) << j["slice"];
  // Both halves, as `cloudrp slice` reports them.
  EXPECT_LE(j["slice"]["part_error_mm"].get<double>(), 0.08 + 1e-9) << j["slice"];
  EXPECT_TRUE(j["slice"]["within_tol"].get<bool>()) << j["slice"];
  EXPECT_EQ(j["slice_progress"], 1.0);
  EXPECT_TRUE(j["plan"]["fits"].get<bool>());
  bool sliced = false;
  for (const json& e : j["events"]) sliced = sliced || e["kind"] == "sliced";
  EXPECT_TRUE(sliced);
  const auto chart = s.client().Get(("/api/jobs/" + std::to_string(id) + "/charts/error.svg").c_str());
  ASSERT_TRUE(chart);
  EXPECT_EQ(chart->status, 200);
  EXPECT_NE(chart->body.find("<svg"), std::string::npos);
  ASSERT_EQ(s.post("/api/jobs/" + std::to_string(id) + "/start").status, 200);
  j = s.wait_state(id, "completed", 120s);
  ASSERT_EQ(j["state"], "completed") << j;
  const std::size_t n = j["layers"];
  EXPECT_EQ(builds_per_layer(s.state(), "sim-variable", j["machine_job_id"], n), std::vector<std::size_t>(n, 1));
}

}  // namespace
}  // namespace cloudrp::console::testing
