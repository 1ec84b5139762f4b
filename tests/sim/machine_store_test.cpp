// The simulated machine's store owns its state directory: one store at a time on it, and
// its atomic rewrites go through temporaries of its own, never through a name another
// process (or a stale link) put there.
#include "sim/machine_store.h"

#include "drivers/protocol/crc32.h"
#include "sim/commit_journal.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/sim_harness.h"

namespace cloudrp::testing {
namespace {

TEST(MachineStore, ASecondStoreOnTheDirectoryIsRefusedNamingTheHolder) {
  TempDir dir;
  sim::MachineStore first(dir.path / "state");
  try {
    sim::MachineStore second(dir.path / "state");
    ADD_FAILURE() << "two stores on one directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("in use by process " + std::to_string(::getpid())),
              std::string::npos) << e.what();
  }
}

TEST(MachineStore, SavingTheJobNeverWritesThroughAStaleTemporaryName) {
  TempDir dir;
  sim::MachineStore store(dir.path / "state");
  const fs::path victim = dir.path / "precious.txt";
  std::ofstream(victim) << "keep me\n";
  fs::create_symlink(victim, dir.path / "state" / "machine.json.tmp");
  sim::StoredJob job;
  job.id = 0xabc;
  job.owner = 7;
  job.layer_count = 3;
  store.save_job(job);
  EXPECT_EQ(read_text(victim), "keep me\n");
  EXPECT_FALSE(fs::is_symlink(dir.path / "state" / "machine.json"));
  const auto loaded = store.load();
  ASSERT_TRUE(loaded.job.has_value());
  EXPECT_EQ(loaded.job->id, 0xabcu);
}

// A store with one job of `n` commits, the first `built` of them logged built.
sim::StoredJob write_job(const fs::path& dir, std::uint32_t n, std::uint32_t built) {
  sim::MachineStore store(dir);
  sim::StoredJob job;
  job.id = 0x5151;
  job.owner = 9;
  job.layer_count = n;
  job.run = 1;
  store.save_job(job);
  store.begin_journal(job);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::vector<std::uint16_t> w(20 + i, static_cast<std::uint16_t>(i + 1));
    const sim::CommitRecord c{i, protocol::crc32_words(w), static_cast<std::uint32_t>(w.size()),
                              static_cast<std::int32_t>(100000 * (i + 1))};
    store.append_commit(job, c, w);
    if (i < built) {
      sim::BuildRecord b;
      b.layer = i;
      b.crc = c.crc;
      b.z_nm = c.z_nm;
      b.z_mm = c.z_nm / 1e6;
      b.thickness_mm = 0.1;
      store.append_build(job, b);
    }
  }
  return job;
}

TEST(MachineStore, DamageInTheMiddleOfTheJournalRefusesToStartAndCutsNothing) {
  TempDir dir;
  const sim::StoredJob job = write_job(dir.path / "state", 4, 1);
  const fs::path jfile = sim::MachineStore(dir.path / "state").journal_path(job);
  std::string bytes = read_text(jfile);
  const std::size_t record1 = sim::scan_journal(bytes).payload_at[1] - 20;  // its length word
  bytes[record1 + 30] = static_cast<char>(bytes[record1 + 30] ^ 0x40);
  { std::ofstream(jfile, std::ios::binary | std::ios::trunc) << bytes; }
  try {
    sim::MachineStore store(dir.path / "state");
    store.load();
    ADD_FAILURE() << "loaded a journal damaged in the middle";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(jfile.string()), std::string::npos) << m;
    EXPECT_NE(m.find("offset " + std::to_string(record1)), std::string::npos) << m;
  }
  EXPECT_EQ(read_text(jfile), bytes) << "acknowledged commits were cut";
}

TEST(MachineStore, ATornTailIsStillCut) {
  TempDir dir;
  const sim::StoredJob job = write_job(dir.path / "state", 3, 0);
  const fs::path jfile = sim::MachineStore(dir.path / "state").journal_path(job);
  const std::string good = read_text(jfile);
  const std::vector<std::uint16_t> w(50, 7);
  const std::string rec = sim::encode_commit_record({3, protocol::crc32_words(w), 50, 400000}, w);
  { std::ofstream(jfile, std::ios::binary | std::ios::app) << rec.substr(0, rec.size() / 2); }
  sim::MachineStore store(dir.path / "state");
  const auto st = store.load();
  EXPECT_EQ(st.commits.size(), 3u);
  EXPECT_EQ(read_text(jfile), good);
}

TEST(MachineStore, TheBuildLogMustAgreeWithTheCommits) {
  TempDir dir;
  write_job(dir.path / "state", 3, 2);
  {
    sim::MachineStore store(dir.path / "state");
    EXPECT_EQ(store.load().built.size(), 2u);
  }
  // A build line whose CRC is not the commit's: the log and the journal disagree.
  const std::string log = read_text(dir.path / "state" / "build-log.jsonl");
  const auto nl = log.find('\n');
  nlohmann::json first = nlohmann::json::parse(log.substr(0, nl));
  first["crc"] = first["crc"].get<std::uint32_t>() ^ 1u;
  { std::ofstream(dir.path / "state" / "build-log.jsonl", std::ios::binary | std::ios::trunc)
        << first.dump() << log.substr(nl); }
  try {
    sim::MachineStore store(dir.path / "state");
    store.load();
    ADD_FAILURE() << "a build log that contradicts the journal was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("build-log.jsonl"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("layer 0 is logged built with CRC"), std::string::npos) << e.what();
  }
}

// Numbers in the state files are whole numbers in range, or the file is damaged: a
// "layer": 1.5 was read as layer 1, and a float beyond the type's range was undefined
// behaviour (the class of bug fuzz_send_journal found in the send journal).
TEST(MachineStore, ANumberThatIsNotAWholeNumberInRangeIsDamage) {
  for (const char* bad : {"1.5", "3.3e121", "-1", "4294967296"}) {
    TempDir dir;
    write_job(dir.path / "state", 3, 2);
    const std::string log = read_text(dir.path / "state" / "build-log.jsonl");
    const auto nl = log.find('\n');
    std::string second = log.substr(nl + 1);
    const auto at = second.find("\"layer\":1");
    ASSERT_NE(at, std::string::npos) << second;
    second.replace(at, 9, std::string("\"layer\":") + bad);
    { std::ofstream(dir.path / "state" / "build-log.jsonl", std::ios::binary | std::ios::trunc)
          << log.substr(0, nl + 1) << second; }
    try {
      sim::MachineStore store(dir.path / "state");
      store.load();
      ADD_FAILURE() << "\"layer\":" << bad << " was read as a layer";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("build-log.jsonl"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("\"layer\" is not a whole number"), std::string::npos) << e.what();
    }
  }
}

TEST(MachineStore, AStartedLayerWithoutItsBuildLineIsReported) {
  TempDir dir;
  const sim::StoredJob job = write_job(dir.path / "state", 3, 1);
  {
    sim::MachineStore store(dir.path / "state");
    EXPECT_FALSE(store.load().started.has_value());
    store.append_start(job, 0);
    store.append_start(job, 1);  // started, never logged built: a power cut mid-layer
  }
  sim::MachineStore store(dir.path / "state");
  const auto st = store.load();
  ASSERT_TRUE(st.started.has_value());
  EXPECT_EQ(*st.started, 1u);
  EXPECT_EQ(st.built.size(), 1u);
}

}  // namespace
}  // namespace cloudrp::testing
