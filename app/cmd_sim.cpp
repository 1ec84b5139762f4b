// cloudrp sim — the simulated RP machine, in the foreground until SIGINT/SIGTERM.
// Its panel: SIGUSR1 presses pause, SIGUSR2 resume (SimMachine::panel_pause/resume);
// each press prints one line saying what it did.
#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include "app/command_registry.h"
#include "config/machine_profile.h"
#include "sim/fault_plan.h"
#include "sim/faulty_device.h"
#include "sim/server.h"
#include "sim/sim_machine.h"
#include "sim/store_disk.h"

namespace cloudrp::app {
namespace {

struct SimCliOptions {
  std::string profile;
  std::string connect;
  std::string bind = "127.0.0.1";
  std::string state_dir;
  std::string ready_file;
  int layer_time_ms = 200;
  int queue = 8;
  std::uint32_t max_layer_words = protocol::kMaxLayerWords;
  std::vector<std::string> faults;
};

// Through a temporary of a unique name made exclusively, so two sims (or a stale name
// left behind) never write into one file; then renamed over PATH.
void write_ready_file(const std::string& path, const std::string& address) {
  std::string tmp = path + ".tmp-XXXXXX";
  const int fd = ::mkostemp(tmp.data(), O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot write the ready file: {}", path, std::strerror(errno)));
  const std::string line = address + "\n";
  const bool ok = ::fchmod(fd, 0644) == 0 &&
                  ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(fmt::format("{}: cannot write the ready file: {}", path, std::strerror(err)));
  }
}

// 127.0.0.0/8, "localhost" or ::1: reachable from this host only.
bool is_loopback(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr a{};
  return ::inet_pton(AF_INET, host.c_str(), &a) == 1 && (ntohl(a.s_addr) >> 24) == 127;
}

int run_sim(const SimCliOptions& o) {
  const config::MachineProfile profile = config::load_profile(o.profile);
  std::string uri_text = o.connect.empty() ? profile.connection : o.connect;
  std::string why;
  auto uri = protocol::parse_machine_uri(uri_text, &why);
  if (!uri) throw std::runtime_error(fmt::format("--connect '{}': {}", uri_text, why));
  if (uri->scheme == protocol::UriScheme::tcp) {
    uri->host = o.bind;  // loopback unless --bind
    if (!is_loopback(o.bind))
      std::fprintf(stderr,
                   "cloudrp sim: warning: --bind %s serves beyond this host, and the protocol has "
                   "no authentication: anyone who reaches the port can read the machine, and "
                   "anyone who sees the traffic can learn the owner token and change its job\n",
                   o.bind.c_str());
  }
  const sim::FaultPlan plan = sim::parse_fault_plan(o.faults);

  // Signals are taken by sigwait below; block them before any thread starts.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);
  sigaddset(&set, SIGUSR2);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  signal(SIGPIPE, SIG_IGN);

  // The power-cut seam counts every write and sync of the state directory from here on.
  if (plan.power_cut_at > 0) sim::disk::set_power_cut(sim::disk::PowerCut::cut, plan.power_cut_at);
  else if (plan.power_cut_count) sim::disk::set_power_cut(sim::disk::PowerCut::count);
  sim::FaultInjector faults(plan);
  sim::SimOptions so;
  so.state_dir = o.state_dir;
  so.layer_time_ms = o.layer_time_ms;
  so.queue_capacity = static_cast<std::uint16_t>(o.queue);
  so.max_layer_words = o.max_layer_words;
  so.error_at = plan.error_at;
  so.error_code = plan.error_code;
  so.power_loss_at = plan.power_loss_at;
  so.power_loss_during = plan.power_loss_during;
  so.fault_injection = plan.any();
  so.on_commit = [&faults] { faults.on_commit(); };
  sim::SimMachine machine(profile, so);
  sim::FaultyDevice device(machine, faults);
  const auto server = sim::start_server(*uri, device, faults);

  const auto snap = machine.snapshot();
  std::printf("cloudrp sim: %s serving %s (state %s: %s, %u layers built%s%s)\n",
              profile.name.c_str(), server->address().c_str(), o.state_dir.c_str(),
              std::string(protocol::to_string(snap.state)).c_str(), snap.completed,
              plan.any() ? ", faults: " : "", plan.describe().c_str());
  std::fflush(stdout);
  if (!o.ready_file.empty()) write_ready_file(o.ready_file, server->address());

  int sig = 0;
  for (;;) {
    sigwait(&set, &sig);
    if (sig != SIGUSR1 && sig != SIGUSR2) break;
    const std::string did = sig == SIGUSR1 ? machine.panel_pause() : machine.panel_resume();
    std::printf("cloudrp sim: panel %s: %s\n", sig == SIGUSR1 ? "pause" : "resume", did.c_str());
    std::fflush(stdout);
  }
  const auto end = machine.snapshot();
  std::printf("cloudrp sim: stopping on signal %d (%s, %u layers built; faults injected: %s)\n",
              sig, std::string(protocol::to_string(end.state)).c_str(), end.completed,
              faults.tally().c_str());
  if (plan.power_cut_at > 0 || plan.power_cut_count)
    std::printf("cloudrp sim: power-cut points: %llu (writes and syncs of the state directory)\n",
                static_cast<unsigned long long>(sim::disk::points()));
  std::fflush(stdout);
  return 0;
}

}  // namespace

CLOUDRP_COMMAND(sim, 80, "Run the simulated RP machine (Modbus TCP/RTU or serial line)",
                [](CLI::App& sub) -> Runner {
                  auto o = std::make_shared<SimCliOptions>();
                  sub.add_option("--profile", o->profile, "Machine profile (YAML)")
                      ->required()->check(CLI::ExistingFile);
                  sub.add_option("--connect", o->connect,
                                 "Where to serve: tcp://HOST:PORT (PORT 0: pick a free one), "
                                 "rtu://DEVICE?baud=B&parity=N&slave=S, serial://DEVICE?baud=B "
                                 "(default: the profile's connection)");
                  sub.add_option("--bind", o->bind,
                                 "Address a tcp:// server binds (default 127.0.0.1, loopback)");
                  sub.add_option("--state-dir", o->state_dir,
                                 "Directory for the machine's state and build-log.jsonl")
                      ->required();
                  sub.add_option("--layer-time-ms", o->layer_time_ms,
                                 "Scaled build time of one layer, ms")
                      ->check(CLI::Range(0, 3600000))->capture_default_str();
                  sub.add_option("--queue", o->queue, "Layers the machine holds ahead of the build")
                      ->check(CLI::Range(1, 1000))->capture_default_str();
                  sub.add_option("--max-layer-words", o->max_layer_words,
                                 "Largest layer payload the machine takes, words (4 per vertex)")
                      ->check(CLI::Range(16u, protocol::kMaxLayerWords))->capture_default_str();
                  sub.add_option("--ready-file", o->ready_file,
                                 "Write the bound address here once serving");
                  sub.add_option("--fault", o->faults,
                                 "Inject a fault (repeatable):\n"
                                 "  drop-after=N[:MS]  drop the link when the Nth commit is accepted,\n"
                                 "                     before its reply (RTU/serial: deaf MS ms, 1000)\n"
                                 "  busy-every=N       answer every Nth request busy (exception 6)\n"
                                 "  error-at=N[:CODE]  machine error CODE (default 1) at layer N\n"
                                 "  corrupt-every=N    corrupt every Nth reply frame\n"
                                 "  stall-ms=M[@N]     delay replies M ms (only request N with @N)\n"
                                 "  power-loss-at=N    die by SIGKILL after N layers built\n"
                                 "  power-loss-during=N  die by SIGKILL while building layer N\n"
                                 "  power-cut=N        cut the power before the Nth write/sync of the\n"
                                 "                     state dir: unsynced data lost, then SIGKILL\n"
                                 "  power-cut=count    count those points; printed when the sim stops");
                  return [o] { return run_sim(*o); };
                });

}  // namespace cloudrp::app
