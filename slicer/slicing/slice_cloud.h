// slice_cloud.h — the whole slicer: a point cloud in, a layer stack of variable
// thickness out, every point within ε of the layered solid wherever that is achievable.
//
//   SliceResult r = slice_cloud(cloud, params, progress);
//
// Pipeline (free functions, each in its own file):
//   detect_outliers (on the cloud as read; one k-d tree, which also gives the point
//   spacing; the outliers are left out of everything below, and returned)
//   → build_frame (rotate the build direction to +z, platform at the lowest point)
//   → ZSortedCloud → ThicknessSearch layer by layer (rough slicing by band widths,
//   medial points, contours by the chosen method, fine slicing by the true 3D error)
//   → LayerStack → measure_shape_error (the same measure `cloudrp check` uses).
//
// Units mm. Deterministic for a given input and parameters (also across thread counts).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "slicer/cloud/outliers.h"
#include "slicer/cloud/point_cloud.h"
#include "slicer/error/scan_surface.h"
#include "slicer/error/shape_error.h"
#include "core/layer_stack.h"
#include "slicer/slicing/build_frame.h"
#include "slicer/slicing/contour_method.h"

namespace cloudrp {

struct SliceParams {
  double tol = 0.1;                     // ε: shape tolerance, mm
  double min_layer = 0.04;              // thinnest layer, mm
  double max_layer = std::numeric_limits<double>::infinity();  // thickest layer, mm
  double step = 0.0;                    // machine thickness step, mm (0: any)
  ContourMethod method = ContourMethod::was;
  Eigen::Vector3d build_dir{0, 0, 1};   // build direction in cloud coordinates
  double band_factor = 1.0;             // rough-slicing band tolerance, in units of ε
  double sort_radius_factor = 1.0;      // tangent-walk radius, in units of ε
  double curve_factor = 0.5;            // WAS curve-step 2D tolerance, in units of ε
  double precision = 0.04;              // relative precision of the fine thickness search
  double flat_nz = 0.0;                 // |n_z| above which a surface counts as horizontal; 0: from
                                        // min_layer / ε (slice_cloud.cpp), 0.9 (26°) to level_nz
  double level_nz = 0.996;              // ... and level (~5°): the walls' second tracing (thickness_search.h)
  bool measure = true;                  // measure the finished stack (measure_shape_error)
  OutlierParams outliers;               // stray points left out before slicing (enabled: --outliers auto)
};

// Progress: fraction of the height done (0..1) and a short label ("layer 12").
using SliceProgress = std::function<void(double fraction, const std::string& label)>;

struct SliceStageTimes {
  double tree_s = 0;      // the k-d tree over the cloud and the point spacing
  double outliers_s = 0;  // the outlier detection on that tree (and the kept points' spacing)
  double frame_s = 0, sort_s = 0, layers_s = 0, measure_s = 0;
  double scan_s = 0;  // every point's plane of the scanned-surface model (its tree is built in sort_s)
};

struct SliceResult {
  LayerStack stack;            // build coordinates
  BuildFrame frame;            // cloud -> build coordinates (the platform at the lowest kept point)
  CloudPoints build_points;    // the kept points (the cloud without its outliers), build coordinates
  OutlierResult outliers;      // rows of the input cloud left out, and why
  CloudPoints outlier_points;  // those rows in build coordinates (#outliers by 3, mm)
  ShapeError error;            // measured on the final stack, all points (if params.measure)
  SliceStageTimes times;
  std::vector<double> rough_thickness;     // per layer, mm
  std::vector<std::size_t> candidates;     // fine-search evaluations per layer
  // Layers where no thickness held within ε when the search sized them, and which the
  // final stack still leaves beyond ε one way or the other (a layer whose top points the
  // layer above's cap came to hold is not one; with params.measure off, every layer the
  // search could not hold).
  std::vector<std::size_t> unheld_layers;
  std::vector<std::size_t> ansas_fallback_layers;  // --method ansas: layers with WAS's walls
  double spacing = 0.0;                    // estimated point spacing, mm
  double flat_nz = 0.0;                    // the |n_z| above which surfaces were left to caps
  // The judge's model of the scanned surface (of build_points, ε/2 settle; its planes
  // fitted): measure the stack against it rather than build another (it holds its own
  // copy of the points).
  std::shared_ptr<const ScanSurface> scan;
};

// Throws std::invalid_argument for unusable parameters (tol <= 0, min > max, ...).
// The thinnest layer when the operator names none: ε/4, within 0.01..0.2 mm (a quarter
// of the tolerance resolves a cap's step; a machine's profile narrows it further).
double default_min_layer(double tol_mm);

SliceResult slice_cloud(const PointCloud& cloud, const SliceParams& params,
                        const SliceProgress& progress = {});

}  // namespace cloudrp
