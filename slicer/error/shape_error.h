// shape_error.h — measure how far a cloud lies from a layer stack.
//
// Input: the stack and the cloud in build coordinates (#P by 3, mm; see build_frame.h).
// Output, per layer: the number of cloud points in its slab [z_bottom, z_top) (the top
// slab closed), the largest true 3D distance of those points to the layered solid
// (err_3d, layered_solid.h) and the largest 2D distance of their projections to the
// layer's own contours (err_2d, the thesis's measure); and overall maxima, the index of
// the worst point, and the points outside the stack's z range (measured too, by 3D
// distance, and counted apart).
//
// This one function is what `cloudrp slice` reports and what `cloudrp check` prints:
// the same code, so the two agree by construction. Parallel over points (TBB),
// deterministic.
#pragma once

#include <cstddef>
#include <vector>

#include "slicer/cloud/point_cloud.h"
#include "core/layer_stack.h"

namespace cloudrp {

struct LayerShapeError {
  std::size_t points = 0;
  double err_3d = 0.0;  // mm; 0 for a layer with no points
  double err_2d = 0.0;  // mm
};

struct ShapeError {
  std::vector<LayerShapeError> layers;
  double max_3d = 0.0;          // over all points, mm
  double max_2d = 0.0;          // over points inside the z range, mm
  std::size_t worst_point = 0;  // index of the point with max_3d
  std::size_t points = 0;
  std::size_t outside = 0;      // points below the platform or above the top
  double max_3d_outside = 0.0;
  std::size_t over_tol = 0;     // points with 3D distance > tol (when tol > 0 was given)
};

ShapeError measure_shape_error(const LayerStack& stack, const CloudPoints& build_points,
                               double tol = 0.0);

// Copy the per-layer figures into the stack (Layer::err_3d, err_2d, points).
void store_shape_error(LayerStack& stack, const ShapeError& e);

}  // namespace cloudrp
