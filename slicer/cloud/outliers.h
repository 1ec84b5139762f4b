// outliers.h — stray points of a scan: which points the part should not be made to hold.
//
// A scanner leaves single points flying off a shiny edge and small clusters of noise
// from a fixture or a reflection. If they stay in the cloud every one becomes material
// (every point must lie within ε of the part). detect_outliers finds two kinds, before
// slicing, on the cloud as read (distances do not depend on the build direction):
//
//   isolated       a point whose mean distance d̄ to its k nearest other points is
//                  beyond the cloud's own spread AND beyond its neighbours':
//                    d̄ > T_global = max(median(d̄) + mad_factor · 1.4826 · MAD(d̄),
//                                       median_factor · median(d̄))
//                    d̄ > local_factor · median of d̄ over its k neighbours
//                  (T_global is distance_mm instead, when that is set). The second test
//                  keeps a sparse but genuine region (a thin spike, a grazing strip): its
//                  points are as far apart as their neighbours are.
//   small_cluster  a connected component, at link radius L (link_mm, or link_factor ×
//                  the point spacing), of at most C points (cluster_points, or
//                  max(100, P / 1000)), and never the largest component. Isolated points
//                  take no part in the linking. Components are exact for radius L: they
//                  are formed from the k-nearest-neighbour edges no longer than L, then
//                  every point of a component still small is joined to all its
//                  non-isolated neighbours within L (one radius query per such point), so
//                  the cost stays that of one k-NN pass on a cloud without strays.
//
// What the defaults never touch: a point with k neighbours about as close as theirs
// are (any surface sampled at any density, a one-point-wide spike), and anything
// linked at L to a component of more than C points. A stray close to the body (within
// the local spacing) is not told from noise and stays; so does a streak of strays as
// dense as the body and touching it.
//
// Inputs: points #P by 3 (mm); tree: a CloudKdTree over exactly those points (the one
// the slicer builds for the point spacing, reused); spacing: point_spacing() of the
// points (mm). Output: OutlierResult, indices ascending. Deterministic for a given input
// and parameters, whatever the thread count (queries run in parallel into fixed slots;
// the linking is sequential). Cost: P k-NN queries (k + 1 points each), O(P k) linking,
// radius queries only for points in small components. Clouds of at most k + 1 points
// have no outliers. Throws std::invalid_argument for parameters out of range.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "slicer/cloud/cloud_kdtree.h"
#include "slicer/cloud/point_cloud.h"

namespace cloudrp {

enum class OutlierRule : std::uint8_t {
  isolated,       // far from its k nearest points, farther than they are from theirs
  small_cluster,  // in a small component disconnected from the body at the link radius
};

std::string_view outlier_rule_name(OutlierRule rule);  // "isolated", "small_cluster"

struct OutlierParams {
  bool enabled = true;           // false: --outliers off, nothing is detected
  std::size_t k = 8;             // neighbours of the mean distance d̄
  double mad_factor = 8.0;       // isolated: beyond median + this many robust sigmas (1.4826 MAD)
  double median_factor = 3.0;    // isolated: and beyond this many times the median d̄
  double local_factor = 3.0;     // isolated: and beyond this many times its neighbours' median d̄
  double distance_mm = 0.0;      // > 0: the global threshold on d̄, mm, instead of the two above
  double link_factor = 8.0;      // components: link radius in point spacings
  double link_mm = 0.0;          // > 0: the link radius, mm, instead of link_factor × spacing
  std::size_t cluster_points = 0;  // components of at most this many points are strays; 0: max(100, P/1000)
};

struct OutlierResult {
  std::vector<std::size_t> index;  // rows of the input that are outliers, ascending
  std::vector<OutlierRule> rule;   // per outlier, the rule that caught it
  std::vector<double> mean_knn_mm; // per outlier, its d̄ (mm)
  // The thresholds as applied (for the report):
  std::size_t k = 0;               // neighbours of d̄
  double median_knn_mm = 0.0;      // median d̄ over the cloud
  double mad_knn_mm = 0.0;         // median absolute deviation of d̄
  double isolated_mm = 0.0;        // T_global (0: the isolated rule was not applied)
  double link_mm = 0.0;            // link radius L (0: the component rule was not applied)
  std::size_t cluster_points = 0;  // C
  std::size_t clusters = 0;        // small components left out
  std::size_t isolated_count = 0;
  std::size_t cluster_count = 0;   // points in small components

  std::size_t size() const { return index.size(); }
  bool empty() const { return index.empty(); }
};

// Checks params (k >= 1, factors > 0, thresholds >= 0, all finite).
void check_outlier_params(const OutlierParams& params);

OutlierResult detect_outliers(const CloudPoints& points, const CloudKdTree& tree, double spacing,
                              const OutlierParams& params = {});

// Convenience: builds the tree and measures the spacing itself.
OutlierResult detect_outliers(const CloudPoints& points, const OutlierParams& params = {});

// One flag per row of a P-point cloud: 1 for an outlier.
std::vector<std::uint8_t> outlier_mask(const OutlierResult& outliers, std::size_t point_count);

// The rows of points that are not outliers, in their order (#P - outliers by 3), and
// the rows that are (in the order of outliers.index).
CloudPoints kept_points(const CloudPoints& points, const OutlierResult& outliers);
CloudPoints outlier_points(const CloudPoints& points, const OutlierResult& outliers);

}  // namespace cloudrp
