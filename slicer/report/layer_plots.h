// layer_plots.h — the report's two per-layer charts of a LayerStack (svg_plot.h):
//   error per layer against z: err_3d and err_2d (and, given the part → scan measure,
//     each layer's worst part → scan) as steps over each layer's slab [z_bottom, z_top],
//     with the tolerance epsilon as a dashed reference line;
//   thickness per layer against z: each layer's thickness as a step over its slab.
// Layers whose error is unknown (NaN) leave a gap. Units: mm on both axes.
// With `outliers` (the points left out as strays: x = z, y = their 3D distance to the
// part, mm), the error chart also marks each as a dot in its own colour; the y axis
// stays at the layers' scale (up to max(2ε, 1.2 × the largest layer error)) and a stray
// farther than that sits on the top edge.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/layer_stack.h"
#include "slicer/error/part_surface_error.h"
#include "slicer/report/svg_plot.h"

namespace cloudrp {

// One step series over the slabs: x = z_bottom(i) for every layer plus the top of the
// last, y = value(i) (the last value repeated at the top).
template <class F>
PlotSeries slab_steps(const LayerStack& s, std::string name, F value) {
  PlotSeries p;
  p.name = std::move(name);
  p.style = PlotStyle::steps;
  for (std::size_t i = 0; i < s.size(); ++i) {
    p.x.push_back(s.z_bottom(i));
    p.y.push_back(value(i));
  }
  if (!s.empty()) {
    p.x.push_back(s.layers.back().z_top);
    p.y.push_back(p.y.back());
  }
  return p;
}

// Options of a chart against z (mm) with its y axis from 0.
inline PlotOptions z_plot_options(std::string title, std::string y_label) {
  PlotOptions o;
  o.title = std::move(title);
  o.x_label = "z (mm)";
  o.y_label = std::move(y_label);
  o.y_min = 0.0;
  return o;
}

inline constexpr const char* kOutlierColor = "#d6249f";  // strays, in every drawing

// part (optional): the part → scan measure of the same stack (part_surface_error.h),
// drawn as the third series, each layer's worst (its walls and caps) against z: both
// halves of the tolerance on one chart.
std::string error_per_layer_svg(const LayerStack& stack, double epsilon_mm,
                                const std::vector<Eigen::Vector2d>* outliers = nullptr,
                                const PartSurfaceError* part = nullptr);
std::string thickness_per_layer_svg(const LayerStack& stack);

}  // namespace cloudrp
