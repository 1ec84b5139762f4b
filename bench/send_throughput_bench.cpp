// send_throughput_bench — how fast a job streams over Modbus TCP, next to the raw
// libmodbus write rate to the same machine, measured in the same run.
//
//   send_throughput_bench --connect tcp://127.0.0.1:PORT --profile P.yaml --state-dir DIR
//                         [--layers N] [--vertices V] [--raw-writes W] [--rounds R]
//
// R rounds, alternating, so both see the same load from whatever else runs:
//   raw:  on a job opened for the purpose, W writes of 123 registers (one full chunk of
//         the chunk window: 8 header + 115 payload words) with modbus_write_registers
//         in a loop — the most the link and the machine carry, no protocol above it;
//   send: N layers of one V-vertex loop streamed by machine::run_job through
//         drivers::MachineClient exactly as `cloudrp send` does (journal fsync
//         included), timed from the first layer to the last acknowledgement;
// then one more raw round. Each send round is compared with the mean of the raw rounds
// just before and after it (the same load): ratio = send payload bytes/s over raw
// register bytes/s (246 bytes a write, 8 of them chunk header: the conservative
// comparison); the figure is the median over the rounds. The best round of each is
// printed too, with every round's figure. Payload bytes are the encoded layer words, 2
// bytes each. Run it through bench/send_throughput.sh.
#include <fmt/format.h>
#include <modbus/modbus.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "config/machine_profile.h"
#include "drivers/link.h"
#include "drivers/machine_client.h"
#include "drivers/protocol/register_map.h"
#include "machine/build_plan.h"
#include "machine/job_id.h"
#include "machine/job_runner.h"
#include "machine/journal.h"
#include "machine/make_payload.h"
#include "machine/spec_from_profile.h"

namespace {

using namespace cloudrp;
using Clock = std::chrono::steady_clock;

struct Args {
  std::string connect, profile, state_dir;
  std::size_t layers = 300, vertices = 1000, raw_writes = 4000;
  int rounds = 5;
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "send_throughput_bench: %s\nusage: send_throughput_bench --connect URI "
                       "--profile P --state-dir DIR [--layers N] [--vertices V] [--raw-writes W] [--rounds R]\n", why);
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) usage(("missing value for " + k).c_str());
    const std::string v = argv[++i];
    if (k == "--connect") a.connect = v;
    else if (k == "--profile") a.profile = v;
    else if (k == "--state-dir") a.state_dir = v;
    else if (k == "--layers") a.layers = std::stoul(v);
    else if (k == "--vertices") a.vertices = std::stoul(v);
    else if (k == "--raw-writes") a.raw_writes = std::stoul(v);
    else if (k == "--rounds") a.rounds = std::max(1, std::stoi(v));
    else usage(("unknown option " + k).c_str());
  }
  if (a.connect.empty() || a.profile.empty() || a.state_dir.empty()) usage("--connect, --profile and --state-dir are required");
  return a;
}

LayerStack job_of(std::size_t layers, std::size_t vertices) {
  LayerStack s;
  for (std::size_t i = 0; i < layers; ++i) {
    Layer l;
    l.z_top = 0.1 * static_cast<double>(i + 1);
    Path p;
    const double r = 20.0 + static_cast<double>(i % 7);
    for (std::size_t k = 0; k < vertices; ++k) {
      const double t = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(vertices);
      p.push_back(to_point(100.0 + r * std::cos(t), 100.0 + r * std::sin(t)));
    }
    l.contours.push_back({std::move(p), 1});
    s.layers.push_back(std::move(l));
  }
  return s;
}

std::uint64_t token() {
  std::random_device rd;
  return (std::uint64_t{rd()} << 32 | rd()) | 1u;
}

// W raw writes of a full chunk to an open job; returns writes per second.
double raw_rate(const config::MachineProfile& profile, const std::string& uri_text, std::size_t writes) {
  const auto uri = protocol::parse_machine_uri(uri_text);
  if (!uri || uri->scheme != protocol::UriScheme::tcp) usage("the raw baseline needs a tcp:// URI");
  // Open a job for the chunks to belong to (so every write is one the machine accepts).
  auto link = drivers::open_link(uri_text, {profile.timeouts.response_ms, profile.timeouts.retries});
  drivers::MachineClient client(*link);
  const std::uint64_t owner = token();
  client.begin_job(token(), owner, 1);

  modbus_t* ctx = modbus_new_tcp_pi(uri->host.c_str(), std::to_string(uri->port).c_str());
  if (ctx == nullptr || modbus_connect(ctx) != 0) usage("raw libmodbus connect failed");
  modbus_set_slave(ctx, 1);
  std::vector<std::uint16_t> chunk(protocol::kMaxWriteCount, 0x5a5a);
  protocol::put_u64(&chunk[0], owner);
  protocol::put_u32(&chunk[4], 0);  // layer 0
  protocol::put_u32(&chunk[6], 0);  // offset 0: the same chunk each time (idempotent)
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < writes; ++i)
    if (modbus_write_registers(ctx, protocol::reg::chunk, protocol::kMaxWriteCount, chunk.data()) !=
        protocol::kMaxWriteCount) {
      std::fprintf(stderr, "raw write %zu failed: %s\n", i, modbus_strerror(errno));
      std::exit(1);
    }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  modbus_close(ctx);
  modbus_free(ctx);
  client.abort();
  return static_cast<double>(writes) / s;
}


// Streams one job of the given layers; returns seconds from the first layer to the
// last acknowledgement, and waits (untimed) until the machine has built it.
double send_once(const config::MachineProfile& profile, const machine::MachineSpec& spec,
                 const machine::BuildPlan& plan, const Args& a, int round) {
  const std::uint64_t id = machine::job_id(plan.layers, spec.name) ^ token();
  machine::Journal journal = machine::Journal::create(
      machine::journal_path(a.state_dir, id),
      {id, token(), plan.layers.size(), fmt::format("bench-{}", round), a.profile, spec.name});
  auto link = drivers::open_link(a.connect, {profile.timeouts.response_ms, profile.timeouts.retries});
  machine::RunnerOptions ro;
  ro.wait_until_built = false;  // the link's throughput, not the build time
  ro.progress_status_ms = 1000000;
  const auto t0 = Clock::now();
  const machine::RunResult r = machine::run_job(*link, plan, journal, ro);
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (r.sent != plan.layers.size()) {
    std::fprintf(stderr, "sent %zu of %zu layers\n", r.sent, plan.layers.size());
    std::exit(1);
  }
  drivers::MachineClient c(*link);  // untimed: the next job may open only when this one is built
  c.wait_for([](const drivers::MachineStatus& st) { return st.state == protocol::MachineState::done; }, 600000);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  try {
    const config::MachineProfile profile = config::load_profile(a.profile);
    const machine::MachineSpec spec = machine::spec_from_profile(profile);
    const LayerStack job = job_of(a.layers, a.vertices);
    const machine::BuildPlan plan = machine::build_plan(job, spec);
    std::size_t payload_bytes = 0;
    for (std::size_t i = 0; i < plan.layers.size(); ++i)
      payload_bytes += 2 * protocol::encoded_words(machine::make_payload(plan.layers.layers[i], plan.layers.z_bottom(i)));

    // Alternate raw and send rounds so both see the same load; keep the best of each
    // (the least disturbed by whatever else runs on the machine).
    std::vector<double> raws, sends;
    for (int round = 0; round < a.rounds; ++round) {
      raws.push_back(raw_rate(profile, a.connect, a.raw_writes));
      sends.push_back(send_once(profile, spec, plan, a, round));
    }
    raws.push_back(raw_rate(profile, a.connect, a.raw_writes));
    // Each send round against the raw rounds just before and after it: the same load.
    std::vector<double> ratios;
    for (std::size_t i = 0; i < sends.size(); ++i) {
      const double raw_here = 0.5 * (raws[i] + raws[i + 1]) * protocol::kMaxWriteCount * 2.0;
      ratios.push_back(static_cast<double>(payload_bytes) / sends[i] / raw_here);
    }
    std::vector<double> sorted = ratios;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];

    const double raw = *std::max_element(raws.begin(), raws.end());
    const double send_s = *std::min_element(sends.begin(), sends.end());
    const double layers_s = static_cast<double>(plan.layers.size()) / send_s;
    const double bytes_s = static_cast<double>(payload_bytes) / send_s;
    const double raw_bytes_s = raw * protocol::kMaxWriteCount * 2.0;
    std::string raw_runs, send_runs, ratio_runs;
    for (double r : raws) raw_runs += fmt::format(" {:.0f}", r);
    for (double x : sends) send_runs += fmt::format(" {:.0f}", static_cast<double>(plan.layers.size()) / x);
    for (double r : ratios) ratio_runs += fmt::format(" {:.3f}", r);
    std::printf("send: %zu layers of %zu vertices (%zu payload bytes each) over %s, %d rounds\n",
                plan.layers.size(), a.vertices, payload_bytes / plan.layers.size(), a.connect.c_str(), a.rounds);
    std::printf("send layers/s          %10.1f   best (rounds:%s)\n", layers_s, send_runs.c_str());
    std::printf("send payload bytes/s   %10.0f   best\n", bytes_s);
    std::printf("raw libmodbus writes/s %10.1f   best, 123 registers each (rounds:%s)\n", raw, raw_runs.c_str());
    std::printf("raw register bytes/s   %10.0f   best\n", raw_bytes_s);
    std::printf("ratio per round (send payload B/s / raw register B/s around it):%s\n", ratio_runs.c_str());
    std::printf("ratio                  %10.3f   median of the rounds (aim >= 0.5)\n", median);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "send_throughput_bench: %s\n", e.what());
    return 1;
  }
}
