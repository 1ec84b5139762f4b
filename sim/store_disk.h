// store_disk.h — the simulated machine's disk: every write, sync, rename, removal and
// truncation in its state directory goes through here, each checked (std::runtime_error:
// "FILE: CALL: strerror"), and here is the test seam that cuts the power.
//
// Power cut (`cloudrp sim --fault power-cut=N`, set_power_cut()): every write (one
// write_all), truncation, file sync and directory sync is a numbered point, counted from
// 1 over the whole process. Just before point N executes, the power goes:
//   - every file the store touched is cut back to the length it had at its last sync
//     (what was written since is lost; files are append-only or written once, so the
//     synced length is all that survives);
//   - the directory changes since that directory's last sync are undone, latest first: a
//     file created goes, a rename is taken back (the source name returns, and the old
//     file under the target name with what it held), a removed file comes back;
//   - the process dies by SIGKILL, under the lock every disk call takes, so no other
//     thread writes after the cut.
// Files the process found on disk count as synced as they were. `power-cut=count` cuts
// nothing: points() tells how many there were (the sim prints it when it stops), so a
// test can cut at every one of them in turn.
// Without a power-cut plan every call goes straight to the system, with no lock and no
// bookkeeping.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace cloudrp::sim::disk {

enum class PowerCut { off, count, cut };

// Once, before any store is opened (cloudrp sim does it from --fault). at: the point to
// cut before (1-based), with PowerCut::cut.
void set_power_cut(PowerCut mode, std::uint64_t at = 0);
std::uint64_t points();  // points passed so far (counted in count and cut mode)

// open(2) of `file` with flags/mode; a file it creates is a directory change. Throws.
int open_file(const std::filesystem::path& file, int flags, mode_t mode = 0644);
// mkostemp(3) on `tmpl` (ending in XXXXXX, replaced by the name made). Throws.
int make_temp(std::string& tmpl);
void close_file(int fd);

void write_all(int fd, const std::filesystem::path& file, const void* data, std::size_t n);
void sync(int fd, const std::filesystem::path& file);       // fsync
void sync_data(int fd, const std::filesystem::path& file);  // fdatasync
void sync_dir(const std::filesystem::path& dir);
void truncate(int fd, const std::filesystem::path& file, off_t length);
// By path (opens, truncates, syncs, closes): cutting a torn tail on load is on disk
// before anything goes after it.
void truncate_synced(const std::filesystem::path& file, off_t length);
void rename(const std::filesystem::path& from, const std::filesystem::path& to);
void remove(const std::filesystem::path& file);  // a missing file is not an error

}  // namespace cloudrp::sim::disk
