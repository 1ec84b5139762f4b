// job_check.h — can this machine build this job? Checked before anything is sent.
//
// Input: the job's layer stack (as read from its file) and the machine's figures.
// Output: the problems, each a reason with the numbers and what to do about it; an
// empty list means the machine can build the job. Checks, in this order:
//   - the job has layers, in strictly ascending z;
//   - thickness: a variable machine gets the layers as they are, snapped to its step
//     (snap_to_step.h), so every snapped thickness must lie in [min, max]; a fixed
//     machine gets the job resampled to its thickness T (resample_uniform.h), which
//     cannot reproduce a job layer thinner than T, so every job layer must be >= T.
//     Thicker job layers are fine there: they become several uniform ones;
//   - envelope: the x/y extent of every vertex (contours, open polylines, hatches)
//     within the machine's envelope x/y; the height actually built (a fixed machine's
//     n·T) within its envelope z.
// Thicknesses are compared with a 1 nm tolerance. O(layers + vertices). Never throws
// for a valid MachineSpec.
#pragma once

#include <string>
#include <vector>

#include "machine/machine_spec.h"
#include "core/layer_stack.h"

namespace cloudrp::machine {

struct JobProblem {
  std::string reason;   // one sentence with the figures: what does not fit and why
  std::string todo;     // one sentence: what the operator can do about it
};

struct JobCheckOptions {
  std::string profile_path;   // named in the advice ("re-slice with --profile P")
};

std::vector<JobProblem> job_check(const LayerStack& job, const MachineSpec& machine,
                                  const JobCheckOptions& options = {});

// "job does not fit the machine NAME: REASON; TODO. REASON; TODO." on one line.
std::string describe_problems(const std::vector<JobProblem>& problems,
                              const MachineSpec& machine);

}  // namespace cloudrp::machine
