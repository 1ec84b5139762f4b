#include "slicer/slicing/column_extent.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "slicer/geometry/distance_transform.h"
#include "slicer/geometry/grid_components.h"
#include "slicer/geometry/raster_region.h"
#include "slicer/geometry/region_index.h"

namespace cloudrp {

ColumnExtent::ColumnExtent(const ZSortedCloud& cloud, double cell_mm) : cell_(cell_mm) {
  if (cloud.size() == 0 || !(cell_mm > 0)) return;
  Eigen::Vector2d lo = cloud.xy(0), hi = lo;
  for (std::size_t i = 1; i < cloud.size(); ++i) {
    lo = lo.cwiseMin(cloud.xy(i));
    hi = hi.cwiseMax(cloud.xy(i));
  }
  // Keep the grid to a few million cells whatever the extent.
  const double area = std::max((hi.x() - lo.x()) * (hi.y() - lo.y()), 1e-12);
  cell_ = std::max(cell_, std::sqrt(area / 4e6));
  origin_ = lo;
  nx_ = static_cast<int>((hi.x() - lo.x()) / cell_) + 1;
  ny_ = static_cast<int>((hi.y() - lo.y()) / cell_) + 1;
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  lo_.assign(n, std::numeric_limits<float>::infinity());
  hi_.assign(n, -std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector2d q = cloud.xy(i);
    const int cx = std::clamp(static_cast<int>((q.x() - origin_.x()) / cell_), 0, nx_ - 1);
    const int cy = std::clamp(static_cast<int>((q.y() - origin_.y()) / cell_), 0, ny_ - 1);
    const std::size_t c = static_cast<std::size_t>(cy) * nx_ + cx;
    const float z = static_cast<float>(cloud.z(i));
    lo_[c] = std::min(lo_[c], z);
    hi_[c] = std::max(hi_[c], z);
  }
}

bool ColumnExtent::encloses(const Path& area, double z_bottom, double z_top, double rim) const {
  if (nx_ == 0 || area.size() < 3) return false;
  const RegionIndex region(Paths{area});
  Eigen::Vector2d lo(RegionIndex::kInf, RegionIndex::kInf), hi = -lo;
  for (const Point2& p : area) {
    const Eigen::Vector2d v(to_mm(p.x), to_mm(p.y));
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor((lo.x() - origin_.x()) / cell_)));
  const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((hi.x() - origin_.x()) / cell_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((lo.y() - origin_.y()) / cell_)));
  const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((hi.y() - origin_.y()) / cell_)));
  // Deep cells first (away from the rim, whose columns hold the ring's own surface);
  // a hole too small for any falls back on every cell whose centre it contains.
  for (const double margin : {rim, 0.0}) {
    bool any = false, below = false, above = false;
    for (int cy = y0; cy <= y1; ++cy)
      for (int cx = x0; cx <= x1; ++cx) {
        const Eigen::Vector2d c = origin_ + Eigen::Vector2d((cx + 0.5) * cell_, (cy + 0.5) * cell_);
        if (!region.contains(c)) continue;
        if (margin > 0 && region.boundary_distance(c, margin) <= margin) continue;
        any = true;
        const std::size_t k = static_cast<std::size_t>(cy) * nx_ + cx;
        below = below || static_cast<double>(lo_[k]) < z_bottom;
        above = above || static_cast<double>(hi_[k]) > z_top;
        if (below && above) return true;
      }
    if (any) return false;
  }
  return false;
}

std::vector<Loop2d> ColumnExtent::shadow(double z, int close_cells, Side side) const {
  if (nx_ == 0) return {};
  // A margin of unmarked cells around the extent, so the closing and the trace see the
  // region's outside.
  const int m = std::max(close_cells, 0) + 2;
  CellGrid g;
  g.nx = nx_ + 2 * m;
  g.ny = ny_ + 2 * m;
  g.cell = cell_;
  g.origin = origin_ - Eigen::Vector2d::Constant(m * cell_);
  g.on.assign(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny), 0);
  bool any = false;
  const float zf = static_cast<float>(z);
  for (int cy = 0; cy < ny_; ++cy)
    for (int cx = 0; cx < nx_; ++cx)
      if (side == Side::above ? hi_[static_cast<std::size_t>(cy) * nx_ + cx] >= zf
                              : lo_[static_cast<std::size_t>(cy) * nx_ + cx] <= zf) {
        g.on[static_cast<std::size_t>(cy + m) * g.nx + (cx + m)] = 1;
        any = true;
      }
  if (!any) return {};
  // Closed by a disc (dilated, then eroded, through the exact distance transform): a
  // square's closing squares the outline off at the outermost points, leaving steps a
  // gap between them deep, and a step on a gentle slope is a cap far from the surface.
  const double r2 = static_cast<double>(close_cells) * close_cells;
  const std::vector<double> d_in = squared_distance_cells(g.on, g.nx, g.ny);
  for (std::size_t k = 0; k < g.on.size(); ++k) g.on[k] = d_in[k] > r2 ? 1 : 0;  // outside the dilation
  const std::vector<double> d_out = squared_distance_cells(g.on, g.nx, g.ny);
  for (std::size_t k = 0; k < g.on.size(); ++k) g.on[k] = d_out[k] > r2 ? 1 : 0;
  // Gaps of the sampling that the disc did not close (random sampling leaves an empty
  // circle of some 4 spacings' radius among 10^5 points): holes no wider than a disc of
  // twice the closing radius are filled. A hole the part has is wider, or it is below
  // what the sampling resolves.
  std::vector<int> label;
  const int holes = label_grid_components(g.on, g.nx, g.ny, 0, false, label);
  std::vector<std::size_t> count(static_cast<std::size_t>(holes), 0);
  std::vector<std::uint8_t> border(static_cast<std::size_t>(holes), 0);
  for (int y = 0; y < g.ny; ++y)
    for (int x = 0; x < g.nx; ++x) {
      const int l = label[static_cast<std::size_t>(y) * g.nx + x];
      if (l < 0) continue;
      ++count[static_cast<std::size_t>(l)];
      if (x == 0 || y == 0 || x == g.nx - 1 || y == g.ny - 1) border[static_cast<std::size_t>(l)] = 1;
    }
  const double fill_cells = std::numbers::pi * 4.0 * r2;
  for (std::size_t k = 0; k < g.on.size(); ++k) {
    const int l = label[k];
    if (l >= 0 && !border[static_cast<std::size_t>(l)] &&
        (side == Side::below || static_cast<double>(count[static_cast<std::size_t>(l)]) <= fill_cells))
      g.on[k] = 1;
  }
  return trace_cells(std::move(g));
}

}  // namespace cloudrp
