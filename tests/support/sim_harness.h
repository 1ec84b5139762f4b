// sim_harness.h — what the integration tests (tests/sim, tests/drivers, tests/machine,
// tests/console, tests/app) need to drive the real `cloudrp` executable and simulator:
// temporary directories (temp_dir.h), child processes with timeouts, the simulator as a
// child (ready when it has written its --ready-file), free loopback ports, socat pty
// pairs, the simulator's build log, and small file helpers. Header-only.
//
// Timeouts are generous (a loaded 2-core machine) and scaled under CLOUDRP_SANITIZED;
// nothing sleeps in place of a readiness signal: everything waits on a condition (a file
// appearing, a line count reached) with a deadline.
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/layer_stack.h"
#include "tests/support/temp_dir.h"

namespace cloudrp::testing {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using cloudrp::test::TempDir;  // tests/support/temp_dir.h

// Longer waits under the sanitizers: they run several times slower.
inline int slow_factor() { return std::getenv("CLOUDRP_SANITIZED") ? 4 : 1; }
inline std::chrono::milliseconds scaled(std::chrono::milliseconds d) { return d * slow_factor(); }

// Polls `done` until it holds or `timeout` (scaled) has passed; the last answer.
inline bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + scaled(timeout);
  while (Clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return done();
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> read_lines(const fs::path& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

inline std::size_t count_lines(const fs::path& p) {
  const std::string s = read_text(p);
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// A child process (looked up on PATH unless the name has a '/'); stdin is /dev/null,
// stdout and stderr go to files: two (each truncated), or one `log` both append to.
// Killed (SIGKILL) if still running when destroyed.
class Process {
 public:
  Process(const std::vector<std::string>& args, const fs::path& out, const fs::path& err)
      : out_(out), err_(err) {
    start(args, O_TRUNC);
  }
  Process(const std::vector<std::string>& args, const fs::path& log) : out_(log), err_(log) {
    start(args, O_APPEND);
  }
  ~Process() {
    if (running()) {
      kill(SIGKILL);
      wait(10s);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool running() {
    if (status_) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      status_ = st;
      return false;
    }
    return true;
  }
  // Exit code, 128 + signal if killed, nullopt on timeout (scaled).
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    if (!wait_until([&] { return !running(); }, timeout)) return std::nullopt;
    if (WIFEXITED(*status_)) return WEXITSTATUS(*status_);
    return 128 + WTERMSIG(*status_);
  }
  // SIGTERM, then SIGKILL if it has not exited within `grace`.
  void stop(std::chrono::milliseconds grace = 10s) {
    if (!running()) return;
    kill(SIGTERM);
    if (!wait(grace)) {
      kill(SIGKILL);
      wait(10s);
    }
  }
  void kill(int sig) {
    if (!status_) ::kill(pid_, sig);
  }
  pid_t pid() const { return pid_; }
  std::string out() const { return read_text(out_); }
  std::string err() const { return read_text(err_); }

 private:
  void start(const std::vector<std::string>& args, int mode) {
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      const int o = ::open(out_.c_str(), O_WRONLY | O_CREAT | mode, 0644);
      const int e = out_ == err_ ? o : ::open(err_.c_str(), O_WRONLY | O_CREAT | mode, 0644);
      const int in = ::open("/dev/null", O_RDONLY);
      ::dup2(in, 0);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::setenv("CLOUDRP_NO_PROGRESS", "1", 1);
      std::vector<char*> argv;
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execvp(argv[0], argv.data());
      ::_exit(127);
    }
  }

  pid_t pid_ = -1;
  std::optional<int> status_;
  fs::path out_, err_;
};

// A sanitizer (ASan, UBSan) complained in this output.
inline bool sanitizer_report(const std::string& err) {
  return err.find("ERROR: AddressSanitizer") != std::string::npos ||
         err.find("ERROR: LeakSanitizer") != std::string::npos ||
         err.find("runtime error:") != std::string::npos;
}

// Runs `cloudrp ARGS...` to completion (timeout: test failure) and returns its exit code.
struct ExeResult {
  int code = -1;
  std::string out, err;
};
inline ExeResult run_cloudrp(const std::vector<std::string>& args, const fs::path& dir,
                             std::chrono::milliseconds timeout = 300s) {
  static int n = 0;
  const std::string tag = std::to_string(++n);
  std::vector<std::string> a{CLOUDRP_EXE};
  a.insert(a.end(), args.begin(), args.end());
  Process p(a, dir / ("run" + tag + ".out"), dir / ("run" + tag + ".err"));
  const auto code = p.wait(timeout);
  EXPECT_TRUE(code.has_value()) << "cloudrp timed out: " << args[0];
  ExeResult r{code.value_or(-1), p.out(), p.err()};
  EXPECT_FALSE(sanitizer_report(r.err)) << "cloudrp " << args[0] << ":\n" << r.err;
  return r;
}

// Run a shell command; returns its exit status and fills `out` with stdout+stderr.
inline int run_command(const std::string& cmd, std::string* out) {
  std::string full = cmd + " 2>&1";
  FILE* p = ::popen(full.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::string s;
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) s.append(buf, n);
  const int st = ::pclose(p);
  if (out) *out = s;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// `cloudrp sim` as a child, its output appended to dir/sim.log. Ready when the ready
// file holds the address (a test failure and an exception if it never does).
class SimProcess {
 public:
  SimProcess(const fs::path& dir, const std::string& profile, const std::string& connect,
             std::vector<std::string> extra = {}, const std::string& state = "state")
      : ready_(dir / ("ready-" + std::to_string(counter()++))), log_(dir / "sim.log") {
    std::vector<std::string> argv = {CLOUDRP_EXE, "sim", "--profile", profile_path(profile),
                                     "--connect", connect, "--state-dir",
                                     (dir / state).string(), "--ready-file", ready_.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    child_ = std::make_unique<Process>(argv, log_);
    address_ = wait_ready();
  }

  static std::string profile_path(const std::string& name) {
    if (name.find('/') != std::string::npos) return name;
    return std::string(CLOUDRP_SOURCE_DIR) + "/config/profiles/" + name + ".yaml";
  }

  // Stops the sim; a sanitizer report in its log fails the test that ran it.
  ~SimProcess() {
    child_->stop();
    const std::string log = read_text(log_);
    if (sanitizer_report(log)) ADD_FAILURE() << "cloudrp sim: sanitizer report:\n" << log;
  }
  SimProcess(const SimProcess&) = delete;
  SimProcess& operator=(const SimProcess&) = delete;

  const std::string& address() const { return address_; }
  int port() const { return std::stoi(address_.substr(address_.rfind(':') + 1)); }
  Process& child() { return *child_; }
  std::string log() const { return read_text(log_); }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::string wait_ready() {
    std::string a;
    wait_until([&] {
      if (fs::exists(ready_)) {
        a = read_text(ready_);
        while (!a.empty() && (a.back() == '\n' || a.back() == '\r')) a.pop_back();
        if (!a.empty()) return true;
      }
      return !child_->running();
    }, 30s);
    if (!a.empty()) return a;
    ADD_FAILURE() << "cloudrp sim never became ready; log:\n" << read_text(log_);
    throw std::runtime_error("sim not ready");
  }

  fs::path ready_;
  fs::path log_;
  std::unique_ptr<Process> child_;
  std::string address_;
};

// A loopback port that was free a moment ago.
inline int free_tcp_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(s);
  return ntohs(a.sin_port);
}

// Two pseudo-terminals joined by socat, dir/NAME-a (the controller's end) and dir/NAME-b
// (the machine's end): what is written to one comes out of the other. A test failure
// and an exception if socat does not make both links.
class PtyPair {
 public:
  explicit PtyPair(const fs::path& dir, const std::string& name = "pty")
      : a_(dir / (name + "-a")), b_(dir / (name + "-b")),
        socat_({"socat", "-d", "-d", "pty,raw,echo=0,link=" + a_.string(),
                "pty,raw,echo=0,link=" + b_.string()},
               dir / (name + "-socat.log")) {
    if (!wait_until([&] { return (fs::exists(a_) && fs::exists(b_)) || !socat_.running(); }, 20s) ||
        !fs::exists(a_) || !fs::exists(b_)) {
      ADD_FAILURE() << "socat did not create the pty pair";
      throw std::runtime_error("no pty pair");
    }
  }
  bool ready() const { return true; }  // constructed: both links are there
  std::string a() const { return a_.string(); }
  std::string b() const { return b_.string(); }
  bool alive() { return socat_.running(); }

 private:
  fs::path a_, b_;
  Process socat_;
};

// One line of the simulator's build-log.jsonl.
struct BuiltLayer {
  std::size_t layer = 0;
  double z = 0, thickness = 0;
  std::size_t loops = 0, vertices = 0;
};

inline std::vector<BuiltLayer> read_build_log(const fs::path& p) {
  std::vector<BuiltLayer> out;
  std::istringstream in(read_text(p));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line);
    out.push_back({j.at("layer").get<std::size_t>(), j.at("z").get<double>(),
                   j.at("thickness").get<double>(), j.at("loops").get<std::size_t>(),
                   j.at("vertices").get<std::size_t>()});
  }
  return out;
}

inline std::size_t vertices_of(const Layer& l) {
  std::size_t n = 0;
  for (const auto& c : l.contours) n += c.points.size();
  return n;
}

// The build log is the stack, layer by layer: index, z, thickness, loops, vertices.
inline ::testing::AssertionResult log_equals(const std::vector<BuiltLayer>& log, const LayerStack& s) {
  if (log.size() != s.size())
    return ::testing::AssertionFailure() << "build log has " << log.size() << " layers, the job " << s.size();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const BuiltLayer& b = log[i];
    if (b.layer != i || std::fabs(b.z - s.layers[i].z_top) > 1e-6 ||
        std::fabs(b.thickness - s.thickness(i)) > 1e-6 || b.loops != s.layers[i].contours.size() ||
        b.vertices != vertices_of(s.layers[i]))
      return ::testing::AssertionFailure()
             << "log line " << i << ": layer " << b.layer << " z " << b.z << " thickness "
             << b.thickness << " loops " << b.loops << " vertices " << b.vertices
             << "; the job's layer " << i << ": z " << s.layers[i].z_top << " thickness "
             << s.thickness(i) << " loops " << s.layers[i].contours.size() << " vertices "
             << vertices_of(s.layers[i]);
  }
  return ::testing::AssertionSuccess();
}

}  // namespace cloudrp::testing
