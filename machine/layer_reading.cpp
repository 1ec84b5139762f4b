#include "machine/layer_reading.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <map>

#include "machine/drop_platform_layer.h"
#include "core/units.h"

namespace cloudrp::machine {

namespace {

constexpr double kTol_mm = units::kSameHeight_mm;

bool has_geometry(const Layer& l) {
  return !l.contours.empty() || !l.open_polylines.empty() || !l.hatches.empty();
}

// The most frequent spacing between consecutive layers, in nm; ties go to the thinner.
std::int64_t common_spacing_nm(const LayerStack& job) {
  std::map<std::int64_t, std::size_t> count;
  for (std::size_t i = 1; i < job.size(); ++i)
    ++count[units::mm_to_nm(job.layers[i].z_top - job.layers[i - 1].z_top)];
  std::int64_t best = 0;
  std::size_t best_n = 0;
  for (const auto& [nm, n] : count)  // ascending nm: a tie keeps the thinner
    if (n > best_n) {
      best = nm;
      best_n = n;
    }
  return best;
}

}  // namespace

std::string LayerReading::describe() const {
  if (kind == Kind::tops)
    return platform_layer_dropped
               ? "each layer's z read as its top (the CLI standard); the file's empty first "
                 "layer at the platform builds nothing and was dropped"
               : "each layer's z read as its top (the CLI standard)";
  return fmt::format("the file's first layer lies at the platform (z {} mm) with geometry, so "
                     "each z is read as the height of the slice a layer starts at: layer i "
                     "builds from its z up to the next one's, the last by the file's common "
                     "spacing {} mm (the part's top at z {} mm, one spacing above the file's "
                     "highest z {} mm)",
                     platform_mm, spacing_mm, file_top_mm + spacing_mm, file_top_mm);
}

LayerReading apply_layer_reading(LayerStack& job) {
  LayerReading r;
  if (drop_platform_layer(job)) {
    r.platform_layer_dropped = true;
    return r;
  }
  if (job.size() < 2 || !units::same_height(job.z_bottom(0), job.layers[0].z_top) || !has_geometry(job.layers[0]))
    return r;
  for (std::size_t i = 1; i < job.size(); ++i)
    if (!(job.layers[i].z_top > job.layers[i - 1].z_top + kTol_mm)) return r;  // out of order
  const std::int64_t spacing = common_spacing_nm(job);
  r.kind = LayerReading::Kind::slice_heights;
  r.spacing_mm = units::nm_to_mm(static_cast<double>(spacing));
  r.platform_mm = job.layers[0].z_top;
  r.file_top_mm = job.layers.back().z_top;
  job.z_platform = job.layers[0].z_top;
  for (std::size_t i = 0; i + 1 < job.size(); ++i) job.layers[i].z_top = job.layers[i + 1].z_top;
  job.layers.back().z_top = r.file_top_mm + r.spacing_mm;
  return r;
}

}  // namespace cloudrp::machine
