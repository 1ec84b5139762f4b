// stack_bounds.h — the bounding box of a layer stack, for file headers and drawings.
//
// Input: a LayerStack. Output, mm: the x/y box of every contour vertex (and, unless
// contours_only, of open polylines and hatch ends), and the z range from z_platform to the
// top layer's z_top. has_xy is false (box all zeros) when there is no vertex at all;
// z_min = z_max = z_platform for an empty stack. O(vertices).
#pragma once

#include "core/layer_stack.h"

namespace cloudrp {

struct StackBounds {
  bool has_xy = false;  // at least one vertex
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;  // mm
  double z_min = 0, z_max = 0;                        // mm
};

StackBounds stack_bounds(const LayerStack& stack, bool contours_only = false);

}  // namespace cloudrp
