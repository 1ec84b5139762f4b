// slice_report.h — the JSON report of one `cloudrp slice` run (--report FILE).
//
// Input: the cloud as read and its file name, the parameters the slicer ran with (their
// thickness limits already narrowed by a machine profile, if any: `profile` names the
// file and `machine` the machine, both "" when none), the contour method as the operator
// named it, the slicer's result, the stack as written and its measure (stack_measure.h),
// and the run's times (s). Output: an object with
//   tool, cloud {file, format, points, points_kept, bbox}, params {tol, method,
//   min_layer, max_layer, step, build_dir, profile, machine}, frame {rotation, z_shift},
//   layers (layer_table_json, with each layer's rough_thickness and candidates),
//   totals (shape_error_totals_json), outliers (outliers_json), unheld_layers,
//   ansas_fallback_layers, times_s {load, tree_and_spacing, outliers, frame,
//   sort_and_slope (the z order, the normals, the scanned-surface model's tree),
//   scan_surface (its planes), layers, measure, write, total}.
// Lengths in mm.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "slicer/cloud/point_cloud.h"
#include "slicer/report/stack_measure.h"
#include "slicer/slicing/slice_cloud.h"

namespace cloudrp {

struct SliceRunTimes {
  double load_s = 0, measure_s = 0, write_s = 0, total_s = 0;  // the rest: SliceResult::times
};

struct SliceReportInput {
  const std::string& cloud_file;
  const PointCloud& cloud;
  const SliceParams& params;
  const std::string& method;   // as the operator named it
  const std::string& profile;  // machine profile file, "" for none
  const std::string& machine;  // its machine's name, "" for none
  const SliceResult& result;
  const LayerStack& stack;     // as written
  const StackMeasure& measure;
  SliceRunTimes times;
};

nlohmann::json slice_report_json(const SliceReportInput& in);

}  // namespace cloudrp
