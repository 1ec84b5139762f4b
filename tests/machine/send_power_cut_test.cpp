// Power cut at every write and sync point, with the real executables (docs/sending.md,
// "Power cuts"). The sim's power-cut seam (sim/store_disk.h) numbers every write and sync
// of its state directory; a first run of a 5-layer job with `--fault power-cut=count`
// says how many there are. Then, for each point N in turn, a fresh machine and controller:
// the sim cuts the power just before point N (what was written since the last sync is
// lost, unsynced renames are undone, SIGKILL), the controller is killed too, the sim is
// restarted on its state directory and `cloudrp send --resume --continue-held` (the
// operator's word for a layer the cut interrupted) finishes the job. Each time the build
// log is exactly the job: every layer built once, none twice, none skipped.
// The points are dealt round-robin to kShards tests, so ctest runs them in parallel.
#include <gtest/gtest.h>

#include <regex>

#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine::testing;

namespace {

constexpr int kShards = 6;
constexpr std::size_t kLayers = 5;
constexpr int kLayerMs = 2;

std::vector<std::string> send_args(const fs::path& dir, const std::string& uri) {
  return {"send", (dir / "job.cli").string(), "--profile", shipped_profile("sim-variable"),
          "--connect", uri, "--state-dir", (dir / "state").string(), "--give-up-s", "300"};
}

// The whole job once, counting the points; the number the sim prints when it stops.
std::size_t count_points() {
  TempDir d("cut-count");
  const LayerStack job = write_job(variable_job(kLayers), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  Sim sim(d.path, "sim", shipped_profile("sim-variable"), uri, d.path / "machine", kLayerMs,
          {"--fault", "power-cut=count"});
  EXPECT_TRUE(sim.ready()) << sim.err();
  const auto r = run_cloudrp(send_args(d.path, uri), d.path);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(log_equals(read_build_log(d.path / "machine" / "build-log.jsonl"), job));
  sim.process().kill(SIGTERM);
  EXPECT_EQ(sim.process().wait(30s), 0);
  std::smatch m;
  const std::string out = sim.process().out();
  if (!std::regex_search(out, m, std::regex("power-cut points: ([0-9]+)"))) {
    ADD_FAILURE() << "the sim did not print its count: " << out;
    return 0;
  }
  return std::stoul(m[1]);
}

// Cut before point n; restart; resume. The build log must be the job.
void cut_and_recover(std::size_t n) {
  SCOPED_TRACE("power cut before point " + std::to_string(n));
  TempDir d("cut");
  const LayerStack job = write_job(variable_job(kLayers), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  const fs::path log = d.path / "machine" / "build-log.jsonl";
  {
    Sim sim(d.path, "sim1", shipped_profile("sim-variable"), uri, d.path / "machine", kLayerMs,
            {"--fault", "power-cut=" + std::to_string(n)});
    ASSERT_TRUE(sim.ready()) << sim.err();
    std::vector<std::string> a{CLOUDRP_EXE};
    const auto s = send_args(d.path, uri);
    a.insert(a.end(), s.begin(), s.end());
    Process ctl(a, d.path / "ctl.out", d.path / "ctl.err");
    ASSERT_EQ(sim.process().wait(120s), 128 + SIGKILL) << "the sim did not cut the power: " << sim.err()
                                                       << "\ncontroller: " << ctl.err();
    EXPECT_NE(sim.err().find("the power goes before write/sync point " + std::to_string(n)), std::string::npos)
        << sim.err();
    ctl.kill(SIGKILL);  // the controller goes too; its journal is what it synced
    ctl.wait(30s);
  }
  Sim sim(d.path, "sim2", shipped_profile("sim-variable"), uri, d.path / "machine", kLayerMs);
  ASSERT_TRUE(sim.ready()) << "the machine did not come back on its state directory: " << sim.err();
  auto args = send_args(d.path, uri);
  args.push_back("--resume");
  args.push_back("--continue-held");
  const auto r = run_cloudrp(args, d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err << "\nsim: " << sim.err();
  EXPECT_TRUE(log_equals(read_build_log(log), job));
}

class SendPowerCut : public ::testing::TestWithParam<int> {};

TEST_P(SendPowerCut, EveryLayerIsBuiltOnceWhereverThePowerGoes) {
  const std::size_t points = count_points();
  ASSERT_GT(points, 4 * kLayers) << "each layer is a commit (write + sync) and a start and a build line";
  const int shard = GetParam();
  if (shard == 0) std::printf("power-cut points of a %zu-layer job: %zu\n", kLayers, points);
  for (std::size_t n = 1 + static_cast<std::size_t>(shard); n <= points; n += kShards) {
    cut_and_recover(n);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

INSTANTIATE_TEST_SUITE_P(Shards, SendPowerCut, ::testing::Range(0, kShards));

}  // namespace
