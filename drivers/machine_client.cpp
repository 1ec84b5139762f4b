#include "drivers/machine_client.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "drivers/protocol/crc32.h"
#include "core/units.h"
#include "drivers/protocol/register_device.h"

namespace cloudrp::drivers {

using protocol::Opcode;
using protocol::Result;
namespace reg = protocol::reg;

namespace {

void sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

bool is_busy(const LinkError& e) {
  return e.code() == LinkErrc::exception &&
         e.device_code() == static_cast<int>(protocol::DeviceException::busy);
}
bool is_refusal(const LinkError& e) {
  return e.code() == LinkErrc::exception &&
         e.device_code() == static_cast<int>(protocol::DeviceException::device_failure);
}

MachineStatus decode_status(const std::vector<std::uint16_t>& w, std::uint16_t version) {
  // w holds registers 15..39, or 15..44 from a machine whose protocol has register 44.
  auto at = [&](std::uint16_t r) { return &w[r - reg::state]; };
  MachineStatus s;
  s.state = static_cast<MachineState>(*at(reg::state));
  s.layers_completed = protocol::get_u32(at(reg::layers_completed));
  s.error = static_cast<MachineError>(*at(reg::error_code));
  const std::uint32_t last = protocol::get_u32(at(reg::last_committed));
  s.has_committed = last != protocol::kNone32;
  s.last_committed = s.has_committed ? last : 0;
  s.last_crc = protocol::get_u32(at(reg::last_crc));
  s.job_id = protocol::get_u64(at(reg::job_id));
  // Since 1.2 the machine shows only the owner's fingerprint; a 1.0 or 1.1 machine shows
  // the token itself, of which the client keeps nothing but the fingerprint either.
  s.owner_fingerprint = protocol::has_owner_fingerprint(version)
                            ? protocol::get_u32(at(reg::owner_fingerprint))
                            : protocol::owner_fingerprint(protocol::get_u64(at(reg::owner_fingerprint)));
  s.layer_count = protocol::get_u32(at(reg::layer_count));
  const std::uint32_t b = protocol::get_u32(at(reg::building));
  s.is_building = b != protocol::kNone32;
  s.building = s.is_building ? b : 0;
  s.queue_depth = *at(reg::queue_depth);
  s.queue_capacity = *at(reg::queue_capacity);
  s.max_layer_words = protocol::get_u32(at(reg::max_layer_words));
  s.chunk_words = *at(reg::chunk_words);
  if (w.size() > reg::pause_cause - reg::state)
    s.pause_cause = static_cast<protocol::PauseCause>(*at(reg::pause_cause));
  if (w.size() > reg::jobs_begun + 1 - reg::state) {
    s.store_id = protocol::get_u64(at(reg::store_id));
    s.jobs_begun = protocol::get_u32(at(reg::jobs_begun));
  }
  return s;
}

}  // namespace

MachineClient::MachineClient(Link& link, ClientOptions options)
    : link_(link), options_(options) {}

std::vector<std::uint16_t> MachineClient::read(std::uint16_t address, std::uint16_t count) {
  int backoff = options_.busy_backoff_ms;
  for (int attempt = 0;; ++attempt) {
    try {
      return link_.read_registers(address, count);
    } catch (const LinkError& e) {
      if (!is_busy(e) || attempt >= options_.busy_retries) throw;
    }
    sleep_ms(backoff);
    backoff = std::min(backoff * 2, 200);
  }
}

MachineClient::Outcome MachineClient::write(std::uint16_t address,
                                            std::span<const std::uint16_t> words) {
  const std::uint16_t opcode =
      address == reg::chunk ? static_cast<std::uint16_t>(Opcode::chunk) : words[0];
  int backoff = options_.busy_backoff_ms;
  int busy = 0;
  // The result registers belong to the connection: if the link reconnected between the
  // write and the read-back, they do not answer this write. Writes are idempotent, so
  // write again.
  for (int round = 0; round < 4; ++round) {
    bool refused = false;
    try {
      link_.write_registers(address, words);
    } catch (const LinkError& e) {
      if (is_busy(e)) {
        if (++busy > options_.busy_retries) throw;
        sleep_ms(backoff);
        backoff = std::min(backoff * 2, 200);
        --round;
        continue;
      }
      if (!is_refusal(e)) throw;
      refused = true;
    }
    // Accepted chunks need no read-back: the only accepted result of a chunk is ok.
    if (!refused && opcode == static_cast<std::uint16_t>(Opcode::chunk)) return {};
    const auto r = read(reg::result_code, 4);
    if (r[3] != opcode) continue;
    Outcome o{static_cast<Result>(r[0]), protocol::get_u32(&r[1])};
    if (refused == protocol::accepted(o.result)) continue;  // not this write's answer
    return o;
  }
  throw LinkError(LinkErrc::io, fmt::format("{}: the result of {} could not be read back",
                                            link_.describe(),
                                            protocol::to_string(static_cast<Opcode>(opcode))));
}

MachineClient::Outcome MachineClient::command(Opcode op, std::span<const std::uint16_t> args) {
  std::vector<std::uint16_t> w;
  w.reserve(args.size() + 1);
  w.push_back(static_cast<std::uint16_t>(op));
  w.insert(w.end(), args.begin(), args.end());
  return write(reg::command, w);
}

void MachineClient::refuse(const std::string& what, const Outcome& o) {
  const std::uint32_t d = o.detail;
  std::string why{protocol::to_string(o.result)};
  std::string next = "check the job and the machine";
  MachineError me = MachineError::none;
  switch (o.result) {
    case Result::not_owner:
      next = "wait for the running job to end, or abort it from the controller that owns it";
      break;
    case Result::no_job: next = "begin the job first"; break;
    case Result::job_running: next = "abort the running job before starting another"; break;
    case Result::out_of_sequence:
      why += fmt::format(" (the machine expects layer {})", d);
      next = fmt::format("resend from layer {}", d);
      break;
    case Result::crc_mismatch:
      why += fmt::format(" (the machine holds CRC {:08x})", d);
      next = "the link corrupts data: check it and resend the layer";
      break;
    case Result::length_mismatch:
      why += fmt::format(" (the machine holds {} words)", d);
      next = "resend the layer";
      break;
    case Result::conflict:
      why += fmt::format(" (committed with CRC {:08x})", d);
      next = "the job changed since it was started: abort it and begin a new job";
      break;
    case Result::bad_payload: why += fmt::format(" (at word {})", d); break;
    case Result::thickness:
      why += fmt::format(" ({} mm)", units::nm_to_mm(static_cast<double>(d)));
      next = "re-slice within the machine's thickness range";
      break;
    case Result::envelope:
      why += fmt::format(" (z_top {} mm)", static_cast<std::int32_t>(d) / 1e6);
      next = "the part does not fit the build envelope";
      break;
    case Result::z_order: why += fmt::format(" (z_top {} mm)", static_cast<std::int32_t>(d) / 1e6); break;
    case Result::wrong_state:
      why += fmt::format(" (machine {})", protocol::to_string(static_cast<MachineState>(d)));
      break;
    case Result::beyond_job: why += fmt::format(" (the job has {} layers)", d); break;
    case Result::too_large: why += fmt::format(" (limit {} words)", d); break;
    case Result::queue_full: next = "wait for the machine to build and try again"; break;
    case Result::faulted:
      me = static_cast<MachineError>(d);
      why += fmt::format(" ({})", protocol::to_string(me));
      next = "clear the fault, then resume";
      break;
    case Result::storage:
      me = MachineError::storage_failure;
      next = "fix the machine's storage, clear the fault, then resume";
      break;
    default: break;
  }
  throw DeviceError(fmt::format("{}: {} refused: {}: {}", link_.describe(), what, why, next),
                    o.result, d, me);
}

MachineIdentity MachineClient::identify() {
  const auto w = read(reg::magic, reg::identity_count);
  MachineIdentity id;
  id.magic = w[reg::magic];
  id.version = w[reg::version];
  version_ = id.version;
  id.capabilities = w[reg::capabilities];
  id.min_thickness_um = protocol::get_u32(&w[reg::min_thickness_um]);
  id.max_thickness_um = protocol::get_u32(&w[reg::max_thickness_um]);
  id.step_um = protocol::get_u32(&w[reg::step_um]);
  id.envelope_um = {protocol::get_u32(&w[reg::envelope_x_um]),
                    protocol::get_u32(&w[reg::envelope_y_um]),
                    protocol::get_u32(&w[reg::envelope_z_um])};
  if (id.magic != protocol::kMagic || (id.version >> 8) != (protocol::kVersion >> 8))
    throw DeviceError(
        fmt::format("{}: not an RP machine of protocol {}.x (magic {:04x}, version {}.{}); "
                    "check the URI", link_.describe(), protocol::kVersion >> 8, id.magic,
                    id.version >> 8, id.version & 0xFF),
        Result::bad_command, id.magic);
  return id;
}

MachineStatus MachineClient::status() {
  if (!version_) version_ = read(reg::version, 1)[0];
  const std::uint16_t end = protocol::has_store_id(*version_)      ? reg::readable_end
                            : protocol::has_pause_cause(*version_) ? reg::pause_cause + 1
                                                                   : reg::result_code;
  return decode_status(read(reg::state, static_cast<std::uint16_t>(end - reg::state)), *version_);
}

JobStart MachineClient::begin_job(std::uint64_t job_id, std::uint64_t owner,
                                  std::uint32_t layer_count) {
  if (job_id == 0 || owner == 0 || layer_count == 0)
    throw std::invalid_argument("begin_job: job id, owner and layer count must be non-zero");
  std::uint16_t a[10];
  protocol::put_u64(&a[0], owner);
  protocol::put_u64(&a[4], job_id);
  protocol::put_u32(&a[8], layer_count);
  const Outcome o = command(Opcode::begin_job, a);
  if (!protocol::accepted(o.result))
    refuse(fmt::format("begin of job {:016x}", job_id), o);
  owner_ = owner;
  job_id_ = job_id;
  return {o.result == Result::resumed, status()};
}

SendResult MachineClient::send_layer(std::uint32_t index, const protocol::LayerPayload& payload) {
  if (owner_ == 0) throw std::logic_error("send_layer before begin_job");
  const std::vector<std::uint16_t> words = encode_payload(payload);
  SendResult sent;
  sent.crc = protocol::crc32_words(words);
  const std::string what = fmt::format("layer {}", index);

  std::vector<std::uint16_t> chunk(protocol::kMaxWriteCount);
  protocol::put_u64(&chunk[0], owner_);
  protocol::put_u32(&chunk[4], index);
  std::uint16_t commit[10];
  protocol::put_u64(&commit[0], owner_);
  protocol::put_u32(&commit[4], index);
  protocol::put_u32(&commit[6], static_cast<std::uint32_t>(words.size()));
  protocol::put_u32(&commit[8], sent.crc);

  const auto start = std::chrono::steady_clock::now();
  for (int attempt = 0;; ++attempt) {
    for (std::size_t off = 0; off < words.size(); off += protocol::kChunkData) {
      const std::size_t n = std::min<std::size_t>(protocol::kChunkData, words.size() - off);
      protocol::put_u32(&chunk[6], static_cast<std::uint32_t>(off));
      std::copy_n(words.begin() + static_cast<std::ptrdiff_t>(off), n, chunk.begin() + 8);
      const Outcome o = write(reg::chunk, std::span(chunk.data(), protocol::kChunkHeader + n));
      if (!protocol::accepted(o.result)) refuse(what + " chunk at word " + std::to_string(off), o);
      ++sent.chunks;
    }
    for (;;) {
      const Outcome o = command(Opcode::commit_layer, commit);
      if (protocol::accepted(o.result)) {
        sent.duplicate = o.result == Result::duplicate;
        // The acknowledgement: the machine reports it holds this index (and CRC).
        const auto ack = read(reg::last_committed, 4);
        const std::uint32_t last = protocol::get_u32(&ack[0]);
        if (last == protocol::kNone32 || last < index ||
            (last == index && protocol::get_u32(&ack[2]) != sent.crc))
          throw LinkError(LinkErrc::io,
                          fmt::format("{}: commit of layer {} accepted but not acknowledged "
                                      "(last committed {})", link_.describe(), index,
                                      last == protocol::kNone32 ? -1 : static_cast<long>(last)));
        return sent;
      }
      if (o.result != Result::queue_full) {
        if ((o.result == Result::crc_mismatch || o.result == Result::length_mismatch) &&
            attempt < options_.layer_resends)
          break;  // resend every chunk
        refuse("commit of " + what, o);
      }
      // Queue full: wait for room, then commit again (the chunks stay staged).
      const auto waited = std::chrono::duration_cast<std::chrono::milliseconds>(
          std::chrono::steady_clock::now() - start).count();
      if (waited > options_.queue_wait_ms) refuse("commit of " + what, o);
      const MachineStatus s = status();
      if (s.state == MachineState::fault)
        refuse("commit of " + what, {Result::faulted, static_cast<std::uint32_t>(s.error)});
      if (s.queue_depth >= s.queue_capacity) sleep_ms(options_.poll_ms);
    }
  }
}

void MachineClient::owner_command(Opcode op) {
  if (owner_ == 0) throw std::logic_error(fmt::format("{} before begin_job", protocol::to_string(op)));
  std::uint16_t a[4];
  protocol::put_u64(a, owner_);
  const Outcome o = command(op, a);
  if (!protocol::accepted(o.result)) refuse(std::string(protocol::to_string(op)), o);
}

void MachineClient::pause() { owner_command(Opcode::pause); }
void MachineClient::resume() { owner_command(Opcode::resume); }
void MachineClient::abort() { owner_command(Opcode::abort); }
void MachineClient::clear_fault() { owner_command(Opcode::clear_fault); }

MachineStatus MachineClient::wait_for(const std::function<bool(const MachineStatus&)>& done,
                                      int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    MachineStatus s = status();
    if (done(s)) return s;
    if (std::chrono::steady_clock::now() > deadline)
      throw LinkError(LinkErrc::timeout,
                      fmt::format("{}: waited {} ms, machine {} with {} layers built",
                                  link_.describe(), timeout_ms, protocol::to_string(s.state),
                                  s.layers_completed));
    sleep_ms(options_.poll_ms);
  }
}

MachineStatus MachineClient::wait_for_completed(std::uint32_t count, int timeout_ms) {
  return wait_for(
      [&](const MachineStatus& s) {
        if (s.layers_completed >= count) return true;
        if (s.state == MachineState::fault)
          refuse(fmt::format("building layer {}", s.layers_completed),
                 {Result::faulted, static_cast<std::uint32_t>(s.error)});
        if (s.state == MachineState::aborted || s.state == MachineState::idle ||
            (job_id_ != 0 && s.job_id != job_id_))
          refuse("waiting for layers",
                 {Result::wrong_state, static_cast<std::uint32_t>(s.state)});
        return false;
      },
      timeout_ms);
}

}  // namespace cloudrp::drivers
