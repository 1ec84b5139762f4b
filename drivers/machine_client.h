// machine_client.h — the client side of the job protocol, written once above any Link.
//
// MachineClient speaks docs/protocol.md in registers through a Link it does not own
// (open_link() makes one from a URI). It is what machine/ uses to stream a job:
//
//   auto link = drivers::open_link(profile.connection, {profile.timeouts.response_ms,
//                                                      profile.timeouts.retries});
//   drivers::MachineClient m(*link);
//   MachineIdentity id = m.identify();            // check the job fits the machine
//   JobStart s = m.begin_job(job_id, owner, n);   // s.resumed: continue from s.status
//   for (i = s.status.next_index(); i < n; ++i) m.send_layer(i, payload[i]);
//   m.wait_for_completed(n, timeout_ms);
//
// Resends are safe everywhere: a Link may resend any request, and send_layer() of a
// layer the machine already holds (same index and CRC) is acknowledged as a duplicate
// and never built twice. Busy answers (Modbus exception 6) are retried with backoff;
// a full layer queue is waited out. After a link drop the same owner simply calls
// begin_job() again with the same job id: the machine answers "resumed" and status
// says where to continue.
//
// Errors: LinkError (transport, after the link's own retries), DeviceError (the
// machine refused: protocol::Result + detail, or a machine error). Not thread-safe:
// one MachineClient per thread.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "drivers/device_error.h"
#include "drivers/link.h"
#include "drivers/protocol/layer_payload.h"
#include "drivers/protocol/register_map.h"

namespace cloudrp::drivers {

using protocol::MachineError;
using protocol::MachineState;

// Registers 0..14: who the machine is. Lengths in µm as on the wire; _mm helpers.
struct MachineIdentity {
  std::uint16_t magic = 0;               // protocol::kMagic
  std::uint16_t version = 0;             // major << 8 | minor
  std::uint16_t capabilities = 0;        // protocol::cap bits
  std::uint32_t min_thickness_um = 0;    // thinnest layer
  std::uint32_t max_thickness_um = 0;    // thickest layer
  std::uint32_t step_um = 0;             // thickness granularity, 0: any
  std::array<std::uint32_t, 3> envelope_um{};  // build envelope x, y, z

  bool variable() const { return capabilities & protocol::cap::variable_thickness; }
  double min_thickness_mm() const { return min_thickness_um / 1000.0; }
  double max_thickness_mm() const { return max_thickness_um / 1000.0; }
  double step_mm() const { return step_um / 1000.0; }
  double envelope_mm(int axis) const { return envelope_um[static_cast<std::size_t>(axis)] / 1000.0; }
};

// Registers 15..39 (and 44 from a protocol 1.1 machine, 44..50 from 1.2): what the
// machine is doing.
struct MachineStatus {
  MachineState state = MachineState::idle;
  std::uint32_t layers_completed = 0;   // built in the current job: layers 0..n-1
  MachineError error = MachineError::none;
  bool has_committed = false;           // any layer committed in this job?
  std::uint32_t last_committed = 0;     // its index (valid if has_committed)
  std::uint32_t last_crc = 0;           // its CRC-32
  std::uint64_t job_id = 0;             // 0: no job
  // The job owner's fingerprint (protocol::owner_fingerprint of its token; 0: no job). The
  // token itself is never readable: owned_by() compares a token against it.
  std::uint32_t owner_fingerprint = 0;
  std::uint32_t layer_count = 0;        // layers in the job
  bool is_building = false;             // a layer is being built now
  std::uint32_t building = 0;           // its index (valid if is_building)
  std::uint16_t queue_depth = 0;        // committed, not yet built
  std::uint16_t queue_capacity = 0;     // most layers the machine holds ahead
  std::uint32_t max_layer_words = 0;    // payload size limit
  std::uint16_t chunk_words = 0;        // data words per chunk
  // Why the job is paused (register 44); none when not paused. nullopt: a protocol 1.0
  // machine, which does not say.
  std::optional<protocol::PauseCause> pause_cause;
  // The machine's state storage (registers 45..50, protocol 1.2): its id, and the jobs
  // begun on it. nullopt / 0 from an older machine.
  std::optional<std::uint64_t> store_id;
  std::uint32_t jobs_begun = 0;

  // True when the job's owner has this token (up to the fingerprint's 2^-32 chance of
  // another token sharing it; the machine still checks the whole token on every command).
  bool owned_by(std::uint64_t token) const {
    return token != 0 && owner_fingerprint == protocol::owner_fingerprint(token);
  }

  // The index the machine expects next (0 if nothing committed).
  std::uint32_t next_index() const { return has_committed ? last_committed + 1 : 0; }
};

struct JobStart {
  bool resumed = false;   // the machine already held this job for this owner
  MachineStatus status;   // status right after begin_job
};

struct SendResult {
  bool duplicate = false;  // the machine already held this layer: not built twice
  std::uint32_t crc = 0;   // CRC-32 of the payload as sent
  std::uint32_t chunks = 0;  // chunk writes made (0 for a duplicate found up front)
};

struct ClientOptions {
  int busy_retries = 40;        // retries of one request answered "busy" (exception 6)
  int busy_backoff_ms = 10;     // first wait after busy; doubles up to 200 ms
  int queue_wait_ms = 600000;   // longest wait for room in a full layer queue
  int poll_ms = 20;             // status polling interval while waiting
  int layer_resends = 2;        // whole-layer resends after a CRC/length mismatch
};

class MachineClient {
 public:
  explicit MachineClient(Link& link, ClientOptions options = {});

  // Registers 0..14. Throws DeviceError(bad_command) when the magic or major version
  // is not ours (not an RP machine of this protocol).
  MachineIdentity identify();
  // Registers 15..39, and 44 when the machine's protocol has it (its version is read
  // once per client, by identify() or the first status()).
  MachineStatus status();

  // Open (or re-attach to) a job. job_id and owner must be non-zero; the same owner
  // calling again with the same job id resumes it.
  JobStart begin_job(std::uint64_t job_id, std::uint64_t owner, std::uint32_t layer_count);
  // Chunked write of layer `index` + commit + acknowledgement. Idempotent: a layer the
  // machine already holds with the same CRC returns duplicate = true.
  SendResult send_layer(std::uint32_t index, const protocol::LayerPayload& payload);
  void pause();
  void resume();
  void abort();
  void clear_fault();  // fault -> paused; resume() continues

  // Poll until `done(status)` holds; throws LinkError(timeout) after timeout_ms.
  MachineStatus wait_for(const std::function<bool(const MachineStatus&)>& done, int timeout_ms);
  // Poll until layers_completed >= count. Throws DeviceError if the machine faults
  // or the job is aborted meanwhile, LinkError(timeout) after timeout_ms.
  MachineStatus wait_for_completed(std::uint32_t count, int timeout_ms);

  // The owner token used by the commands (set by begin_job). set_owner() adopts a job
  // without begin_job, e.g. to abort it after the controller restarted.
  std::uint64_t owner() const { return owner_; }
  void set_owner(std::uint64_t owner) { owner_ = owner; }
  Link& link() { return link_; }

 private:
  std::vector<std::uint16_t> read(std::uint16_t address, std::uint16_t count);
  // Write a command/chunk; returns the machine's Result (accepted ones) and detail,
  // throws DeviceError for refusals other than those in `tolerated`.
  struct Outcome {
    protocol::Result result = protocol::Result::ok;
    std::uint32_t detail = 0;
  };
  Outcome write(std::uint16_t address, std::span<const std::uint16_t> words);
  Outcome command(protocol::Opcode op, std::span<const std::uint16_t> args);
  void owner_command(protocol::Opcode op);
  [[noreturn]] void refuse(const std::string& what, const Outcome& o);

  Link& link_;
  ClientOptions options_;
  std::uint64_t owner_ = 0;
  std::uint64_t job_id_ = 0;
  std::optional<std::uint16_t> version_;  // the machine's protocol version, once read
};

}  // namespace cloudrp::drivers
