// Acceptance: killed with SIGKILL mid-job and started again on the same state
// directory, the sim comes back with its state — what it built stays built, and it
// says so when asked (probe) — and the build log never holds a layer twice.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "drivers/machine_client.h"
#include "tests/drivers/job_fixture.h"
#include "tests/support/sim_harness.h"

namespace cloudrp::testing {
namespace {

using protocol::MachineState;

TEST(SlowSimRestart, SigkillMidJobLosesNothingAndBuildsNothingTwice) {
  TempDir dir;
  constexpr std::uint32_t kLayers = 10;
  const auto layers = ring_payloads(kLayers, 0.1);
  auto sim = std::make_unique<SimProcess>(dir.path, "sim-variable", "tcp://127.0.0.1:0",
                                          std::vector<std::string>{"--layer-time-ms", "60", "--queue", "10"});
  const std::string uri = sim->address();
  {
    auto link = drivers::open_link(uri, {2000 * slow_factor(), 3});
    drivers::MachineClient m(*link);
    m.begin_job(0xFEED, 0xBEEF, kLayers);
    for (std::uint32_t i = 0; i < 7; ++i) m.send_layer(i, layers[i]);
    m.wait_for_completed(3, 60000);
  }
  sim->child().kill(SIGKILL);
  ASSERT_EQ(sim->child().wait(30s), 128 + SIGKILL);
  const std::size_t logged = read_lines(dir.path / "state" / "build-log.jsonl").size();
  EXPECT_GE(logged, 3u);

  // Same directory, same port.
  sim = std::make_unique<SimProcess>(dir.path, "sim-variable", uri,
                                     std::vector<std::string>{"--layer-time-ms", "20"});
  std::string out;
  ASSERT_EQ(run_command(std::string(CLOUDRP_EXE) + " probe " + uri + " --json", &out), 0) << out;
  const auto probe = nlohmann::json::parse(out);
  EXPECT_EQ(probe["status"]["layers_completed"], logged);
  EXPECT_EQ(probe["status"]["last_committed"], 6);  // every acknowledged commit survived
  EXPECT_EQ(probe["status"]["state"], "paused");    // no moving by itself after a power cut
  // and it says why (register 44): killed in the middle of a layer (it builds whenever a
  // layer is queued), or in the instant between two
  const std::string cause = probe["status"]["pause_cause"].get<std::string>();
  EXPECT_TRUE(cause == "interrupted" || cause == "restart") << cause;
  EXPECT_EQ(probe["status"]["job_id"], "000000000000feed");

  auto link = drivers::open_link(uri, {2000 * slow_factor(), 3});
  drivers::MachineClient m(*link);
  const drivers::JobStart js = m.begin_job(0xFEED, 0xBEEF, kLayers);
  EXPECT_TRUE(js.resumed);
  EXPECT_EQ(js.status.next_index(), 7u);
  m.resume();
  for (std::uint32_t i = js.status.next_index(); i < kLayers; ++i) m.send_layer(i, layers[i]);
  EXPECT_EQ(m.wait_for_completed(kLayers, 60000).state, MachineState::done);

  const auto lines = read_lines(dir.path / "state" / "build-log.jsonl");
  ASSERT_EQ(lines.size(), kLayers);
  std::set<int> seen;
  for (const auto& l : lines) {
    const auto j = nlohmann::json::parse(l);
    EXPECT_TRUE(seen.insert(j["layer"].get<int>()).second) << "layer built twice: " << l;
    for (const char* k : {"layer", "z", "thickness", "loops", "vertices"}) EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(*seen.rbegin(), static_cast<int>(kLayers) - 1);
}

TEST(SlowSimRestart, RepeatedKillsDuringABuildStillBuildEachLayerOnce) {
  TempDir dir;
  constexpr std::uint32_t kLayers = 8;
  const auto layers = ring_payloads(kLayers, 0.1);
  const std::vector<std::string> args = {"--layer-time-ms", "40", "--queue", "8"};
  auto sim = std::make_unique<SimProcess>(dir.path, "sim-variable", "tcp://127.0.0.1:0", args);
  const std::string uri = sim->address();
  std::uint32_t sent = 0;
  for (int round = 0; round < 4; ++round) {
    auto link = drivers::open_link(uri, {2000 * slow_factor(), 3});
    drivers::MachineClient m(*link);
    const auto js = m.begin_job(1, 2, kLayers);
    if (js.status.state == MachineState::paused) m.resume();
    for (sent = js.status.next_index(); sent < kLayers; ++sent) m.send_layer(sent, layers[sent]);
    const auto before = m.status().layers_completed;
    if (round < 3) {
      // Kill as soon as one more layer is built.
      m.wait_for([&](const drivers::MachineStatus& s) { return s.layers_completed > before ||
                                                               s.state == MachineState::done; },
                 60000);
      sim->child().kill(SIGKILL);
      ASSERT_TRUE(sim->child().wait(30s));
      sim = std::make_unique<SimProcess>(dir.path, "sim-variable", uri, args);
    } else {
      m.wait_for_completed(kLayers, 60000);
    }
  }
  const auto lines = read_lines(dir.path / "state" / "build-log.jsonl");
  ASSERT_EQ(lines.size(), kLayers);
  for (std::size_t i = 0; i < lines.size(); ++i)
    EXPECT_EQ(nlohmann::json::parse(lines[i])["layer"], i);
}

}  // namespace
}  // namespace cloudrp::testing
