// One controller per job: `send` holds its state directory's lock for the whole run, so a
// second `send` or `send --resume` of the job refuses at once, naming the holder's pid,
// and the machine builds every layer once. The same for two `cloudrp sim` on one
// machine state directory: the second refuses before it reads or rewrites anything.
#include <gtest/gtest.h>

#include <map>

#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine::testing;

namespace {

bool has_journal(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".journal") return true;
  return false;
}

std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) out[e.path().filename().string()] = read_text(e.path());
  return out;
}

}  // namespace

TEST(SendLock, ASecondSendOrResumeOfTheJobRefusesAtOnceNamingTheHolder) {
  TempDir d("lock");
  const std::size_t n = 30;
  write_job(variable_job(n), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  Sim sim(d.path, "sim", shipped_profile("sim-variable"), uri, d.path / "machine", 100);
  ASSERT_TRUE(sim.ready()) << sim.err();
  const std::vector<std::string> send{CLOUDRP_EXE, "send", (d.path / "job.cli").string(), "--profile",
                                      shipped_profile("sim-variable"), "--connect", uri,
                                      "--state-dir", (d.path / "state").string()};
  Process first(send, d.path / "first.out", d.path / "first.err");
  // The journal exists once the first holds the lock and has begun.
  ASSERT_TRUE(wait_until([&] { return has_journal(d.path / "state") || !first.running(); }, 60s));
  ASSERT_TRUE(first.running()) << first.err();
  const std::string holder = "in use by process " + std::to_string(first.pid());
  for (const bool resume : {true, false}) {
    SCOPED_TRACE(resume ? "--resume" : "send");
    std::vector<std::string> args(send.begin() + 1, send.end());
    if (resume) args.push_back("--resume");
    const auto r = run_cloudrp(args, d.path, 20s);  // at once: no waiting for the first
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_NE(r.err.find(holder), std::string::npos) << r.err;
    EXPECT_NE(r.err.find((d.path / "state").string()), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
  }
  ASSERT_TRUE(first.running()) << "the test needs the first send still running; " << first.out();
  const auto code = first.wait(120s);
  ASSERT_EQ(code, 0) << first.out() << first.err();
  // Every layer built exactly once, in order: the refused ones sent nothing.
  const auto log = read_build_log(d.path / "machine" / "build-log.jsonl");
  ASSERT_EQ(log.size(), n);
  for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(log[k].layer, k);
  // The lock goes with its process: the next --resume of the job runs (and has nothing to do).
  std::vector<std::string> resume(send.begin() + 1, send.end());
  resume.push_back("--resume");
  const auto again = run_cloudrp(resume, d.path);
  EXPECT_EQ(again.code, 0) << again.out << again.err;
  EXPECT_NE(again.out.find("nothing to do"), std::string::npos) << again.out;
  EXPECT_EQ(read_build_log(d.path / "machine" / "build-log.jsonl").size(), n);
}

TEST(SendLock, ASecondSimOnAStateDirRefusesBeforeTouchingIt) {
  TempDir d("simlock");
  write_job(variable_job(4), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  Sim a(d.path, "a", shipped_profile("sim-variable"), uri, d.path / "machine", 1);
  ASSERT_TRUE(a.ready()) << a.err();
  const auto r = run_cloudrp({"send", (d.path / "job.cli").string(), "--profile",
                              shipped_profile("sim-variable"), "--connect", uri, "--state-dir",
                              (d.path / "state").string()}, d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto before = contents(d.path / "machine");
  ASSERT_TRUE(before.count("machine.json"));

  const std::string uri_b = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  Process b({CLOUDRP_EXE, "sim", "--profile", shipped_profile("sim-variable"), "--connect", uri_b,
             "--state-dir", (d.path / "machine").string()},
            d.path / "b.out", d.path / "b.err");
  const auto code = b.wait(20s);
  ASSERT_TRUE(code.has_value()) << "the second sim kept running on the first one's directory";
  EXPECT_EQ(*code, 1) << b.err();
  EXPECT_NE(b.err().find("in use by process " + std::to_string(a.process().pid())), std::string::npos)
      << b.err();
  EXPECT_EQ(b.err().find('\n'), b.err().size() - 1) << "one line: " << b.err();
  EXPECT_EQ(contents(d.path / "machine"), before) << "the second sim changed the first one's files";
  // The first still serves.
  const auto p = run_cloudrp({"probe", uri}, d.path);
  EXPECT_EQ(p.code, 0) << p.err;
}
