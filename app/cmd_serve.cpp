// cloudrp serve — the operator console: several machines, their job queues, live
// progress and history in the browser (docs/console.md).
//
//   cloudrp serve --machines DIR_OR_FILES... --state-dir DIR [--bind 127.0.0.1:8765]
//                 [--token-file F] [--connect NAME=URI|profile]... [--sim-layer-ms MS]
//                 [--max-upload-mb MB] [--give-up-s S]
//
// This file only wires console/ together: profiles -> machines (embedded simulated
// machines unless --connect names a URI), the service, the HTTP server; SIGINT/SIGTERM
// stop it (a building job is paused at its machine; Resume continues it). It prints
// "cloudrp serve: listening on http://HOST:PORT/" once it accepts connections (PORT 0
// in --bind: an ephemeral port) and writes the same address to STATE/address.
// Safety: any --bind other than a loopback address needs --token-file.
// Exit codes: 0 stopped, 1 error, 2 usage.
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/command_registry.h"
#include "console/console_service.h"
#include "console/http_api.h"
#include "core/atomic_file.h"

namespace {

namespace fs = std::filesystem;
using namespace cloudrp;

struct ServeCliOptions {
  std::vector<std::string> machines;
  std::string state_dir;
  std::string bind = "127.0.0.1:8765";
  std::string token_file;
  std::vector<std::string> connect;
  int sim_layer_ms = 500;
  int max_upload_mb = 256;
  int give_up_s = 120;
};

bool loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::pair<std::string, int> split_bind(const std::string& b) {
  const auto colon = b.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw CLI::ValidationError("--bind", "expected HOST:PORT, got '" + b + "'");
  int port = -1;
  try {
    port = std::stoi(b.substr(colon + 1));
  } catch (const std::exception&) {
  }
  if (port < 0 || port > 65535) throw CLI::ValidationError("--bind", "bad port in '" + b + "'");
  return {b.substr(0, colon), port};
}

std::string read_token(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read the token file", file));
  std::string t;
  std::getline(in, t);
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  if (t.size() < 16) throw std::runtime_error(fmt::format("{}: the token must be at least 16 characters on its first line", file));
  return t;
}

int run_serve(const ServeCliOptions& o) {
  const auto [host, port] = split_bind(o.bind);
  std::string token;
  if (!o.token_file.empty()) token = read_token(o.token_file);
  if (!loopback(host) && token.empty())
    throw CLI::ValidationError("--bind", fmt::format("{} is not a loopback address: give --token-file, "
                                                     "so that every request must carry its token", host));
  std::map<std::string, std::string> where;
  for (const std::string& c : o.connect) {
    const auto eq = c.find('=');
    if (eq == std::string::npos || eq == 0)
      throw CLI::ValidationError("--connect", "expected NAME=URI or NAME=profile, got '" + c + "'");
    where[c.substr(0, eq)] = c.substr(eq + 1);
  }
  console::ServeOptions so;
  so.state_dir = o.state_dir;
  so.sim_layer_ms = o.sim_layer_ms;
  so.max_upload_bytes = static_cast<std::size_t>(o.max_upload_mb) << 20;
  so.give_up_s = o.give_up_s;
  for (const std::string& m : o.machines)
    for (const fs::path& p : console::profile_files(m)) so.machines.push_back({p, console::kInproc});
  for (auto& m : so.machines) {
    const std::string name = config::load_profile(m.profile).name;
    if (const auto it = where.find(name); it != where.end()) {
      m.where = it->second;
      where.erase(it);
    }
  }
  if (!where.empty())
    throw CLI::ValidationError("--connect", fmt::format("no machine named '{}' among the profiles", where.begin()->first));

  // SIGINT and SIGTERM go to one thread that stops the server; every other thread
  // (started below) inherits the blocked mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  sigset_t old_mask;
  pthread_sigmask(SIG_BLOCK, &stop_signals, &old_mask);

  console::ConsoleService service(so);
  console::HttpApi api(service, token);
  const int bound = api.bind(host, port);
  const std::string address = fmt::format("http://{}:{}/", host.find(':') != std::string::npos ? "[" + host + "]" : host, bound);
  {
    AtomicFile f(fs::path(o.state_dir) / "address", false);
    f.stream() << address << "\n";
    f.commit();
  }
  std::string machines;
  for (const auto& m : so.machines)
    machines += fmt::format("{}{} ({})", machines.empty() ? "" : ", ", m.profile.stem().string(), m.where);
  std::thread listener([&] { api.serve(); });
  fmt::print("cloudrp serve: listening on {} (machines: {}; state {})\n", address, machines, o.state_dir);
  std::fflush(stdout);

  std::thread waiter([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    service.hub().close();
    api.stop();
  });
  listener.join();
  // The server stopped by itself (not by a signal): wake the waiter.
  pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
  service.stop();
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  fmt::print("cloudrp serve: stopped\n");
  return 0;
}

}  // namespace

CLOUDRP_COMMAND(serve, 75, "The operator console: machines, job queues, live progress and history in the browser",
                [](CLI::App& sub) -> cloudrp::app::Runner {
                  auto o = std::make_shared<ServeCliOptions>();
                  sub.add_option("--machines", o->machines, "machine profiles (YAML), or directories of them")
                      ->required()
                      ->expected(1, -1);
                  sub.add_option("--state-dir", o->state_dir, "where the console keeps its database, uploads and journals")
                      ->required();
                  sub.add_option("--bind", o->bind, "HOST:PORT to listen on (default 127.0.0.1:8765; port 0: any free port)");
                  sub.add_option("--token-file", o->token_file, "a file whose first line is the token every request must carry")
                      ->check(CLI::ExistingFile);
                  sub.add_option("--connect", o->connect,
                                 "NAME=URI: the machine NAME is at URI (NAME=profile: its profile's connection); "
                                 "others are embedded simulated machines (inproc)");
                  sub.add_option("--sim-layer-ms", o->sim_layer_ms, "embedded machines: simulated build time per layer, ms")
                      ->check(CLI::Range(0, 600000));
                  sub.add_option("--max-upload-mb", o->max_upload_mb, "largest upload taken, MiB (default 256)")
                      ->check(CLI::Range(1, 4096));
                  sub.add_option("--give-up-s", o->give_up_s, "stop a job after its machine is unreachable this long, s")
                      ->check(CLI::Range(1, 86400));
                  return [o] { return run_serve(*o); };
                });
