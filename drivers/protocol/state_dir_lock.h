// state_dir_lock.h — one process at a time on a state directory (the controller's send
// state, the simulated machine's store).
//
// StateDirLock(dir, who) creates dir if needed (durably: fsync of each new directory and
// of its parent, durable_io.h), opens (creating) dir/cloudrp.lock and
// takes flock(LOCK_EX | LOCK_NB) on it, held until the object goes (or the process dies:
// the kernel drops the lock, so a crash never leaves the directory locked). The holder
// writes "PID WHO\n" into the file, for the message the next one gets. If another
// process holds it, the constructor throws StateDirBusy at once, without waiting, with
// the holder's pid:
//   "DIR is in use by process 4242 (cloudrp send part.cli): ..."
// The lock file stays when the lock is released (removing it would race with the next
// locker). It lives here because both machine/ and sim/ use it (conventions.md).
// Other failures (cannot create or open): std::runtime_error naming the path.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace cloudrp::protocol {

class StateDirBusy : public std::runtime_error {
 public:
  StateDirBusy(const std::string& message, pid_t holder)
      : std::runtime_error(message), holder_(holder) {}
  pid_t holder() const { return holder_; }  // 0 if the holder did not say yet

 private:
  pid_t holder_;
};

class StateDirLock {
 public:
  // who: what holds it, for the next one's message ("cloudrp send part.cli").
  StateDirLock(const std::filesystem::path& dir, const std::string& who);
  ~StateDirLock();
  StateDirLock(const StateDirLock&) = delete;
  StateDirLock& operator=(const StateDirLock&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace cloudrp::protocol
