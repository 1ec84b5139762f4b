#include "slicer/slicing/bridge_openings.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "slicer/geometry/clean_contours.h"
#include "slicer/geometry/raster_region.h"
#include "slicer/geometry/region_index.h"
#include "slicer/geometry/region_ops.h"

namespace cloudrp {

Paths bridge_openings(const Paths& region, const Paths& reference, double z, const ScanSurface& scan,
                      double cell_mm, int close_cells, double min_width_mm) {
  if (reference.empty() || !(cell_mm > 0) || scan.size() == 0) return region;
  // The bites: what the reference holds and the region does not, wider than min_width.
  const Paths gap = region_difference(reference, region);
  if (gap.empty()) return region;
  const double h = 0.5 * min_width_mm;
  const Paths wide = offset_region(offset_region(gap, -h), h);
  if (wide.empty()) return region;
  const RegionIndex index(wide);
  coord_t x0 = wide[0][0].x, x1 = x0, y0 = wide[0][0].y, y1 = y0;
  for (const Path& p : wide)
    for (const Point2& q : p) {
      x0 = std::min(x0, q.x), x1 = std::max(x1, q.x);
      y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
    }
  const double ox = to_mm(x0), oy = to_mm(y0);
  const int nx = static_cast<int>(std::ceil((to_mm(x1) - ox) / cell_mm)) + 1;
  const int ny = static_cast<int>(std::ceil((to_mm(y1) - oy) / cell_mm)) + 1;
  std::vector<Eigen::Vector2d> open;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d q(ox + (i + 0.5) * cell_mm, oy + (j + 0.5) * cell_mm);
      if (index.contains(q) && scan.sample({q.x(), q.y(), z}).unscanned) open.push_back(q);
    }
  if (open.empty()) return region;
  // Closed as the caps are, and kept within the reference (the closing's cells reach a
  // cell past the points).
  Paths fill = clean_contours(raster_region(open, cell_mm, close_cells));
  fill = region_difference(fill, region_difference(fill, reference));
  return fill.empty() ? region : region_union(region, fill);
}

}  // namespace cloudrp
