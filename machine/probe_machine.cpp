#include "machine/probe_machine.h"

#include <fmt/format.h>

#include "drivers/machine_client.h"
#include "drivers/protocol/register_map.h"
#include "machine/identity_check.h"
#include "machine/job_error.h"
#include "machine/wire_check.h"

namespace cloudrp::machine {

void probe_machine(drivers::Link& link, const MachineSpec& spec, const std::string& profile_path,
                   const BuildPlan& plan) {
  drivers::MachineClient probe(link);
  const drivers::MachineIdentity identity = probe.identify();
  const auto mismatch = identity_check(spec, identity, profile_path);
  if (!mismatch.empty())
    throw JobError(JobError::Kind::refused,
                   fmt::format("{} is not the machine {} describes: ", link.describe(), profile_path) +
                       describe_problems(mismatch, spec));
  // And the machine's own limit on a layer's size, and whether it takes scan vectors
  // (capability bit 4, protocol 1.3), before the first layer goes.
  MachineSpec probed = spec;
  probed.takes_vectors = spec.takes_vectors && (identity.capabilities & protocol::cap::scan_vectors) != 0;
  const auto too_large = wire_check(plan, probed, probe.status().max_layer_words);
  if (!too_large.empty())
    throw JobError(JobError::Kind::refused,
                   fmt::format("{}: ", link.describe()) + describe_problems(too_large, spec));
}

}  // namespace cloudrp::machine
