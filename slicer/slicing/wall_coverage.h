// wall_coverage.h — how much of a slab's wall points its traced walls account for.
//
// A contour walk over a sparse or broken ring of points can close a speck and lose the
// rest of the ring; the loops are valid, the layer is not. The share of the wall points
// (the slab's projected fit points) that lie within `reach` of some wall loop tells the
// two apart: near 1 for walls that follow their points, small for a speck.
//
// Inputs: the wall loops (fixed point), the fit points (mm, the slab's projections),
// reach (mm). At most `max_points` of the fit points are looked at, evenly strided.
// Output: the share in [0, 1]; 1 when there are no fit points. Deterministic.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/coord.h"

namespace cloudrp {

double wall_coverage(const Paths& walls, const std::vector<Eigen::Vector2d>& fit, double reach,
                     std::size_t max_points = 4000);

}  // namespace cloudrp
