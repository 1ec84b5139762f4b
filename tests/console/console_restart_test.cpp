// A console killed with SIGKILL in the middle of a build (the embedded machine with it:
// a power cut of both) and started again on the same state directory continues the job
// from its journal with the runner `send` uses: every layer built exactly once, and the
// history says what happened. A console stopped with SIGTERM leaves its job paused at
// the machine, and Resume finishes it after the next start.
#include <gtest/gtest.h>

#include "tests/console/console_harness.h"

namespace cloudrp::console::testing {
namespace {

std::string path(std::int64_t id, const std::string& what) { return "/api/jobs/" + std::to_string(id) + "/" + what; }

bool has_event(const json& j, const std::string& kind) {
  for (const json& e : j["events"])
    if (e["kind"] == kind) return true;
  return false;
}

TEST(ConsoleRestart, SigkillMidJobThenRestartResumesWithNothingBuiltTwice) {
  TempDir dir("console-restart");
  const fs::path state = dir.path / "state";
  std::int64_t id = 0;
  std::size_t built_before = 0;
  {
    Server s(state, 100, {}, "first");
    ASSERT_TRUE(s.ready()) << s.err();
    const Reply up = s.upload("part.cli", cli_job(25, 0.1), "sim-variable");
    ASSERT_EQ(up.status, 201) << up.text;
    id = up.body["id"];
    ASSERT_EQ(s.wait_state(id, "ready")["state"], "ready");
    ASSERT_EQ(s.post(path(id, "start")).status, 200);
    const json j = s.wait_job(id, [](const json& x) { return x["layers_built"].get<int>() >= 3 || (x["state"] != "building" && x["state"] != "queued"); });
    ASSERT_EQ(j["state"], "building") << j;
    s.process().kill(SIGKILL);
    ASSERT_TRUE(s.process().wait(30s).has_value());
    built_before = j["layers_built"];
  }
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
  std::int64_t id = 0;
  {
    Server s(state, 100, {}, "first");
    ASSERT_TRUE(s.ready()) << s.err();
    const Reply up = s.upload("part.cli", cli_job(25, 0.1), "sim-variable");
    ASSERT_EQ(up.status, 201) << up.text;
    id = up.body["id"];
    ASSERT_EQ(s.wait_state(id, "ready")["state"], "ready");
    ASSERT_EQ(s.post(path(id, "start")).status, 200);
    const json j = s.wait_job(id, [](const json& x) { return x["layers_built"].get<int>() >= 2 || (x["state"] != "building" && x["state"] != "queued"); });
    ASSERT_EQ(j["state"], "building") << j;
    EXPECT_EQ(s.stop(), std::optional<int>(0)) << s.err();
  }
  Server s(state, 100, {}, "second");
  ASSERT_TRUE(s.ready()) << s.err();
  json j = s.job(id);
  ASSERT_EQ(j["state"], "paused") << j;
  ASSERT_EQ(s.post(path(id, "resume")).status, 200);
  j = s.wait_state(id, "completed", 120s);
  ASSERT_EQ(j["state"], "completed") << j;
  EXPECT_EQ(builds_per_layer(state, "sim-variable", j["machine_job_id"], 25), std::vector<std::size_t>(25, 1));
}

}  // namespace
}  // namespace cloudrp::console::testing
