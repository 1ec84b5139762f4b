// The simulated machine's store owns its state directory: one store at a time on it, and
// its atomic rewrites go through temporaries of its own, never through a name another
// process (or a stale link) put there.
#include "sim/machine_store.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "tests/sim/sim_harness.h"

namespace cloudrp::testing {
namespace {

TEST(MachineStore, ASecondStoreOnTheDirectoryIsRefusedNamingTheHolder) {
  TempDir dir;
  sim::MachineStore first(dir / "state");
  try {
    sim::MachineStore second(dir / "state");
    ADD_FAILURE() << "two stores on one directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("in use by process " + std::to_string(::getpid())),
              std::string::npos) << e.what();
  }
}

TEST(MachineStore, SavingTheJobNeverWritesThroughAStaleTemporaryName) {
  TempDir dir;
  sim::MachineStore store(dir / "state");
  const fs::path victim = dir / "precious.txt";
  std::ofstream(victim) << "keep me\n";
  fs::create_symlink(victim, dir / "state" / "machine.json.tmp");
  sim::StoredJob job;
  job.id = 0xabc;
  job.owner = 7;
  job.layer_count = 3;
  store.save_job(job);
  EXPECT_EQ(read_text(victim), "keep me\n");
  EXPECT_FALSE(fs::is_symlink(dir / "state" / "machine.json"));
  const auto loaded = store.load();
  ASSERT_TRUE(loaded.job.has_value());
  EXPECT_EQ(loaded.job->id, 0xabcu);
}

}  // namespace
}  // namespace cloudrp::testing
