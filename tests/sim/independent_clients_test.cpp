// Acceptance: clients that share no code with cloudrp — pymodbus (Debian's
// python3-pymodbus) and mbpoll — read the identity block correctly, over Modbus TCP on
// loopback and over Modbus RTU on a socat pty pair, and get exception 2 for an
// unmapped address.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "config/machine_profile.h"
#include "tests/support/sim_harness.h"

namespace cloudrp::testing {
namespace {

// The 19 registers a profile must produce, computed here from the YAML, not the sim.
std::vector<int> expected_identity(const std::string& profile) {
  const auto p = config::load_profile(SimProcess::profile_path(profile));
  auto hi = [](double mm) { return static_cast<int>(std::llround(mm * 1000) >> 16); };
  auto lo = [](double mm) { return static_cast<int>(std::llround(mm * 1000) & 0xFFFF); };
  const int caps = 0x800e | (p.layers.variable ? 1 : 0) | (p.scan ? 0x10 : 0);
  return {0x5250, 0x0103, caps,
          hi(p.layers.min_thickness_mm), lo(p.layers.min_thickness_mm),
          hi(p.layers.max_thickness_mm), lo(p.layers.max_thickness_mm),
          hi(p.layers.step_mm), lo(p.layers.step_mm),
          hi(p.build_envelope_mm[0]), lo(p.build_envelope_mm[0]),
          hi(p.build_envelope_mm[1]), lo(p.build_envelope_mm[1]),
          hi(p.build_envelope_mm[2]), lo(p.build_envelope_mm[2]),
          0, 0, 0, 0};
}

std::string python() { return "/usr/bin/python3 " + std::string(CLOUDRP_SOURCE_DIR) + "/tests/sim/read_identity.py"; }

void expect_pymodbus(const std::string& args, const std::vector<int>& want) {
  std::string out;
  ASSERT_EQ(run_command(python() + " " + args, &out), 0) << out;
  const auto j = nlohmann::json::parse(out.substr(out.find('{')));
  EXPECT_EQ(j["registers"].get<std::vector<int>>(), want);
  EXPECT_EQ(j["unmapped_exception"], 2);
}

// mbpoll prints "[N]: value" per register (-0: N is the PDU address).
std::vector<int> mbpoll_values(const std::string& out) {
  std::vector<int> v;
  const std::regex row(R"(\[(\d+)\]:\s+(\d+))");
  for (std::sregex_iterator it(out.begin(), out.end(), row), end; it != end; ++it)
    v.push_back(std::stoi((*it)[2]));
  return v;
}

TEST(IndependentClients, PymodbusAndMbpollReadTheIdentityOverTcp) {
  TempDir dir;
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  const auto want = expected_identity("sim-variable");
  expect_pymodbus("tcp 127.0.0.1 " + std::to_string(sim.port()), want);
  std::string out;
  const std::string mb = "mbpoll -m tcp -p " + std::to_string(sim.port()) + " -a 1 -0 -r 0 -c 19 -1 -o 5 127.0.0.1";
  ASSERT_EQ(run_command(mb, &out), 0) << out;
  EXPECT_EQ(mbpoll_values(out), want) << out;
  const std::string bad = "mbpoll -m tcp -p " + std::to_string(sim.port()) + " -a 1 -0 -r 1000 -c 2 -1 -o 5 127.0.0.1";
  run_command(bad, &out);
  EXPECT_NE(out.find("Illegal data address"), std::string::npos) << out;
}

TEST(IndependentClients, PymodbusAndMbpollReadTheIdentityOverRtuOnAPty) {
  TempDir dir;
  PtyPair pty(dir.path);
  SimProcess sim(dir.path, "sim-fixed", "rtu://" + pty.b() + "?baud=19200&parity=N&slave=7");
  const auto want = expected_identity("sim-fixed");
  expect_pymodbus("rtu " + pty.a() + " 19200 7", want);
  std::string out;
  const std::string mb = "mbpoll -m rtu -b 19200 -P none -a 7 -0 -r 0 -c 19 -1 -o 5 " + pty.a();
  ASSERT_EQ(run_command(mb, &out), 0) << out;
  EXPECT_EQ(mbpoll_values(out), want) << out;
  run_command("mbpoll -m rtu -b 19200 -P none -a 7 -0 -r 1000 -c 2 -1 -o 5 " + pty.a(), &out);
  EXPECT_NE(out.find("Illegal data address"), std::string::npos) << out;
  // Another slave address on the same bus: the sim stays silent, as RTU demands.
  const auto t0 = Clock::now();
  run_command("mbpoll -m rtu -b 19200 -P none -a 8 -0 -r 0 -c 1 -1 -o 0.3 " + pty.a(), &out);
  EXPECT_NE(out.find("timed out"), std::string::npos) << out;
  EXPECT_GE(Clock::now() - t0, std::chrono::milliseconds(250));
  EXPECT_TRUE(sim.child().running());
}

}  // namespace
}  // namespace cloudrp::testing
