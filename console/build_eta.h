// build_eta.h — the time a build still needs: the plan's time model, corrected by the
// layers measured on the machine so far.
//
// Input: the plan's estimated time of every planned layer (BuildPlan::layer_time_s, s),
// and, as the build goes, each time the machine's built count rises: the count and the
// moment (steady clock). Output: the remaining seconds and which estimate that is:
//   - "plan": no layer measured yet in this run: the plan's time of the layers not built;
//   - "measured": factor = (measured time of the layers built in this run) / (the plan's
//     time of those layers); remaining = factor × the plan's time of the layers not built.
//     The layers' relative times come from the model, their scale from the machine.
// The first count seen in a run (a start, a resume, a restart) starts the clock: the
// layer in progress then is not measured. A pause restarts it (restart()). Never throws.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <vector>

namespace cloudrp::console {

struct Eta {
  double remaining_s = 0.0;
  bool measured = false;        // false: the plan's figure alone
  double factor = 1.0;          // measured / plan over the layers measured (1 if none)
  std::size_t layers_measured = 0;
};

class BuildEta {
 public:
  using Clock = std::chrono::steady_clock;
  explicit BuildEta(std::vector<double> plan_layer_s = {}) : plan_(std::move(plan_layer_s)) {}

  // The machine reports `built` layers at time `t`.
  void observe(std::size_t built, Clock::time_point t);
  // The build stopped (pause, reconnect, restart): the next count starts a new clock.
  void restart() { origin_.reset(); }

  Eta eta(std::size_t built) const;

 private:
  double plan_s(std::size_t from, std::size_t to) const;

  std::vector<double> plan_;
  std::optional<std::pair<std::size_t, Clock::time_point>> origin_;  // first count of this run
  double measured_s_ = 0.0;     // over all runs: measured time of the layers measured
  double measured_plan_s_ = 0.0;  // the plan's time of the same layers
  std::size_t measured_layers_ = 0;
  std::size_t last_built_ = 0;
  Clock::time_point last_t_{};
};

}  // namespace cloudrp::console
