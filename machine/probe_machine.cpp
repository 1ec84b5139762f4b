#include "machine/probe_machine.h"

#include <fmt/format.h>

#include "drivers/machine_client.h"
#include "machine/identity_check.h"
#include "machine/job_error.h"
#include "machine/wire_check.h"

namespace cloudrp::machine {

void probe_machine(drivers::Link& link, const MachineSpec& spec, const std::string& profile_path,
                   const BuildPlan& plan) {
  drivers::MachineClient probe(link);
  const auto mismatch = identity_check(spec, probe.identify(), profile_path);
  if (!mismatch.empty())
    throw JobError(JobError::Kind::refused,
                   fmt::format("{} is not the machine {} describes: ", link.describe(), profile_path) +
                       describe_problems(mismatch, spec));
  // And the machine's own limit on a layer's size, before the first layer goes.
  const auto too_large = wire_check(plan, spec, probe.status().max_layer_words);
  if (!too_large.empty())
    throw JobError(JobError::Kind::refused,
                   fmt::format("{}: ", link.describe()) + describe_problems(too_large, spec));
}

}  // namespace cloudrp::machine
