#include "console/build_eta.h"

#include <algorithm>

namespace cloudrp::console {

double BuildEta::plan_s(std::size_t from, std::size_t to) const {
  double s = 0.0;
  for (std::size_t i = from; i < to && i < plan_.size(); ++i) s += plan_[i];
  return s;
}

void BuildEta::observe(std::size_t built, Clock::time_point t) {
  if (!origin_) {
    origin_ = std::make_pair(built, t);
    last_built_ = built;
    last_t_ = t;
    return;
  }
  if (built <= last_built_) return;
  measured_s_ += std::chrono::duration<double>(t - last_t_).count();
  measured_plan_s_ += plan_s(last_built_, built);
  measured_layers_ += built - last_built_;
  last_built_ = built;
  last_t_ = t;
}

Eta BuildEta::eta(std::size_t built) const {
  Eta e;
  const double plan_left = plan_s(built, plan_.size());
  e.remaining_s = plan_left;
  if (measured_layers_ > 0 && measured_plan_s_ > 0.0) {
    e.measured = true;
    e.factor = measured_s_ / measured_plan_s_;
    e.layers_measured = measured_layers_;
    e.remaining_s = e.factor * plan_left;
  }
  e.remaining_s = std::max(0.0, e.remaining_s);
  return e;
}

}  // namespace cloudrp::console
