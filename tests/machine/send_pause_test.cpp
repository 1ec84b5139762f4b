// Paused at the panel vs paused after a restart, with the real executables: the
// operator presses pause at the simulated machine's panel (SIGUSR1) during a send; the
// controller does not resume it, tells the operator how to, and carries on once resume
// is pressed there (SIGUSR2). The build log is the job, exactly once.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine::testing;

namespace {

nlohmann::json probe(const std::string& uri, const fs::path& dir) {
  const auto r = run_cloudrp({"probe", uri, "--json"}, dir, 60s);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? nlohmann::json::parse(r.out)["status"] : nlohmann::json();
}

// Paused at the panel and no layer in the build: what is built is what stays built.
bool held_and_idle(const nlohmann::json& s) {
  return s.is_object() && s.value("pause_cause", std::string()) == "panel" && s.contains("building") &&
         s["building"].is_null();
}

}  // namespace

TEST(SendPause, APanelPauseIsHeldUntilTheOperatorResumesAtTheMachine) {
  TempDir d("panel");
  const LayerStack job = write_job(variable_job(40), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  const fs::path log = d.path / "machine" / "build-log.jsonl";
  Sim sim(d.path, "sim", shipped_profile("sim-variable"), uri, d.path / "machine", 40);
  ASSERT_TRUE(sim.ready()) << sim.err();
  Process ctl({CLOUDRP_EXE, "send", (d.path / "job.cli").string(), "--profile",
               shipped_profile("sim-variable"), "--connect", uri, "--state-dir",
               (d.path / "state").string()},
              d.path / "ctl.out", d.path / "ctl.err");
  ASSERT_TRUE(wait_until([&] { return count_lines(log) >= 4 || !ctl.running(); }, 120s));
  ASSERT_TRUE(ctl.running()) << ctl.out() << ctl.err();

  sim.process().kill(SIGUSR1);  // the operator presses pause at the machine
  const std::string told = "press resume there or run `cloudrp send " + (d.path / "job.cli").string();
  ASSERT_TRUE(wait_until([&] { return ctl.err().find(told) != std::string::npos || !ctl.running(); }, 120s))
      << ctl.err();
  ASSERT_TRUE(ctl.running()) << ctl.out() << ctl.err();
  EXPECT_NE(ctl.err().find("paused at the machine (at the machine's panel"), std::string::npos) << ctl.err();
  EXPECT_NE(sim.process().out().find("panel pause: paused at the panel"), std::string::npos);

  // The controller leaves the hold alone: over a while the machine stays paused at the
  // panel and builds nothing.
  ASSERT_TRUE(wait_until([&] { return held_and_idle(probe(uri, d.path)); }, 60s));
  const nlohmann::json first = probe(uri, d.path);
  EXPECT_EQ(first["state"], "paused");
  EXPECT_EQ(first["pause_cause"], "panel");
  const std::size_t built = count_lines(log);
  std::this_thread::sleep_for(scaled(1500ms));
  const nlohmann::json later = probe(uri, d.path);
  EXPECT_EQ(later["state"], "paused");
  EXPECT_EQ(later["pause_cause"], "panel");
  EXPECT_EQ(later["layers_completed"], first["layers_completed"]);
  EXPECT_EQ(count_lines(log), built);
  EXPECT_LT(built, job.size());
  EXPECT_TRUE(ctl.running());

  sim.process().kill(SIGUSR2);  // resume at the machine
  const auto code = ctl.wait(300s);
  ASSERT_EQ(code, 0) << ctl.out() << ctl.err();
  EXPECT_NE(ctl.err().find("the machine runs the job again"), std::string::npos) << ctl.err();
  EXPECT_FALSE(sanitizer_report(ctl.err())) << ctl.err();
  EXPECT_TRUE(log_equals(read_build_log(log), job));
}

TEST(SendPause, SendResumeReleasesAPanelHoldMadeWhileNoControllerRanOnlyWithTheOperatorsWord) {
  TempDir d("panel-resume");
  const LayerStack job = write_job(variable_job(30), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  const fs::path log = d.path / "machine" / "build-log.jsonl";
  Sim sim(d.path, "sim", shipped_profile("sim-variable"), uri, d.path / "machine", 40);
  ASSERT_TRUE(sim.ready()) << sim.err();
  const std::vector<std::string> send{"send", (d.path / "job.cli").string(), "--profile",
                                      shipped_profile("sim-variable"), "--connect", uri,
                                      "--state-dir", (d.path / "state").string()};
  {  // the controller dies mid-job, then the operator pauses at the machine
    std::vector<std::string> a{CLOUDRP_EXE};
    a.insert(a.end(), send.begin(), send.end());
    Process ctl(a, d.path / "ctl.out", d.path / "ctl.err");
    ASSERT_TRUE(wait_until([&] { return count_lines(log) >= 3 || !ctl.running(); }, 120s));
    ASSERT_TRUE(ctl.running()) << ctl.out() << ctl.err();
    ctl.kill(SIGKILL);
    ctl.wait(30s);
  }
  sim.process().kill(SIGUSR1);
  // Held, and the layer that was in the build when pause was pressed has finished (the
  // panel lets it finish; on a loaded machine that can take longer than its 40 ms).
  ASSERT_TRUE(wait_until([&] { return held_and_idle(probe(uri, d.path)); }, 60s));
  std::vector<std::string> resume = send;
  resume.push_back("--resume");
  // --resume alone: a hold made at the panel needs the operator's word; explained, kept.
  const auto asked = run_cloudrp(resume, d.path);
  EXPECT_EQ(asked.code, 3) << asked.out << asked.err;
  EXPECT_NE(asked.err.find("held at the machine's panel"), std::string::npos) << asked.err;
  EXPECT_NE(asked.err.find("--resume --continue-held"), std::string::npos) << asked.err;
  // Still held: nothing is built after the layer that was in the build.
  const std::size_t built = count_lines(log);
  EXPECT_EQ(probe(uri, d.path)["pause_cause"], "panel");
  EXPECT_EQ(count_lines(log), built);
  EXPECT_LT(built, job.size());
  resume.push_back("--continue-held");
  const auto r = run_cloudrp(resume, d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("continuing at layer"), std::string::npos) << r.err;
  EXPECT_TRUE(log_equals(read_build_log(log), job));
}
