// raster_region.h — the planar region covered by a set of points, as contours.
//
// Input: points (mm) and a cell size c (mm). The cells holding a point are marked,
// closed morphologically (dilate then erode by `close_cells` cells, so gaps narrower
// than about 2·close_cells·c between points do not split the region), and the boundary
// of the marked set is traced along cell edges (filled side on the left: outer loops
// counter-clockwise, holes clockwise) and then simplified by Douglas–Peucker within
// c/2. Every input point lies inside the region or within c of its boundary.
//
// Used for the parts of a layer held by a horizontal cap (flat faces, the poles of
// round bodies): there the layer's region must cover (or avoid) an area of points, not
// follow a band. Output is raw loops in mm; pass them through clean_contours.
// O(points + cells); the grid is capped at ~4M cells by coarsening c.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "slicer/geometry/clean_contours.h"

namespace cloudrp {

std::vector<Loop2d> raster_region(const std::vector<Eigen::Vector2d>& points, double cell_mm,
                                  int close_cells = 1);

// A grid of cells, row-major (cell (x, y) covers origin + [x, x+1)·cell × [y, y+1)·cell).
struct CellGrid {
  int nx = 0, ny = 0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // mm
  double cell = 0.0;                                 // mm
  std::vector<std::uint8_t> on;                      // nx·ny, non-zero: marked
};

// The boundary of the marked cells of a grid, traced and simplified as raster_region
// does (the same loops raster_region gives for the cells it marks). The grid's border
// cells should be unmarked.
std::vector<Loop2d> trace_cells(CellGrid grid);

}  // namespace cloudrp
