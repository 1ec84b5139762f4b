// durable_io: checked fsync of files and directories, and new directories made durable
// (each new one and its parent synced); a failed sync is reported with its path and call.
#include "drivers/protocol/durable_io.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <mutex>
#include <set>

#include "tests/support/sim_harness.h"

namespace cloudrp::protocol {
namespace {

using cloudrp::testing::TempDir;
namespace fs = std::filesystem;

// Records every path synced; fails those under `fail_under` with EIO.
struct SyncSpy {
  std::mutex mu;
  std::vector<fs::path> synced;
  fs::path fail_under;
  SyncSpy() {
    inject_sync_failure_for_tests([this](const fs::path& p) {
      std::lock_guard lock(mu);
      synced.push_back(p);
      const std::string s = p.string(), f = fail_under.string();
      return !f.empty() && s.compare(0, f.size(), f) == 0 ? EIO : 0;
    });
  }
  ~SyncSpy() { inject_sync_failure_for_tests(nullptr); }
  bool saw(const fs::path& p) {
    std::lock_guard lock(mu);
    for (const auto& s : synced)
      if (fs::weakly_canonical(s) == fs::weakly_canonical(p)) return true;
    return false;
  }
};

TEST(DurableIo, ANewDirectoryIsSyncedWithEveryParentItWasMadeIn) {
  TempDir d;
  SyncSpy spy;
  const fs::path deep = d.path / "a" / "b" / "c";
  EXPECT_FALSE(create_directories_durably(deep));
  EXPECT_TRUE(fs::is_directory(deep));
  for (const fs::path& p : {d.path / "a" / "b" / "c", d.path / "a" / "b", d.path / "a", d.path})
    EXPECT_TRUE(spy.saw(p)) << p << " not synced";
  // Existing ones are left alone.
  spy.synced.clear();
  EXPECT_FALSE(create_directories_durably(deep));
  EXPECT_TRUE(spy.synced.empty());
}

TEST(DurableIo, AFailedSyncNamesThePathAndTheCall) {
  TempDir d;
  SyncSpy spy;
  spy.fail_under = d.path;
  const DurableFailure f = sync_directory(d.path);
  ASSERT_TRUE(f);
  EXPECT_EQ(f.err, EIO);
  EXPECT_EQ(f.message(), d.path.string() + ": fsync of the directory failed: Input/output error");
  const int fd = ::open((d.path / "x").c_str(), O_WRONLY | O_CREAT, 0644);
  const DurableFailure g = sync_file(fd, d.path / "x");
  ::close(fd);
  ASSERT_TRUE(g);
  EXPECT_EQ(g.message().find('\n'), std::string::npos);
  EXPECT_NE(g.message().find("fsync failed"), std::string::npos) << g.message();
  EXPECT_TRUE(create_directories_durably(d.path / "new"));  // its sync failed: reported
}

TEST(DurableIo, SyncsThatWorkReportNothing) {
  TempDir d;
  const int fd = ::open((d.path / "x").c_str(), O_WRONLY | O_CREAT, 0644);
  EXPECT_FALSE(sync_file(fd, d.path / "x"));
  EXPECT_FALSE(sync_file_data(fd, d.path / "x"));
  ::close(fd);
  EXPECT_FALSE(sync_directory(d.path));
  EXPECT_EQ(sync_directory(d.path / "missing").err, ENOENT);
}

}  // namespace
}  // namespace cloudrp::protocol
