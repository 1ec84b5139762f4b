// wire_check.h — will every planned layer reach the machine whole, and will the machine
// take it? Checked before the first layer is sent, so that nothing that can be known
// beforehand fails in the middle of a build.
//
// Input: the plan (its layers are machine layers 0..N-1; plan.source maps them to job
// layers), the machine's figures, and the machine's payload limit in words (status
// register max_layer_words, read at the probe; 0: not known yet, that check skipped).
// Output: the problems (machine/job_check.h's JobProblem), each naming the layers
// concerned ("layers 3, 7..9 and 12 of 40") with the figures and what to do; empty:
// every layer goes as planned. Checked per planned layer, as the wire and the machine
// would (docs/protocol.md):
//   - content the link cannot carry: open polylines, loops of fewer than 3 vertices
//     (make_payload would drop them silently), hatches unless the machine takes scan
//     vectors (MachineSpec::takes_vectors: a scan section, confirmed by capability bit 4
//     at the probe) and the plan has their exposure (payload format 2);
//   - the wire's range: z_top, z_bottom and every vertex within ±2147.483647 mm;
//   - the layer's place in the envelope: z_bottom >= 0 and z_top <= the envelope's z
//     (what the machine checks on every commit; 10 nm allowed for rounding);
//   - size: 7 + Σ(2 + 4·vertices) words (format 2: + 12 + 8·hatches) <= max_layer_words.
// Where x, y lie on the platform is the machine's business (it does not check them);
// the part's x/y size is job_check's. O(planned layers · vertices). Never throws.
#pragma once

#include <cstdint>
#include <vector>

#include "machine/build_plan.h"
#include "machine/job_check.h"
#include "machine/machine_spec.h"

namespace cloudrp::machine {

std::vector<JobProblem> wire_check(const BuildPlan& plan, const MachineSpec& machine,
                                   std::uint32_t max_layer_words);

// "3, 7..9 and 12" for sorted indices; at most `shown` runs, then "and N more".
std::string layer_list(const std::vector<std::size_t>& indices, std::size_t shown = 6);

}  // namespace cloudrp::machine
