// console_job.h — the console's own record of a job and of a machine while it runs
// (console_service.h's private state; only console_service*.cpp, job_slicing.cpp and
// machine_worker.cpp include it). Every field is guarded by ConsoleService's mutex but
// `request` (atomic: the runner's poll hook reads it) and the MachineSlot fields only its
// worker thread touches (status_link, last_status).
// Also the small file helpers those files share.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "console/build_eta.h"
#include "console/console_machine.h"
#include "console/job_record.h"
#include "drivers/link.h"
#include "machine/build_plan.h"
#include "core/atomic_file.h"

namespace cloudrp::console {

using Clock = std::chrono::steady_clock;

// What the operator asked of a running job; the runner's poll hook reads it.
enum class Request { none, pause, resume, abort };

struct Job {
  JobRecord rec;
  std::optional<machine::BuildPlan> plan;   // when planned and fits
  double slice_progress = 0.0;              // slicing: fraction done
  nlohmann::json slice_summary;             // slice_upload.h
  BuildEta eta;
  std::atomic<Request> request{Request::none};
  std::string request_who;                  // who asked it
  bool run_wanted = false;                  // the machine's worker should run it
  bool word = false;                        // that run has the operator's resume (continue
                                            // a hold, clear a fault)
  bool running = false;                     // a runner has it now
  bool held = false;                        // the machine holds it paused, runner waiting
  bool reconnecting = false;
  bool began = false;                       // the runner began it on the machine (a journal exists)
  bool cancel_slicing = false;
  std::size_t confirmed = 0;
  std::string note;                         // the runner's last notice
  std::string wire_id;                      // the job's id on the machine (job_id.h), 16 hex
};

struct MachineSlot {
  std::unique_ptr<ConsoleMachine> m;
  std::thread thread;
  std::string state = "unknown";   // the machine's own state (register 15) as last read
  std::string fault;               // its error, when in fault
  std::string reach;               // "" or why it could not be read
  nlohmann::json identity;         // what the machine itself reports (registers 0..14), once read
  std::unique_ptr<drivers::Link> status_link;
  Clock::time_point last_status{};
};

// The whole file ("" if it cannot be read).
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Written atomically (core/atomic_file.h), its directory made first.
inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  AtomicFile f(p, true);
  f.stream() << text;
  f.commit();
}

inline std::span<const std::uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace cloudrp::console
