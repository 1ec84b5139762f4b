#include "slicer/slicing/slice_cloud.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "slicer/cloud/cloud_kdtree.h"
#include "slicer/cloud/outliers.h"
#include "slicer/cloud/point_spacing.h"
#include "slicer/error/scan_surface.h"
#include "slicer/error/part_surface_error.h"
#include "slicer/slicing/slope_shift.h"
#include "slicer/slicing/surface_slope.h"
#include "slicer/slicing/thickness_search.h"
#include "slicer/slicing/z_sorted_cloud.h"

namespace cloudrp {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check_params(const SliceParams& p) {
  if (!(p.tol > 0) || !std::isfinite(p.tol)) throw std::invalid_argument("--tol must be > 0 mm");
  if (!(p.min_layer > 0) || !std::isfinite(p.min_layer))
    throw std::invalid_argument("--min-layer must be > 0 mm");
  if (!(p.max_layer >= p.min_layer))
    throw std::invalid_argument("--max-layer must be >= --min-layer");
  if (p.step < 0 || !std::isfinite(p.step)) throw std::invalid_argument("thickness step must be >= 0");
}
}  // namespace

double default_min_layer(double tol_mm) { return std::clamp(tol_mm / 4.0, 0.01, 0.2); }

SliceResult slice_cloud(const PointCloud& cloud, const SliceParams& params,
                        const SliceProgress& progress) {
  check_params(params);
  check_outlier_params(params.outliers);
  SliceResult res;
  // One k-d tree over the cloud as read: the point spacing and the outlier detection
  // both query it. The part is made of the kept points only; the platform is at the
  // lowest of them (a stray below the part does not lift it).
  auto t0 = std::chrono::steady_clock::now();
  const CloudPoints* kept = &cloud.points;
  CloudPoints kept_storage;
  if (cloud.points.rows() >= 2) {
    const CloudKdTree tree(cloud.points);
    res.spacing = point_spacing(cloud.points, tree, nullptr);
    res.times.tree_s = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    res.outliers = detect_outliers(cloud.points, tree, res.spacing, params.outliers);
    if (!res.outliers.empty()) {
      kept_storage = kept_points(cloud.points, res.outliers);
      kept = &kept_storage;
      const std::vector<std::uint8_t> drop = outlier_mask(res.outliers, static_cast<std::size_t>(cloud.points.rows()));
      res.spacing = point_spacing(cloud.points, tree, &drop);  // of the kept points
    }
  }
  res.times.outliers_s = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  res.frame = build_frame(*kept, params.build_dir);
  res.build_points = res.frame.apply(*kept);
  res.outlier_points = res.frame.apply(outlier_points(cloud.points, res.outliers));
  res.times.frame_s = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  // Three independent reads of the kept points, run side by side (each deterministic):
  // the z order, the near-horizontal surfaces at the scale of ε, and the scanned surface
  // the judge measures the part against (its k-d tree is built on one thread: beside the
  // other two it costs little wall time).
  std::optional<ZSortedCloud> sorted_storage;
  std::vector<Eigen::Vector3f> normals;
  std::vector<float> variation, tilt_sd;
  tbb::parallel_invoke([&] { sorted_storage.emplace(res.build_points); },
                       [&] { normals = surface_normals(res.build_points, params.tol, &variation, &tilt_sd); },
                       [&] { res.scan = std::make_shared<const ScanSurface>(res.build_points, judge_scan_params(params.tol)); });
  const ZSortedCloud& sorted = *sorted_storage;
  // Which surfaces are caps' business. A surface at angle α from the horizontal lays a
  // band of points t / tan α wide into a slab of thickness t. At the thinnest slab that
  // band is under ε — a wall can follow it — exactly when tan α >= min_layer / ε; a
  // flatter surface cannot be a wall at any thickness the search may choose, and is left
  // to the caps. (Not below 26°, the earlier fixed rule: the thesis's clouds at their
  // minimum layers; not above level_nz.) A fixed 26° took the cow's belly, at ε 0.7 and
  // a 0.1 mm minimum, for caps: its rings of wall points broke where it meets the legs.
  const double flat_nz = params.flat_nz > 0
                             ? params.flat_nz
                             : std::clamp(1.0 / std::hypot(1.0, params.min_layer / params.tol), 0.9, params.level_nz);
  res.flat_nz = flat_nz;
  std::vector<std::uint8_t> flat(sorted.size()), level(sorted.size()), gentle(sorted.size());
  std::vector<Eigen::Vector3f> sorted_normals(sorted.size());
  std::vector<float> sorted_variation(sorted.size()), sorted_tilt_sd(sorted.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    sorted_normals[i] = normals[sorted.original_index(i)];
    sorted_variation[i] = variation[sorted.original_index(i)];
    sorted_tilt_sd[i] = tilt_sd[sorted.original_index(i)];
    const double nz = std::fabs(static_cast<double>(sorted_normals[i].z()));
    flat[i] = nz >= flat_nz ? 1 : 0;
    level[i] = nz >= params.level_nz ? 1 : 0;
    gentle[i] = nz >= 0.5 ? 1 : 0;  // within 60° of level
  }
  const std::vector<Eigen::Vector2f> shift = slope_shift(sorted_normals, sorted_variation, 0.05, 0.3, 2.0, sorted_tilt_sd);
  res.times.sort_s = seconds_since(t0);

  ThicknessSearchParams tp;
  tp.tol = params.tol;
  tp.min_layer = params.min_layer;
  tp.max_layer = params.max_layer;
  tp.step = params.step;
  tp.band_tol = params.band_factor * params.tol;
  tp.cap_tol = params.tol;
  tp.precision = params.precision;
  // Walls of thin slabs are traced from a window at least ε tall, and at least four point
  // spacings: a sparse scan's thin slab is otherwise a few scattered rows of points.
  tp.contour_window = std::max(params.tol, 4.0 * res.spacing);
  tp.contour.method = params.method;
  tp.contour.tol = params.tol;
  tp.contour.curve_tol = params.curve_factor * params.tol;
  tp.contour.sort_radius = params.sort_radius_factor * params.tol;
  tp.contour.cap_cell = 0.5 * params.tol;
  // A cap's points close into one area when the closing disc holds a few of them: with
  // random sampling at median nearest-neighbour distance s (density ln 2 / (π s²)), a
  // disc of radius 2.7 s holds five on average. Cells of ε/2 and one cell of closing
  // leave the area of a scan sampled about as sparsely as ε full of holes.
  tp.contour.cap_close_cells = std::max(1, static_cast<int>(std::ceil(2.7 * res.spacing / tp.contour.cap_cell)));
  // Part → scan: every candidate's own surface is judged against the scanned surface.
  t0 = std::chrono::steady_clock::now();
  const ScanSurface& scan = *res.scan;
  // The judge touches nearly every point's plane: fitted all at once, in spatial order.
  scan.fit_all();
  res.times.scan_s = seconds_since(t0);
  tp.scan = &scan;
  tp.slope_shift = shift;
  tp.level = level;
  tp.gentle = gentle;
  tp.sliver_width = 0.5 * params.tol;
  tp.band_walls = true;
  tp.shadow_reading = true;
  // The shadow's closing: a disc of twice the caps' radius, 5.4 spacings. A rim of points
  // above a gentle slab's mid-plane has gaps a few spacings wide, and the caps' radius
  // left each a notch 0.3 mm deep: on a 25° slope, a cap 0.3 mm from the surface (a ball's
  // crown at ε 0.15, a 0.05 mm slab).
  tp.shadow_close_cells = 2 * tp.contour.cap_close_cells;
  // Through-holes: no point within 4 spacings of a column. With random sampling at
  // median spacing s (density ln 2 / (π s²)), a disc of radius 4s holds 11 points on
  // average; one face leaves it empty with probability e^-11 (2e-5 per cell).
  tp.through_hole_reach = std::max(4.0 * res.spacing, tp.contour.cap_cell);

  t0 = std::chrono::steady_clock::now();
  ThicknessSearch search(sorted, std::move(flat), tp, 0.0);
  const double height = std::max(sorted.z_max(), 1e-12);
  std::vector<LayerChoice> choices = search.run([&](double z_top) {
    if (progress) progress(std::min(1.0, z_top / height), "z " + std::to_string(z_top));
  });
  // A top layer left without contours holds no material: its points are held, within ε,
  // by the cap on top of the layer below (the search measured that). It is dropped; the
  // solid is the same, and its top lies within ε of the highest point. (Merging it into
  // the layer below would raise that layer's cap and lose the points just under it.)
  while (choices.size() > 1 && choices.back().contours.empty() && choices.back().within_tol)
    choices.pop_back();
  for (LayerChoice& c : choices) {
    Layer layer;
    layer.z_top = c.z_top;
    layer.points = c.points;
    for (Path& p : c.contours) layer.contours.push_back(Contour{std::move(p), 1});
    res.stack.layers.push_back(std::move(layer));
    res.rough_thickness.push_back(c.rough_thickness);
    res.candidates.push_back(c.candidates);
    if (!c.within_tol) res.unheld_layers.push_back(res.stack.size() - 1);
    if (c.wall_fallback) res.ansas_fallback_layers.push_back(res.stack.size() - 1);
  }
  res.times.layers_s = seconds_since(t0);

  if (params.measure) {
    t0 = std::chrono::steady_clock::now();
    res.error = measure_shape_error(res.stack, res.build_points, params.tol);
    store_shape_error(res.stack, res.error);
    if (!res.unheld_layers.empty()) {
      // The search's verdict was on the stack as it stood: after a backtrack a layer
      // sized strictly may leave points near its top that the next layer's cap then
      // holds. What stands is the final stack's figures, both halves, as `check` finds.
      const PartSurfaceError part = measure_part_surface_error(res.stack, scan, report_surface_params(params.tol));
      std::vector<std::size_t> still;
      for (const std::size_t k : res.unheld_layers)
        if (res.stack.layers[k].err_3d > params.tol || part.layers[k].all().worst > params.tol) still.push_back(k);
      res.unheld_layers = std::move(still);
    }
    res.times.measure_s = seconds_since(t0);
  }
  return res;
}

}  // namespace cloudrp
