// console_db.h — the console's SQLite database, STATE/console.sqlite: the machines seen,
// the jobs and every job's events (the history: who did what, when, and the outcome).
//
// Tables: machines(id, name, uri, profile, first_seen, last_seen); jobs (JobRecord's
// fields, plan and settings as JSON text); events(seq, job, machine, time, kind, who,
// text). WAL journal with synchronous=FULL: a change that returned survives a SIGKILL
// or a power cut. The schema is created when missing. Thread-safe (one mutex).
// Errors: std::runtime_error "STATE/console.sqlite: WHAT SQLite SAID".
#pragma once

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "console/job_record.h"

struct sqlite3;

namespace cloudrp::console {

struct MachineRow {
  std::string id, name, uri, profile, first_seen, last_seen;
};

struct EventRow {
  std::int64_t seq = 0;
  std::int64_t job = 0;        // 0: about a machine or the server
  std::string machine;
  std::string time;            // UTC
  std::string kind;            // "created", "started", "paused", "layer", "completed", ...
  std::string who;             // "operator NAME", "server", "runner"
  std::string text;            // one line
};

class ConsoleDb {
 public:
  explicit ConsoleDb(const std::filesystem::path& file);
  ~ConsoleDb();
  ConsoleDb(const ConsoleDb&) = delete;
  ConsoleDb& operator=(const ConsoleDb&) = delete;

  // Records the machine; keeps first_seen of a known one, sets last_seen.
  void machine_seen(const MachineRow& m);
  std::vector<MachineRow> machines();

  std::int64_t insert_job(const JobRecord& j);  // returns the new id
  void update_job(const JobRecord& j);
  std::vector<JobRecord> jobs();

  std::int64_t add_event(EventRow e);           // returns seq
  // A job's events (job > 0), or all (job 0), oldest first; the last `limit`.
  std::vector<EventRow> events(std::int64_t job, std::size_t limit = 1000);

 private:
  void exec(const char* sql);
  [[noreturn]] void fail(const std::string& what);

  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  std::mutex mu_;
};

}  // namespace cloudrp::console
