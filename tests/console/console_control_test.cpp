// The operator's commands through the API on the embedded machine: pause and resume
// (the send rules: 409 on a wrong state), one queue per machine in order (reorder,
// remove), cancel before and during a build. Every wait polls the API.
#include <gtest/gtest.h>

#include "tests/console/console_harness.h"

namespace cloudrp::console::testing {
namespace {

const auto path = job_path;

TEST(ConsoleControl, PauseHoldsTheJobAndResumeFinishesItWithNothingBuiltTwice) {
  TempDir dir("console-control");
  Server s(dir.path / "state", 100);
  ASSERT_TRUE(s.ready()) << s.err();
  const std::int64_t id = s.upload_ready("part.cli", cli_job(20, 0.1), "sim-variable");
  json j = s.start_until_built(id, 2);
  ASSERT_EQ(j["state"], "building") << j;
  // While it builds: the ETA comes from the plan corrected by the layers measured.
  EXPECT_EQ(j["eta_basis"], "measured") << j;
  EXPECT_GT(j["eta_layers_measured"].get<int>(), 0);
  const Reply m = s.get("/api/machines");
  bool shown = false;
  for (const json& x : m.body)
    if (x["id"] == "sim-variable") shown = !x["job"].is_null() && x["job"]["id"] == id;
  EXPECT_TRUE(shown) << m.text;

  ASSERT_EQ(s.post(path(id, "pause"), "grace").status, 200);
  j = s.wait_state(id, "paused");
  ASSERT_EQ(j["state"], "paused") << j;
  EXPECT_LT(j["layers_built"].get<int>(), 20);
  EXPECT_EQ(s.post(path(id, "pause")).status, 409);
  EXPECT_EQ(s.post(path(id, "start")).status, 409);

  ASSERT_EQ(s.post(path(id, "resume"), "grace").status, 200);
  j = s.wait_state(id, "completed", 120s);
  ASSERT_EQ(j["state"], "completed") << j;
  EXPECT_EQ(builds_per_layer(s.state(), "sim-variable", j["machine_job_id"], 20), std::vector<std::size_t>(20, 1));
  std::vector<std::string> by_grace;
  for (const json& e : j["events"])
    if (e["who"] == "grace") by_grace.push_back(e["kind"]);
  EXPECT_EQ(by_grace, (std::vector<std::string>{"pause_requested", "paused", "resume_requested"}));
}

TEST(ConsoleControl, OneQueuePerMachineInOrderWithReorderAndRemove) {
  TempDir dir("console-control");
  Server s(dir.path / "state", 60);
  ASSERT_TRUE(s.ready()) << s.err();
  const std::int64_t a = s.upload_ready("a.cli", cli_job(15, 0.1, 40), "sim-variable");
  const std::int64_t b = s.upload_ready("b.cli", cli_job(3, 0.1, 60), "sim-variable");
  const std::int64_t c = s.upload_ready("c.cli", cli_job(3, 0.1, 80), "sim-variable");
  const std::int64_t d = s.upload_ready("d.cli", cli_job(3, 0.1, 70), "sim-variable");
  const std::int64_t f = s.upload_ready("f.cli", cli_job(3, 0.4, 70), "sim-fixed");
  for (const auto id : {a, b, c, d}) ASSERT_EQ(s.post(path(id, "start")).status, 200);
  ASSERT_EQ(s.wait_state(a, "building")["state"], "building");
  // The other machine's queue is its own: f builds while a holds sim-variable.
  ASSERT_EQ(s.post(path(f, "start")).status, 200);
  EXPECT_EQ(s.wait_state(f, "completed")["state"], "completed");
  EXPECT_EQ(s.job(b)["queue_position"], 0);
  EXPECT_EQ(s.job(c)["queue_position"], 1);
  // d to the front, b off the queue.
  ASSERT_EQ(s.post("/api/jobs/" + std::to_string(d) + "/move?to=0").status, 200);
  EXPECT_EQ(s.job(d)["queue_position"], 0);
  ASSERT_EQ(s.post(path(b, "dequeue")).status, 200);
  EXPECT_EQ(s.job(b)["state"], "ready");
  EXPECT_EQ(s.post(path(b, "dequeue")).status, 409);
  const Reply m = s.get("/api/machines");
  for (const json& x : m.body)
    if (x["id"] == "sim-variable") {
      EXPECT_EQ(x["queue"], json::array({d, c})) << m.text;
    }

  for (const auto id : {a, d, c}) EXPECT_EQ(s.wait_state(id, "completed", 120s)["state"], "completed");
  // In that order: each began after the one before was completed.
  auto first_time = [&](std::int64_t id, const std::string& kind) {
    const json job = s.job(id);
    for (const json& e : job["events"])
      if (e["kind"] == kind) return e["seq"].get<std::int64_t>();
    return std::int64_t{-1};
  };
  EXPECT_LT(first_time(a, "completed"), first_time(d, "building"));
  EXPECT_LT(first_time(d, "completed"), first_time(c, "building"));
  EXPECT_EQ(s.job(b)["state"], "ready");
}

TEST(ConsoleControl, CancelEndsAQueuedJobAtOnceAndABuildingOneAtTheMachine) {
  TempDir dir("console-control");
  Server s(dir.path / "state", 100);
  ASSERT_TRUE(s.ready()) << s.err();
  const std::int64_t a = s.upload_ready("a.cli", cli_job(30, 0.1, 40), "sim-variable");
  const std::int64_t b = s.upload_ready("b.cli", cli_job(3, 0.1, 60), "sim-variable");
  json j = s.start_until_built(a, 1);
  ASSERT_EQ(s.post(path(b, "start")).status, 200);
  EXPECT_EQ(s.job(b)["state"], "queued");
  ASSERT_EQ(s.post(path(b, "cancel")).status, 200);
  EXPECT_EQ(s.job(b)["state"], "aborted");
  ASSERT_EQ(j["state"], "building") << j;
  ASSERT_EQ(s.post(path(a, "cancel")).status, 200);
  j = s.wait_state(a, "aborted");
  ASSERT_EQ(j["state"], "aborted") << j;
  EXPECT_LT(j["layers_built"].get<int>(), 30);
  EXPECT_EQ(s.post(path(a, "resume")).status, 409);
  // The machine ended the job too.
  EXPECT_TRUE(wait_until([&] {
    for (const json& x : s.get("/api/machines").body)
      if (x["id"] == "sim-variable") return x["state"] == "aborted";
    return false;
  }, 30s)) << s.get("/api/machines").text;
}

}  // namespace
}  // namespace cloudrp::console::testing
