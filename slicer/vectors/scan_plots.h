// scan_plots.h — two per-layer charts of a scanned job (svg_plot.h), against z in mm:
//   energy density per layer: the hatch and contour E (J/mm³) as steps over each layer's
//     slab, the reference E as a dashed line; a layer the limits could not serve shows
//     where it leaves the line;
//   scan time per layer: the layer's scan time (s: vectors at their speeds, jumps).
#pragma once

#include <string>

#include "slicer/vectors/scan_layers.h"

namespace cloudrp {

std::string energy_per_layer_svg(const ScanJob& job);
std::string scan_time_per_layer_svg(const ScanJob& job);

}  // namespace cloudrp
