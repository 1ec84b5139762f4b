// `cloudrp sim` and `cloudrp probe` as a user meets them: help that documents the
// faults, and bad input answered with one line naming what and where, exit status 1
// (usage errors 2), never a crash.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/sim_harness.h"

namespace cloudrp::testing {
namespace {

std::string exe() { return CLOUDRP_EXE; }

int lines_of(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(SimCli, HelpDocumentsEveryFault) {
  std::string out;
  ASSERT_EQ(run_command(exe() + " sim --help", &out), 0);
  for (const char* f : {"drop-after", "busy-every", "error-at", "corrupt-every", "stall-ms",
                        "power-loss-at", "power-loss-during", "power-cut=N", "power-cut=count", "--ready-file", "--state-dir", "--layer-time-ms"})
    EXPECT_NE(out.find(f), std::string::npos) << f;
}

TEST(SimCli, BadInputIsOneLineNamingIt) {
  TempDir dir;
  std::ofstream(dir.path / "bad.yaml") << "name: x\nconnection: tcp://127.0.0.1:1\nlayers: {variable: true}\n";
  const std::string prof = SimProcess::profile_path("sim-variable");
  const std::string st = " --state-dir " + (dir.path / "st").string();
  struct Case {
    std::string args, want;
  } cases[] = {
      {"sim --profile " + (dir.path / "bad.yaml").string() + st, "layers.min_thickness"},
      {"sim --profile " + prof + st + " --fault explode=1", "explode"},
      {"sim --profile " + prof + st + " --fault busy-every=0", "busy-every=0"},
      {"sim --profile " + prof + st + " --connect tcp://nowhere", "tcp://nowhere"},
      {"sim --profile " + prof + " --state-dir /proc/cloudrp --connect tcp://127.0.0.1:0", "/proc/cloudrp"},
      {"probe ftp://x", "ftp://x"},
      {"probe tcp://127.0.0.1:1 --timeout-ms 200 --retries 0", "tcp://127.0.0.1:1"},
  };
  for (const auto& c : cases) {
    std::string out;
    EXPECT_EQ(run_command(exe() + " " + c.args, &out), 1) << c.args << "\n" << out;
    EXPECT_EQ(lines_of(out), 1) << out;
    EXPECT_NE(out.find(c.want), std::string::npos) << out;
    EXPECT_EQ(out.rfind("cloudrp ", 0), 0u) << out;
  }
}

TEST(SimCli, ProbeOfASilentLineIsOneLineError) {
  TempDir dir;  // a pty pair with nothing on the machine's end
  PtyPair pty(dir.path);
  std::string out;
  EXPECT_EQ(run_command(exe() + " probe serial://" + pty.a() + " --timeout-ms 100 --retries 1", &out), 1);
  EXPECT_EQ(lines_of(out), 1) << out;
  EXPECT_NE(out.find("no answer"), std::string::npos) << out;
}

TEST(SimCli, ProbePrintsATableOrOneJsonObject) {
  TempDir dir;
  SimProcess sim(dir.path, "sim-fixed", "tcp://127.0.0.1:0");
  std::string out;
  ASSERT_EQ(run_command(exe() + " probe " + sim.address(), &out), 0) << out;
  EXPECT_NE(out.find("0.200 mm (fixed)"), std::string::npos) << out;
  EXPECT_NE(out.find("200 x 200 x 200 mm"), std::string::npos) << out;
  ASSERT_EQ(run_command(exe() + " probe " + sim.address() + " --json", &out), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["identity"]["magic"], 0x5250);
  EXPECT_EQ(j["identity"]["min_thickness_um"], 200);
  EXPECT_EQ(j["identity"]["variable"], false);
  EXPECT_EQ(j["status"]["state"], "idle");
}

TEST(SimCli, ANonLoopbackBindIsWarnedAboutBeforeItIsBound) {
  // 192.0.2.1 (TEST-NET-1) is no address of this host: the bind fails, nothing listens
  // beyond loopback, and the warning has been printed first.
  TempDir dir;
  std::string out;
  const int rc = run_command("timeout 20 " + exe() + " sim --profile " + SimProcess::profile_path("sim-variable") +
                                 " --state-dir " + (dir.path / "st").string() +
                                 " --connect tcp://127.0.0.1:0 --bind 192.0.2.1",
                             &out);
  EXPECT_NE(rc, 0) << out;
  EXPECT_NE(out.find("warning: --bind 192.0.2.1 serves beyond this host, and the protocol has no "
                     "authentication"), std::string::npos) << out;
  // On loopback: no warning.
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  EXPECT_EQ(sim.log().find("warning"), std::string::npos) << sim.log();
}

TEST(SimCli, StopsCleanlyOnSigterm) {
  TempDir dir;
  SimProcess sim(dir.path, "sim-variable", "tcp://127.0.0.1:0");
  sim.child().kill(SIGTERM);
  EXPECT_EQ(sim.child().wait(30s), 0) << sim.log();
  EXPECT_NE(sim.log().find("stopping on signal 15"), std::string::npos);
}

}  // namespace
}  // namespace cloudrp::testing
