#include "slicer/report/stack_measure.h"

#include <tbb/parallel_invoke.h>

#include "slicer/error/contour_stray.h"
#include "slicer/report/outlier_table.h"

namespace cloudrp {

StackMeasure measure_stack(const LayerStack& stack, const CloudPoints& build_points,
                           const CloudPoints& outlier_points, const ScanSurface& scan, double tol) {
  StackMeasure m;
  // Independent measures, each deterministic (the scanned surface's queries too): side by
  // side, so one's serial parts (building its index, sorting) overlap another's work.
  tbb::parallel_invoke([&] { m.err = measure_shape_error(stack, build_points, tol); },
                       [&] { m.stray = contour_stray(stack, build_points, report_stray_params(tol)); },
                       [&] { m.part = measure_part_surface_error(stack, scan, report_surface_params(tol)); },
                       [&] { m.outlier_dist = outlier_distances(stack, outlier_points); });
  return m;
}

}  // namespace cloudrp
