// slice_upload.h — a cloud job's slicing: the operator's settings read from the upload
// form, and the cloud sliced for the job's machine.
//
// Settings (form fields, all text): tol (mm, > 0, required), method ("was" default or
// "ansas"), min_layer (mm, default tol/4 within 0.01..0.2, as `cloudrp slice`),
// max_layer (mm, default none), build_dir ("X,Y,Z", default "0,0,1"). Read into JSON by
// slice_settings(); a bad value is std::invalid_argument with one line naming the field.
// slice_for_machine(): the thickness limits narrowed to the machine
// (machine/slice_limits.h), then slicer/slicing/slice_cloud.h with the progress callback;
// the stack is passed through the CLI writer and reader (as `cloudrp slice` writes it) and
// measured on that, so the figures are the file's. Output: the CLI file's bytes, the
// error and thickness charts (SVG) and a summary {layers, height_mm, max_error_mm (scan
// → part), points_over_tol, part_error_mm (part → scan), part_over_fraction (of the
// part's surface), within_tol (both halves), points, points_kept, outliers, min_layer_mm,
// seconds}. Throws what the slicer throws.
#pragma once

#include <functional>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "config/machine_profile.h"
#include "slicer/cloud/point_cloud.h"

namespace cloudrp::console {

// fields: form field name -> value, only those the operator gave.
nlohmann::json slice_settings(const std::map<std::string, std::string>& fields);

struct SlicedUpload {
  std::string cli;            // the job, CLI 2.0 ASCII
  std::string error_svg;      // error per layer against z
  std::string thickness_svg;  // thickness per layer against z
  nlohmann::json summary;
};

SlicedUpload slice_for_machine(const PointCloud& cloud, const nlohmann::json& settings,
                               const config::MachineProfile& machine,
                               const std::function<void(double fraction)>& progress);

}  // namespace cloudrp::console
