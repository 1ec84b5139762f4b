// register_map.h — the machine protocol's register map: the single source of truth
// that docs/protocol.md mirrors. Shared by the drivers (client side) and the simulated
// machine (device side).
//
// Everything is Modbus holding registers (16-bit words), read with function 03 and
// written with function 16 (or 06 for one word). 32-bit values take two registers and
// 64-bit values four, high word first. Addresses not listed are unmapped: reading or
// writing them gets Modbus exception 2 (illegal data address), as does writing a
// read-only register or reading a write-only one.
//
//   0x0000..0x0012  identity and state (the fixed part, for any Modbus client)   read
//   0x0013..0x0027  job status                                                  read
//   0x0028..0x002B  result of this connection's last command                    read
//   0x002C          why the job is paused (since 1.1)                            read
//   0x002D..0x0032  the state storage's id and the jobs begun on it (since 1.2)  read
//                   store_id: random, non-zero, chosen when the machine's state storage
//                   was made and kept with it (a machine whose state was wiped or replaced
//                   has another); jobs_begun: how many begin_job of a new job it made
//                   durable there. A begin_job the machine never made durable (it lost
//                   power first) leaves both as they were: that is how a controller that
//                   recorded them before its begin_job tells "never took it, built
//                   nothing" from "lost its state" (docs/sending.md).
// The owner token is never readable (since 1.2): registers 27..28 show its fingerprint
// (owner_fingerprint()), 29..30 read 0. Every command and chunk that changes a job must
// carry the token itself.
//   0x0080..0x008F  command block: one write = one command                      write
//   0x0100..0x017A  chunk window: one write = one chunk of a layer              write
//
// Every write is idempotent by design (docs/protocol.md, "Resends"), so any link may
// resend a request whose answer it did not get.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace cloudrp::protocol {

inline constexpr std::uint16_t kMagic = 0x5250;            // "RP"
inline constexpr std::uint16_t kVersion = 0x0103;          // major << 8 | minor: 1.3
inline constexpr std::uint32_t kNone32 = 0xFFFFFFFFu;      // "no layer" in index registers
inline constexpr std::uint16_t kMaxReadCount = 125;        // Modbus function 03 limit
inline constexpr std::uint16_t kMaxWriteCount = 123;       // Modbus function 16 limit
inline constexpr std::uint32_t kMaxLayerWords = 1u << 22;  // 8 MiB payload, ~1M vertices

namespace reg {
// --- identity and state (fixed part) -------------------------------------------------
inline constexpr std::uint16_t magic = 0;             // kMagic
inline constexpr std::uint16_t version = 1;           // kVersion
inline constexpr std::uint16_t capabilities = 2;      // Capability bits
inline constexpr std::uint16_t min_thickness_um = 3;  // u32
inline constexpr std::uint16_t max_thickness_um = 5;  // u32
inline constexpr std::uint16_t step_um = 7;           // u32, 0: any thickness in range
inline constexpr std::uint16_t envelope_x_um = 9;     // u32
inline constexpr std::uint16_t envelope_y_um = 11;    // u32
inline constexpr std::uint16_t envelope_z_um = 13;    // u32
inline constexpr std::uint16_t state = 15;            // MachineState
inline constexpr std::uint16_t layers_completed = 16; // u32, built in the current job
inline constexpr std::uint16_t error_code = 18;       // MachineError, 0 none
// --- job status -----------------------------------------------------------------------
inline constexpr std::uint16_t last_committed = 19;   // u32 index, kNone32 if none
inline constexpr std::uint16_t last_crc = 21;         // u32 CRC-32 of that layer
inline constexpr std::uint16_t job_id = 23;           // u64, 0 if no job
inline constexpr std::uint16_t owner_fingerprint = 27;  // u32 owner_fingerprint() of the job's
                                                        // token (1.0, 1.1: 27..30 held the token)
inline constexpr std::uint16_t reserved_29 = 29;      // 2 words, read as 0 (since 1.2)
inline constexpr std::uint16_t layer_count = 31;      // u32 layers in the job
inline constexpr std::uint16_t building = 33;         // u32 index being built, kNone32
inline constexpr std::uint16_t queue_depth = 35;      // committed, not yet built
inline constexpr std::uint16_t queue_capacity = 36;   // most layers committed ahead
inline constexpr std::uint16_t max_layer_words = 37;  // u32 payload size limit, words
inline constexpr std::uint16_t chunk_words = 39;      // data words per chunk write
// --- result of this connection's last command or chunk -------------------------------
inline constexpr std::uint16_t result_code = 40;      // Result
inline constexpr std::uint16_t result_detail = 41;    // u32, meaning per Result
inline constexpr std::uint16_t result_opcode = 43;    // Opcode it answers (0: a chunk)
// --- since 1.1 (a 1.0 machine answers exception 2: read only when version >= 0x0101) --
inline constexpr std::uint16_t pause_cause = 44;      // PauseCause while paused, else 0
// --- since 1.2 (a 1.1 machine answers exception 2: read only when version >= 0x0102) --
inline constexpr std::uint16_t store_id = 45;         // u64 the machine's state storage (below)
inline constexpr std::uint16_t jobs_begun = 49;       // u32 jobs begun on that storage
inline constexpr std::uint16_t readable_end = 51;     // one past the last readable
inline constexpr std::uint16_t identity_count = 19;   // the fixed part: 0..18
// --- write-only areas -----------------------------------------------------------------
inline constexpr std::uint16_t command = 0x0080;      // command block
inline constexpr std::uint16_t command_max = 16;      // longest command, words
inline constexpr std::uint16_t chunk = 0x0100;        // chunk window
}  // namespace reg

// Capability bits (register 2).
namespace cap {
inline constexpr std::uint16_t variable_thickness = 1u << 0;  // builds variable thickness
inline constexpr std::uint16_t job_protocol = 1u << 1;        // this document's job protocol
inline constexpr std::uint16_t pause_resume = 1u << 2;        // pause / resume commands
inline constexpr std::uint16_t persistent = 1u << 3;          // state survives power loss
inline constexpr std::uint16_t scan_vectors = 1u << 4;        // takes payload format 2 (hatches,
                                                              // exposure; since 1.3)
inline constexpr std::uint16_t simulated = 1u << 15;          // a simulator, not hardware
inline constexpr std::uint16_t fault_injection = 1u << 14;    // simulator with --fault
}  // namespace cap

// Register 15.
enum class MachineState : std::uint16_t {
  idle = 0,       // no job
  receiving = 1,  // job open, nothing left to build: waiting for the next layer
  building = 2,   // building committed layers
  paused = 3,     // job held (by command, or after a restart or a cleared fault)
  fault = 4,      // machine error (register 18); clear_fault -> paused
  done = 5,       // every layer of the job built
  aborted = 6,    // job aborted; a new job may begin
};

// Register 44 (protocol 1.1): why a paused job is held. The controller resumes by
// itself only after a restart; any other hold is the operator's to release.
enum class PauseCause : std::uint16_t {
  none = 0,           // not paused
  command = 1,        // a controller's pause command
  panel = 2,          // the operator, at the machine's panel
  restart = 3,        // the machine restarted (power loss) with layers left to build
  fault_cleared = 4,  // clear_fault: the fault is gone, the job waits to be resumed
  interrupted = 5,    // the machine restarted after losing power while building a layer:
                      // that layer (layers_completed) is half built; the operator decides
};

// Protocol versions that carry register 44.
inline bool has_pause_cause(std::uint16_t version) {
  return (version >> 8) > 1 || ((version >> 8) == 1 && (version & 0xFF) >= 1);
}

// Protocol versions whose registers 27..28 hold the owner's fingerprint, not its token
// (1.0 and 1.1 machines show the token itself in 27..30: a client fingerprints it).
inline bool has_owner_fingerprint(std::uint16_t version) {
  return (version >> 8) > 1 || ((version >> 8) == 1 && (version & 0xFF) >= 2);
}

// Protocol versions with registers 45..50 (store_id, jobs_begun).
inline bool has_store_id(std::uint16_t version) { return has_owner_fingerprint(version); }

// What the machine shows of an owner token (registers 27..28, since 1.2): the high 32 bits
// of a bijective 64-bit mix (MurmurHash3's fmix64) of it. Every fingerprint is shared by
// 2^32 tokens, so reading it does not tell the token; a controller compares it with the
// fingerprint of its own token to see whether the job is its own. 0 only when no job.
inline std::uint32_t owner_fingerprint(std::uint64_t token) {
  if (token == 0) return 0;
  std::uint64_t h = token;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  const auto fp = static_cast<std::uint32_t>(h >> 32);
  return fp == 0 ? 1u : fp;
}

// Register 18.
enum class MachineError : std::uint16_t {
  none = 0,
  recoater_jam = 1,      // the layer could not be spread
  laser_fault = 2,       // energy source failed during the layer
  over_temperature = 3,  // build chamber too hot
  storage_failure = 4,   // the machine could not persist its state
};

// Command opcodes (first word of the command block). Layout, words after the opcode:
//   begin_job    owner u64, job_id u64, layer_count u32      (11 words in all)
//   commit_layer owner u64, index u32, words u32, crc u32    (11)
//   pause / resume / abort / clear_fault   owner u64         (5)
enum class Opcode : std::uint16_t {
  chunk = 0,  // not a command: marks chunk writes in result_opcode
  begin_job = 1,
  commit_layer = 2,
  pause = 3,
  resume = 4,
  abort = 5,
  clear_fault = 6,
};
inline constexpr std::uint16_t kBeginJobWords = 11;
inline constexpr std::uint16_t kCommitWords = 11;
inline constexpr std::uint16_t kOwnerCommandWords = 5;

// Chunk write at reg::chunk: owner u64, index u32, offset u32 (words into the layer's
// payload), then 1..kChunkData payload words.
inline constexpr std::uint16_t kChunkHeader = 8;
inline constexpr std::uint16_t kChunkData = kMaxWriteCount - kChunkHeader;  // 115

// Result of a command or chunk (register 40). A rejected write is answered with Modbus
// exception 4 (device failure) and this register says why; result_detail carries the
// figure named in the comment. Accepted writes leave ok, duplicate or resumed.
enum class Result : std::uint16_t {
  ok = 0,
  duplicate = 1,        // that layer is already committed with that CRC: not built twice
  resumed = 2,          // begin_job for the job this owner already holds (detail: completed)
  not_owner = 10,       // another controller owns the running job
  no_job = 11,          // no job open
  job_running = 12,     // this owner has another job running (detail: none)
  out_of_sequence = 13, // detail: the index the machine expects next
  crc_mismatch = 14,    // detail: CRC-32 of the words the machine holds
  length_mismatch = 15, // detail: words the machine holds for that index
  conflict = 16,        // index committed earlier with another CRC (detail: that CRC)
  bad_payload = 17,     // detail: word offset where decoding failed
  thickness = 18,       // thickness outside what the machine builds (detail: nm)
  envelope = 19,        // layer outside the build envelope (detail: z_top nm)
  z_order = 20,         // z_top not above the previous layer's (detail: z_top nm)
  wrong_state = 21,     // not allowed in this state (detail: MachineState)
  beyond_job = 22,      // index >= layer_count (detail: layer_count)
  too_large = 23,       // payload over max_layer_words (detail: the limit)
  bad_command = 24,     // unknown opcode, wrong length or zero token/count
  queue_full = 25,      // queue at capacity, try again later (detail: capacity)
  faulted = 26,         // machine in fault (detail: MachineError)
  storage = 27,         // could not persist; the machine is now in fault
  chunk_gap = 28,       // chunk offset past the words held (detail: words held)
  vectors_outside = 29, // a hatch leaves the layer's loops (detail: its index; since 1.3)
};

std::string_view to_string(MachineState s);
std::string_view to_string(MachineError e);
std::string_view to_string(PauseCause c);
std::string_view to_string(Result r);
std::string_view to_string(Opcode o);

// True when the result means "accepted".
inline bool accepted(Result r) {
  return r == Result::ok || r == Result::duplicate || r == Result::resumed;
}

// --- word packing, high word first --------------------------------------------------
inline void put_u32(std::uint16_t* w, std::uint32_t v) {
  w[0] = static_cast<std::uint16_t>(v >> 16);
  w[1] = static_cast<std::uint16_t>(v);
}
inline void put_u64(std::uint16_t* w, std::uint64_t v) {
  put_u32(w, static_cast<std::uint32_t>(v >> 32));
  put_u32(w + 2, static_cast<std::uint32_t>(v));
}
inline std::uint32_t get_u32(const std::uint16_t* w) {
  return (std::uint32_t{w[0]} << 16) | w[1];
}
inline std::uint64_t get_u64(const std::uint16_t* w) {
  return (std::uint64_t{get_u32(w)} << 32) | get_u32(w + 2);
}

}  // namespace cloudrp::protocol
