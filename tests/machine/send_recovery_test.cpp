// Exactly once across failures, with the real executables: the controller killed with
// SIGKILL mid-job and resumed; the sim killed mid-job and restarted on its state dir; a
// link drop after a commit whose acknowledgement is lost. Each time the sim's build log
// is exactly the job: no layer built twice, none skipped.
#include <gtest/gtest.h>

#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine::testing;

namespace {

std::size_t confirmed_in_journal(const fs::path& state_dir) {
  std::error_code ec;
  if (!fs::exists(state_dir, ec)) return 0;
  for (const auto& e : fs::directory_iterator(state_dir, ec)) {
    if (e.path().extension() != ".journal") continue;
    const std::string s = read_text(e.path());
    std::size_t n = 0;
    for (std::size_t p = s.find("\"confirmed\""); p != std::string::npos; p = s.find("\"confirmed\"", p + 1)) ++n;
    return n;
  }
  return 0;
}

std::vector<std::string> send_args(const fs::path& dir, const std::string& uri) {
  return {CLOUDRP_EXE, "send", (dir / "job.cli").string(), "--profile", shipped_profile("sim-variable"),
          "--connect", uri, "--state-dir", (dir / "state").string(), "--give-up-s", "300"};
}

}  // namespace

TEST(SendRecovery, ControllerKilledMidJobThenResumed) {
  TempDir d("kill-ctl");
  const LayerStack job = write_job(variable_job(60), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  Sim sim(d.path, "sim", shipped_profile("sim-variable"), uri, d.path / "machine", 40);
  ASSERT_TRUE(sim.ready()) << sim.err();
  {
    Process ctl(send_args(d.path, uri), d.path / "ctl.out", d.path / "ctl.err");
    ASSERT_TRUE(wait_until([&] { return confirmed_in_journal(d.path / "state") >= 15 || !ctl.running(); }, 120s));
    ASSERT_TRUE(ctl.running()) << "finished before it could be killed: " << ctl.out() << ctl.err();
    ctl.kill(SIGKILL);
    ASSERT_EQ(ctl.wait(30s), 128 + SIGKILL);
  }
  const std::size_t before = count_lines(d.path / "machine" / "build-log.jsonl");
  EXPECT_LT(before, job.size());
  auto args = send_args(d.path, uri);
  args.erase(args.begin());
  args.push_back("--resume");
  const auto r = run_cloudrp(args, d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err << "\nsim: " << sim.err();
  EXPECT_NE(r.err.find("re-attached to the job"), std::string::npos) << r.err;
  EXPECT_TRUE(log_equals(read_build_log(d.path / "machine" / "build-log.jsonl"), job));
  // Resuming a finished job sends nothing more.
  const auto again = run_cloudrp(args, d.path);
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(log_equals(read_build_log(d.path / "machine" / "build-log.jsonl"), job));
}

TEST(SendRecovery, SimKilledMidJobAndRestartedOnItsStateDir) {
  TempDir d("kill-sim");
  const LayerStack job = write_job(variable_job(60), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  const fs::path log = d.path / "machine" / "build-log.jsonl";
  auto sim = std::make_unique<Sim>(d.path, "sim1", shipped_profile("sim-variable"), uri, d.path / "machine", 40);
  ASSERT_TRUE(sim->ready()) << sim->err();
  Process ctl(send_args(d.path, uri), d.path / "ctl.out", d.path / "ctl.err");
  ASSERT_TRUE(wait_until([&] { return count_lines(log) >= 15 || !ctl.running(); }, 120s));
  ASSERT_TRUE(ctl.running()) << ctl.out() << ctl.err();
  sim->process().kill(SIGKILL);  // a power cut
  ASSERT_TRUE(sim->process().wait(30s).has_value());
  sim.reset();
  sim = std::make_unique<Sim>(d.path, "sim2", shipped_profile("sim-variable"), uri, d.path / "machine", 40);
  ASSERT_TRUE(sim->ready()) << sim->err();

  // Killed in the middle of a layer (it builds whenever a layer is queued), the machine
  // holds the job "interrupted": that is the operator's to release, with their word.
  // Killed in the instant between two layers, it holds it "restart": the controller's.
  ASSERT_TRUE(wait_until([&] { return !ctl.running() ||
                                      ctl.err().find("lost power in the middle") != std::string::npos; },
                         300s)) << ctl.err();
  if (ctl.running()) {
    ctl.kill(SIGINT);  // no terminal: left paused, exit 3
    ASSERT_EQ(ctl.wait(60s), 3) << ctl.err();
    EXPECT_EQ(read_build_log(log).size(), count_lines(log));
    auto args = send_args(d.path, uri);
    args.erase(args.begin());
    args.push_back("--resume");
    args.push_back("--continue-held");
    const auto r = run_cloudrp(args, d.path);
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_TRUE(log_equals(read_build_log(log), job)) << ctl.err();
    return;
  }
  const auto code = ctl.wait(300s);
  ASSERT_TRUE(code.has_value()) << "controller did not finish";
  if (*code != 0) {
    // Allowed: the controller stopped and told the operator to resume.
    ASSERT_EQ(*code, 1) << ctl.err();
    ASSERT_NE(ctl.err().find("--resume"), std::string::npos) << ctl.err();
    auto args = send_args(d.path, uri);
    args.erase(args.begin());
    args.push_back("--resume");
    const auto r = run_cloudrp(args, d.path);
    ASSERT_EQ(r.code, 0) << r.out << r.err;
  } else {
    // It noticed the machine had been away and reconciled with what it had built.
    EXPECT_NE(ctl.err().find("re-attached to the job"), std::string::npos) << ctl.err();
  }
  EXPECT_TRUE(log_equals(read_build_log(log), job)) << ctl.err();
  EXPECT_FALSE(sanitizer_report(ctl.err())) << ctl.err();
  // A hold after the machine's restart is the controller's to release: it never waited
  // for the operator.
  EXPECT_EQ(ctl.err().find("press resume there"), std::string::npos) << ctl.err();
}

TEST(SendRecovery, LinkDroppedAfterACommitWhoseAckIsLost) {
  TempDir d("drop");
  const LayerStack job = write_job(variable_job(25), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  Sim sim(d.path, "sim", shipped_profile("sim-variable"), uri, d.path / "machine", 5,
          {"--fault", "drop-after=7"});
  ASSERT_TRUE(sim.ready()) << sim.err();
  auto args = send_args(d.path, uri);
  args.erase(args.begin());
  const auto r = run_cloudrp(args, d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err << "\nsim: " << sim.err();
  // The commit whose reply was dropped was sent again and recognised as held: once.
  EXPECT_NE(r.out.find("(1 of them already held by the machine"), std::string::npos) << r.out;
  EXPECT_TRUE(log_equals(read_build_log(d.path / "machine" / "build-log.jsonl"), job));
}

TEST(SendRecovery, SigintWithoutATerminalPausesAndResumeFinishes) {
  TempDir d("sigint");
  const LayerStack job = write_job(variable_job(50), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  Sim sim(d.path, "sim", shipped_profile("sim-variable"), uri, d.path / "machine", 40);
  ASSERT_TRUE(sim.ready()) << sim.err();
  Process ctl(send_args(d.path, uri), d.path / "ctl.out", d.path / "ctl.err");
  ASSERT_TRUE(wait_until([&] { return confirmed_in_journal(d.path / "state") >= 5 || !ctl.running(); }, 120s));
  ASSERT_TRUE(ctl.running()) << ctl.out() << ctl.err();
  ctl.kill(SIGINT);  // stdin is /dev/null: no one to ask, so it pauses
  ASSERT_EQ(ctl.wait(120s), 3) << ctl.out() << ctl.err();
  EXPECT_FALSE(sanitizer_report(ctl.err())) << ctl.err();
  EXPECT_NE(ctl.out().find("paused at layer"), std::string::npos) << ctl.out();
  EXPECT_NE(ctl.out().find("--resume"), std::string::npos) << ctl.out();
  // The machine holds the job paused: it stops building once the layer in progress is done.
  const std::size_t built = count_lines(d.path / "machine" / "build-log.jsonl");
  EXPECT_LT(built, job.size());
  auto args = send_args(d.path, uri);
  args.erase(args.begin());
  args.push_back("--resume");
  const auto r = run_cloudrp(args, d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(log_equals(read_build_log(d.path / "machine" / "build-log.jsonl"), job));
}
