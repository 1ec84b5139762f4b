// The console's API against a real `cloudrp serve` on loopback: the machines, uploads
// (refused when they do not parse, bounded, stored by content hash whatever their name),
// a CLI job planned, queued, built exactly once, its drawings, report and history, and
// the state rules (409).
#include <gtest/gtest.h>

#include "tests/console/console_harness.h"

namespace cloudrp::console::testing {
namespace {

TEST(ConsoleApi, ListsEachMachineOfTheProfilesWithItsKeys) {
  TempDir dir("console-api");
  Server s(dir.path / "state", 20);
  ASSERT_TRUE(s.ready()) << s.err();
  const Reply r = s.get("/api/machines");
  ASSERT_EQ(r.status, 200) << r.text;
  ASSERT_TRUE(r.body.is_array());
  ASSERT_EQ(r.body.size(), 3u) << r.text;  // config/profiles: sim-fixed, sim-laser, sim-variable
  std::set<std::string> ids;
  for (const json& m : r.body) {
    for (const char* k : {"id", "name", "uri", "state", "variable", "job"}) EXPECT_TRUE(m.contains(k)) << k << " " << m;
    ids.insert(m["id"].get<std::string>());
    EXPECT_EQ(m["uri"], "inproc");
    EXPECT_TRUE(m["job"].is_null());
    EXPECT_EQ(m["variable"].get<bool>(), m["id"] != "sim-fixed");
  }
  EXPECT_EQ(ids, (std::set<std::string>{"sim-fixed", "sim-laser", "sim-variable"}));
  // The machine's own state, read from it once it is polled.
  const bool idle = wait_until([&] {
    for (const json& m : s.get("/api/machines").body)
      if (m["state"] != "idle") return false;
    return true;
  }, 30s);
  EXPECT_TRUE(idle) << s.get("/api/machines").text;
  for (const json& m : s.get("/api/machines").body) {
    ASSERT_TRUE(m["identity"].is_object()) << m;
    EXPECT_EQ(m["identity"]["variable"], m["variable"]);
  }
  // The page is served from the binary.
  const auto page = s.client().Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("cloudrp console"), std::string::npos);
  EXPECT_EQ(s.client().Get("/console.js")->status, 200);
}

TEST(ConsoleApi, RefusesUploadsThatDoNotParseWithTheReadersLine) {
  TempDir dir("console-api");
  Server s(dir.path / "state", 20, {"--max-upload-mb", "1"});
  ASSERT_TRUE(s.ready()) << s.err();
  // A CLI file without its header: the CLI reader's one-line message comes back.
  Reply r = s.upload("broken.cli", "$$LAYER/1\n$$POLYLINE/1,1,3,0,0,1,0,0,1\n", "sim-variable");
  EXPECT_EQ(r.status, 400) << r.text;
  ASSERT_TRUE(r.body.contains("error")) << r.text;
  const std::string msg = r.body["error"].get<std::string>();
  EXPECT_NE(msg.find("broken.cli"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  // A cloud that is not one.
  r = s.upload("cloud.ply", "ply\nformat nonsense\n", "sim-variable", {{"tol", "0.1"}});
  EXPECT_EQ(r.status, 400) << r.text;
  EXPECT_NE(r.body.value("error", "").find("cloud.ply"), std::string::npos) << r.text;
  // A cloud without a tolerance, a file of no known kind, a machine that is not served.
  EXPECT_EQ(s.upload("c.xyz", "0 0 0\n1 1 1\n", "sim-variable").status, 400);
  EXPECT_EQ(s.upload("notes.docx", "x", "sim-variable").status, 400);
  EXPECT_EQ(s.upload("a.cli", cli_job(3, 0.1), "no-such-machine").status, 400);
  // Larger than --max-upload-mb: refused before it is read.
  r = s.upload("big.cli", std::string(3u << 20, 'x'), "sim-variable");
  EXPECT_EQ(r.status, 413) << r.text;
  // Nothing refused was stored, and no job was made.
  EXPECT_TRUE(fs::is_empty(s.state() / "uploads"));
  EXPECT_EQ(s.get("/api/jobs").body.size(), 0u);
}

TEST(ConsoleApi, FileNamesNeverReachAPath) {
  TempDir dir("console-api");
  Server s(dir.path / "state", 20);
  ASSERT_TRUE(s.ready()) << s.err();
  const std::string job = cli_job(3, 0.1);
  const Reply r = s.upload("../../escape.cli", job, "sim-variable");
  ASSERT_EQ(r.status, 201) << r.text;
  EXPECT_FALSE(fs::exists(dir.path / "escape.cli"));
  EXPECT_FALSE(fs::exists(s.state() / "escape.cli"));
  // Stored once, by content: the same bytes under another name are the same file.
  ASSERT_EQ(s.upload("again.cli", job, "sim-variable").status, 201);
  std::vector<std::string> stored;
  for (const auto& e : fs::directory_iterator(s.state() / "uploads")) stored.push_back(e.path().filename().string());
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_TRUE(std::regex_match(stored[0], std::regex("[0-9a-f]{16}-[0-9]+\\.cli"))) << stored[0];
}

TEST(ConsoleApi, ACliJobIsPlannedQueuedAndBuiltExactlyOnce) {
  TempDir dir("console-api");
  Server s(dir.path / "state", 20);
  ASSERT_TRUE(s.ready()) << s.err();
  const std::int64_t id = s.upload_ready("part.cli", cli_job(12, 0.1), "sim-variable");
  ASSERT_NE(id, 0);

  // The plan, before anything is sent.
  json j = s.job(id);
  for (const char* k : {"id", "name", "machine", "state", "layers", "layers_built", "eta_s"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["layers"], 12);
  EXPECT_EQ(j["layers_built"], 0);
  const json& plan = j["plan"];
  EXPECT_TRUE(plan["fits"].get<bool>());
  EXPECT_FALSE(plan["resampled"].get<bool>());
  EXPECT_GT(plan["build_time_s"].get<double>(), 0.0);
  // Uniform layers of the machine's 0.02 mm minimum: 60 of them for 1.2 mm, so 12 layers save.
  EXPECT_EQ(plan["uniform_layers"], 60);
  EXPECT_GT(plan["saving"].get<double>(), 0.5);
  EXPECT_EQ(j["eta_basis"], "plan");
  EXPECT_NEAR(j["eta_s"].get<double>(), plan["build_time_s"].get<double>(), 1e-6);
  EXPECT_EQ(s.post(job_path(id, "pause")).status, 409);

  ASSERT_EQ(s.post(job_path(id, "start"), "ada").status, 200);
  j = s.wait_state(id, "completed");
  ASSERT_EQ(j["state"], "completed") << j;
  EXPECT_EQ(j["layers_built"], 12);
  EXPECT_EQ(j["eta_s"], 0.0);
  const auto builds = builds_per_layer(s.state(), "sim-variable", j["machine_job_id"], 12);
  EXPECT_EQ(builds, std::vector<std::size_t>(12, 1));

  // The history: who queued it, the runner's steps, the outcome.
  std::vector<std::string> kinds;
  bool by_ada = false;
  for (const json& e : j["events"]) {
    kinds.push_back(e["kind"]);
    by_ada = by_ada || (e["kind"] == "queued" && e["who"] == "ada");
  }
  EXPECT_TRUE(by_ada) << j["events"];
  for (const char* k : {"created", "ready", "queued", "building", "completed"})
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), k), kinds.end()) << k;

  // The wrong state: 409 with one line.
  const Reply again = s.post(job_path(id, "start"));
  EXPECT_EQ(again.status, 409);
  EXPECT_NE(again.body.value("error", "").find("completed"), std::string::npos) << again.text;
  EXPECT_EQ(s.post(job_path(id, "resume")).status, 409);
  EXPECT_EQ(s.post("/api/jobs/999/start").status, 404);

  // The drawings and the report.
  const auto svg = s.client().Get(("/api/jobs/" + std::to_string(id) + "/layers/3.svg").c_str());
  ASSERT_TRUE(svg);
  EXPECT_EQ(svg->status, 200);
  EXPECT_NE(svg->body.find("<svg"), std::string::npos);
  EXPECT_EQ(s.client().Get(("/api/jobs/" + std::to_string(id) + "/layers/12.svg").c_str())->status, 404);
  const auto chart = s.client().Get(("/api/jobs/" + std::to_string(id) + "/charts/thickness.svg").c_str());
  ASSERT_TRUE(chart);
  EXPECT_EQ(chart->status, 200);
  const Reply rep = s.get("/api/jobs/" + std::to_string(id) + "/report.json");
  ASSERT_EQ(rep.status, 200);
  EXPECT_EQ(rep.body["layers_table"].size(), 12u);
  EXPECT_EQ(rep.body["state"], "completed");
  EXPECT_TRUE(rep.body["plan"]["fits"].get<bool>());
}

TEST(ConsoleApi, AJobTheMachineCannotBuildIsRefusedWithTheReasons) {
  TempDir dir("console-api");
  Server s(dir.path / "state", 20);
  ASSERT_TRUE(s.ready()) << s.err();
  // 1.5 mm layers on a machine that builds at most 1 mm.
  const Reply up = s.upload("slabs.cli", cli_job(4, 1.5), "sim-variable");
  ASSERT_EQ(up.status, 201) << up.text;
  const json j = s.wait_state(up.body["id"], "refused");
  ASSERT_EQ(j["state"], "refused") << j;
  EXPECT_FALSE(j["plan"]["fits"].get<bool>());
  EXPECT_FALSE(j["plan"]["problems"].empty());
  EXPECT_NE(j["error"].get<std::string>().find("sim-variable"), std::string::npos) << j["error"];
  EXPECT_EQ(s.post(job_path(up.body["id"], "start")).status, 409);
}

TEST(ConsoleApi, AFixedMachineGetsTheJobResampledAndThePlanSaysSo) {
  TempDir dir("console-api");
  Server s(dir.path / "state", 20);
  ASSERT_TRUE(s.ready()) << s.err();
  const std::int64_t id = s.upload_ready("thick.cli", cli_job(3, 0.4), "sim-fixed");
  ASSERT_NE(id, 0);
  json j = s.job(id);
  EXPECT_TRUE(j["plan"]["resampled"].get<bool>());
  EXPECT_EQ(j["plan"]["job_layers"], 3);
  EXPECT_EQ(j["layers"], 6);  // 1.2 mm in uniform 0.2 mm layers
  EXPECT_EQ(j["plan"]["variable_layers"], 3);
  EXPECT_GT(j["plan"]["saving"].get<double>(), 0.0);
  ASSERT_EQ(s.post(job_path(id, "start")).status, 200);
  j = s.wait_state(id, "completed");
  EXPECT_EQ(j["state"], "completed") << j;
  EXPECT_EQ(builds_per_layer(s.state(), "sim-fixed", j["machine_job_id"], 6), std::vector<std::size_t>(6, 1));
}

}  // namespace
}  // namespace cloudrp::console::testing

namespace cloudrp::console::testing {
namespace {

TEST(ConsoleApi, AMachineAtAUriIsDrivenOverItsLink) {
  TempDir dir("console-api");
  // The simulated machine as its own process on Modbus TCP, the console connecting to it.
  Process sim({CLOUDRP_EXE, "sim", "--profile", (kProfiles / "sim-variable.yaml").string(), "--connect",
               "tcp://127.0.0.1:0", "--state-dir", (dir.path / "sim").string(), "--layer-time-ms", "20",
               "--ready-file", (dir.path / "ready").string()},
              dir.path / "sim.out", dir.path / "sim.err");
  ASSERT_TRUE(wait_until([&] { return !cloudrp::testing::read_text(dir.path / "ready").empty(); }, 30s)) << sim.err();
  std::string uri = cloudrp::testing::read_text(dir.path / "ready");
  while (!uri.empty() && std::isspace(static_cast<unsigned char>(uri.back()))) uri.pop_back();
  Server s(dir.path / "state", 20, {"--connect", "sim-variable=" + uri});
  ASSERT_TRUE(s.ready()) << s.err();
  bool listed = false;
  for (const json& m : s.get("/api/machines").body) listed = listed || (m["id"] == "sim-variable" && m["uri"] == uri);
  EXPECT_TRUE(listed) << s.get("/api/machines").text;
  const std::int64_t id = s.upload_ready("part.cli", cli_job(8, 0.1), "sim-variable");
  ASSERT_NE(id, 0);
  ASSERT_EQ(s.post(job_path(id, "start")).status, 200);
  const json j = s.wait_state(id, "completed");
  ASSERT_EQ(j["state"], "completed") << j;
  // Built by that machine, each layer once (its build log, not the console's state).
  EXPECT_EQ(builds_in_log(dir.path / "sim" / "build-log.jsonl", j["machine_job_id"], 8),
            std::vector<std::size_t>(8, 1));
  EXPECT_FALSE(fs::exists(s.state() / "machines" / "sim-variable"));
}

}  // namespace
}  // namespace cloudrp::console::testing
