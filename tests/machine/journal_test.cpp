#include "machine/journal.h"

#include <cerrno>

#include "drivers/protocol/durable_io.h"
#include "core/format_error.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "machine/job_id.h"
#include "core/format_error.h"
#include "tests/machine/test_stacks.h"

using namespace cloudrp;
using namespace cloudrp::machine;
namespace fs = std::filesystem;

namespace {
using cloudrp::test::TempDir;
JournalHeader header(std::size_t n) {
  return {0x1234abcd5678ef90ull, 0xfeedfacecafebeefull, n, "part.cli", "p.yaml", "sim"};
}
std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(Journal, RecordsConfirmationsAndReadsThemBack) {
  TempDir d("journal");
  const fs::path p = journal_path(d.path / "state", 0x1234abcd5678ef90ull);
  {
    Journal j = Journal::create(p, header(10));
    for (std::size_t i : {0u, 1u, 2u, 2u, 3u}) j.confirm(i);
    EXPECT_EQ(j.state().confirmed_count, 4u);
  }
  const JournalState s = read_journal(p);
  EXPECT_EQ(s.header.job_id, 0x1234abcd5678ef90ull);
  EXPECT_EQ(s.header.owner, 0xfeedfacecafebeefull);
  EXPECT_EQ(s.header.layer_count, 10u);
  EXPECT_EQ(s.header.job_file, "part.cli");
  EXPECT_EQ(s.confirmed_count, 4u);
  EXPECT_EQ(s.next_unconfirmed(), 4u);
  EXPECT_EQ(s.end, JournalState::End::open);
  EXPECT_FALSE(s.torn_tail);
}

TEST(Journal, TornLastLineIsDroppedAndTruncatedOnReopen) {
  TempDir d("journal");
  const fs::path p = d.path / "j.journal";
  {
    Journal j = Journal::create(p, header(5));
    j.confirm(0);
    j.confirm(1);
  }
  {  // a crash in the middle of writing {"confirmed":2}
    std::ofstream out(p, std::ios::app | std::ios::binary);
    out << "{\"confir";
  }
  const JournalState s = read_journal(p);
  EXPECT_TRUE(s.torn_tail);
  EXPECT_EQ(s.confirmed_count, 2u);
  {
    Journal j = Journal::reopen(p);
    j.confirm(2);
    j.finish(JournalState::End::done);
  }
  const JournalState again = read_journal(p);
  EXPECT_FALSE(again.torn_tail);
  EXPECT_EQ(again.confirmed_count, 3u);
  EXPECT_EQ(again.end, JournalState::End::done);
  EXPECT_EQ(text_of(p).find("confir\n"), std::string::npos);
}

TEST(Journal, GarbageOnTheLastCompleteLineCountsAsTorn) {
  TempDir d("journal");
  const fs::path p = d.path / "j.journal";
  { Journal::create(p, header(3)).confirm(0); }
  { std::ofstream(p, std::ios::app | std::ios::binary) << std::string(7, '\0') << "\n"; }
  const JournalState s = read_journal(p);
  EXPECT_TRUE(s.torn_tail);
  EXPECT_EQ(s.confirmed_count, 1u);
}

TEST(Journal, DamageBeforeTheLastLineIsAnError) {
  TempDir d("journal");
  const fs::path p = d.path / "j.journal";
  { Journal::create(p, header(3)).confirm(0); }
  { std::ofstream(p, std::ios::app | std::ios::binary) << "nonsense\n{\"confirmed\":1}\n"; }
  try {
    read_journal(p);
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

TEST(Journal, OutOfRangeIndexIsRefused) {
  TempDir d("journal");
  Journal j = Journal::create(d.path / "j.journal", header(3));
  EXPECT_THROW(j.confirm(3), std::out_of_range);
  { std::ofstream(d.path / "k.journal") << "{\"journal\":\"cloudrp-send\",\"version\":1,\"job_id\":\"1\","
                                           "\"owner\":\"2\",\"layers\":2}\n{\"confirmed\":5}\n{\"end\":\"done\"}\n"; }
  EXPECT_THROW(read_journal(d.path / "k.journal"), FormatError);
}

TEST(Journal, CreateReplacesAnOldJournal) {
  TempDir d("journal");
  const fs::path p = d.path / "j.journal";
  {
    Journal j = Journal::create(p, header(3));
    j.confirm(0);
    j.finish(JournalState::End::done);
  }
  { Journal::create(p, header(3)); }
  const JournalState s = read_journal(p);
  EXPECT_EQ(s.confirmed_count, 0u);
  EXPECT_EQ(s.end, JournalState::End::open);
}

TEST(JobId, SameContentSameIdAnyChangeAnother) {
  using cloudrp::machine::testing::stack_of;
  const LayerStack a = stack_of({0.1, 0.2, 0.3});
  EXPECT_EQ(job_id(a, "sim"), job_id(stack_of({0.1, 0.2, 0.3}), "sim"));
  EXPECT_NE(job_id(a, "sim"), job_id(a, "other"));
  LayerStack b = a;
  b.layers[1].contours[0].points[3].x += 1;  // one nanometre
  EXPECT_NE(job_id(a, "sim"), job_id(b, "sim"));
  LayerStack c = a;
  c.layers[2].z_top += 0.001;
  EXPECT_NE(job_id(a, "sim"), job_id(c, "sim"));
  EXPECT_EQ(from_hex(to_hex(job_id(a, "sim"))), job_id(a, "sim"));
}

TEST(Journal, CreateNeverWritesThroughAStaleTemporaryName) {
  // A file at the old fixed temporary name (another controller's, or a link left there)
  // is neither truncated nor written: create() makes a temporary of its own.
  TempDir d("journal");
  const auto path = machine::journal_path(d.path, 0x1234);
  std::filesystem::create_directories(d.path);
  const auto victim = d.path / "precious.txt";
  std::ofstream(victim) << "keep me\n";
  std::filesystem::create_symlink(victim, path.string() + ".new");
  {
    Journal j = Journal::create(path, header(3));
    j.confirm(0);
  }
  EXPECT_EQ(text_of(victim), "keep me\n");
  EXPECT_FALSE(std::filesystem::is_symlink(path));
  EXPECT_EQ(read_journal(path).confirmed_count, 1u);
  // and no temporary of its own left behind
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(d.path)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 3u);  // the journal, the victim, the stale link
}

TEST(Journal, AnAlteredRecordIsCaughtByItsCrc) {
  // A record that still parses, with a plausible index, but not what was written: before
  // the last line it is damage (an error naming the line), as the last line a torn tail.
  TempDir d("journal");
  const fs::path p = d.path / "j.journal";
  {
    Journal j = Journal::create(p, header(5));
    j.confirm(0);
    j.confirm(1);
    j.confirm(2);
  }
  const std::string good = text_of(p);
  auto altered = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << t;
    t.replace(at, from.size(), to);
    std::ofstream(p, std::ios::binary | std::ios::trunc) << t;
  };
  altered("\"confirmed\":1", "\"confirmed\":4");
  try {
    read_journal(p);
    FAIL() << "an altered record was read as good";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("crc"), std::string::npos) << e.what();
  }
  altered("\"confirmed\":2", "\"confirmed\":3");  // the last line
  const JournalState s = read_journal(p);
  EXPECT_TRUE(s.torn_tail);
  EXPECT_EQ(s.confirmed_count, 2u);
  EXPECT_FALSE(s.confirmed[3]);
  // The header is covered too: another owner token is damage, not a journal.
  altered("\"owner\":\"feedfacecafebeef\"", "\"owner\":\"feedfacecafebeee\"");
  EXPECT_THROW(read_journal(p), FormatError);
}

namespace {
// Every sync of a path under `under` fails with EIO while it lives; the paths synced.
struct FailSyncs {
  std::vector<fs::path> synced;
  explicit FailSyncs(fs::path under) {
    cloudrp::protocol::inject_sync_failure_for_tests([this, under](const fs::path& p) {
      synced.push_back(p);
      return !under.empty() && p.string().rfind(under.string(), 0) == 0 ? EIO : 0;
    });
  }
  ~FailSyncs() { cloudrp::protocol::inject_sync_failure_for_tests(nullptr); }
};
}  // namespace

TEST(Journal, ANewStateDirectoryAndItsParentAreSyncedWithTheJournal) {
  TempDir d("journal");
  FailSyncs spy{fs::path()};
  const fs::path file = d.path / "new" / "state" / "send.journal";
  Journal::create(file, header(3));
  auto saw = [&](const fs::path& p) {
    for (const auto& s : spy.synced)
      if (fs::weakly_canonical(s) == fs::weakly_canonical(p)) return true;
    return false;
  };
  EXPECT_TRUE(saw(d.path / "new" / "state"));  // the journal's directory, after the rename
  EXPECT_TRUE(saw(d.path / "new"));            // the new directory's entry in its parent
  EXPECT_TRUE(saw(d.path));
}

TEST(Journal, AFailedSyncStopsWithOneLineNamingTheJournal) {
  TempDir d("journal");
  fs::create_directories(d.path);
  const fs::path file = d.path / "send.journal";
  {
    FailSyncs fail(d.path);  // the temporary's fsync, then the directory's
    try {
      Journal::create(file, header(3));
      FAIL() << "expected FormatError";
    } catch (const cloudrp::FormatError& e) {
      const std::string w = e.what();
      EXPECT_EQ(w.find('\n'), std::string::npos) << w;
      EXPECT_NE(w.find("fsync failed: Input/output error"), std::string::npos) << w;
      EXPECT_NE(w.find(file.string()), std::string::npos) << w;
    }
    EXPECT_FALSE(fs::exists(file));  // nothing half made
  }
  Journal j = Journal::create(file, header(3));
  {
    FailSyncs fail(file);
    EXPECT_THROW(j.confirm(0), cloudrp::FormatError);  // not durable: the caller must stop
    EXPECT_THROW(j.note_begin(), cloudrp::FormatError);
  }
}

// Found by fuzz_send_journal: a header whose "version" is a float beyond int's range was
// converted to int (undefined behaviour; UBSan stops there), and a "confirmed": 1.5 was
// read as layer 1. Every number in a journal is a whole number in range, or the record is
// damaged.
TEST(Journal, ANumberThatIsNotAWholeNumberInRangeIsDamage) {
  TempDir d("journal");
  fs::create_directories(d.path);
  const fs::path file = d.path / "j.journal";
  const std::string header =
      "{\"journal\":\"cloudrp-send\",\"version\":1,\"job_id\":\"1\",\"owner\":\"2\",\"layers\":3}\n";
  for (const std::string& bad :
       {std::string("{\"journal\":\"cloudrp-send\",\"version\":3.3e121,\"job_id\":\"1\",\"owner\":\"2\",\"layers\":3}\n"
                    "{\"confirmed\":0}\n"),
        std::string("{\"journal\":\"cloudrp-send\",\"version\":1,\"job_id\":\"1\",\"owner\":\"2\",\"layers\":1e300}\n"
                    "{\"confirmed\":0}\n"),
        header + "{\"confirmed\":1.5}\n{\"confirmed\":0}\n", header + "{\"confirmed\":-1}\n{\"confirmed\":0}\n",
        header + "{\"confirmed\":1e300}\n{\"confirmed\":0}\n"}) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bad;
    EXPECT_THROW(read_journal(file), cloudrp::FormatError) << bad;
  }
  // The fuzzer's input itself, kept in its corpus: a damaged header, not a crash.
  const fs::path crash = fs::path(CLOUDRP_SOURCE_DIR) / "fuzz" / "corpus" / "send_journal" / "regress-float-version.journal";
  ASSERT_TRUE(fs::exists(crash));
  EXPECT_THROW(read_journal(crash), cloudrp::FormatError);
}
