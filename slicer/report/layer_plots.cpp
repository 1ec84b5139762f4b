#include "slicer/report/layer_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cloudrp {

std::string error_per_layer_svg(const LayerStack& s, double epsilon_mm,
                                const std::vector<Eigen::Vector2d>* outliers, const PartSurfaceError* part) {
  std::vector<PlotSeries> series = {
      slab_steps(s, "3D error (cloud to layered solid)", [&](std::size_t i) { return s.layers[i].err_3d; }),
      slab_steps(s, "2D error (slab to its contours)", [&](std::size_t i) { return s.layers[i].err_2d; })};
  if (part && part->layers.size() == s.size())
    series.push_back(slab_steps(s, "part -> scan (layer's surface to the scan)",
                                [&](std::size_t i) { return part->layers[i].all().worst; }));
  char label[64];
  std::snprintf(label, sizeof label, "epsilon = %g mm", epsilon_mm);
  PlotOptions o = z_plot_options("Error per layer", "error (mm)");
  if (outliers && !outliers->empty()) {
    double top = 2.0 * epsilon_mm;
    for (const Layer& l : s.layers)
      for (double e : {l.err_3d, l.err_2d})
        if (std::isfinite(e)) top = std::max(top, 1.2 * e);
    if (part)
      for (const LayerSurfaceError& l : part->layers)
        if (std::isfinite(l.all().worst)) top = std::max(top, 1.2 * l.all().worst);
    PlotSeries dots;
    char name[128];
    std::snprintf(name, sizeof name, "left out as outliers: distance to the part (beyond %.2g mm: at the top)", top);
    dots.name = name;
    dots.style = PlotStyle::dots;
    dots.color = kOutlierColor;
    for (const Eigen::Vector2d& p : *outliers) {
      dots.x.push_back(p.x());
      dots.y.push_back(std::isfinite(p.y()) ? std::min(p.y(), top) : top);
    }
    series.push_back(std::move(dots));
    o.y_max = 1.04 * top;  // room for the dots of the far strays
  }
  return svg_plot(series, {PlotReference{epsilon_mm, label}}, o);
}

std::string thickness_per_layer_svg(const LayerStack& s) {
  const PlotOptions o = z_plot_options("Layer thickness", "thickness (mm)");
  return svg_plot({slab_steps(s, "thickness", [&](std::size_t i) { return s.thickness(i); })}, {}, o);
}

}  // namespace cloudrp
