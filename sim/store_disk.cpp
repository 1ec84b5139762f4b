#include "sim/store_disk.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <vector>

#include "drivers/protocol/durable_io.h"

namespace cloudrp::sim::disk {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& call, int err) {
  throw std::runtime_error(fmt::format("{}: {}: {}", file.string(), call, std::strerror(err)));
}

std::atomic<int> g_mode{static_cast<int>(PowerCut::off)};
std::atomic<std::uint64_t> g_at{0};
std::atomic<std::uint64_t> g_points{0};

PowerCut mode() { return static_cast<PowerCut>(g_mode.load()); }

// --- the bookkeeping of cut mode (under g_mu) -----------------------------------------
std::mutex g_mu;

struct DirChange {
  enum class Kind { created, renamed, removed } kind;
  fs::path dir;
  fs::path path;                      // created / removed: the file; renamed: the target
  fs::path from;                      // renamed: the source name
  std::optional<std::string> before;  // renamed: the target's old bytes; removed: its bytes
};

std::map<std::string, off_t> g_synced;  // file -> length at its last sync
std::vector<DirChange> g_changes;       // since each directory's last sync

std::string key(const fs::path& p) { return p.lexically_normal().string(); }

off_t size_of(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? st.st_size : -1;
}

std::optional<std::string> read_synced(const fs::path& p) {
  const off_t n = size_of(p);
  if (n < 0) return std::nullopt;
  const auto it = g_synced.find(key(p));
  const off_t keep = it == g_synced.end() ? n : std::min(n, it->second);
  std::string bytes(static_cast<std::size_t>(keep), '\0');
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t r = ::pread(fd, bytes.data() + got, bytes.size() - got, static_cast<off_t>(got));
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  ::close(fd);
  bytes.resize(got);
  return bytes;
}

void write_back(const fs::path& p, const std::string& bytes) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w <= 0) break;
    done += static_cast<std::size_t>(w);
  }
  ::close(fd);
}

// A file first seen: what is on disk counts as synced.
void track(const fs::path& p) {
  const std::string k = key(p);
  if (!g_synced.count(k)) g_synced[k] = std::max<off_t>(0, size_of(p));
}

[[noreturn]] void cut_power(std::uint64_t point) {
  std::size_t dropped = 0, files = 0;
  for (const auto& [file, synced] : g_synced) {
    const off_t now = size_of(file);
    if (now > synced) {
      dropped += static_cast<std::size_t>(now - synced);
      ++files;
      if (::truncate(file.c_str(), synced) != 0) std::perror(file.c_str());
    }
  }
  const std::size_t undone = g_changes.size();
  for (auto it = g_changes.rbegin(); it != g_changes.rend(); ++it) {
    switch (it->kind) {
      case DirChange::Kind::created: ::unlink(it->path.c_str()); break;
      case DirChange::Kind::renamed:
        ::rename(it->path.c_str(), it->from.c_str());
        if (it->before) write_back(it->path, *it->before);
        break;
      case DirChange::Kind::removed:
        if (it->before) write_back(it->path, *it->before);
        break;
    }
  }
  std::fprintf(stderr,
               "cloudrp sim: power-cut=%llu: the power goes before write/sync point %llu: %zu "
               "unsynced bytes in %zu files lost, %zu unsynced directory changes undone\n",
               static_cast<unsigned long long>(g_at.load()), static_cast<unsigned long long>(point),
               dropped, files, undone);
  std::fflush(stderr);
  ::kill(::getpid(), SIGKILL);
  std::abort();  // not reached
}

// A write or sync point: counted; in cut mode, the power may go before it.
void point() {
  const std::uint64_t n = ++g_points;
  if (mode() == PowerCut::cut && n == g_at.load()) cut_power(n);
}

// The lock of cut mode (no lock otherwise).
struct Guard {
  std::unique_lock<std::mutex> lock;
  Guard() {
    if (mode() == PowerCut::cut) lock = std::unique_lock(g_mu);
  }
  bool tracking() const { return lock.owns_lock(); }
};

void note_change(DirChange c) { g_changes.push_back(std::move(c)); }

}  // namespace

void set_power_cut(PowerCut m, std::uint64_t at) {
  g_at = at;
  g_mode = static_cast<int>(m);
}

std::uint64_t points() { return g_points.load(); }

int open_file(const fs::path& file, int flags, mode_t mode_bits) {
  Guard g;
  const bool existed = g.tracking() && size_of(file) >= 0;
  const int fd = ::open(file.c_str(), flags | O_CLOEXEC, mode_bits);
  if (fd < 0) fail(file, "open", errno);
  if (g.tracking()) {
    if (!existed && (flags & O_CREAT)) {
      g_synced[key(file)] = 0;
      note_change({DirChange::Kind::created, file.parent_path(), file, {}, std::nullopt});
    } else {
      track(file);
    }
  }
  return fd;
}

int make_temp(std::string& tmpl) {
  Guard g;
  const int fd = ::mkostemp(tmpl.data(), O_CLOEXEC);
  if (fd < 0) fail(tmpl, "mkostemp", errno);
  if (g.tracking()) {
    const fs::path p = tmpl;
    g_synced[key(p)] = 0;
    note_change({DirChange::Kind::created, p.parent_path(), p, {}, std::nullopt});
  }
  return fd;
}

void close_file(int fd) {
  if (fd >= 0) ::close(fd);
}

void write_all(int fd, const fs::path& file, const void* data, std::size_t n) {
  Guard g;
  point();
  if (g.tracking()) track(file);
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail(file, "write", errno);
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

void sync(int fd, const fs::path& file) {
  Guard g;
  point();
  if (const auto f = protocol::sync_file(fd, file)) throw std::runtime_error(f.message());
  if (g.tracking()) g_synced[key(file)] = std::max<off_t>(0, size_of(file));
}

void sync_data(int fd, const fs::path& file) {
  Guard g;
  point();
  if (const auto f = protocol::sync_file_data(fd, file)) throw std::runtime_error(f.message());
  if (g.tracking()) g_synced[key(file)] = std::max<off_t>(0, size_of(file));
}

void sync_dir(const fs::path& dir) {
  Guard g;
  point();
  if (const auto f = protocol::sync_directory(dir)) throw std::runtime_error(f.message());
  if (g.tracking()) {
    const std::string k = key(dir);
    std::erase_if(g_changes, [&](const DirChange& c) { return key(c.dir) == k; });
  }
}

void truncate(int fd, const fs::path& file, off_t length) {
  Guard g;
  point();
  if (g.tracking()) track(file);
  if (::ftruncate(fd, length) != 0) fail(file, "ftruncate", errno);
  if (g.tracking()) {
    off_t& s = g_synced[key(file)];
    s = std::min(s, length);
  }
}

void truncate_synced(const fs::path& file, off_t length) {
  const int fd = open_file(file, O_WRONLY);
  try {
    truncate(fd, file, length);
    sync(fd, file);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

void rename(const fs::path& from, const fs::path& to) {
  Guard g;
  std::optional<std::string> before;
  if (g.tracking()) before = read_synced(to);
  if (::rename(from.c_str(), to.c_str()) != 0) fail(to, "rename", errno);
  if (g.tracking()) {
    const auto it = g_synced.find(key(from));
    const off_t synced = it == g_synced.end() ? size_of(to) : it->second;
    if (it != g_synced.end()) g_synced.erase(it);
    g_synced[key(to)] = synced;
    note_change({DirChange::Kind::renamed, to.parent_path(), to, from, std::move(before)});
  }
}

void remove(const fs::path& file) {
  Guard g;
  std::optional<std::string> before;
  if (g.tracking()) before = read_synced(file);
  if (::unlink(file.c_str()) != 0) {
    if (errno == ENOENT) return;
    fail(file, "unlink", errno);
  }
  if (g.tracking()) {
    g_synced.erase(key(file));
    note_change({DirChange::Kind::removed, file.parent_path(), file, {}, std::move(before)});
  }
}

}  // namespace cloudrp::sim::disk
