#include "slicer/cloud/validate_for_slicing.h"

#include <fmt/format.h>

#include "core/format_error.h"

namespace cloudrp {

void validate_for_slicing(const PointCloud& cloud) {
  const Eigen::Index n = cloud.size();
  if (n < 2)
    throw FormatError(cloud.source, fmt::format("cloud has {} point{}: nothing to slice", n,
                                                n == 1 ? "" : "s"));
  const double lo = cloud.points.col(2).minCoeff();
  const double hi = cloud.points.col(2).maxCoeff();
  if (!(hi - lo >= kMinCloudHeightMm))
    throw FormatError(cloud.source,
                      fmt::format("cloud has no height along z (all points at z = {})", lo));
}

}  // namespace cloudrp
