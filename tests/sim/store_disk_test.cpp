// The sim store's disk (sim/store_disk.h): the power-cut seam, in a child process that it
// kills: what was written since a file's last sync is gone, a rename whose directory was
// not synced is taken back (the old file returns under its name), a file created without a
// directory sync goes, and what was synced stays. Count mode only counts.
#include "sim/store_disk.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>

#include "tests/support/sim_harness.h"

namespace cloudrp::sim {
namespace {

using namespace cloudrp::testing;

void put(const fs::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
}

// Runs body in a child with the power cut before point `at`; returns how the child ended
// (128 + signal, or its exit code).
int in_child(std::uint64_t at, const std::function<void()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    disk::set_power_cut(disk::PowerCut::cut, at);
    try {
      body();
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFSIGNALED(st) ? 128 + WTERMSIG(st) : WEXITSTATUS(st);
}

TEST(StoreDisk, APowerCutLosesWhatWasNotSyncedAndNothingElse) {
  TempDir d;
  const fs::path log = d.path / "log", snap = d.path / "snap", fresh = d.path / "fresh";
  put(snap, "old snapshot");  // on disk before: counts as synced
  const int how = in_child(6, [&] {
    const int fd = disk::open_file(log, O_WRONLY | O_CREAT | O_APPEND);
    disk::sync_dir(d.path);                 // 1: the log's name is on disk
    disk::write_all(fd, log, "synced\n", 7);  // 2
    disk::sync_data(fd, log);                 // 3
    disk::write_all(fd, log, "lost\n", 5);    // 4: never synced
    std::string tmp = (d.path / "snap.tmp-XXXXXX").string();
    const int t = disk::make_temp(tmp);
    disk::write_all(t, tmp, "new snapshot", 12);  // 5
    disk::sync(t, tmp);                           // 6: the power goes before it
    disk::rename(tmp, snap);
    const int f = disk::open_file(fresh, O_WRONLY | O_CREAT);
    disk::close_file(f);
  });
  EXPECT_EQ(how, 128 + SIGKILL);
  EXPECT_EQ(read_text(log), "synced\n");
  EXPECT_EQ(read_text(snap), "old snapshot");
  EXPECT_FALSE(fs::exists(fresh));
  for (const auto& e : fs::directory_iterator(d.path))  // the temporary's name was never synced
    EXPECT_EQ(e.path().filename().string().find("snap.tmp-"), std::string::npos) << e.path();
}

TEST(StoreDisk, ARenameIsTakenBackUntilItsDirectoryIsSynced) {
  TempDir d;
  const fs::path snap = d.path / "snap";
  put(snap, "old");
  const int how = in_child(4, [&] {
    std::string tmp = (d.path / "snap.tmp-XXXXXX").string();
    const int t = disk::make_temp(tmp);
    disk::write_all(t, tmp, "new", 3);  // 1
    disk::sync(t, tmp);                 // 2
    disk::close_file(t);
    disk::rename(tmp, snap);
    const int u = disk::open_file(d.path / "other", O_WRONLY | O_CREAT);
    disk::write_all(u, d.path / "other", "x", 1);  // 3
    disk::sync_data(u, d.path / "other");          // 4: cut before it, before any directory sync
  });
  EXPECT_EQ(how, 128 + SIGKILL);
  EXPECT_EQ(read_text(snap), "old");
  EXPECT_FALSE(fs::exists(d.path / "other"));

  const int synced = in_child(3, [&] {
    std::string tmp = (d.path / "snap.tmp-XXXXXX").string();
    const int t = disk::make_temp(tmp);
    disk::write_all(t, tmp, "new", 3);  // 1
    disk::sync(t, tmp);                 // 2
    disk::close_file(t);
    disk::rename(tmp, snap);
    disk::sync_dir(d.path);           // 3: cut before it
  });
  EXPECT_EQ(synced, 128 + SIGKILL);
  EXPECT_EQ(read_text(snap), "old");
  const int done = in_child(4, [&] {
    std::string tmp = (d.path / "snap.tmp-XXXXXX").string();
    const int t = disk::make_temp(tmp);
    disk::write_all(t, tmp, "new", 3);  // 1
    disk::sync(t, tmp);                 // 2
    disk::close_file(t);
    disk::rename(tmp, snap);
    disk::sync_dir(d.path);           // 3
    disk::remove(snap);                 // not synced: comes back
    disk::sync_dir(d.path / "nowhere");      // 4: cut before it
  });
  EXPECT_EQ(done, 128 + SIGKILL);
  EXPECT_EQ(read_text(snap), "new");
}

TEST(StoreDisk, CountModeCountsEveryWriteAndSync) {
  TempDir d;
  const pid_t pid = ::fork();
  if (pid == 0) {
    disk::set_power_cut(disk::PowerCut::count);
    const fs::path f = d.path / "f";
    const int fd = disk::open_file(f, O_WRONLY | O_CREAT | O_APPEND);
    disk::write_all(fd, f, "a", 1);
    disk::sync_data(fd, f);
    disk::truncate(fd, f, 0);
    disk::sync(fd, f);
    disk::sync_dir(d.path);
    ::_exit(disk::points() == 5 ? 0 : 1);
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
}

}  // namespace
}  // namespace cloudrp::sim
