#include "slicer/cloud/point_spacing.h"

#include <algorithm>
#include <cmath>

#include "slicer/cloud/cloud_kdtree.h"
#include "core/coord.h"

namespace cloudrp {

std::vector<Eigen::Index> spacing_sample(Eigen::Index n, std::size_t samples) {
  std::vector<Eigen::Index> idx;
  if (n <= 0 || samples == 0) return idx;
  const auto s = static_cast<Eigen::Index>(samples);
  if (s >= n) {
    idx.resize(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) idx[static_cast<std::size_t>(i)] = i;
    return idx;
  }
  idx.reserve(samples);
  for (Eigen::Index k = 0; k < s; ++k)
    idx.push_back(static_cast<Eigen::Index>((static_cast<int128_t>(2 * k + 1) * n) / (2 * s)));
  return idx;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  const double hi = v[m];
  if (v.size() % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m));
  return 0.5 * (lo + hi);
}

double point_spacing(const CloudPoints& points, const SpacingParams& params) {
  if (points.rows() < 2) return 0.0;
  const CloudKdTree tree(points);
  return point_spacing(points, tree, nullptr, params);
}

double point_spacing(const CloudPoints& points, const CloudKdTree& tree,
                     const std::vector<std::uint8_t>* drop, const SpacingParams& params) {
  // The kept rows (all when nothing is dropped).
  std::vector<Eigen::Index> kept;
  if (drop) {
    kept.reserve(static_cast<std::size_t>(points.rows()));
    for (Eigen::Index i = 0; i < points.rows(); ++i)
      if (!(*drop)[static_cast<std::size_t>(i)]) kept.push_back(i);
  }
  const Eigen::Index n = drop ? static_cast<Eigen::Index>(kept.size()) : points.rows();
  if (n < 2) return 0.0;
  const std::vector<Eigen::Index> sample = spacing_sample(n, params.samples);
  std::vector<double> d;
  d.reserve(sample.size());
  std::vector<std::size_t> index;
  std::vector<double> dist2;
  for (Eigen::Index s : sample) {
    const Eigen::Index i = drop ? kept[static_cast<std::size_t>(s)] : s;
    const double q[3] = {points(i, 0), points(i, 1), points(i, 2)};
    // The query is in the cloud, so the nearest kept point is itself (or a duplicate at
    // 0): the second kept distance is the distance to the nearest other kept point.
    // Dropped rows are few; ask for more neighbours until two kept ones are among them.
    for (std::size_t k = 2;; k *= 2) {
      k = std::min<std::size_t>(k, tree.size());
      index.resize(k);
      dist2.resize(k);
      const std::size_t found = tree.knn(q, k, index.data(), dist2.data());
      int seen = 0;
      double best = -1;
      for (std::size_t j = 0; j < found && seen < 2; ++j) {
        if (drop && (*drop)[index[j]]) continue;
        if (++seen == 2) best = dist2[j];
      }
      if (seen == 2) {
        d.push_back(std::sqrt(best));
        break;
      }
      if (found < k || k >= tree.size()) break;
    }
  }
  return median_of(std::move(d));
}

}  // namespace cloudrp
