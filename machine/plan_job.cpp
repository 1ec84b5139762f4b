#include "machine/plan_job.h"

#include <utility>

#include "machine/wire_check.h"

namespace cloudrp::machine {

PlannedJob plan_job(LayerStack job, const MachineSpec& spec, const std::string& profile_path) {
  PlannedJob p;
  p.job = std::move(job);
  p.reading = apply_layer_reading(p.job);
  p.problems = job_check(p.job, spec, {profile_path});
  if (!p.problems.empty()) return p;
  BuildPlan plan = build_plan(p.job, spec);
  // What would fail in the middle of the build, as far as known without the machine:
  // content the link cannot carry, the wire's range, each layer's z in the envelope.
  p.problems = wire_check(plan, spec, 0);
  if (p.problems.empty()) p.plan = std::move(plan);
  return p;
}

}  // namespace cloudrp::machine
