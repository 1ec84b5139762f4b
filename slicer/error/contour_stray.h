// contour_stray.h — how far each layer's contours stray from the cloud.
//
// For layer k, the largest distance (mm) from any point of its contours — every vertex
// and points along every edge, sample_mm apart — to the nearest projected cloud point
// of its slab [z_bottom, z_top] widened by reach_mm above and below
// (a wall is traced from points a little above and below a thin slab). A contour that
// follows the cloud stays within about ε; one that runs across a gap in the scan, or
// around nothing, shows here. Layers without contours or without points give 0 / inf.
//
// Input: the stack and the cloud in build coordinates. Output: one value per layer.
// Deterministic; parallel over layers.
#pragma once

#include <vector>

#include "slicer/cloud/point_cloud.h"
#include "core/layer_stack.h"

namespace cloudrp {

struct StrayParams {
  double sample_mm = 0.05;  // spacing of the points sampled along contour edges
  double reach_mm = 0.0;    // slab widened by this much above and below
};

// As `slice`'s report and `check` measure it: a slab widened by ε/2 (walls are traced
// from a window taller than a thin slab), edges sampled every ε/4.
StrayParams report_stray_params(double tol);

std::vector<double> contour_stray(const LayerStack& stack, const CloudPoints& build_points,
                                  const StrayParams& params = {});

}  // namespace cloudrp
