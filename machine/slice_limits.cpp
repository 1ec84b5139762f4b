#include "machine/slice_limits.h"

#include "machine/spec_from_profile.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace cloudrp::machine {

void limit_to_machine(SliceParams& p, const config::MachineProfile& prof) {
  // The machine's thickness rule has one home, its MachineSpec (what job_check checks).
  const MachineSpec m = spec_from_profile(prof);
  if (m.variable_thickness) {
    p.min_layer = std::max(p.min_layer, m.min_thickness_mm);
    p.max_layer = std::min(p.max_layer, m.max_thickness_mm);
    p.step = m.thickness_step_mm;
  } else {
    p.min_layer = p.max_layer = m.fixed_thickness_mm;
    p.step = 0.0;
  }
  if (p.min_layer > p.max_layer)
    throw std::invalid_argument(fmt::format("--min-layer {} mm is above the machine's maximum {} mm ({})",
                                            p.min_layer, p.max_layer, prof.source));
}

}  // namespace cloudrp::machine
