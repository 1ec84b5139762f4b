#include "drivers/protocol/register_map.h"

namespace cloudrp::protocol {

std::string_view to_string(MachineState s) {
  switch (s) {
    case MachineState::idle: return "idle";
    case MachineState::receiving: return "receiving";
    case MachineState::building: return "building";
    case MachineState::paused: return "paused";
    case MachineState::fault: return "fault";
    case MachineState::done: return "done";
    case MachineState::aborted: return "aborted";
  }
  return "unknown state";
}

std::string_view to_string(MachineError e) {
  switch (e) {
    case MachineError::none: return "no error";
    case MachineError::recoater_jam: return "recoater jam";
    case MachineError::laser_fault: return "laser fault";
    case MachineError::over_temperature: return "over temperature";
    case MachineError::storage_failure: return "storage failure";
  }
  return "unknown machine error";
}

std::string_view to_string(PauseCause c) {
  switch (c) {
    case PauseCause::none: return "not paused";
    case PauseCause::command: return "paused by a controller's pause command";
    case PauseCause::panel: return "paused at the machine's panel";
    case PauseCause::restart: return "paused by the machine's restart";
    case PauseCause::fault_cleared: return "paused after a cleared fault";
    case PauseCause::interrupted: return "interrupted during a layer by a power cut";
  }
  return "paused for an unknown reason";
}

std::string_view to_string(Result r) {
  switch (r) {
    case Result::ok: return "ok";
    case Result::duplicate: return "duplicate (already committed, not built twice)";
    case Result::resumed: return "resumed";
    case Result::not_owner: return "another controller owns the running job";
    case Result::no_job: return "no job open";
    case Result::job_running: return "another job of this owner is running";
    case Result::out_of_sequence: return "layer out of sequence";
    case Result::crc_mismatch: return "CRC mismatch";
    case Result::length_mismatch: return "length mismatch";
    case Result::conflict: return "layer already committed with another CRC";
    case Result::bad_payload: return "malformed layer payload";
    case Result::thickness: return "thickness not buildable";
    case Result::envelope: return "outside the build envelope";
    case Result::z_order: return "z not above the previous layer";
    case Result::wrong_state: return "not allowed in this state";
    case Result::beyond_job: return "index beyond the job's layer count";
    case Result::too_large: return "layer payload too large";
    case Result::bad_command: return "malformed command";
    case Result::queue_full: return "layer queue full";
    case Result::faulted: return "machine in fault";
    case Result::storage: return "machine storage failure";
    case Result::chunk_gap: return "chunk offset past the data held";
    case Result::vectors_outside: return "a hatch leaves the layer's loops";
  }
  return "unknown result";
}

std::string_view to_string(Opcode o) {
  switch (o) {
    case Opcode::chunk: return "chunk";
    case Opcode::begin_job: return "begin_job";
    case Opcode::commit_layer: return "commit_layer";
    case Opcode::pause: return "pause";
    case Opcode::resume: return "resume";
    case Opcode::abort: return "abort";
    case Opcode::clear_fault: return "clear_fault";
  }
  return "unknown opcode";
}

}  // namespace cloudrp::protocol
