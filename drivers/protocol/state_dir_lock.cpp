#include "drivers/protocol/state_dir_lock.h"

#include "drivers/protocol/durable_io.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>

namespace cloudrp::protocol {

namespace {

// What the holder wrote: "PID WHO\n"; empty if it has not written it yet.
std::string read_holder(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return {};
  std::string s(buf, static_cast<std::size_t>(n));
  const auto nl = s.find('\n');
  return nl == std::string::npos ? std::string() : s.substr(0, nl);
}

}  // namespace

StateDirLock::StateDirLock(const std::filesystem::path& dir, const std::string& who)
    : path_(dir / "cloudrp.lock") {
  // A new state directory, durably: its entry in its parent survives a power cut too.
  if (const DurableFailure f = create_directories_durably(dir))
    throw std::runtime_error(fmt::format("cannot create the state directory: {}", f.message()));
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0)
    throw std::runtime_error(fmt::format("{}: cannot open the lock file: {}", path_.string(), std::strerror(errno)));
  while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EINTR) continue;
    const int err = errno;
    if (err != EWOULDBLOCK) {
      ::close(fd_);
      throw std::runtime_error(fmt::format("{}: cannot lock: {}", path_.string(), std::strerror(err)));
    }
    // The holder writes its pid right after it locks: give it a moment to.
    std::string holder = read_holder(fd_);
    for (int i = 0; i < 50 && holder.empty(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      holder = read_holder(fd_);
    }
    ::close(fd_);
    fd_ = -1;
    pid_t pid = 0;
    try {
      pid = static_cast<pid_t>(std::stol(holder));
    } catch (const std::exception&) {
      pid = 0;
    }
    const auto sp = holder.find(' ');
    const std::string what = sp == std::string::npos ? std::string() : " (" + holder.substr(sp + 1) + ")";
    throw StateDirBusy(
        pid > 0 ? fmt::format("{} is in use by process {}{}: only one may use it at a time; wait "
                              "for it to finish or stop it", dir.string(), pid, what)
                : fmt::format("{} is in use by another process (its lock {} is held): only one "
                              "may use it at a time", dir.string(), path_.string()),
        pid);
  }
  const std::string line = fmt::format("{} {}\n", ::getpid(), who);
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error(fmt::format("{}: cannot write the lock file: {}", path_.string(), std::strerror(err)));
  }
}

StateDirLock::~StateDirLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace cloudrp::protocol
