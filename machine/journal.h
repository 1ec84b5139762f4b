// journal.h — the send journal: what the machine confirmed, on disk, crash-safe.
//
// One append-only file per job in the state dir (journal_path()), JSON lines:
//   {"journal":"cloudrp-send","version":2,"job_id":"<16 hex>","owner":"<16 hex>",
//    "layers":N,"job":"part.cli","profile":"p.yaml","machine":"NAME"}     header, first
//   {"intent":"begin","store":"<16 hex>","jobs_begun":R}
//                                   the controller is about to begin the job on the machine:
//                                   written (and fsync'd) before its first begin_job, so a
//                                   journal without it never told the machine anything.
//                                   store, jobs_begun (a protocol 1.2 machine): its state
//                                   storage's id and jobs begun there, read just before; a
//                                   machine that still shows both never made the begin
//                                   durable, so it built nothing of the job
//   {"confirmed":I}                 machine layer I was confirmed committed by the machine
//   {"end":"done"} | {"end":"aborted"}                   the job is over, either way
// Every record is written with one write(2) and fsync'd before the call returns, so a
// record that is in the journal was on disk before the controller acted on it. Every sync
// is checked (drivers/protocol/durable_io.h): the file's, and its directory's when the
// journal is created (a new state directory and its parent too); a failed one throws
// FormatError, which stops the run with its one-line message.
// Version 2 (written since): every record, the header too, carries "crc":"<8 hex>", the
// CRC-32 of the record's JSON without it (keys sorted, as nlohmann dumps them); a record
// whose CRC does not match was altered and counts as damaged (torn if it is the last).
// Version 1 journals (no CRCs) are still read.
//
// A crash can leave the last line torn (no newline, or unparsable bytes): reading drops
// it (torn_tail = true) and reopen() truncates it before appending. That is safe because
// the journal only ever lags the machine: the machine's own record of what it built is
// the ground truth, and the runner re-adds confirmations it finds on reconnect
// (docs/sending.md). A damaged line before the last is a FormatError.
//
// The journal is what lets a restarted controller (send --resume) know the job id and
// owner token to re-attach with.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cloudrp::machine {

struct JournalHeader {
  std::uint64_t job_id = 0;        // job_id.h
  std::uint64_t owner = 0;         // random token this controller owns the job with
  std::size_t layer_count = 0;     // planned layers
  std::string job_file;            // for messages
  std::string profile_file;
  std::string machine;
};

struct JournalState {
  enum class End { open, done, aborted };
  JournalHeader header;
  std::vector<bool> confirmed;     // size layer_count; confirmed[i]: the machine confirmed i
  std::size_t confirmed_count = 0;
  End end = End::open;
  bool begun = false;              // the intent record is there: begin_job may have reached the machine
  std::optional<std::uint64_t> intent_store;  // the machine's store id then (protocol 1.2)
  std::uint32_t intent_jobs_begun = 0;        // and the jobs begun on it then
  bool torn_tail = false;          // a torn last record was dropped
  bool sealed = false;             // version 2: every record carries its CRC

  // The first layer not confirmed (layer_count when all are).
  std::size_t next_unconfirmed() const;
};

// STATE_DIR/send-<job id>.journal
std::filesystem::path journal_path(const std::filesystem::path& state_dir, std::uint64_t job_id);

// Read a journal. Throws FormatError if it cannot be read or is damaged before its end.
JournalState read_journal(const std::filesystem::path& path);

class Journal {
 public:
  // Start a journal for a new job, replacing any file at `path` atomically (creates the
  // directory): the header goes to a temporary of a unique name made exclusively
  // (PATH.new-XXXXXX), fsync'd, renamed over PATH. Throws FormatError. The caller holds
  // the state directory's lock (drivers/protocol/state_dir_lock.h) for the whole send.
  static Journal create(const std::filesystem::path& path, const JournalHeader& header);
  // Open an existing journal to go on appending (drops a torn tail). Throws FormatError.
  static Journal reopen(const std::filesystem::path& path);

  Journal(Journal&& other) noexcept;
  Journal& operator=(Journal&& other) noexcept;
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  ~Journal();

  const JournalState& state() const { return state_; }
  const std::filesystem::path& path() const { return path_; }

  // Record that the machine confirmed layer `index` (no-op if already recorded).
  // Durable when it returns. Throws FormatError on a write error, std::out_of_range
  // for an index >= layer_count.
  void confirm(std::size_t index);
  // Record the intent to begin the job on the machine (no-op if recorded). Durable when it
  // returns; call it before the first command that changes the machine. Throws FormatError.
  // store, jobs_begun: the machine's (MachineStatus::store_id, jobs_begun) as read just
  // before, when it shows them (protocol 1.2).
  void note_begin(std::optional<std::uint64_t> store = std::nullopt, std::uint32_t jobs_begun = 0);
  void finish(JournalState::End end);  // done or aborted

 private:
  Journal(std::filesystem::path path, int fd, JournalState state);
  void append(const std::string& line);

  std::filesystem::path path_;
  int fd_ = -1;
  JournalState state_;
};

}  // namespace cloudrp::machine
