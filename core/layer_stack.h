// layer_stack.h — the sliced model: layers of variable thickness, each a set of
// closed planar contours.
//
// Build coordinates, mm: x and y as in the cloud (after the build-direction rotation,
// if any); z measured from the build platform, which touches the cloud's lowest point
// along the build direction. Layers are in ascending z and contiguous: layer i spans
// [z_bottom(i), z_top] with z_bottom(i) = z_top of layer i-1 (z_platform for i = 0).
// Only z_top is stored, as in a CLI file ($$LAYER/z is the top of the layer).
//
// Contours are closed (first vertex not repeated), fixed-point (coord.h), outer loops
// counter-clockwise and holes clockwise seen from +z: orientation IS the outer/hole flag.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "core/coord.h"

namespace cloudrp {

struct Contour {
  Path points;   // closed loop, first vertex not repeated; CCW outer, CW hole
  int part = 1;  // part id (CLI $$LABEL id); our slicer writes everything as part 1
};

// Content other writers put in CLI files, kept so that convert round-trips it.
// Our slicer never produces these.
struct OpenPolyline {
  Path points;  // open: first and last vertex differ (CLI dir 2)
  int part = 1;
};
struct Hatches {
  std::vector<Point2> ends;  // pairs: segment k runs from ends[2k] to ends[2k+1]
  int part = 1;
};

struct Layer {
  double z_top = 0.0;                  // mm, top of the layer (build coordinates)
  std::vector<Contour> contours;       // closed loops
  std::vector<OpenPolyline> open_polylines;
  std::vector<Hatches> hatches;

  // Measured when known (NaN otherwise), mm: the largest distance of this slab's cloud
  // points to the layered solid (err_3d) and to this layer's own contours in 2D (err_2d).
  double err_3d = std::numeric_limits<double>::quiet_NaN();
  double err_2d = std::numeric_limits<double>::quiet_NaN();
  std::size_t points = 0;  // cloud points in the slab (0 when unknown)
};

struct LayerLabel {
  int part = 1;
  std::string name = "cloudrp";
};

struct LayerStack {
  std::vector<Layer> layers;      // ascending z_top
  double z_platform = 0.0;        // z_bottom of the first layer, mm
  std::vector<LayerLabel> labels{LayerLabel{}};

  std::size_t size() const { return layers.size(); }
  bool empty() const { return layers.empty(); }
  double z_bottom(std::size_t i) const { return i == 0 ? z_platform : layers[i - 1].z_top; }
  double thickness(std::size_t i) const { return layers[i].z_top - z_bottom(i); }
  double height() const { return layers.empty() ? 0.0 : layers.back().z_top - z_platform; }
};

// Index of the layer whose slab [z_bottom, z_top) holds z, or size() if none.
// The top layer's slab is closed at the top. Binary search, O(log n).
std::size_t layer_at(const LayerStack& stack, double z_mm);

// The layer's closed contours as a region (its paths, in order).
Paths contour_paths(const Layer& layer);

}  // namespace cloudrp
