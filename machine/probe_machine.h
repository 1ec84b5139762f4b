// probe_machine.h — is the machine on this link the one the profile describes, and will
// it take every planned layer? Asked once per run, before the first layer is sent.
//
// Input: an open Link, the profile's spec and path, the plan. Output: nothing when the
// machine is the profile's and takes the plan's largest layer; else JobError(refused)
// with one line naming the link, the profile and every mismatch (identity_check.h,
// wire_check.h with the machine's max_layer_words). LinkError from the link as is.
#pragma once

#include <string>

#include "drivers/link.h"
#include "machine/build_plan.h"
#include "machine/machine_spec.h"

namespace cloudrp::machine {

void probe_machine(drivers::Link& link, const MachineSpec& spec, const std::string& profile_path,
                   const BuildPlan& plan);

}  // namespace cloudrp::machine
