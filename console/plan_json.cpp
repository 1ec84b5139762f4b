#include "console/plan_json.h"

#include "machine/job_check.h"

namespace cloudrp::console {

nlohmann::json plan_json(const machine::PlannedJob& p, const machine::MachineSpec& spec) {
  nlohmann::json j;
  j["fits"] = p.problems.empty() && p.plan.has_value();
  j["problems"] = nlohmann::json::array();
  for (const auto& q : p.problems) j["problems"].push_back({{"reason", q.reason}, {"todo", q.todo}});
  if (!p.problems.empty()) j["message"] = machine::describe_problems(p.problems, spec);
  j["reading"] = p.reading.describe();
  j["job_layers"] = p.job.size();
  if (!p.plan) return j;
  const machine::BuildPlan& b = *p.plan;
  j["mode"] = machine::to_string(b.mode);
  j["resampled"] = b.mode == machine::BuildPlan::Mode::resampled;
  j["layers"] = b.layers.size();
  j["vertices"] = b.vertices;
  j["max_snap_shift_mm"] = b.max_snap_shift_mm;
  j["thinner_layers"] = b.thinner_layers;
  j["build_time_s"] = b.build_time_s;
  j["timing_assumed"] = spec.timing_assumed;
  j["timing"] = {{"layer_s", spec.layer_time_s},
                 {"area_s_per_mm2", spec.area_time_s_per_mm2},
                 {"contour_s_per_mm", spec.contour_time_s_per_mm}};
  j["uniform_thickness_mm"] = b.uniform_thickness_mm;
  j["uniform_layers"] = b.uniform_layers;
  j["uniform_time_s"] = b.uniform_time_s;
  j["variable_layers"] = b.variable_layers;
  j["variable_time_s"] = b.variable_time_s;
  j["saving"] = b.saving();
  j["layer_time_s"] = b.layer_time_s;
  nlohmann::json t = nlohmann::json::array();
  for (std::size_t i = 0; i < b.layers.size(); ++i) t.push_back(b.layers.thickness(i));
  j["thickness_mm"] = std::move(t);
  return j;
}

}  // namespace cloudrp::console
