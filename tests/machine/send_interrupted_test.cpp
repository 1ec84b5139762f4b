// Power lost in the middle of a layer, with the real executables: the machine persists
// "layer i started" before building it, so the restarted machine holds the job with the
// cause "interrupted" rather than rebuilding the half-built layer by itself; the running
// controller does not resume it, `send --resume` explains it and stops, and only the
// operator's word (--continue-held) continues. Every layer is then logged built once.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine::testing;

namespace {

nlohmann::json status(const std::string& uri, const fs::path& dir) {
  const auto r = run_cloudrp({"probe", uri, "--json"}, dir, 60s);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? nlohmann::json::parse(r.out)["status"] : nlohmann::json();
}

}  // namespace

TEST(SendInterrupted, APowerCutMidLayerWaitsForTheOperatorsWord) {
  TempDir d("interrupted");
  const std::size_t n = 10;
  const LayerStack job = write_job(variable_job(n), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  const fs::path log = d.path / "machine" / "build-log.jsonl";
  auto sim = std::make_unique<Sim>(d.path, "sim1", shipped_profile("sim-variable"), uri,
                                   d.path / "machine", 30, std::vector<std::string>{"--fault", "power-loss-during=3"});
  ASSERT_TRUE(sim->ready()) << sim->err();
  const std::vector<std::string> send{"send", (d.path / "job.cli").string(), "--profile",
                                      shipped_profile("sim-variable"), "--connect", uri,
                                      "--state-dir", (d.path / "state").string(), "--give-up-s", "300"};
  std::vector<std::string> a{CLOUDRP_EXE};
  a.insert(a.end(), send.begin(), send.end());
  Process ctl(a, d.path / "ctl.out", d.path / "ctl.err");
  ASSERT_TRUE(sim->process().wait(120s).has_value()) << "the sim did not die in layer 3";
  EXPECT_NE(sim->err().find("power-loss-during=3"), std::string::npos) << sim->err();
  sim.reset();
  EXPECT_EQ(read_build_log(log).size(), 3u);
  sim = std::make_unique<Sim>(d.path, "sim2", shipped_profile("sim-variable"), uri, d.path / "machine", 30);
  ASSERT_TRUE(sim->ready()) << sim->err();
  EXPECT_EQ(status(uri, d.path)["pause_cause"], "interrupted");

  // The running controller reconnects, finds the hold and waits: it is not its to release.
  ASSERT_TRUE(wait_until([&] { return ctl.err().find("lost power in the middle of layer 3") != std::string::npos ||
                                      !ctl.running(); }, 120s)) << ctl.err();
  ASSERT_TRUE(ctl.running()) << ctl.out() << ctl.err();
  EXPECT_NE(ctl.err().find("--continue-held"), std::string::npos) << ctl.err();
  EXPECT_EQ(status(uri, d.path)["pause_cause"], "interrupted");
  ctl.kill(SIGINT);  // no terminal: the job stays paused, exit 3
  EXPECT_EQ(ctl.wait(60s), 3) << ctl.out() << ctl.err();
  EXPECT_EQ(read_build_log(log).size(), 3u);

  // --resume alone explains it and stops; nothing built.
  std::vector<std::string> resume = send;
  resume.push_back("--resume");
  const auto r = run_cloudrp(resume, d.path);
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("the machine lost power in the middle of building layer 3 of 10: that layer is half built"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--resume --continue-held"), std::string::npos) << r.err;
  EXPECT_EQ(status(uri, d.path)["pause_cause"], "interrupted");
  EXPECT_EQ(read_build_log(log).size(), 3u);

  // The operator's word: layer 3 is built again from its start, then the rest.
  resume.push_back("--continue-held");
  const auto go = run_cloudrp(resume, d.path);
  ASSERT_EQ(go.code, 0) << go.out << go.err;
  EXPECT_TRUE(log_equals(read_build_log(log), job));
}
