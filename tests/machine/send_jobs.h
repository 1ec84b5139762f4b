// send_jobs.h — jobs and profiles the send integration tests write to disk.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "machine/drop_platform_layer.h"
#include "slicer/layers/read_cli.h"
#include "slicer/layers/write_cli.h"
#include "tests/support/sim_harness.h"
#include "tests/machine/test_stacks.h"

namespace cloudrp::machine::testing {

using namespace cloudrp::testing;  // the harness: TempDir, Process, SimProcess, run_cloudrp...

// n layers, thicknesses whole micrometres in 0.03..0.33 mm (on sim-variable's 1 µm step
// and within its 0.02..1.0 mm); layer i has one loop of 8 + i vertices, so every layer is
// told apart by its vertex count in the build log.
inline LayerStack variable_job(std::size_t n) {
  LayerStack s;
  double z = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    z += 0.03 + 0.05 * static_cast<double>(i % 7);
    Layer l;
    l.z_top = std::round(z * 1000.0) / 1000.0;
    l.contours.push_back({circle(60.0, 60.0, 10.0 + static_cast<double>(i % 5), 8 + i), 1});
    s.layers.push_back(std::move(l));
  }
  return s;
}

// Writes the job and returns it as read back (what `send` will read).
inline LayerStack write_job(const LayerStack& s, const fs::path& file) {
  CliWriteOptions o;
  o.date = "010125";
  write_cli(s, file, o);
  LayerStack back = read_cli(file);
  drop_platform_layer(back);
  return back;
}

inline std::string shipped_profile(const std::string& name) {
  return std::string(CLOUDRP_SOURCE_DIR) + "/config/profiles/" + name + ".yaml";
}

inline fs::path write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

// `cloudrp sim` on URI with the given state dir; waits for its ready file.
class Sim {
 public:
  Sim(const fs::path& dir, const std::string& tag, const std::string& profile, const std::string& uri,
      const fs::path& state_dir, int layer_time_ms, std::vector<std::string> extra = {})
      : ready_(dir / (tag + ".ready")) {
    std::error_code ec;
    fs::remove(ready_, ec);
    std::vector<std::string> args{CLOUDRP_EXE, "sim", "--profile", profile, "--connect", uri,
                                  "--state-dir", state_dir.string(), "--layer-time-ms",
                                  std::to_string(layer_time_ms), "--ready-file", ready_.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    proc_ = std::make_unique<Process>(args, dir / (tag + ".out"), dir / (tag + ".err"));
    ready_ok_ = wait_until([&] { return fs::exists(ready_) || !proc_->running(); }, 60s) &&
                fs::exists(ready_);
  }
  // Stopped with SIGTERM (a clean exit, so sanitizers report), then its log checked.
  ~Sim() {
    if (proc_->running()) {
      proc_->kill(SIGTERM);
      proc_->wait(30s);
    }
    EXPECT_FALSE(sanitizer_report(proc_->err())) << "sim:\n" << proc_->err();
  }
  Sim(const Sim&) = delete;
  Sim& operator=(const Sim&) = delete;
  bool ready() const { return ready_ok_; }
  Process& process() { return *proc_; }
  std::string err() const { return proc_->err(); }

 private:
  fs::path ready_;
  std::unique_ptr<Process> proc_;
  bool ready_ok_ = false;
};

}  // namespace cloudrp::machine::testing
