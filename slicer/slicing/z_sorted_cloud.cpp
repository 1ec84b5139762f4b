#include "slicer/slicing/z_sorted_cloud.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>

namespace cloudrp {

ZSortedCloud::ZSortedCloud(const CloudPoints& p) {
  const std::size_t n = static_cast<std::size_t>(p.rows());
  // (z, row) pairs are unique, so sorting them in parallel is the stable sort by z, the
  // same order however the sort runs.
  std::vector<std::pair<double, std::size_t>> keyed(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const tbb::blocked_range<std::size_t>& b) {
    for (std::size_t i = b.begin(); i < b.end(); ++i) keyed[i] = {p(static_cast<Eigen::Index>(i), 2), i};
  });
  tbb::parallel_sort(keyed.begin(), keyed.end());
  index_.resize(n);
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const tbb::blocked_range<std::size_t>& b) {
    for (std::size_t i = b.begin(); i < b.end(); ++i) {
      index_[i] = keyed[i].second;
      const auto r = static_cast<Eigen::Index>(index_[i]);
      x_[i] = p(r, 0);
      y_[i] = p(r, 1);
      z_[i] = p(r, 2);
    }
  });
}

IndexRange ZSortedCloud::range(double z_lo, double z_hi, bool closed_top) const {
  IndexRange r;
  r.begin = static_cast<std::size_t>(std::lower_bound(z_.begin(), z_.end(), z_lo) - z_.begin());
  r.end = static_cast<std::size_t>(
      (closed_top ? std::upper_bound(z_.begin(), z_.end(), z_hi)
                  : std::lower_bound(z_.begin(), z_.end(), z_hi)) -
      z_.begin());
  if (r.end < r.begin) r.end = r.begin;
  return r;
}

}  // namespace cloudrp
