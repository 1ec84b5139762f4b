// plan_job.h — a job read from its file, checked and planned for one machine: the steps
// `cloudrp send` and the console (`cloudrp serve`) both take before anything is sent.
//
// Input: the job's layer stack as read_cli gave it, the machine's spec and the profile's
// path (named in the advice). Output: the layer reading applied (layer_reading.h), the
// problems if the machine cannot build it (job_check.h, then wire_check.h with the
// machine's payload limit unknown), else the plan (build_plan.h). Never throws for a
// valid MachineSpec.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "machine/build_plan.h"
#include "machine/job_check.h"
#include "machine/layer_reading.h"
#include "machine/machine_spec.h"
#include "core/layer_stack.h"

namespace cloudrp::machine {

struct PlannedJob {
  LayerStack job;                   // the job as read, with the layer reading applied
  LayerReading reading;
  std::vector<JobProblem> problems; // empty: the machine can build it
  std::optional<BuildPlan> plan;    // set when problems is empty
};

PlannedJob plan_job(LayerStack job, const MachineSpec& spec, const std::string& profile_path);

}  // namespace cloudrp::machine
