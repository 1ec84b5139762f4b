#include "slicer/vectors/scan_plots.h"

#include <cstdio>

#include "slicer/report/layer_plots.h"

namespace cloudrp {

std::string energy_per_layer_svg(const ScanJob& job) {
  const LayerStack& s = job.stack;
  const PlotOptions o = z_plot_options("Energy density per layer", "E (J/mm³)");
  std::vector<PlotReference> refs;
  if (!job.layers.empty()) {
    char label[64];
    std::snprintf(label, sizeof label, "hatch reference %.4g J/mm³", job.layers[0].hatch.reference_j_mm3);
    refs.push_back({job.layers[0].hatch.reference_j_mm3, label});
  }
  return svg_plot({slab_steps(s, "hatches", [&](std::size_t i) { return job.layers[i].hatch.energy_j_mm3; }),
                   slab_steps(s, "contours", [&](std::size_t i) { return job.layers[i].contour.energy_j_mm3; })},
                  refs, o);
}

std::string scan_time_per_layer_svg(const ScanJob& job) {
  const PlotOptions o = z_plot_options("Scan time per layer", "scan time (s)");
  return svg_plot({slab_steps(job.stack, "scan time", [&](std::size_t i) { return job.layers[i].scan_s; })},
                  {}, o);
}

}  // namespace cloudrp
