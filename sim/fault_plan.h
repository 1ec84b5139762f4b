// fault_plan.h — faults the simulated machine injects on request (`cloudrp sim --fault`),
// so that tests can drive every recovery path of a controller.
//
// Each --fault is NAME=VALUE; repeatable, all may combine. Counters start at 1 and run
// over the whole process (all connections together):
//   drop-after=N[:MS]   when the Nth layer commit is accepted, drop the link before the
//                       reply: TCP closes that connection; RTU and serial go deaf for MS ms
//                       (default 1000). Once. Drives "commit executed, ack lost".
//   busy-every=N        every Nth request is answered "busy" (Modbus exception 6, or
//                       "!! N 6 busy") without being executed.
//   error-at=N[:CODE]   when layer N (0-based job index) is about to be built, the machine
//                       faults with error CODE (register 18; default 1, recoater jam). Once.
//   corrupt-every=N     every Nth reply is corrupted on the wire: RTU one bit (bad CRC),
//                       serial one character (bad checksum), TCP the transaction id.
//   stall-ms=M[@N]      delay replies by M ms: every reply, or only the Nth request's.
//   power-loss-at=N     die by SIGKILL right after the Nth layer built is logged, as a
//                       power cut would (restart on the same --state-dir to recover).
//   power-loss-during=N die by SIGKILL in the middle of building layer N (0-based index),
//                       once its start is on disk: the restarted machine holds the job
//                       "interrupted" (pause cause 5) and waits for the operator's word.
//   power-cut=N         cut the power just before the Nth write or sync of the state
//                       directory (store_disk.h): what was written since each file's
//                       last sync is lost, unsynced renames, creations and removals are
//                       undone, and the machine dies by SIGKILL.
//   power-cut=count     cut nothing; count those points and print how many there were
//                       when the sim stops ("power-cut points: N"), for a test that cuts
//                       at every one in turn.
// parse_fault_plan() throws std::invalid_argument naming the option and the value.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace cloudrp::sim {

struct FaultPlan {
  std::uint32_t drop_after = 0;     // 0: off
  int drop_ms = 1000;               // deaf time on RTU / serial
  std::uint32_t busy_every = 0;     // 0: off
  std::int64_t error_at = -1;       // layer index, -1: off
  std::uint16_t error_code = 1;     // protocol::MachineError
  std::uint32_t corrupt_every = 0;  // 0: off
  int stall_ms = 0;                 // 0: off
  std::uint32_t stall_at = 0;       // 0: every request
  std::int64_t power_loss_at = -1;  // layers built, -1: off
  std::int64_t power_loss_during = -1;  // layer index, -1: off
  std::uint64_t power_cut_at = 0;   // write/sync point to cut the power before, 0: off
  bool power_cut_count = false;     // count the write/sync points

  bool any() const;
  std::string describe() const;  // "busy-every=5 corrupt-every=7", "" if none
};

FaultPlan parse_fault_plan(const std::vector<std::string>& specs);

// The run-time side, shared by the transports (thread-safe).
class FaultInjector {
 public:
  explicit FaultInjector(FaultPlan plan = {}) : plan_(plan) {}
  const FaultPlan& plan() const { return plan_; }

  // A request arrived: sleeps for a stall if one is due; returns true if the request
  // must be answered busy instead of executed.
  bool on_request();
  // A reply is about to be sent: true if this one is to be corrupted.
  bool corrupt_reply();
  // The machine accepted a layer commit.
  void on_commit();
  // True once, right after the commit that triggers drop-after: the transport that
  // carried it drops the link instead of replying.
  bool take_drop();

  // What was injected so far: "busy=3 corrupt=2 stall=1 drop=1".
  std::string tally() const;

 private:
  FaultPlan plan_;
  std::atomic<std::uint64_t> requests_{0};
  std::atomic<std::uint64_t> replies_{0};
  std::atomic<std::uint64_t> commits_{0};
  std::atomic<bool> drop_due_{false};
  std::atomic<bool> dropped_{false};
  std::atomic<std::uint64_t> busy_{0}, corrupt_{0}, stall_{0};
};

}  // namespace cloudrp::sim
