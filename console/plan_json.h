// plan_json.h — the plan of a job for a machine as the console's API shows it, before
// anything is sent.
//
// Input: machine::plan_job's result and the machine's spec. Output: a JSON object:
//   {"fits": bool, "problems": [{"reason","todo"}], "message": one line when it does not fit,
//    "reading": the layer reading's sentence,
//    "mode": "as_sliced"|"snapped"|"resampled", "job_layers", "layers", "vertices",
//    "max_snap_shift_mm", "resampled": bool, "thinner_layers" (fixed machine: job layers
//    thinner than its thickness, whose detail the resampling loses),
//    "build_time_s", "timing_assumed", "timing": {"layer_s","area_s_per_mm2","contour_s_per_mm"},
//    "uniform_thickness_mm", "uniform_layers", "uniform_time_s",
//    "variable_layers", "variable_time_s", "saving" (fraction, 1 - variable/uniform),
//    "layer_time_s": [s per planned layer], "thickness_mm": [per planned layer]}
// Seconds and millimetres. Never throws.
#pragma once

#include <nlohmann/json.hpp>

#include "machine/machine_spec.h"
#include "machine/plan_job.h"

namespace cloudrp::console {

nlohmann::json plan_json(const machine::PlannedJob& p, const machine::MachineSpec& spec);

}  // namespace cloudrp::console
