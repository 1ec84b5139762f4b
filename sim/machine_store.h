// machine_store.h — the simulated machine's state on disk, so a SIGKILL (or a power
// cut) loses nothing it acknowledged and nothing is built twice after a restart, with
// one disk sync per acknowledged commit.
//
// In the state directory:
//   machine.json       snapshot of the job (id, owner, layer count, run, control state,
//                      error, pause cause), rewritten atomically (temporary file, fsync,
//                      rename, fsync of the directory) — only when the control state
//                      changes (begin, pause, resume, abort, fault, clear, done, restart);
//                      never per layer.
//   job-ID-RUN.journal the job's commits, append-only: a header, then per committed
//                      layer one record holding both the commit (index, CRC, words, z_nm)
//                      and its payload, written with one write(2) and made durable with
//                      one fdatasync before the commit is acknowledged. Created (atomically)
//                      when the job begins; the previous job's journal is removed then.
//   build-log.jsonl    one line per layer built {job, run, layer, z, thickness, loops,
//                      vertices, crc, z_nm, time}, and for a laser layer (payload format 2)
//                      its scan figures {hatches, vector_mm, jump_mm, energy_j_mm3, scan_s,
//                      coverage, raster_points, uncovered} (sim/vector_check.h), appended
//                      and fdatasynced; never rewritten
//                      except to cut a torn last line. It is the truth about what was built.
//   store-id           16 hex digits and a newline: this state storage's id (status
//                      registers 45..48), random, made (durably) when the directory is
//                      first used; a wiped or new directory gets a new one.
//   build-starts.jsonl one line per layer the machine starts building {job, run, layer,
//                      time}, appended and fdatasynced before the build begins: a start
//                      without its build-log line is a layer a power cut interrupted.
// On load the job comes from machine.json, what was committed from its journal, what
// was built from the build log; the layers committed but not built (and their payloads)
// are what the journal holds past the build log. A torn journal tail (a record cut short
// or failing its checksum: power cut mid-write, never acknowledged) and a torn build-log
// line are cut off. Lines of other jobs (or of an earlier run of the same job id) are
// ignored; the log keeps them all.
//
// The journal's bytes: commit_journal.h.
//
// Threads: append_build() and append_start() (one thread) may run while another thread
// calls the other methods (they have their own files); those others must not run
// concurrently with each other.
// Every write and sync goes through store_disk.h (checked; the power-cut test seam).
// Errors are std::runtime_error naming the file and what failed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/protocol/layer_payload.h"
#include "drivers/protocol/register_map.h"
#include "drivers/protocol/state_dir_lock.h"
#include "sim/commit_journal.h"
#include "sim/vector_check.h"

namespace cloudrp::sim {

struct StoredJob {
  std::uint64_t id = 0;
  std::uint64_t owner = 0;
  std::uint32_t layer_count = 0;
  std::uint32_t run = 0;  // counts jobs begun in this directory: tells apart two runs of one job id
  protocol::MachineState state = protocol::MachineState::receiving;
  protocol::MachineError error = protocol::MachineError::none;
  protocol::PauseCause pause_cause = protocol::PauseCause::none;  // when state is paused
};

struct BuildRecord {
  std::uint32_t layer = 0;
  double z_mm = 0, thickness_mm = 0;
  std::size_t loops = 0, vertices = 0;
  std::uint32_t crc = 0;
  std::int32_t z_nm = 0;
  // A laser layer's figures (sim/vector_check.h), logged with it (since protocol 1.3);
  // written, not read back (nothing resumes from them).
  std::optional<VectorFigures> scan;
};

struct LoadedState {
  std::optional<StoredJob> job;
  std::vector<CommitRecord> commits;  // of the job, in index order
  std::vector<BuildRecord> built;     // of the job, in layer order
  // Payloads of the committed layers not built: unbuilt[k] is commits[built.size() + k]'s.
  std::vector<std::vector<std::uint16_t>> unbuilt;
  // The highest layer of the job whose build was started (build-starts.jsonl), if any:
  // == built.size() means the machine stopped in the middle of building it.
  std::optional<std::uint32_t> started;
};

class MachineStore {
 public:
  // Creates the directory if needed and locks it (DIR/cloudrp.lock, state_dir_lock.h)
  // for the store's lifetime, before anything in it is read or written: a second
  // machine on the directory throws at once, naming the first one's pid. Throws if it
  // cannot be written, or if it holds the state of an older sim (commits.jsonl,
  // layers/), which this one would misread.
  explicit MachineStore(std::filesystem::path dir);
  ~MachineStore();
  MachineStore(const MachineStore&) = delete;
  MachineStore& operator=(const MachineStore&) = delete;

  LoadedState load();
  void save_job(const std::optional<StoredJob>& job);
  // A new, empty journal for this job (after save_job of it); earlier journals go.
  void begin_journal(const StoredJob& job);
  // The commit and its payload in one record: one write, one fdatasync. On failure the
  // record is taken back (truncated away), so the journal never holds a torn record
  // before a good one.
  void append_commit(const StoredJob& job, const CommitRecord& c,
                     const std::vector<std::uint16_t>& payload);
  void append_build(const StoredJob& job, const BuildRecord& b);
  // Layer `layer` is about to be built: one line, one fdatasync (build thread, like
  // append_build).
  void append_start(const StoredJob& job, std::uint32_t layer);

  const std::filesystem::path& dir() const { return dir_; }
  std::uint64_t store_id() const { return store_id_; }
  std::filesystem::path journal_path(const StoredJob& job) const;

 private:
  void open_journal(const StoredJob& job);
  void append_line(int& fd, const std::filesystem::path& file, const std::string& line);
  void atomic_write(const std::filesystem::path& file, const std::string& bytes);

  std::filesystem::path dir_;
  std::unique_ptr<protocol::StateDirLock> lock_;  // held for the store's lifetime
  std::uint64_t store_id_ = 0;
  int journal_fd_ = -1;
  std::uint64_t journal_job_ = 0;   // which job's journal journal_fd_ appends to
  std::uint32_t journal_run_ = 0;
  bool journal_torn_ = false;       // a failed append could not be taken back
  int log_fd_ = -1;
  int start_fd_ = -1;
};

}  // namespace cloudrp::sim
