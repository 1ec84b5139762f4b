#include "slicer/slicing/empty_columns.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "slicer/geometry/distance_transform.h"
#include "slicer/geometry/grid_components.h"
#include "slicer/geometry/raster_region.h"
#include "slicer/geometry/region_ops.h"

namespace cloudrp {

Paths empty_columns(const ZSortedCloud& cloud, double cell_mm, double reach_mm) {
  if (cloud.size() == 0 || !(cell_mm > 0) || !(reach_mm > 0)) return {};
  Eigen::Vector2d lo = cloud.xy(0), hi = lo;
  for (std::size_t i = 1; i < cloud.size(); ++i) {
    lo = lo.cwiseMin(cloud.xy(i));
    hi = hi.cwiseMax(cloud.xy(i));
  }
  // A margin of two cells beyond the footprint: the outside is one component that
  // touches the border.
  const double area = std::max((hi.x() - lo.x()) * (hi.y() - lo.y()), 1e-12);
  const double cell = std::max(cell_mm, std::sqrt(area / 4e6));
  const Eigen::Vector2d origin = lo - Eigen::Vector2d::Constant(2 * cell);
  const int nx = static_cast<int>((hi.x() - lo.x()) / cell) + 5;
  const int ny = static_cast<int>((hi.y() - lo.y()) / cell) + 5;
  std::vector<std::uint8_t> seeds(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector2d q = (cloud.xy(i) - origin) / cell;
    const int cx = std::clamp(static_cast<int>(q.x()), 0, nx - 1), cy = std::clamp(static_cast<int>(q.y()), 0, ny - 1);
    seeds[static_cast<std::size_t>(cy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(cx)] = 1;
  }
  // Empty: the cell's centre farther than `reach` from every seed cell's (a cell's own
  // point may lie half a cell's diagonal from its centre: allowed for).
  const std::vector<double> d2 = squared_distance_cells(seeds, nx, ny);
  const double r_cells = reach_mm / cell + 0.7072;
  std::vector<std::uint8_t> empty(seeds.size(), 0);
  for (std::size_t i = 0; i < seeds.size(); ++i) empty[i] = d2[i] > r_cells * r_cells ? 1 : 0;
  std::vector<int> label;
  const int n = label_grid_components(empty, nx, ny, 1, false, label);
  std::vector<char> border(static_cast<std::size_t>(n), 0);  // the component reaches the grid's edge
  for (int x = 0; x < nx; ++x)
    for (const int y : {0, ny - 1}) {
      const int l = label[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x)];
      if (l >= 0) border[static_cast<std::size_t>(l)] = 1;
    }
  for (int y = 0; y < ny; ++y)
    for (const int x : {0, nx - 1}) {
      const int l = label[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x)];
      if (l >= 0) border[static_cast<std::size_t>(l)] = 1;
    }
  CellGrid holes{nx, ny, origin, cell, std::vector<std::uint8_t>(seeds.size(), 0)};
  bool any = false;
  for (std::size_t i = 0; i < seeds.size(); ++i)
    if (label[i] >= 0 && !border[static_cast<std::size_t>(label[i])]) {
      holes.on[i] = 1;
      any = true;
    }
  if (!any) return {};
  const Paths outline = to_paths(trace_cells(std::move(holes)));
  // Grown back toward the points, to about a cell short of them (the empty cells' centres
  // lie beyond reach + ½ diagonal of every seed cell's centre, a point up to ½ diagonal
  // from its cell's: reach − 1.5 cells leaves about a cell between).
  return offset_region(region_union(outline, {}), std::max(0.0, reach_mm - 1.5 * cell));
}

}  // namespace cloudrp
