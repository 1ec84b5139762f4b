// cloudrp check MODEL.cli CLOUD --tol EPS [--json] [--build-dir X,Y,Z] — measure any layer
// file against a cloud: per layer the true 3D distance of its slab's points to the
// layered solid and the thesis's 2D error (slicer/error/shape_error.h, the very measure
// `cloudrp slice` reports), plus the validity of every layer's contours.
// The cloud is put in build coordinates as the slicer does: the build direction (default
// +z) rotated to +z, the platform at the lowest point.
// Both halves of the tolerance are measured: scan → part (every cloud point within ε of
// the part's surface, err_3d) and part → scan (every point of the part's surface — walls
// over each slab's full height, the caps between layers, platform and top — within ε of
// the scanned surface, part_err; slicer/error/part_surface_error.h).
// Stray points (slicer/cloud/outliers.h; --outliers auto, the default, as `slice` does)
// are left out of the measure and listed apart, with their distance to the part: every
// figure above is for the kept points only, and the scanned surface is theirs. The build
// frame is that of the kept points (platform at the lowest of them), as in `slice`.
// Exit: 0 both halves within ε (for the kept points) and every contour valid; 3
// measured, but not so; 1 bad input; 2 usage. The `stray` column is how far each layer's contours run from the
// slab's points (within ε/2 above and below): about ε or less for contours that follow
// the cloud; more where a contour closes a gap in the scan.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "slicer/slicing/parse_build_direction.h"
#include "app/command_registry.h"
#include "app/outlier_options.h"
#include "slicer/cloud/read_cloud.h"
#include "slicer/cloud/validate_for_slicing.h"
#include "slicer/report/stack_measure.h"
#include "slicer/error/part_surface_error.h"
#include "slicer/error/scan_surface.h"
#include "slicer/error/shape_error.h"
#include "slicer/geometry/contour_validity.h"
#include "slicer/layers/read_cli.h"
#include "slicer/report/layer_table.h"
#include "slicer/report/outlier_table.h"
#include "slicer/slicing/build_frame.h"

namespace cloudrp::app {
namespace {

struct CheckOptions {
  std::string model, cloud, build_dir = "0,0,1";
  double tol = 0;
  bool json = false;
  OutlierOptions outliers;
};

constexpr std::size_t kOutliersPrinted = 20;  // text mode: the first this many, one line each

int run_check(const CheckOptions& o) {
  const LayerStack stack = read_cli(o.model);
  const PointCloud cloud = read_cloud(o.cloud);
  validate_for_slicing(cloud);
  const OutlierParams op = o.outliers.params();
  const OutlierResult outliers = detect_outliers(cloud.points, op);
  const CloudPoints kept = kept_points(cloud.points, outliers);
  const BuildFrame frame = build_frame(kept, parse_build_direction(o.build_dir));
  const CloudPoints pts = frame.apply(kept);
  const CloudPoints outlier_pts = frame.apply(outlier_points(cloud.points, outliers));
  const ScanSurface scan(pts, judge_scan_params(o.tol));  // as the search judges
  const StackMeasure m = measure_stack(stack, pts, outlier_pts, scan, o.tol);  // as `slice` measures
  const ShapeError& err = m.err;
  const std::vector<double>& stray = m.stray;
  const PartSurfaceError& part = m.part;
  const std::vector<double>& outlier_dist = m.outlier_dist;

  nlohmann::json invalid = nlohmann::json::array();
  for (std::size_t k = 0; k < stack.size(); ++k) {
    for (const std::string& problem : contour_problems(contour_paths(stack.layers[k]), 5))
      invalid.push_back({{"layer", k}, {"problem", problem}});
  }
  const bool part_ok = part.total.worst <= o.tol;
  const bool ok = err.over_tol == 0 && part_ok && invalid.empty();

  if (o.json) {
    nlohmann::json j;
    j["model"] = o.model;
    j["cloud"] = o.cloud;
    j["layers"] = layer_table_json(stack, err, &stray, &part);
    j["totals"] = shape_error_totals_json(stack, err, o.tol, &stray, &part);
    j["invalid_contours"] = invalid;
    j["points_in_file"] = cloud.size();
    j["points_measured"] = pts.rows();
    j["outliers"] = outliers_json(outliers, op, cloud.points, &outlier_dist);
    j["ok"] = ok;
    std::puts(j.dump(1).c_str());
  } else {
    fmt::print("{:>5} {:>10} {:>10} {:>9} {:>5} {:>8} {:>8} {:>9} {:>9} {:>9} {:>9} {:>7}  {}\n", "layer",
               "z_bottom", "z_top", "thick", "loops", "verts", "points", "err_3d", "err_2d", "stray",
               "part_err", "over%", "worst part point (x y z)");
    for (std::size_t k = 0; k < stack.size(); ++k) {
      std::size_t v = 0;
      for (const Contour& c : stack.layers[k].contours) v += c.points.size();
      const LayerShapeError& e = err.layers[k];
      const SurfacePatchError pe = part.layers[k].all();
      const std::string where = pe.samples ? fmt::format("{:.3f} {:.3f} {:.3f}", pe.where.x(), pe.where.y(), pe.where.z()) : "-";
      fmt::print("{:>5} {:>10.4f} {:>10.4f} {:>9.4f} {:>5} {:>8} {:>8} {:>9.4f} {:>9.4f} {:>9.4f} {:>9.4f} {:>7.2f}  {}{}\n", k,
                 stack.z_bottom(k), stack.layers[k].z_top, stack.thickness(k),
                 stack.layers[k].contours.size(), v, e.points, e.err_3d, e.err_2d, stray[k], pe.worst,
                 pe.area > 0 ? 100.0 * pe.area_over / pe.area : 0.0, where,
                 e.err_3d > o.tol || pe.worst > o.tol ? "  > tol" : "");
    }
    fmt::print("{} layers; {} points ({} outside the stack's z range); max error {:.4f} mm (3D), "
               "{:.4f} mm (2D); {} points beyond {} mm; {} contour problems\n",
               stack.size(), err.points, err.outside, err.max_3d, err.max_2d, err.over_tol, o.tol,
               invalid.size());
    fmt::print("part -> scan: worst {:.4f} mm (layer {}, at {:.3f} {:.3f} {:.3f}); {:.2f}% of the part's "
               "surface ({:.2f} mm²) beyond {} mm, in {} layers; {:.2f} mm² faces openings of the scan "
               "(no data there, not judged)\n",
               part.total.worst, part.worst_layer, part.total.where.x(), part.total.where.y(),
               part.total.where.z(), part.total.area > 0 ? 100.0 * part.total.area_over / part.total.area : 0.0,
               part.total.area_over, o.tol, part.layers_over, part.total.area_unscanned);
    for (const auto& p : invalid)
      fmt::print("  layer {}: {}\n", p["layer"].get<std::size_t>(), p["problem"].get<std::string>());
    if (outliers.empty()) {
      fmt::print("measured: all {} points of {} (--outliers {})\n", cloud.size(), o.cloud, o.outliers.mode);
    } else {
      fmt::print("measured: {} of {} points; the figures above and the tolerance are for them only. "
                 "{}, not measured against {} mm; their distance to the part:\n",
                 pts.rows(), cloud.size(), outliers_line(outliers), o.tol);
      for (std::size_t t = 0; t < outliers.size() && t < kOutliersPrinted; ++t) {
        const auto i = static_cast<Eigen::Index>(outliers.index[t]);
        fmt::print("  point {} ({:.4f} {:.4f} {:.4f}): {}, {:.4f} mm from the part\n", outliers.index[t],
                   cloud.points(i, 0), cloud.points(i, 1), cloud.points(i, 2),
                   outlier_rule_name(outliers.rule[t]), outlier_dist[t]);
      }
      if (outliers.size() > kOutliersPrinted)
        fmt::print("  ... and {} more (--json lists the first {})\n", outliers.size() - kOutliersPrinted,
                   kOutliersListed);
    }
  }
  return ok ? 0 : 3;
}

}  // namespace
}  // namespace cloudrp::app

CLOUDRP_COMMAND(check, 40, "Measure a layer file against a cloud: per-layer 3D and 2D error, contour validity",
                [](CLI::App& sub) -> cloudrp::app::Runner {
                  auto o = std::make_shared<cloudrp::app::CheckOptions>();
                  sub.add_option("model", o->model, "layer file (CLI 2.0, ASCII or binary)")->required();
                  sub.add_option("cloud", o->cloud, "cloud file: PLY, XYZ/TXT, CSV or PCD")->required();
                  sub.add_option("--tol", o->tol, "shape tolerance epsilon, mm")->required()->check(CLI::PositiveNumber);
                  sub.add_option("--build-dir", o->build_dir, "build direction X,Y,Z the model was sliced along (default 0,0,1)");
                  sub.add_flag("--json", o->json, "print one JSON object");
                  cloudrp::app::add_outlier_options(sub, o->outliers);
                  return [o] { return cloudrp::app::run_check(*o); };
                });
