#include "drivers/protocol/durable_io.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <vector>

namespace cloudrp::protocol {

namespace {

std::mutex g_inject_mu;
std::function<int(const std::filesystem::path&)> g_inject;

int injected(const std::filesystem::path& p) {
  std::lock_guard lock(g_inject_mu);
  return g_inject ? g_inject(p) : 0;
}

DurableFailure failed(int err, const std::filesystem::path& p, std::string call) {
  return {err, p, std::move(call)};
}

template <class Sync>
DurableFailure checked(int fd, const std::filesystem::path& p, const char* call, Sync sync) {
  if (const int e = injected(p)) return failed(e, p, call);
  while (sync(fd) != 0) {
    if (errno == EINTR) continue;
    return failed(errno, p, call);
  }
  return {};
}

}  // namespace

std::string DurableFailure::message() const {
  return fmt::format("{}: {} failed: {}", path.string(), call, std::strerror(err));
}

DurableFailure sync_file(int fd, const std::filesystem::path& file) {
  return checked(fd, file, "fsync", [](int f) { return ::fsync(f); });
}

DurableFailure sync_file_data(int fd, const std::filesystem::path& file) {
  return checked(fd, file, "fdatasync", [](int f) { return ::fdatasync(f); });
}

DurableFailure sync_directory(const std::filesystem::path& dir) {
  const std::filesystem::path d = dir.empty() ? std::filesystem::path(".") : dir;
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return failed(errno, d, "open of the directory");
  const DurableFailure f = checked(fd, d, "fsync of the directory", [](int x) { return ::fsync(x); });
  ::close(fd);
  return f;
}

DurableFailure create_directories_durably(const std::filesystem::path& dir) {
  if (dir.empty()) return {};
  // The missing tail of the path, outermost first.
  std::vector<std::filesystem::path> missing;
  std::error_code ec;
  std::filesystem::path start = std::filesystem::absolute(dir, ec).lexically_normal();
  if (start.filename().empty()) start = start.parent_path();  // "a/b/" is "a/b"
  for (std::filesystem::path p = start;
       !p.empty() && !std::filesystem::exists(p, ec); p = p.parent_path()) {
    missing.insert(missing.begin(), p);
    if (p == p.parent_path()) break;
  }
  for (const auto& p : missing) {
    if (::mkdir(p.c_str(), 0755) != 0 && errno != EEXIST) return failed(errno, p, "mkdir");
    if (auto f = sync_directory(p)) return f;
    if (auto f = sync_directory(p.parent_path())) return f;
  }
  if (!std::filesystem::is_directory(dir, ec)) return failed(ENOTDIR, dir, "mkdir");
  return {};
}

void inject_sync_failure_for_tests(std::function<int(const std::filesystem::path&)> f) {
  std::lock_guard lock(g_inject_mu);
  g_inject = std::move(f);
}

}  // namespace cloudrp::protocol
