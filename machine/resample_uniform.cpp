#include "machine/resample_uniform.h"

#include "core/units.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cloudrp::machine {

namespace {
constexpr double kTol_mm = units::kSameHeight_mm;
constexpr double kMaxLayers = 1e8;        // refuse absurd requests before allocating
}  // namespace

std::size_t uniform_layer_count(double height_mm, double thickness_mm) {
  if (!std::isfinite(thickness_mm) || thickness_mm <= 0.0)
    throw std::invalid_argument("resample: the layer thickness must be finite and > 0");
  if (!(height_mm > kTol_mm)) return 0;
  const double n = std::ceil((height_mm - kTol_mm) / thickness_mm);
  if (n > kMaxLayers)
    throw std::invalid_argument("resample: thickness too small for this job (more than 1e8 layers)");
  return static_cast<std::size_t>(std::max(1.0, n));
}

UniformStack resample_uniform(const LayerStack& job, double thickness_mm) {
  const std::size_t n = uniform_layer_count(job.height(), thickness_mm);
  UniformStack out;
  out.stack.z_platform = job.z_platform;
  out.stack.labels = job.labels;
  out.stack.layers.reserve(n);
  out.source.reserve(n);
  if (job.empty()) return out;
  const double top = job.layers.back().z_top;
  for (std::size_t k = 0; k < n; ++k) {
    const double kd = static_cast<double>(k);
    const double mid = std::min(job.z_platform + (kd + 0.5) * thickness_mm, top);
    const std::size_t src = layer_at(job, mid);
    Layer layer = job.layers[src];
    layer.z_top = job.z_platform + (kd + 1.0) * thickness_mm;
    layer.err_3d = std::numeric_limits<double>::quiet_NaN();
    layer.err_2d = std::numeric_limits<double>::quiet_NaN();
    layer.points = 0;
    out.stack.layers.push_back(std::move(layer));
    out.source.push_back(src);
  }
  return out;
}

}  // namespace cloudrp::machine
