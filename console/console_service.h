// console_service.h — the console's core: machines, jobs, their queues and the job
// runner, behind the HTTP API (http_api.h) and independent of HTTP.
//
// Input: ServeOptions (profiles and where each machine is, the state directory, limits).
// The state directory holds: console.sqlite (console_db.h), uploads/ (upload_store.h),
// jobs/ID/ (the job's charts, slicing summary and its send journal, send/), machines/ID/
// (an embedded machine's own state), cloudrp.lock (one console per state directory).
// One worker thread per machine takes its jobs in order: a job that holds the machine
// (building, or paused there) first, then the queue's head; it runs machine::run_job —
// the code `cloudrp send` runs — with a journal per job, so a console killed mid-job
// and started again continues it from the journal and the machine's own record, nothing
// built twice (docs/console.md). Commands follow job_state.h; a wrong state is
// ApiError(409). Slicing runs on its own thread per cloud job. Every change is published
// on the EventHub and kept in the database. Thread-safe.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "console/console_db.h"
#include "console/console_machine.h"
#include "console/event_hub.h"
#include "console/job_state.h"
#include "console/upload_store.h"

namespace cloudrp::protocol {
class StateDirLock;
}

namespace cloudrp::console {

// An API answer that is not 200: status (400, 404, 409, ...) and one line.
class ApiError : public std::runtime_error {
 public:
  ApiError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

struct MachineSource {
  std::filesystem::path profile;
  std::string where = kInproc;   // "inproc", "profile" or a machine URI
};

struct ServeOptions {
  std::vector<MachineSource> machines;
  std::filesystem::path state_dir;
  int sim_layer_ms = 500;                       // embedded machines: build time per layer
  std::size_t max_upload_bytes = 256u << 20;    // larger uploads: 413
  int give_up_s = 120;                          // the runner's: machine unreachable this long
};

struct Job;
struct MachineSlot;

class ConsoleService {
 public:
  explicit ConsoleService(ServeOptions options);
  ~ConsoleService();
  ConsoleService(const ConsoleService&) = delete;
  ConsoleService& operator=(const ConsoleService&) = delete;

  void stop();  // ends the workers (a building job is left to be continued next start)

  nlohmann::json machines_json();
  nlohmann::json jobs_json();
  nlohmann::json job_json(std::int64_t id);      // with the plan and the events; 404
  nlohmann::json report_json(std::int64_t id);   // 404

  // A new job from an upload: 400 with the reader's one line if it does not parse.
  std::int64_t create_job(const std::string& file_name, const std::string& bytes,
                          const std::string& machine, const std::map<std::string, std::string>& fields,
                          const std::string& who);
  // start, pause, resume, cancel, dequeue; 404, 409. Returns the job.
  nlohmann::json command(std::int64_t id, Command c, const std::string& who);
  // Moves a queued job to `position` in its machine's queue (0: first); 404, 409.
  nlohmann::json move(std::int64_t id, std::size_t position, const std::string& who);

  std::string layer_svg(std::int64_t id, std::size_t k);           // planned layer k; 404
  std::string chart_svg(std::int64_t id, const std::string& name); // "error", "thickness"; 404

  EventHub& hub() { return hub_; }
  const ServeOptions& options() const { return options_; }

 private:
  std::shared_ptr<Job> find(std::int64_t id);
  MachineSlot* slot(const std::string& machine);
  nlohmann::json job_summary(const Job& j) const;   // mu_ held
  void save(Job& j);                                // mu_ held: db + publish
  void event(const Job& j, const std::string& kind, const std::string& who, const std::string& text);
  void set_state(Job& j, JobState s, const std::string& who, const std::string& text);  // mu_ held
  void plan_into(Job& j);                           // mu_ held
  void start_slicing(const std::shared_ptr<Job>& j);
  void slice(std::shared_ptr<Job> j);
  void recover();
  void worker(MachineSlot& m);
  std::shared_ptr<Job> next_for(MachineSlot& m);    // mu_ held
  void run(MachineSlot& m, const std::shared_ptr<Job>& j);
  void idle_status(MachineSlot& m);
  std::filesystem::path job_dir(std::int64_t id) const;

  ServeOptions options_;
  std::unique_ptr<protocol::StateDirLock> lock_;
  ConsoleDb db_;
  UploadStore uploads_;
  EventHub hub_;

  std::mutex mu_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::map<std::int64_t, std::shared_ptr<Job>> jobs_;
  std::vector<std::unique_ptr<MachineSlot>> machines_;
  std::vector<std::thread> slicers_;
};

}  // namespace cloudrp::console
