// sim_machine.h — the simulated RP machine: the device side of docs/protocol.md.
//
// SimMachine implements protocol::RegisterDevice once; every server transport (Modbus
// TCP, Modbus RTU, serial line) and the in-process link call it. Its identity comes
// from a MachineProfile. A worker thread builds committed layers in scaled time
// (layer_time_ms each), in order, appending one line per layer to build-log.jsonl
// (synced outside the lock, so the build never holds up the link). A commit is
// acknowledged after one sync: its record and payload in the job's journal.
// All state lives in the state directory (machine_store.h): constructed on a directory
// a killed machine left, it comes back with what was built and committed; a job that
// was building comes back paused (a machine does not start moving by itself after a
// power cut), with pause cause `restart` (register 44); a job that was paused stays
// paused for the reason it had.
//
// The panel: panel_pause() and panel_resume() are the operator's buttons at the
// machine (`cloudrp sim` maps SIGUSR1 and SIGUSR2 to them). A panel pause holds the
// job with cause `panel`, which a controller must not release by itself.
//
// State machine (register 15):
//   idle/done/aborted --begin_job--> receiving --commit--> building --queue empty--> receiving
//   receiving/building --pause--> paused --resume--> building|receiving
//   building --machine error--> fault --clear_fault--> paused
//   any job state --abort--> aborted;  last layer built --> done
// Pause takes effect when the layer in progress is finished; abort at once.
//
// Thread-safe: one mutex over the state; the worker sleeps outside it.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "config/machine_profile.h"
#include "drivers/protocol/layer_payload.h"
#include "drivers/protocol/register_device.h"
#include "drivers/protocol/register_map.h"
#include "sim/machine_store.h"

namespace cloudrp::sim {

struct SimOptions {
  std::filesystem::path state_dir;   // required: where the machine keeps its state
  int layer_time_ms = 200;           // scaled build time of one layer
  std::uint16_t queue_capacity = 8;  // most layers committed ahead of the build
  std::int64_t error_at = -1;        // fault when about to build this layer (once)
  std::uint16_t error_code = 1;      // the MachineError raised then
  std::int64_t power_loss_at = -1;   // SIGKILL self after this many layers built
  std::int64_t power_loss_during = -1;  // SIGKILL self while building this layer (its start persisted)
  bool fault_injection = false;      // sets capability bit 14
  // Largest layer payload taken, words (status register max_layer_words); at most
  // protocol::kMaxLayerWords. A smaller one plays a machine with less memory.
  std::uint32_t max_layer_words = protocol::kMaxLayerWords;
  // false: no build thread; layers are built only by build_step() (fuzzing, tests that
  // need every step in order).
  bool build_thread = true;
  // Called (under the machine's lock) for every commit accepted (not for duplicates).
  std::function<void()> on_commit;
};

class SimMachine final : public protocol::RegisterDevice {
 public:
  // Loads the state directory. Throws std::runtime_error naming a file that cannot be
  // read or written.
  SimMachine(const config::MachineProfile& profile, SimOptions options);
  ~SimMachine() override;

  protocol::ReadReply read(std::uint64_t client, std::uint16_t address,
                           std::uint16_t count) override;
  protocol::DeviceException write(std::uint64_t client, std::uint16_t address,
                                  std::span<const std::uint16_t> values) override;
  void closed(std::uint64_t client) override;

  struct Snapshot {
    protocol::MachineState state;
    protocol::MachineError error;
    std::uint32_t completed;   // layers built in the job
    std::uint32_t committed;   // layers committed in the job
    std::uint64_t job_id;
    std::uint64_t owner;
    protocol::PauseCause pause_cause;  // none unless paused
  };
  Snapshot snapshot() const;

  // The operator's pause and resume buttons at the machine. Pause holds a receiving or
  // building job (cause panel, also over a job already paused for another reason);
  // resume releases a paused job (not a fault: that needs clear_fault). Each returns
  // what it did, for the operator: "paused at the panel", "nothing to pause (idle)".
  std::string panel_pause();
  std::string panel_resume();

  // Without the build thread (SimOptions::build_thread false): build the next committed
  // layer now, in the caller's thread, taking no scaled time; false if there was none to
  // build (not building, or the layer not committed yet).
  bool build_step();

  // Stop the worker (the destructor does it too).
  void stop();

 private:
  std::uint32_t max_words() const {
    return options_.max_layer_words > 0 && options_.max_layer_words < protocol::kMaxLayerWords
               ? options_.max_layer_words
               : protocol::kMaxLayerWords;
  }
  struct ClientResult {
    protocol::Result result = protocol::Result::ok;
    std::uint32_t detail = 0;
    std::uint16_t opcode = 0xFFFF;
  };
  struct Committed {
    std::uint32_t crc;
    std::int32_t z_nm;
  };

  using Outcome = std::pair<protocol::Result, std::uint32_t>;

  std::vector<std::uint16_t> image(std::uint64_t client) const;
  Outcome command(std::span<const std::uint16_t> w);
  Outcome begin_job(std::uint64_t owner, std::uint64_t id, std::uint32_t count);
  Outcome commit(std::uint64_t owner, std::uint32_t index, std::uint32_t words, std::uint32_t crc);
  Outcome chunk(std::span<const std::uint16_t> w);
  Outcome control(protocol::Opcode op, std::uint64_t owner);
  std::optional<Outcome> check_owner(std::uint64_t owner) const;
  bool job_active() const;
  Outcome check_layer(const protocol::LayerPayload& p) const;
  void save_job();
  void hold(protocol::PauseCause why);  // enter paused for this reason
  void enter_storage_fault(const std::exception& e);
  void worker();
  bool can_build() const;
  // Builds layer completed_ (the lock held on entry and on return; released for the disk
  // writes and, with take_time, the scaled build time).
  void build_layer(std::unique_lock<std::mutex>& lock, bool take_time);
  void restore();

  const config::MachineProfile profile_;
  const SimOptions options_;
  MachineStore store_;

  mutable std::mutex mu_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::uint64_t generation_ = 0;  // bumped by abort / new job: the worker drops its layer

  protocol::MachineState state_ = protocol::MachineState::idle;
  protocol::MachineError error_ = protocol::MachineError::none;
  protocol::PauseCause pause_cause_ = protocol::PauseCause::none;  // while paused
  std::optional<StoredJob> job_;  // its state/error/pause fields are kept in state_/error_/pause_cause_
  std::vector<Committed> committed_;  // per job index
  std::map<std::uint32_t, std::vector<std::uint16_t>> queue_;  // committed, not built
  std::uint32_t completed_ = 0;
  bool building_now_ = false;
  bool error_fired_ = false;

  std::uint32_t staged_index_ = protocol::kNone32;
  std::vector<std::uint16_t> staged_;

  std::map<std::uint64_t, ClientResult> results_;
  std::thread worker_;
};

}  // namespace cloudrp::sim
