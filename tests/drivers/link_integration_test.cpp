// Every driver (Modbus TCP, Modbus RTU, serial line) against the real `cloudrp sim`
// over loopback and socat ptys, with each fault option. A controller loop like
// machine/'s drives the job to the end through whatever the fault does; each test
// then checks the machine built every layer exactly once, and the fault's own mark.
// Slow: ~0.3-3 s per case, 21 cases (ctest -R Slow selects them, -E Slow skips them).
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "drivers/machine_client.h"
#include "tests/drivers/job_fixture.h"
#include "tests/support/sim_harness.h"

namespace cloudrp::drivers {
namespace {

using namespace cloudrp::testing;
using protocol::MachineState;

enum class Transport { tcp, rtu, serial };

struct Case {
  Transport transport;
  std::string fault;  // "" or a --fault value
};

std::string name_of(const ::testing::TestParamInfo<Case>& info) {
  static const char* t[] = {"Tcp", "Rtu", "Serial"};
  std::string f = info.param.fault.empty() ? "NoFault" : info.param.fault;
  std::string out = t[static_cast<int>(info.param.transport)];
  for (char c : f) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

constexpr int kLayers = 6;

struct Env {
  Env(Transport t, const std::vector<std::string>& faults) : transport(t) {
    std::vector<std::string> extra = {"--layer-time-ms", "30"};
    for (const auto& f : faults) extra.insert(extra.end(), {"--fault", f});
    if (t == Transport::tcp) {
      server_uri = "tcp://127.0.0.1:0";
    } else {
      pty = std::make_unique<PtyPair>(dir.path);
      const std::string scheme = t == Transport::rtu ? "rtu://" : "serial://";
      server_uri = scheme + pty->b() + "?baud=115200";
      client_uri = scheme + pty->a() + "?baud=115200";
    }
    sim = std::make_unique<SimProcess>(dir.path, "sim-variable", server_uri, extra);
    if (t == Transport::tcp) client_uri = sim->address();
  }

  // Start the sim again on the same state directory (and the same port or pty).
  void restart() {
    if (transport == Transport::tcp) server_uri = sim->address();
    sim.reset();
    sim = std::make_unique<SimProcess>(dir.path, "sim-variable", server_uri,
                                       std::vector<std::string>{"--layer-time-ms", "30"});
    ++restarts;
  }

  LinkOptions link_options() const { return {400 * slow_factor(), 5}; }

  Transport transport;
  TempDir dir;
  std::unique_ptr<PtyPair> pty;
  std::unique_ptr<SimProcess> sim;
  std::string server_uri, client_uri;
  int restarts = 0;
};

struct Outcome {
  int link_errors = 0;
  int faults_cleared = 0;
  int duplicates = 0;
  int resumed = 0;
  std::uint32_t completed_after_restart = 0;
};

// Drive a job to the end the way a controller must: reconnect after link errors,
// re-attach with begin_job (same id + owner), clear faults, resume, continue from
// what the machine reports.
Outcome run_job(Env& env, bool restart_when_dead) {
  const auto layers = ring_payloads(kLayers, 0.05);
  Outcome out;
  std::unique_ptr<Link> link;
  const auto deadline = Clock::now() + std::chrono::seconds(90 * slow_factor());
  while (Clock::now() < deadline) {
    try {
      if (!link) link = open_link(env.client_uri, env.link_options());
      MachineClient m(*link);
      const JobStart js = m.begin_job(0x1234, 0x77, kLayers);
      out.resumed += js.resumed;
      MachineStatus s = js.status;
      if (env.restarts > 0 && out.completed_after_restart == 0)
        out.completed_after_restart = s.layers_completed;
      if (s.state == MachineState::fault) {
        m.clear_fault();
        ++out.faults_cleared;
        s = m.status();
      }
      if (s.state == MachineState::paused) m.resume();
      for (std::uint32_t i = s.next_index(); i < kLayers; ++i)
        out.duplicates += m.send_layer(i, layers[i]).duplicate;
      m.wait_for_completed(kLayers, 60000 * slow_factor());
      return out;
    } catch (const DeviceError& e) {
      if (e.result() != protocol::Result::faulted) throw;  // only faults are expected
    } catch (const LinkError& e) {
      ++out.link_errors;
      link.reset();
      if (restart_when_dead && !env.sim->child().running()) env.restart();
    }
  }
  ADD_FAILURE() << "job did not finish; sim log:\n" << env.sim->log();
  return out;
}

// Every layer of the job logged exactly once, in order, with its geometry.
void expect_each_layer_built_once(const Env& env) {
  const auto lines = read_lines(env.dir.path / "state" / "build-log.jsonl");
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kLayers));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto j = nlohmann::json::parse(lines[i]);
    EXPECT_EQ(j["layer"], i);
    EXPECT_NEAR(j["z"].get<double>(), 0.05 * (i + 1), 1e-9);
    EXPECT_EQ(j["loops"], 2);
    EXPECT_EQ(j["vertices"], 9);
  }
}

class DriverAgainstSim : public ::testing::TestWithParam<Case> {};

TEST_P(DriverAgainstSim, BuildsTheJobThroughTheFault) {
  const Case c = GetParam();
  std::vector<std::string> faults;
  if (!c.fault.empty()) faults.push_back(c.fault);
  Env env(c.transport, faults);
  {
    auto link = open_link(env.client_uri, env.link_options());
    const MachineIdentity id = MachineClient(*link).identify();
    EXPECT_EQ(id.magic, protocol::kMagic);
    EXPECT_EQ(id.min_thickness_um, 20u);
    EXPECT_EQ(static_cast<bool>(id.capabilities & protocol::cap::fault_injection), !faults.empty());
  }
  const bool power_loss = c.fault.rfind("power-loss-at", 0) == 0;
  const Outcome o = run_job(env, power_loss);
  expect_each_layer_built_once(env);

  const std::string f = c.fault.substr(0, c.fault.find('='));
  if (f == "drop-after") {
    // The commit was executed and its answer lost; the resend was recognised. (On the
    // serial line the line layer itself replays the answer, never re-executing.)
    if (c.transport != Transport::serial) {
      EXPECT_GE(o.duplicates, 1);
    }
  } else if (f == "error-at") {
    EXPECT_EQ(o.faults_cleared, 1);
  } else if (f == "power-loss-at") {
    EXPECT_EQ(env.restarts, 1);
    EXPECT_GE(o.link_errors, 1);
    EXPECT_EQ(o.completed_after_restart, 3u);  // what it built stayed built
    EXPECT_GE(o.resumed, 1);
  } else if (f.empty() || f == "busy-every" || f == "corrupt-every") {
    EXPECT_EQ(o.duplicates, 0);
    EXPECT_EQ(env.restarts, 0);
  }
  // The sim says on exit what it injected: the fault really happened.
  ASSERT_TRUE(env.sim->child().running()) << env.sim->log();
  env.sim->child().stop();
  const std::string log = env.sim->log();
  auto injected = [&](const std::string& what) {
    const auto at = log.rfind(what + "=");
    return at == std::string::npos ? -1 : std::stoi(log.substr(at + what.size() + 1));
  };
  if (f == "busy-every") {
    EXPECT_GE(injected("busy"), 1) << log;
  }
  if (f == "corrupt-every") {
    EXPECT_GE(injected("corrupt"), 1) << log;
  }
  if (f == "stall-ms") {
    EXPECT_EQ(injected("stall"), 1) << log;
  }
  if (f == "drop-after") {
    EXPECT_EQ(injected("drop"), 1) << log;
  }
  if (f.empty()) {
    EXPECT_EQ(injected("busy") + injected("corrupt") + injected("drop"), 0) << log;
  }
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (Transport t : {Transport::tcp, Transport::rtu, Transport::serial})
    for (const char* f : {"", "drop-after=2:800", "busy-every=4", "error-at=2",
                          "corrupt-every=5", "stall-ms=1500@12", "power-loss-at=3"})
      out.push_back({t, f});
  return out;
}

INSTANTIATE_TEST_SUITE_P(SlowEachFault, DriverAgainstSim, ::testing::ValuesIn(cases()), name_of);

TEST(OpenLink, BadUrisAreOneLineErrors) {
  for (const char* uri : {"tcp://127.0.0.1", "tcp://127.0.0.1:0", "nope://x", "rtu://",
                          "serial:///tmp?baud=3"}) {
    try {
      open_link(uri);
      ADD_FAILURE() << uri;
    } catch (const LinkError& e) {
      EXPECT_EQ(e.code(), LinkErrc::bad_uri) << uri;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
  try {
    open_link("serial:///nonexistent/tty");
    FAIL();
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::connect);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tty"), std::string::npos);
  }
}

TEST(OpenLink, ASilentPeerTimesOutAfterTheRetries) {
  TempDir dir;
  PtyPair pty(dir.path);  // nobody on the machine's end
  const auto t0 = Clock::now();
  try {
    open_link("rtu://" + pty.a() + "?baud=115200", {100, 2})->read_registers(0, 1);
    FAIL();
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::timeout) << e.what();
  }
  EXPECT_GE(Clock::now() - t0, std::chrono::milliseconds(300));  // three tries of 100 ms
  try {
    open_link("serial://" + pty.a(), {100, 1});
    FAIL();
  } catch (const LinkError& e) {
    EXPECT_EQ(e.code(), LinkErrc::timeout) << e.what();
  }
}

}  // namespace
}  // namespace cloudrp::drivers
