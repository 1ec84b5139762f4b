// A console killed with SIGKILL in the middle of a build (the embedded machine with it:
// a power cut of both) and started again on the same state directory continues the job
// from its journal with the runner `send` uses: every layer built exactly once, and the
// history says what happened. A console stopped with SIGTERM leaves its job paused at
// the machine, and Resume finishes it after the next start.
#include <gtest/gtest.h>

#include "tests/console/console_harness.h"

namespace cloudrp::console::testing {
namespace {

const auto path = job_path;

// Starts a console on `state`, uploads a 25-layer job and has `built` layers of it built;
// the job's id and layers built then (0, 0 on failure, reported).
std::pair<std::int64_t, std::size_t> console_mid_job(const fs::path& state, int built,
                                                     const std::function<void(Server&)>& then) {
  Server s(state, 100, {}, "first");
  EXPECT_TRUE(s.ready()) << s.err();
  const std::int64_t id = s.upload_ready("part.cli", cli_job(25, 0.1), "sim-variable");
  if (id == 0) return {0, 0};
  const json j = s.start_until_built(id, built);
  EXPECT_EQ(j["state"], "building") << j;
  if (j["state"] != "building") return {0, 0};
  then(s);
  return {id, j["layers_built"].get<std::size_t>()};
}

bool has_event(const json& j, const std::string& kind) {
  for (const json& e : j["events"])
    if (e["kind"] == kind) return true;
  return false;
}

TEST(ConsoleRestart, SigkillMidJobThenRestartResumesWithNothingBuiltTwice) {
  TempDir dir("console-restart");
  const fs::path state = dir.path / "state";
  const auto [id, built_before] = console_mid_job(state, 3, [](Server& s) {
    s.process().kill(SIGKILL);
    EXPECT_TRUE(s.process().wait(30s).has_value());
  });
  ASSERT_NE(id, 0);
  Server s(state, 100, {}, "second");
  ASSERT_TRUE(s.ready()) << s.err();
  // Continued by itself (the machine held the job for a restart), or held because the
  // layer in progress was cut in half: then the operator's Resume continues it.
  json j = s.wait_job(id, [](const json& x) { return x["state"] == "completed" || x["state"] == "paused" || x["state"] == "failed"; }, 120s);
  if (j["state"] == "paused") {
    EXPECT_TRUE(j["held"].get<bool>()) << j;
    ASSERT_EQ(s.post(path(id, "resume")).status, 200);
    j = s.wait_state(id, "completed", 120s);
  }
  ASSERT_EQ(j["state"], "completed") << j;
  EXPECT_GE(j["layers_built"].get<std::size_t>(), built_before);
  EXPECT_EQ(builds_per_layer(state, "sim-variable", j["machine_job_id"], 25), std::vector<std::size_t>(25, 1));
  EXPECT_TRUE(has_event(j, "restarted")) << j["events"];
}

TEST(ConsoleRestart, SigtermLeavesTheJobPausedAndResumeFinishesItAfterTheNextStart) {
  TempDir dir("console-restart");
  const fs::path state = dir.path / "state";
  const auto [id, built_before] = console_mid_job(state, 2, [](Server& s) {
    EXPECT_EQ(s.stop(), std::optional<int>(0)) << s.err();
  });
  ASSERT_NE(id, 0);
  Server s(state, 100, {}, "second");
  ASSERT_TRUE(s.ready()) << s.err();
  json j = s.job(id);
  ASSERT_EQ(j["state"], "paused") << j;
  ASSERT_EQ(s.post(path(id, "resume")).status, 200);
  j = s.wait_state(id, "completed", 120s);
  ASSERT_EQ(j["state"], "completed") << j;
  EXPECT_GE(j["layers_built"].get<std::size_t>(), built_before);
  EXPECT_EQ(builds_per_layer(state, "sim-variable", j["machine_job_id"], 25), std::vector<std::size_t>(25, 1));
}

}  // namespace
}  // namespace cloudrp::console::testing
