#include "slicer/report/slice_report.h"

#include "slicer/report/layer_table.h"
#include "slicer/report/outlier_table.h"

namespace cloudrp {

nlohmann::json slice_report_json(const SliceReportInput& in) {
  const SliceParams& p = in.params;
  const SliceResult& r = in.result;
  const StackMeasure& m = in.measure;
  nlohmann::json j;
  j["tool"] = "cloudrp slice";
  const BoundingBox box = bounding_box(in.cloud.points);
  j["cloud"] = {{"file", in.cloud_file},
                {"format", in.cloud.format},
                {"points", in.cloud.size()},
                {"points_kept", r.build_points.rows()},
                {"bbox", {{box.min.x(), box.min.y(), box.min.z()}, {box.max.x(), box.max.y(), box.max.z()}}}};
  j["params"] = {{"tol", p.tol},
                 {"method", in.method},
                 {"min_layer", p.min_layer},
                 {"max_layer", json_number(p.max_layer)},
                 {"step", p.step},
                 {"build_dir", {p.build_dir.x(), p.build_dir.y(), p.build_dir.z()}},
                 {"profile", in.profile},
                 {"machine", in.machine}};
  const Eigen::Matrix3d& R = r.frame.rotation;
  j["frame"] = {{"rotation", {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
                {"z_shift", r.frame.z_shift}};
  nlohmann::json layers = layer_table_json(in.stack, m.err, &m.stray, &m.part);
  for (std::size_t k = 0; k < layers.size() && k < r.rough_thickness.size(); ++k) {
    layers[k]["rough_thickness"] = r.rough_thickness[k];
    layers[k]["candidates"] = r.candidates[k];
  }
  j["layers"] = std::move(layers);
  j["totals"] = shape_error_totals_json(in.stack, m.err, p.tol, &m.stray, &m.part);
  j["outliers"] = outliers_json(r.outliers, p.outliers, in.cloud.points, &m.outlier_dist);
  j["unheld_layers"] = r.unheld_layers;
  j["ansas_fallback_layers"] = r.ansas_fallback_layers;
  j["times_s"] = {{"load", in.times.load_s},
                  {"tree_and_spacing", r.times.tree_s},
                  {"outliers", r.times.outliers_s},
                  {"frame", r.times.frame_s},
                  {"sort_and_slope", r.times.sort_s},
                  {"scan_surface", r.times.scan_s},
                  {"layers", r.times.layers_s},
                  {"measure", in.times.measure_s},
                  {"write", in.times.write_s},
                  {"total", in.times.total_s}};
  return j;
}

}  // namespace cloudrp
