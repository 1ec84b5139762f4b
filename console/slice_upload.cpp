#include "console/slice_upload.h"


#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <span>
#include <stdexcept>

#include "machine/slice_limits.h"
#include "slicer/error/shape_error.h"
#include "slicer/layers/read_cli.h"
#include "slicer/layers/write_cli.h"
#include "slicer/report/layer_plots.h"
#include "slicer/report/stack_measure.h"
#include "slicer/slicing/parse_build_direction.h"
#include "slicer/slicing/slice_cloud.h"

namespace cloudrp::console {
namespace {

double positive_mm(const std::string& field, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(fmt::format("{}: '{}' is not a length > 0 mm", field, text));
  return v;
}

}  // namespace

nlohmann::json slice_settings(const std::map<std::string, std::string>& f) {
  nlohmann::json s;
  const auto get = [&](const char* k) -> const std::string* {
    const auto it = f.find(k);
    return it == f.end() || it->second.empty() ? nullptr : &it->second;
  };
  const std::string* tol = get("tol");
  if (!tol) throw std::invalid_argument("tol: a cloud needs a shape tolerance in mm (tol)");
  s["tol"] = positive_mm("tol", *tol);
  const std::string* method = get("method");
  s["method"] = method ? *method : "was";
  if (!parse_contour_method(s["method"].get<std::string>()))
    throw std::invalid_argument(fmt::format("method: must be 'was' or 'ansas', not '{}'", *method));
  if (const std::string* v = get("min_layer")) s["min_layer"] = positive_mm("min_layer", *v);
  if (const std::string* v = get("max_layer")) s["max_layer"] = positive_mm("max_layer", *v);
  const std::string* dir = get("build_dir");
  s["build_dir"] = dir ? *dir : "0,0,1";
  parse_build_direction(s["build_dir"].get<std::string>());  // throws with its message
  return s;
}

SlicedUpload slice_for_machine(const PointCloud& cloud, const nlohmann::json& s,
                               const config::MachineProfile& machine,
                               const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  SliceParams p;
  p.tol = s.at("tol").get<double>();
  p.measure = false;  // measured below, on the stack as written
  p.method = *parse_contour_method(s.at("method").get<std::string>());
  p.build_dir = parse_build_direction(s.at("build_dir").get<std::string>());
  p.min_layer = s.contains("min_layer") ? s["min_layer"].get<double>() : default_min_layer(p.tol);
  if (s.contains("max_layer")) p.max_layer = s["max_layer"].get<double>();
  machine::limit_to_machine(p, machine);

  const SliceResult r = slice_cloud(cloud, p, [&](double f, const std::string&) {
    if (progress) progress(f);
  });
  SlicedUpload out;
  out.cli = write_cli_to_string(r.stack, {});
  LayerStack stack = read_cli_from_memory(
      std::span(reinterpret_cast<const std::uint8_t*>(out.cli.data()), out.cli.size()), "sliced.cli");
  // Both halves, measured as `cloudrp slice` and `check` measure them (stack_measure.h).
  std::shared_ptr<const ScanSurface> own;
  if (!r.scan) own = std::make_shared<const ScanSurface>(r.build_points, judge_scan_params(p.tol));
  const StackMeasure m = measure_stack(stack, r.build_points, r.outlier_points, r.scan ? *r.scan : *own, p.tol);
  const ShapeError& err = m.err;
  store_shape_error(stack, err);
  out.error_svg = error_per_layer_svg(stack, p.tol, nullptr, &m.part);
  out.thickness_svg = thickness_per_layer_svg(stack);
  out.summary = {{"layers", stack.size()},
                 {"height_mm", stack.height()},
                 {"max_error_mm", err.max_3d},
                 {"points_over_tol", err.over_tol},
                 {"part_error_mm", m.part.total.worst},
                 {"part_over_fraction", m.part.total.area > 0 ? m.part.total.area_over / m.part.total.area : 0.0},
                 {"within_tol", err.over_tol == 0 && m.part.total.worst <= p.tol},
                 {"points", cloud.size()},
                 {"points_kept", r.build_points.rows()},
                 {"outliers", r.outlier_points.rows()},
                 {"min_layer_mm", p.min_layer},
                 {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  return out;
}

}  // namespace cloudrp::console
