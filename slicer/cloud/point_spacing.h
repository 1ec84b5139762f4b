// point_spacing.h — the typical distance between neighbouring points of a cloud.
//
// point_spacing(points, params): the median, over a deterministic sample of
// params.samples points (all points if the cloud is smaller), of the distance from each
// sampled point to its nearest other point, found with a kd-tree over ALL points
// (cloud_kdtree.h). The sample is spacing_sample(): evenly strided row indices
// floor((2k+1) P / 2S), k = 0..S-1, so the same cloud always gives the same figure.
// Duplicate points count with distance 0 (the median ignores a few of them).
// Input: points #P by 3, mm. Output: mm; 0 for fewer than 2 points.
// Complexity: O(P log P) to build the tree, O(S log P) to query. Never throws.
//
// The second form reuses a tree already built over `points` (the slicer builds one for
// the spacing and the outlier detection) and can leave rows out: with `drop` (one flag
// per row, nonzero = left out) the sample is drawn from the kept rows in their order and
// each sampled point's nearest other KEPT point is measured, so the figure equals
// point_spacing() of the kept rows as a cloud of their own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "slicer/cloud/cloud_kdtree.h"
#include "slicer/cloud/point_cloud.h"

namespace cloudrp {

struct SpacingParams {
  std::size_t samples = 10000;  // points whose nearest-neighbour distance is measured
};

double point_spacing(const CloudPoints& points, const SpacingParams& params = {});
double point_spacing(const CloudPoints& points, const CloudKdTree& tree,
                     const std::vector<std::uint8_t>* drop, const SpacingParams& params = {});

// The sampled row indices, ascending (exposed so tests can check against brute force).
std::vector<Eigen::Index> spacing_sample(Eigen::Index point_count, std::size_t samples);

// Median of values (mean of the two middle ones for an even count); 0 if empty.
double median_of(std::vector<double> values);

}  // namespace cloudrp
