// fuzz_sim_commands — the simulated machine's command state machine (sim::SimMachine):
// jobs begun, layers sent in chunks and committed (valid ones, and ones the input
// spoils), pause, resume, abort, clear_fault with the owner's or another token, raw
// command and chunk writes, the panel's buttons, layers built one at a time, and
// restarts on the same state directory (the machine switched off and on).
// Properties, after every step:
//   - no register shows the job owner's token; registers 27..28 show its fingerprint;
//   - a write carrying another token than the active job's changes nothing;
//   - layers built <= layers committed <= the job's layer count;
//   - a restart keeps the job, its commits and its built layers;
// and at the end, the build log holds each layer of the current job run once, in order.
// Nothing may crash, and the machine must always come back from its own state directory.
#include <fmt/format.h>
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "drivers/protocol/crc32.h"
#include "fuzz/fuzz_rig.h"
#include "sim/sim_machine.h"

namespace {

using namespace cloudrp;
using protocol::MachineState;
using protocol::Opcode;
namespace reg = protocol::reg;

constexpr std::uint64_t kTokens[3] = {0x1111222233334444ull, 0x5555666677778888ull, 0x1111222233334445ull};

bool active(MachineState s) {
  return s != MachineState::idle && s != MachineState::done && s != MachineState::aborted;
}

struct Rig {
  std::filesystem::path dir;
  sim::SimOptions opts;
  std::unique_ptr<sim::SimMachine> m;
  void start() { m = std::make_unique<sim::SimMachine>(fuzzing::sim_variable(), opts); }
};

std::vector<std::uint16_t> owner_words(Opcode op, std::uint64_t token) {
  std::vector<std::uint16_t> w{static_cast<std::uint16_t>(op), 0, 0, 0, 0};
  protocol::put_u64(&w[1], token);
  return w;
}

// The build log's lines of this job run, as layer numbers.
std::vector<std::uint32_t> logged(const std::filesystem::path& file, std::uint64_t job, std::uint32_t run) {
  std::ifstream in(file);
  std::vector<std::uint32_t> out;
  std::string line;
  const std::string id = fmt::format("{:016x}", job);
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j.at("job") == id && j.at("run") == run) out.push_back(j.at("layer").get<std::uint32_t>());
  }
  return out;
}

std::vector<std::uint16_t> words_of(FuzzedDataProvider& in, std::size_t n) {
  std::vector<std::uint16_t> w;
  while (w.size() < n && in.remaining_bytes() > 0) w.push_back(in.ConsumeIntegral<std::uint16_t>());
  return w;
}

void check_image(sim::SimMachine& m) {
  const auto s = m.snapshot();
  const auto r = m.read(77, 0, reg::readable_end);
  if (r.values.size() != reg::readable_end) std::abort();
  for (std::size_t i = 0; s.owner && i + 4 <= r.values.size(); ++i)
    if (protocol::get_u64(&r.values[i]) == s.owner) std::abort();
  if (protocol::get_u32(&r.values[reg::owner_fingerprint]) != (s.job_id ? protocol::owner_fingerprint(s.owner) : 0))
    std::abort();
  if (s.completed > s.committed) std::abort();
  if (s.job_id && s.committed > protocol::get_u32(&r.values[reg::layer_count])) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  static const std::filesystem::path dir = fuzzing::scratch_dir("commands");
  std::error_code ec;
  std::filesystem::remove_all(dir / "state", ec);
  FuzzedDataProvider in(data, size);
  Rig rig;
  rig.opts.state_dir = dir / "state";
  rig.opts.build_thread = false;
  rig.opts.queue_capacity = in.ConsumeIntegralInRange<std::uint16_t>(1, 4);
  rig.opts.error_at = in.ConsumeIntegralInRange<int>(-1, 4);
  rig.opts.error_code = in.ConsumeIntegralInRange<std::uint16_t>(1, 4);
  rig.start();

  for (int step = 0; step < 64 && in.remaining_bytes() > 0; ++step) {
    sim::SimMachine& m = *rig.m;
    const auto before = m.snapshot();
    const std::uint64_t token = kTokens[in.ConsumeIntegralInRange<int>(0, 2)];
    const bool intruder = active(before.state) && token != before.owner;
    const std::uint64_t client = in.ConsumeIntegralInRange<std::uint64_t>(1, 3);
    bool job_write = false;  // a write carrying `token` that may change the job
    switch (in.ConsumeIntegralInRange<int>(0, 10)) {
      case 0: {  // begin_job
        std::vector<std::uint16_t> w(protocol::kBeginJobWords);
        w[0] = static_cast<std::uint16_t>(Opcode::begin_job);
        protocol::put_u64(&w[1], token);
        protocol::put_u64(&w[5], in.ConsumeIntegralInRange<std::uint64_t>(1, 2));
        protocol::put_u32(&w[9], in.ConsumeIntegralInRange<std::uint32_t>(1, 4));
        m.write(client, reg::command, w);
        job_write = true;
        break;
      }
      case 1: {  // a layer in chunks, then its commit; the input may spoil either
        const auto index = in.ConsumeIntegralInRange<std::uint32_t>(0, 4);
        auto words = fuzzing::layer_words(index, in.ConsumeIntegralInRange<std::uint32_t>(15, 120),
                                          in.ConsumeIntegralInRange<std::uint32_t>(1, 120'000),
                                          in.ConsumeIntegralInRange<std::uint32_t>(0, 40));
        if (in.ConsumeBool() && !words.empty())
          words[in.ConsumeIntegralInRange<std::size_t>(0, words.size() - 1)] ^= in.ConsumeIntegral<std::uint16_t>();
        const std::size_t per = in.ConsumeIntegralInRange<std::size_t>(1, protocol::kChunkData);
        for (std::size_t off = 0; off < words.size(); off += per) {
          std::vector<std::uint16_t> c(protocol::kChunkHeader);
          protocol::put_u64(&c[0], token);
          protocol::put_u32(&c[4], index);
          protocol::put_u32(&c[6], static_cast<std::uint32_t>(off));
          c.insert(c.end(), words.begin() + static_cast<std::ptrdiff_t>(off),
                   words.begin() + static_cast<std::ptrdiff_t>(std::min(words.size(), off + per)));
          m.write(client, reg::chunk, c);
        }
        std::vector<std::uint16_t> w(protocol::kCommitWords);
        w[0] = static_cast<std::uint16_t>(Opcode::commit_layer);
        protocol::put_u64(&w[1], token);
        protocol::put_u32(&w[5], index);
        protocol::put_u32(&w[7], static_cast<std::uint32_t>(words.size()) + in.ConsumeIntegralInRange<std::uint32_t>(0, 1));
        protocol::put_u32(&w[9], protocol::crc32_words(words) ^ (in.ConsumeBool() ? 1u : 0u));
        m.write(client, reg::command, w);
        job_write = true;
        break;
      }
      case 2: {  // pause, resume, abort, clear_fault
        const auto op = static_cast<Opcode>(in.ConsumeIntegralInRange<int>(3, 6));
        m.write(client, reg::command, owner_words(op, token));
        job_write = true;
        break;
      }
      case 3: {  // any command words
        const auto w = words_of(in, in.ConsumeIntegralInRange<std::size_t>(1, reg::command_max));
        if (!w.empty()) m.write(client, reg::command, w);
        break;
      }
      case 4: {  // any chunk words, with this token
        auto w = words_of(in, in.ConsumeIntegralInRange<std::size_t>(1, protocol::kMaxWriteCount));
        if (w.size() >= 4) {
          protocol::put_u64(&w[0], token);
          m.write(client, reg::chunk, w);
          job_write = true;
        }
        break;
      }
      case 5: m.panel_pause(); break;
      case 6: m.panel_resume(); break;
      case 7:
      case 8: m.build_step(); break;
      case 9: {  // switched off and on
        rig.m.reset();
        rig.start();
        const auto after = rig.m->snapshot();
        if (after.job_id != before.job_id || after.owner != before.owner ||
            after.committed != before.committed || after.completed != before.completed)
          std::abort();
        // Only a job that was moving changes state: it comes back waiting or held.
        const bool moving = before.state == MachineState::building || before.state == MachineState::receiving;
        if (moving ? after.state != MachineState::receiving && after.state != MachineState::paused &&
                         after.state != MachineState::done
                   : after.state != before.state)
          std::abort();
        break;
      }
      default: {  // any read
        const auto a = in.ConsumeIntegral<std::uint16_t>();
        const auto n = in.ConsumeIntegralInRange<std::uint16_t>(0, 130);
        const auto r = m.read(client, a, n);
        if (r.exception == protocol::DeviceException::none && r.values.size() != n) std::abort();
        break;
      }
    }
    sim::SimMachine& now = *rig.m;
    const auto after = now.snapshot();
    if (job_write && intruder &&
        (after.state != before.state || after.job_id != before.job_id || after.owner != before.owner ||
         after.committed != before.committed || after.completed != before.completed))
      std::abort();
    check_image(now);
  }
  rig.m.reset();
  // The build log of the job in machine.json: each layer once, in order.
  std::ifstream mj(rig.opts.state_dir / "machine.json");
  if (mj) {
    const auto j = nlohmann::json::parse(mj, nullptr, false);
    if (j.is_discarded()) std::abort();
    if (j.contains("job") && !j["job"].is_null()) {
      const auto id = std::stoull(j["job"]["id"].get<std::string>(), nullptr, 16);
      const auto layers = logged(rig.opts.state_dir / "build-log.jsonl", id, j["job"]["run"].get<std::uint32_t>());
      for (std::size_t i = 0; i < layers.size(); ++i)
        if (layers[i] != i) std::abort();
    }
  }
  return 0;
}
