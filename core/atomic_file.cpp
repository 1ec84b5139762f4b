#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "core/format_error.h"

namespace cloudrp {

namespace {

std::string errno_text(int err) { return std::strerror(err); }

// A random 64-bit name part: a unique temp name without a shared counter.
std::string random_part() {
  static thread_local std::mt19937_64 rng{std::random_device{}() ^
                                          (static_cast<std::uint64_t>(::getpid()) << 32)};
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

// fsync, retried on EINTR; 0 or the errno.
int sync_fd(int fd) {
  while (::fsync(fd) != 0)
    if (errno != EINTR) return errno;
  return 0;
}

}  // namespace

AtomicFile::AtomicFile(const std::filesystem::path& path, bool binary) : path_(path) {
  // Made exclusively, so no other process's file, nor what a planted name points to, is
  // ever written; a taken name (a crash left it, or another writer) gets another one.
  for (int attempt = 0;; ++attempt) {
    std::string name = path_.string();
    name.push_back('.');
    name.append(std::to_string(::getpid()));
    name.push_back('.');
    name.append(random_part());
    name.append(".tmp");
    tmp_ = name;
    const int fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::close(fd);
      break;
    }
    if (errno != EEXIST || attempt >= 16)
      throw FormatError(path_, "cannot write: cannot create a temporary file: " + errno_text(errno));
  }
  // The file is ours now (created above); the stream only opens it.
  out_.open(tmp_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) {
    const int err = errno;
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    throw FormatError(path_, "cannot write: " + errno_text(err));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw FormatError(path_, "write failed (disk full?)");
  out_.close();
  if (out_.fail()) throw FormatError(path_, "write failed on close (disk full?)");
  const int fd = ::open(tmp_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FormatError(path_, "cannot reopen the temporary file to sync it: " + errno_text(errno));
  const int synced = sync_fd(fd);
  ::close(fd);
  if (synced != 0) throw FormatError(path_, "fsync of the temporary file failed: " + errno_text(synced));
  if (::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw FormatError(path_, "cannot rename temporary file into place: " + errno_text(errno));
  committed_ = true;  // in place: the destructor must not remove anything now
  const std::filesystem::path dir = path_.has_parent_path() ? path_.parent_path() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) throw FormatError(path_, "cannot open the directory to sync it: " + errno_text(errno));
  const int dsynced = sync_fd(dfd);
  ::close(dfd);
  if (dsynced != 0) throw FormatError(path_, "fsync of the directory failed: " + errno_text(dsynced));
}

}  // namespace cloudrp
