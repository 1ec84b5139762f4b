// atomic_file.h — write a file completely or not at all, durably.
//
// AtomicFile writes to a temporary "<path>.<pid>.<random>.tmp" in the same directory,
// created exclusively (O_CREAT | O_EXCL, mode 0644; a name that exists already, even a
// dangling symlink, is never written through: another random name is tried), and on
// commit() flushes it, fsyncs it, renames it over <path> and fsyncs the directory, so
// that after a power cut <path> is either the old file or the whole new one. Every step is
// checked: a failure throws FormatError naming <path> and the call, and the temporary goes.
// If commit() is never reached (an exception, a bad input found half-way), the destructor
// removes the temporary: no half-written output is left.
//
//   AtomicFile out(path);            // throws FormatError if the directory is not writable
//   out.stream() << ...;
//   out.commit();                    // flush, fsync, rename, fsync dir; throws FormatError
#pragma once

#include <filesystem>
#include <fstream>

namespace cloudrp {

class AtomicFile {
 public:
  explicit AtomicFile(const std::filesystem::path& path, bool binary = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  void commit();

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& temporary() const { return tmp_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace cloudrp
