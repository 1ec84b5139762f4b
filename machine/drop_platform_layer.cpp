#include "machine/drop_platform_layer.h"

#include "core/units.h"

#include <cmath>

namespace cloudrp::machine {

bool drop_platform_layer(LayerStack& job) {
  if (job.empty()) return false;
  const Layer& first = job.layers.front();
  if (!units::same_height(job.z_bottom(0), first.z_top) || !first.contours.empty() ||
      !first.open_polylines.empty() || !first.hatches.empty())
    return false;
  job.z_platform = first.z_top;
  job.layers.erase(job.layers.begin());
  return true;
}

}  // namespace cloudrp::machine
