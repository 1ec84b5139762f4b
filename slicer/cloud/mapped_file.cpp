#include "slicer/cloud/mapped_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/format_error.h"

namespace cloudrp {

namespace {
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};
}  // namespace

MappedFile::MappedFile(const std::filesystem::path& path) {
  Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) throw FormatError(path, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0)
    throw FormatError(path, std::string("cannot stat: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw FormatError(path, "is a directory, not a cloud file");
  if (S_ISREG(st.st_mode)) {
    if (st.st_size == 0) return;
    map_size_ = static_cast<std::size_t>(st.st_size);
    void* m = ::mmap(nullptr, map_size_, PROT_READ, MAP_PRIVATE, f.fd, 0);
    if (m != MAP_FAILED) {
      map_ = m;
      ::madvise(map_, map_size_, MADV_SEQUENTIAL);
      view_ = std::string_view(static_cast<const char*>(map_), map_size_);
      return;
    }
    map_size_ = 0;
  }
  // Not mappable: read it all.
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(f.fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FormatError(path, std::string("read failed: ") + std::strerror(errno));
    }
    if (n == 0) break;
    copy_.append(buf, static_cast<std::size_t>(n));
  }
  view_ = copy_;
}

MappedFile::MappedFile(MappedFile&& o) noexcept
    : map_(o.map_), map_size_(o.map_size_), copy_(std::move(o.copy_)) {
  view_ = map_ ? o.view_ : std::string_view(copy_);
  o.map_ = nullptr;
  o.map_size_ = 0;
  o.view_ = {};
}

MappedFile::~MappedFile() {
  if (map_) ::munmap(map_, map_size_);
}

}  // namespace cloudrp
