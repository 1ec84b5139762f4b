// cloudrp slice CLOUD -o OUT.cli --tol EPS [...] — slice a point cloud directly into
// variable-thickness layers (slicer/slicing/slice_cloud.h) and write the layer stack,
// with a JSON report, layer drawings, error/thickness plots and an STL on request.
//
// The figures reported are measured on the stack exactly as written: the stack is
// passed through the CLI writer and reader (float32 in file units) before measuring,
// so `cloudrp check` on the written file prints the same numbers.
// Stray points (slicer/cloud/outliers.h) are left out before slicing unless
// --outliers off: the part is made for the kept points, every figure is measured on
// them, one line says how many were left out, the report's `outliers` object lists them
// (with their distance to the part), and the layer drawings and the error chart mark
// them in their own colour.
// Exit: 0 every kept point within ε; 3 written, but some points beyond ε (the report
// says where); 1 bad input; 2 usage.
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "slicer/slicing/parse_build_direction.h"
#include "app/command_registry.h"
#include "app/outlier_options.h"
#include "app/progress_bar.h"
#include "config/machine_profile.h"
#include "machine/slice_limits.h"
#include "slicer/cloud/read_cloud.h"
#include "slicer/cloud/validate_for_slicing.h"
#include "slicer/error/part_surface_error.h"
#include "slicer/error/scan_surface.h"
#include "slicer/error/shape_error.h"
#include "core/atomic_file.h"
#include "slicer/layers/read_cli.h"
#include "slicer/layers/write_cli.h"
#include "slicer/layers/write_stl.h"
#include "slicer/layers/write_svg.h"
#include "slicer/report/layer_plots.h"
#include "slicer/report/slice_report.h"
#include "slicer/report/stack_measure.h"
#include "slicer/report/outlier_table.h"
#include "slicer/slicing/slice_cloud.h"

namespace cloudrp::app {
namespace {

struct SliceOptions {
  std::string cloud, out, method = "was", build_dir = "0,0,1", profile, report, svg, plots, stl;
  double tol = 0;
  std::optional<double> min_layer, max_layer;
  bool binary = false;
  int threads = 0;
  OutlierOptions outliers;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ddmmyy from SOURCE_DATE_EPOCH when set (reproducible files), else "" (today).
std::string file_date() {
  const char* e = std::getenv("SOURCE_DATE_EPOCH");
  if (!e) return "";
  const std::time_t t = static_cast<std::time_t>(std::strtoll(e, nullptr, 10));
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:02d}{:02d}{:02d}", tm.tm_mday, tm.tm_mon + 1, tm.tm_year % 100);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path, false);
  f.stream() << text;
  f.commit();
}

int run_slice(const SliceOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  std::optional<tbb::global_control> limit;
  if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, o.threads);

  SliceParams p;
  p.tol = o.tol;
  p.measure = false;  // measured below, on the stack as written
  const auto method = parse_contour_method(o.method);
  if (!method) throw std::invalid_argument("--method must be 'was' or 'ansas', not '" + o.method + "'");
  p.method = *method;
  p.build_dir = parse_build_direction(o.build_dir);
  p.outliers = o.outliers.params();
  // Thickness limits: the flags, narrowed by the machine profile when one is given.
  p.min_layer = o.min_layer.value_or(default_min_layer(o.tol));
  if (o.max_layer) p.max_layer = *o.max_layer;
  std::string machine;
  if (!o.profile.empty()) {
    const config::MachineProfile prof = config::load_profile(o.profile);
    machine = prof.name;
    cloudrp::machine::limit_to_machine(p, prof);
  }

  auto t0 = std::chrono::steady_clock::now();
  const PointCloud cloud = read_cloud(o.cloud);
  validate_for_slicing(cloud);
  const double load_s = seconds_since(t0);

  ProgressBar bar("slicing");
  SliceResult r = slice_cloud(cloud, p, [&](double f, const std::string& label) { bar.update(f, label); });
  bar.finish();

  // The stack exactly as the file will hold it, then its measured errors.
  t0 = std::chrono::steady_clock::now();
  CliWriteOptions wo;
  wo.binary = o.binary;
  wo.date = file_date();
  const std::string bytes = write_cli_to_string(r.stack, wo);
  LayerStack stack = read_cli_from_memory(
      std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), o.out);
  // The search's own model of the scanned surface (as it judged; its planes fitted).
  std::shared_ptr<const ScanSurface> own;
  if (!r.scan) own = std::make_shared<const ScanSurface>(r.build_points, judge_scan_params(o.tol));
  const StackMeasure m = measure_stack(stack, r.build_points, r.outlier_points, r.scan ? *r.scan : *own, o.tol);
  store_shape_error(stack, m.err);
  const ShapeError& err = m.err;
  const PartSurfaceError& part = m.part;
  const std::vector<double>& outlier_dist = m.outlier_dist;
  const double measure_s = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  write_text(o.out, bytes);
  if (!o.stl.empty()) write_stl(stack, o.stl);
  if (!o.plots.empty()) {
    std::filesystem::create_directories(o.plots);
    std::vector<Eigen::Vector2d> marks;  // (z, distance to the part) of every stray
    for (Eigen::Index i = 0; i < r.outlier_points.rows(); ++i)
      marks.emplace_back(r.outlier_points(i, 2), outlier_dist[static_cast<std::size_t>(i)]);
    write_text(std::filesystem::path(o.plots) / "error.svg", error_per_layer_svg(stack, o.tol, &marks, &part));
    write_text(std::filesystem::path(o.plots) / "thickness.svg", thickness_per_layer_svg(stack));
  }
  if (!o.svg.empty()) {
    SvgOptions so;
    so.points.resize(stack.size());
    for (Eigen::Index i = 0; i < r.build_points.rows(); ++i) {
      const std::size_t k = layer_at(stack, r.build_points(i, 2));
      if (k < stack.size()) so.points[k].emplace_back(r.build_points(i, 0), r.build_points(i, 1));
    }
    // Strays on the layer of their height (below the platform: the first; above the
    // top: the last).
    if (!r.outliers.empty() && !stack.empty()) {
      so.outliers.resize(stack.size());
      for (Eigen::Index i = 0; i < r.outlier_points.rows(); ++i) {
        const double z = r.outlier_points(i, 2);
        std::size_t k = layer_at(stack, z);
        if (k >= stack.size()) k = z < 0 ? 0 : stack.size() - 1;
        so.outliers[k].emplace_back(r.outlier_points(i, 0), r.outlier_points(i, 1));
      }
    }
    write_layer_svgs(stack, o.svg, so);
  }
  const double write_s = seconds_since(t0);
  const double total_s = seconds_since(t_start);

  if (!o.report.empty()) {
    const SliceReportInput in{o.cloud, cloud, p, o.method, o.profile, machine, r, stack, m,
                              {load_s, measure_s, write_s, total_s}};
    write_text(o.report, slice_report_json(in).dump(1) + "\n");
  }

  std::size_t vertices = 0;
  for (const Layer& l : stack.layers)
    for (const Contour& c : l.contours) vertices += c.points.size();
  fmt::print("{}: {} layers, {} vertices, height {:.4f} mm; scan -> part {:.4f} mm, part -> scan "
             "{:.4f} mm (tol {} mm); {:.2f} s\n",
             o.out, stack.size(), vertices, stack.height(), err.max_3d, part.total.worst, o.tol, total_s);
  if (!r.outliers.empty())
    fmt::print("{}, see the report{}\n", outliers_line(r.outliers),
               o.report.empty() ? " (--report FILE lists them)" : " " + o.report);
  if (!r.ansas_fallback_layers.empty()) {
    // An operator who asked for ANSAS is told where its loops were not used.
    std::string which;
    for (std::size_t k = 0; k < r.ansas_fallback_layers.size() && k < 8; ++k)
      which += (k ? ", " : "") + std::to_string(r.ansas_fallback_layers[k]);
    if (r.ansas_fallback_layers.size() > 8) which += ", ...";
    fmt::print("ANSAS: {} of {} layers use WAS's loops (ANSAS closed none, or none held): {}\n",
               r.ansas_fallback_layers.size(), stack.size(), which);
  }
  int rc = 0;
  if (err.over_tol > 0) {
    fmt::print(stderr,
               "cloudrp slice: warning: {} of {} points lie beyond {} mm of the part "
               "(worst {:.4f} mm); see the report's per-layer err_3d\n",
               err.over_tol, err.points, o.tol, err.max_3d);
    rc = 3;
  }
  if (part.total.worst > o.tol) {
    fmt::print(stderr,
               "cloudrp slice: warning: {:.2f}% of the part's surface lies beyond {} mm of the scan "
               "(worst {:.4f} mm, layer {}); see the report's per-layer part_err\n",
               part.total.area > 0 ? 100.0 * part.total.area_over / part.total.area : 0.0, o.tol,
               part.total.worst, part.worst_layer);
    rc = 3;
  }
  return rc;
}

}  // namespace
}  // namespace cloudrp::app

CLOUDRP_COMMAND(slice, 30, "Slice a point cloud into variable-thickness layers within a tolerance",
                [](CLI::App& sub) -> cloudrp::app::Runner {
                  auto o = std::make_shared<cloudrp::app::SliceOptions>();
                  sub.add_option("cloud", o->cloud, "cloud file: PLY, XYZ/TXT, CSV or PCD")->required();
                  sub.add_option("-o,--output", o->out, "layer stack to write (CLI 2.0)")->required();
                  sub.add_option("--tol", o->tol, "shape tolerance epsilon, mm: every point within it of the layered model")
                      ->required()
                      ->check(CLI::PositiveNumber);
                  sub.add_option("--method", o->method, "contour method: was (wavelets, default) or ansas");
                  sub.add_option("--min-layer", o->min_layer, "thinnest layer, mm (default tol/4, 0.01..0.2)")
                      ->check(CLI::PositiveNumber);
                  sub.add_option("--max-layer", o->max_layer, "thickest layer, mm (default: no limit)")
                      ->check(CLI::PositiveNumber);
                  sub.add_option("--build-dir", o->build_dir, "build direction X,Y,Z in cloud coordinates (default 0,0,1)");
                  sub.add_option("--profile", o->profile, "machine profile (YAML): its thickness limits and step apply");
                  sub.add_flag("--binary", o->binary, "write binary CLI (default ASCII)");
                  sub.add_option("--report", o->report, "write a JSON report: per-layer figures, totals, times");
                  sub.add_option("--svg", o->svg, "write one SVG per layer (contours over the points) and a contact sheet into DIR");
                  sub.add_option("--plots", o->plots, "write error.svg and thickness.svg (per layer against z) into DIR");
                  sub.add_option("--stl", o->stl, "write the extruded stack as STL");
                  sub.add_option("--threads", o->threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
                  cloudrp::app::add_outlier_options(sub, o->outliers);
                  return [o] { return cloudrp::app::run_slice(*o); };
                });
