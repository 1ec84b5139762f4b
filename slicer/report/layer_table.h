// layer_table.h — the per-layer figures of a measured stack, as JSON, shared by
// `cloudrp slice --report` and `cloudrp check --json` (the same function, so the two
// agree by construction).
//
// layer_table_json(stack, error): one object per layer:
//   index, z_bottom, z_top, thickness (mm), loops, vertices (closing point not counted),
//   points (cloud points in the slab), err_3d, err_2d (mm; null when unknown/infinite),
//   and stray (mm: the contours' largest distance to the slab's points, contour_stray.h)
//   when given; with the part → scan measure (part_surface_error.h), part_err (the
//   worst over the layer's walls and caps), part_over_fraction, part_where, and
//   walls / bottom_cap / top_cap each as patch_json.
// shape_error_totals_json(stack, error, tol): layers, loops, vertices, points,
//   points_outside (below the platform / above the top), max_err_3d, max_err_2d,
//   points_over_tol, within_tol, height, min/max thickness, worst point index; with the
//   part → scan measure: part_err_max, part_area_over, part_over_fraction, part_where,
//   part_worst_layer, part_layers_over, and within_tol covers both halves.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "slicer/error/part_surface_error.h"
#include "slicer/error/shape_error.h"
#include "core/layer_stack.h"

namespace cloudrp {

nlohmann::json layer_table_json(const LayerStack& stack, const ShapeError& error,
                                const std::vector<double>* stray = nullptr,
                                const PartSurfaceError* part = nullptr);
nlohmann::json shape_error_totals_json(const LayerStack& stack, const ShapeError& error,
                                       double tol, const std::vector<double>* stray = nullptr,
                                       const PartSurfaceError* part = nullptr);

// The part → scan figures of one surface patch: worst (mm), where ([x, y, z] mm),
// area and area_over (mm²), over_fraction (area_over / area).
nlohmann::json patch_json(const SurfacePatchError& e);

// A finite number as JSON, NaN or infinity as null.
nlohmann::json json_number(double v);

}  // namespace cloudrp
