// durable_io.h — what makes a write survive a power cut, checked: fsync of a file, fsync of
// a directory (a new name, a rename or a removal is on disk only once its directory is
// synced), and creating a directory so that its own entry, in its parent, is on disk too.
//
// Each call returns a DurableFailure: empty on success, else the errno, the path and the
// call that failed; message() is the one line a caller puts in its error:
//   "/var/lib/cloudrp/state: fsync of the directory failed: Input/output error"
// Used by both the controller (machine/journal.cpp, the state directory lock) and the
// simulated machine (sim/store_disk.cpp), hence here (conventions.md).
//
// Test seam: inject_sync_failure_for_tests(f) makes every sync whose path f maps to a
// non-zero errno fail with it (nullptr: none), so tests can prove a failed sync stops the
// run; process-wide, not for production use.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace cloudrp::protocol {

struct DurableFailure {
  int err = 0;                  // errno; 0: it worked
  std::filesystem::path path;   // the file or directory
  std::string call;             // "fsync", "fdatasync", "fsync of the directory", "mkdir"

  explicit operator bool() const { return err != 0; }
  std::string message() const;  // "PATH: CALL failed: strerror(err)"
};

DurableFailure sync_file(int fd, const std::filesystem::path& file);       // fsync(2)
DurableFailure sync_file_data(int fd, const std::filesystem::path& file);  // fdatasync(2)
DurableFailure sync_directory(const std::filesystem::path& dir);           // open O_DIRECTORY + fsync
// mkdir -p, and for every directory it creates, fsync of that directory and of its parent,
// so the whole new path survives a power cut. Existing directories are left as they are.
DurableFailure create_directories_durably(const std::filesystem::path& dir);

void inject_sync_failure_for_tests(std::function<int(const std::filesystem::path&)> f);

}  // namespace cloudrp::protocol
