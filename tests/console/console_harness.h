// console_harness.h — what the console's API tests need: a real `cloudrp serve` process
// on loopback (an ephemeral port, its own state directory, the embedded simulated
// machines of config/profiles), a real HTTP client (cpp-httplib) and waits on the API's
// own answers with generous deadlines (scaled under the sanitizers), never fixed sleeps.
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "slicer/layers/write_cli.h"
#include "tests/support/sim_harness.h"
#include "tests/machine/test_stacks.h"

namespace cloudrp::console::testing {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using cloudrp::testing::Process;
using cloudrp::testing::scaled;
using cloudrp::testing::TempDir;
using cloudrp::testing::wait_until;
using nlohmann::json;

inline const fs::path kProfiles = fs::path(CLOUDRP_SOURCE_DIR) / "config" / "profiles";

struct Reply {
  int status = 0;
  json body;
  std::string text;
};

inline std::string job_path(std::int64_t id, const std::string& what) {
  return "/api/jobs/" + std::to_string(id) + "/" + what;
}

// A console server process; SIGKILLed when it goes (Process), unless stopped before.
class Server {
 public:
  Server(const fs::path& state, int layer_ms, std::vector<std::string> extra = {}, const std::string& tag = "serve")
      : state_(state) {
    std::vector<std::string> args{CLOUDRP_EXE, "serve", "--machines", kProfiles.string(), "--state-dir",
                                  state.string(), "--sim-layer-ms", std::to_string(layer_ms)};
    bool has_bind = false;
    for (const auto& e : extra) has_bind = has_bind || e == "--bind";
    if (!has_bind) args.insert(args.end(), {"--bind", "127.0.0.1:0"});
    args.insert(args.end(), extra.begin(), extra.end());
    static int n = 0;
    const std::string t = tag + "-" + std::to_string(++n);
    proc_ = std::make_unique<Process>(args, state.parent_path() / (t + ".out"), state.parent_path() / (t + ".err"));
    const std::regex re("listening on http://127\\.0\\.0\\.1:([0-9]+)/");
    ready_ = wait_until([&] {
      std::smatch m;
      const std::string out = proc_->out();
      if (!std::regex_search(out, m, re)) return !proc_->running();
      port_ = std::stoi(m[1].str());
      return true;
    }, 60s) && port_ > 0;
  }

  // A server still running is stopped with SIGTERM; a sanitized one must have reported
  // nothing (leaks are reported at exit).
  ~Server() {
    if (proc_->running()) {
      proc_->kill(SIGTERM);
      EXPECT_EQ(proc_->wait(60s), std::optional<int>(0)) << proc_->err();
    }
    EXPECT_FALSE(cloudrp::testing::sanitizer_report(proc_->err())) << proc_->err();
  }
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  bool ready() const { return ready_; }
  int port() const { return port_; }
  Process& process() { return *proc_; }
  std::string err() const { return proc_->err(); }
  const fs::path& state() const { return state_; }
  void set_token(std::string t) { token_ = std::move(t); }

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(10, 0);
    c.set_read_timeout(60, 0);
    if (!token_.empty()) c.set_bearer_token_auth(token_.c_str());
    return c;
  }

  Reply get(const std::string& path) const { return wrap(client().Get(path.c_str())); }
  Reply post(const std::string& path, const std::string& who = "tester") const {
    httplib::Headers h{{"X-Operator", who}};
    return wrap(client().Post(path.c_str(), h, "", "text/plain"));
  }
  // POST /api/jobs with the file and the form fields.
  Reply upload(const std::string& filename, const std::string& bytes, const std::string& machine,
               const std::vector<std::pair<std::string, std::string>>& fields = {}) const {
    httplib::MultipartFormDataItems items{{"file", bytes, filename, "application/octet-stream"},
                                          {"machine", machine, "", ""}};
    for (const auto& [k, v] : fields) items.push_back({k, v, "", ""});
    return wrap(client().Post("/api/jobs", httplib::Headers{{"X-Operator", "tester"}}, items));
  }

  json job(std::int64_t id) const { return get("/api/jobs/" + std::to_string(id)).body; }

  // Uploads a CLI job and waits for its plan; the job's id (0 if refused or failed).
  std::int64_t upload_ready(const std::string& name, const std::string& bytes, const std::string& machine) const {
    const Reply r = upload(name, bytes, machine);
    EXPECT_EQ(r.status, 201) << r.text;
    const std::int64_t id = r.body.value("id", std::int64_t{0});
    const json j = wait_state(id, "ready");
    EXPECT_EQ(j.value("state", ""), "ready") << j;
    return j.value("state", "") == "ready" ? id : 0;
  }

  // Starts the job and waits until the machine has built `built` layers of it; the job
  // as then (its state "building" unless something went wrong).
  json start_until_built(std::int64_t id, int built) const {
    EXPECT_EQ(post(job_path(id, "start")).status, 200);
    return wait_job(id, [&](const json& x) {
      return x["layers_built"].get<int>() >= built || (x["state"] != "building" && x["state"] != "queued");
    });
  }

  // Polls the job until pred holds; returns the last answer.
  template <class P>
  json wait_job(std::int64_t id, P pred, std::chrono::milliseconds timeout = 60s) const {
    json last;
    wait_until([&] {
      last = job(id);
      return last.is_object() && pred(last);
    }, timeout);
    return last;
  }
  json wait_state(std::int64_t id, const std::string& state, std::chrono::milliseconds timeout = 60s) const {
    // Also stops at an end the job cannot leave, so that a failing test fails at once.
    return wait_job(id, [&](const json& j) {
      const std::string st = j.value("state", "");
      return st == state || st == "completed" || st == "aborted" || st == "refused" ||
             (st == "failed" && state != "building");
    }, timeout);
  }

  // SIGTERM and wait for the exit code.
  std::optional<int> stop() {
    proc_->kill(SIGTERM);
    return proc_->wait(60s);
  }

 private:
  static Reply wrap(const httplib::Result& r) {
    Reply out;
    if (!r) return out;
    out.status = r->status;
    out.text = r->body;
    out.body = json::parse(r->body, nullptr, false);
    return out;
  }

  fs::path state_;
  std::unique_ptr<Process> proc_;
  bool ready_ = false;
  int port_ = 0;
  std::string token_;
};

// A CLI job of `n` layers of `t` mm (machine/test_stacks.h's circles), as the file's bytes.
inline std::string cli_job(std::size_t n, double t, double cx = 50.0) {
  return write_cli_to_string(machine::testing::stack_of(std::vector<double>(n, t), 0.0, cx, 50.0));
}

// A simulated machine's build log (sim/machine_store.h): how many times each layer of the
// machine's job `machine_job_id` (the API's "machine_job_id") was built.
inline std::vector<std::size_t> builds_in_log(const fs::path& build_log, const std::string& machine_job_id,
                                              std::size_t layers) {
  std::vector<std::size_t> n(layers, 0);
  std::istringstream in(cloudrp::testing::read_text(build_log));
  std::string line;
  while (std::getline(in, line)) {
    const json j = json::parse(line, nullptr, false);
    if (!j.is_object() || j.value("job", "") != machine_job_id) continue;
    const auto k = j.value("layer", layers);
    if (k < layers) ++n[k];
  }
  return n;
}

// The same for the console's embedded machine `machine`.
inline std::vector<std::size_t> builds_per_layer(const fs::path& state, const std::string& machine,
                                                 const std::string& machine_job_id, std::size_t layers) {
  return builds_in_log(state / "machines" / machine / "build-log.jsonl", machine_job_id, layers);
}

}  // namespace cloudrp::console::testing
