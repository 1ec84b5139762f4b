// stack_measure.h — every figure a layer stack is judged by against its cloud, measured
// one way for `cloudrp slice`'s report and for `cloudrp check` (so that `check` on the
// written file prints what `slice` printed).
//
// Input: the stack (as written: read back from its CLI bytes), the kept cloud points and
// the strays left out (build coordinates, mm), the scanned-surface model of the kept
// points (judge_scan_params(tol): as the search judged), the tolerance ε (mm).
// Output (mm):
//   err           scan → part: each point's distance to the layered solid (shape_error.h);
//   stray         each layer's contours' largest distance to its slab's points
//                 (contour_stray.h, report_stray_params(tol));
//   part          part → scan: the part's surface against the scan (part_surface_error.h,
//                 report_surface_params(tol));
//   outlier_dist  each stray point's distance to the part (outlier_table.h).
// Deterministic; the measures run side by side, each parallel inside.
#pragma once

#include <vector>

#include "slicer/cloud/point_cloud.h"
#include "slicer/error/part_surface_error.h"
#include "slicer/error/scan_surface.h"
#include "slicer/error/shape_error.h"
#include "core/layer_stack.h"

namespace cloudrp {

struct StackMeasure {
  ShapeError err;
  std::vector<double> stray;
  PartSurfaceError part;
  std::vector<double> outlier_dist;
};

StackMeasure measure_stack(const LayerStack& stack, const CloudPoints& build_points,
                           const CloudPoints& outlier_points, const ScanSurface& scan, double tol);

}  // namespace cloudrp
