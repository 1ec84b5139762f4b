#include "machine/slice_limits.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace cloudrp::machine {

void limit_to_machine(SliceParams& p, const config::MachineProfile& prof) {
  p.min_layer = std::max(p.min_layer, prof.layers.min_thickness_mm);
  p.max_layer = std::min(p.max_layer, prof.layers.max_thickness_mm);
  p.step = prof.layers.variable ? prof.layers.step_mm : 0.0;
  if (!prof.layers.variable) p.min_layer = p.max_layer = prof.layers.max_thickness_mm;
  if (p.min_layer > p.max_layer)
    throw std::invalid_argument(fmt::format("--min-layer {} mm is above the machine's maximum {} mm ({})",
                                            p.min_layer, p.max_layer, prof.source));
}

}  // namespace cloudrp::machine
