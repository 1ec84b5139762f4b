// One process at a time on a state directory: the second is refused at once with the
// holder's pid; the lock goes when its holder does, even when it dies without cleaning up.
#include "drivers/protocol/state_dir_lock.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

using namespace cloudrp::protocol;
namespace fs = std::filesystem;

namespace {
using cloudrp::test::TempDir;
}  // namespace

TEST(StateDirLock, ASecondHolderIsRefusedAtOnceNamingTheFirstsPid) {
  TempDir d("lock");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // holds the lock until killed; dies without any cleanup
    ::close(ready[0]);
    StateDirLock lock(d.path / "state", "holder test");
    const char c = 'x';
    if (::write(ready[1], &c, 1) != 1) ::_exit(2);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::close(ready[0]);
  try {
    StateDirLock second(d.path / "state", "second");
    ADD_FAILURE() << "the second lock was granted while the first is held";
  } catch (const StateDirBusy& e) {
    EXPECT_EQ(e.holder(), child);
    const std::string m = e.what();
    EXPECT_NE(m.find("in use by process " + std::to_string(child) + " (holder test)"), std::string::npos) << m;
    EXPECT_NE(m.find((d.path / "state").string()), std::string::npos) << m;
  }
  ::kill(child, SIGKILL);  // no destructor runs: the kernel releases the flock
  int st = 0;
  ::waitpid(child, &st, 0);
  EXPECT_NO_THROW(StateDirLock again(d.path / "state", "after"));
}

TEST(StateDirLock, TwoHoldersInOneProcessConflictToo) {
  // flock locks belong to the open file: a second SimMachine or send in one process (the
  // tests run many) is refused like one in another process.
  TempDir d("lock");
  StateDirLock first(d.path, "first");
  EXPECT_THROW(StateDirLock second(d.path, "second"), StateDirBusy);
}
