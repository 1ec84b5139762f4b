// sim_harness.h — what the machine integration tests need to drive the real `cloudrp`
// executable and simulator: temporary directories, child processes with timeouts,
// free loopback ports, socat pty pairs, and the simulator's build log.
//
// Everything waits on conditions (a file appearing, a line count reached) with generous
// deadlines rather than sleeping a fixed time, so the tests hold on a loaded machine.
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
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/layer_stack.h"
#include "tests/support/temp_dir.h"

namespace cloudrp::machine::testing {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A slower machine gets more time: sanitizer builds run several times slower.
inline double time_scale() { return std::getenv("CLOUDRP_SANITIZED") ? 4.0 : 1.0; }
inline std::chrono::milliseconds scaled(std::chrono::milliseconds d) {
  return std::chrono::milliseconds(static_cast<long>(static_cast<double>(d.count()) * time_scale()));
}

using cloudrp::test::TempDir;  // tests/support/temp_dir.h

inline bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + scaled(timeout);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return done();
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::size_t count_lines(const fs::path& p) {
  const std::string s = slurp(p);
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// A child process; stdout and stderr go to files. Killed (SIGKILL) if still running
// when destroyed.
class Process {
 public:
  Process(const std::vector<std::string>& args, const fs::path& out, const fs::path& err)
      : out_(out), err_(err) {
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int in = ::open("/dev/null", O_RDONLY);
      ::dup2(in, 0);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::setenv("CLOUDRP_NO_PROGRESS", "1", 1);
      std::vector<char*> argv;
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ~Process() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      wait(10s);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool running() {
    if (status_) return false;
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = st;
      return false;
    }
    return true;
  }
  // Exit code, 128 + signal if killed, nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    if (!wait_until([&] { return !running(); }, timeout)) return std::nullopt;
    if (WIFEXITED(*status_)) return WEXITSTATUS(*status_);
    return 128 + WTERMSIG(*status_);
  }
  void kill(int sig) { ::kill(pid_, sig); }
  pid_t pid() const { return pid_; }
  std::string out() const { return slurp(out_); }
  std::string err() const { return slurp(err_); }

 private:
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

// Two pseudo-terminals joined by socat: dir/NAME-a and dir/NAME-b.
class PtyPair {
 public:
  PtyPair(const fs::path& dir, const std::string& name)
      : a_(dir / (name + "-a")), b_(dir / (name + "-b")),
        socat_({"/usr/bin/socat", "-d", "-d", "pty,raw,echo=0,link=" + a_.string(),
                "pty,raw,echo=0,link=" + b_.string()},
               dir / (name + "-socat.out"), dir / (name + "-socat.err")) {
    ready_ = wait_until([&] { return fs::exists(a_) && fs::exists(b_); }, 20s);
  }
  bool ready() const { return ready_; }
  const fs::path& a() const { return a_; }
  const fs::path& b() const { return b_; }

 private:
  fs::path a_, b_;
  Process socat_;
  bool ready_ = false;
};

// One line of the simulator's build-log.jsonl.
struct BuiltLayer {
  std::size_t layer = 0;
  double z = 0, thickness = 0;
  std::size_t loops = 0, vertices = 0;
};

inline std::vector<BuiltLayer> read_build_log(const fs::path& p) {
  std::vector<BuiltLayer> out;
  std::istringstream in(slurp(p));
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

}  // namespace cloudrp::machine::testing
