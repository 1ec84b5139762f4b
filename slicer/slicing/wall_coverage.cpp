#include "slicer/slicing/wall_coverage.h"

#include <algorithm>

#include "slicer/geometry/region_index.h"

namespace cloudrp {

double wall_coverage(const Paths& walls, const std::vector<Eigen::Vector2d>& fit, double reach,
                     std::size_t max_points) {
  if (fit.empty()) return 1.0;
  if (walls.empty()) return 0.0;
  const RegionIndex index(walls);
  const std::size_t stride = std::max<std::size_t>(1, (fit.size() + max_points - 1) / std::max<std::size_t>(1, max_points));
  std::size_t seen = 0, near = 0;
  for (std::size_t i = 0; i < fit.size(); i += stride) {
    ++seen;
    if (index.boundary_distance(fit[i], reach) != RegionIndex::kInf) ++near;
  }
  return static_cast<double>(near) / static_cast<double>(seen);
}

}  // namespace cloudrp
