#include "machine/snap_to_step.h"

#include "core/units.h"

#include <cmath>
#include <stdexcept>

namespace cloudrp::machine {

SnappedStack snap_to_step(const LayerStack& job, double step_mm) {
  if (!std::isfinite(step_mm) || step_mm <= 0.0)
    throw std::invalid_argument("snap_to_step: the thickness step must be finite and > 0");
  SnappedStack out{job, 0.0, 0};
  for (Layer& layer : out.stack.layers) {
    const double k = std::round((layer.z_top - job.z_platform) / step_mm);
    const double snapped = job.z_platform + k * step_mm;
    if (units::same_height(snapped, layer.z_top)) continue;  // already on the step
    const double shift = std::fabs(snapped - layer.z_top);
    layer.z_top = snapped;
    out.max_shift_mm = std::max(out.max_shift_mm, shift);
    ++out.layers_moved;
  }
  return out;
}

}  // namespace cloudrp::machine
