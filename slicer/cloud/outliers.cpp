#include "slicer/cloud/outliers.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "slicer/cloud/point_spacing.h"

namespace cloudrp {

std::string_view outlier_rule_name(OutlierRule rule) {
  return rule == OutlierRule::isolated ? "isolated" : "small_cluster";
}

void check_outlier_params(const OutlierParams& p) {
  auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  auto non_negative = [](double v) { return v >= 0 && std::isfinite(v); };
  if (p.k < 1 || p.k > 64) throw std::invalid_argument("outliers: k must be 1..64");
  if (!positive(p.mad_factor) || !positive(p.median_factor) || !positive(p.local_factor) ||
      !positive(p.link_factor))
    throw std::invalid_argument("outliers: factors must be > 0");
  if (!non_negative(p.distance_mm)) throw std::invalid_argument("--outlier-distance must be > 0 mm");
  if (!non_negative(p.link_mm)) throw std::invalid_argument("--outlier-link must be > 0 mm");
}

namespace {

// Union-find over point rows: union by size, path halving. Sequential (deterministic).
class Components {
 public:
  explicit Components(std::size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t a) {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];
      a = parent_[a];
    }
    return a;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b] || (size_[a] == size_[b] && b < a)) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }
  std::uint32_t size_of(std::uint32_t a) { return size_[find(a)]; }

 private:
  std::vector<std::uint32_t> parent_, size_;
};

}  // namespace

OutlierResult detect_outliers(const CloudPoints& points, const CloudKdTree& tree, double spacing,
                              const OutlierParams& params) {
  check_outlier_params(params);
  OutlierResult res;
  res.k = params.k;
  const std::size_t n = static_cast<std::size_t>(points.rows());
  if (!params.enabled || n <= params.k + 1) return res;
  if (tree.size() != n) throw std::invalid_argument("detect_outliers: the tree is not over these points");
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("detect_outliers: more than 4e9 points");
  const std::size_t k = params.k;

  // The link radius of step 4, known now: which k-NN edges are links is decided here,
  // from the squared distances the tree has just computed (the very figures a second
  // computation from the rows gives: the same differences, summed in the same order),
  // not in the sequential linking, where reading both ends' rows was half its time.
  const double link_mm = params.link_mm > 0 ? params.link_mm : params.link_factor * spacing;
  const double link2 = link_mm * link_mm;

  // 1. The k nearest other points of every point, the mean distance to them, and which
  // of them lie within the link radius (bit m of link_bits for the m-th neighbour).
  // (Visited in the tree's leaf order, for memory locality; each point's answer goes to
  // its own slot, so the order changes nothing else.)
  std::vector<std::uint32_t> nbr(n * k);
  std::vector<double> mean(n);
  std::vector<std::uint64_t> link_bits(n);
  const std::vector<std::size_t>& order = tree.leaf_order();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<std::size_t> idx(k + 1);
    std::vector<double> d2(k + 1);
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const std::size_t i = order[t];
      const double q[3] = {points(static_cast<Eigen::Index>(i), 0), points(static_cast<Eigen::Index>(i), 1),
                           points(static_cast<Eigen::Index>(i), 2)};
      const std::size_t found = tree.knn(q, k + 1, idx.data(), d2.data());
      // Leave the point itself out (it need not come first among duplicates at 0).
      std::size_t m = 0;
      double sum = 0;
      bool self_skipped = false;
      for (std::size_t j = 0; j < found && m < k; ++j) {
        if (!self_skipped && idx[j] == i) {
          self_skipped = true;
          continue;
        }
        nbr[i * k + m] = static_cast<std::uint32_t>(idx[j]);
        sum += std::sqrt(d2[j]);
        if (d2[j] <= link2) link_bits[i] |= std::uint64_t{1} << m;
        ++m;
      }
      for (std::size_t j = m; j < k; ++j) nbr[i * k + j] = static_cast<std::uint32_t>(i);
      mean[i] = m ? sum / static_cast<double>(m) : 0.0;
    }
  });

  // 2. The cloud's own spread of d̄: median and MAD.
  {
    res.median_knn_mm = median_of(mean);
    std::vector<double> dev(n);
    for (std::size_t i = 0; i < n; ++i) dev[i] = std::fabs(mean[i] - res.median_knn_mm);
    res.mad_knn_mm = median_of(std::move(dev));
  }
  res.isolated_mm = params.distance_mm > 0
                        ? params.distance_mm
                        : std::max(res.median_knn_mm + params.mad_factor * 1.4826 * res.mad_knn_mm,
                                   params.median_factor * res.median_knn_mm);

  // 3. Isolated: beyond the global threshold and beyond its neighbours' median.
  std::vector<std::uint8_t> flag(n, 0);  // 0 kept, 1 isolated, 2 small cluster
  if (res.isolated_mm > 0) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      std::vector<double> around(k);
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        if (!(mean[i] > res.isolated_mm)) continue;
        for (std::size_t j = 0; j < k; ++j) around[j] = mean[nbr[i * k + j]];
        if (mean[i] > params.local_factor * median_of(around)) flag[i] = 1;
      }
    });
  }

  // 4. Components at the link radius, over the points not isolated.
  res.link_mm = link_mm;
  res.cluster_points = params.cluster_points > 0 ? params.cluster_points : std::max<std::size_t>(100, n / 1000);
  if (res.link_mm > 0) {
    Components comp(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (flag[i]) continue;
      for (std::size_t j = 0; j < k; ++j) {
        const std::uint32_t b = nbr[i * k + j];
        if (b != i && !flag[b] && (link_bits[i] >> j & 1)) comp.join(static_cast<std::uint32_t>(i), b);
      }
    }
    std::uint32_t largest = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!flag[i]) largest = std::max(largest, comp.size_of(static_cast<std::uint32_t>(i)));
    auto small = [&](std::size_t i) {
      const std::uint32_t s = comp.size_of(static_cast<std::uint32_t>(i));
      return s <= res.cluster_points && s < largest;
    };
    // Points of components still small: join them to everything within L (exact
    // components: every edge with an end in a small component is now seen).
    std::vector<std::uint32_t> open;
    for (std::size_t i = 0; i < n; ++i)
      if (!flag[i] && small(i)) open.push_back(static_cast<std::uint32_t>(i));
    std::vector<std::vector<std::uint32_t>> near(open.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, open.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t t = r.begin(); t != r.end(); ++t) {
        const auto i = static_cast<Eigen::Index>(open[t]);
        const double q[3] = {points(i, 0), points(i, 1), points(i, 2)};
        for (const auto& [j, d2] : tree.within(q, res.link_mm))
          if (!flag[j] && d2 <= link2) near[t].push_back(static_cast<std::uint32_t>(j));
      }
    });
    for (std::size_t t = 0; t < open.size(); ++t)
      for (std::uint32_t j : near[t]) comp.join(open[t], j);
    largest = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!flag[i]) largest = std::max(largest, comp.size_of(static_cast<std::uint32_t>(i)));
    std::vector<std::uint32_t> roots;
    for (std::uint32_t i : open)
      if (small(i)) {
        flag[i] = 2;
        roots.push_back(comp.find(i));
      }
    std::sort(roots.begin(), roots.end());
    res.clusters = static_cast<std::size_t>(std::unique(roots.begin(), roots.end()) - roots.begin());
  }

  for (std::size_t i = 0; i < n; ++i) {
    if (!flag[i]) continue;
    res.index.push_back(i);
    res.rule.push_back(flag[i] == 1 ? OutlierRule::isolated : OutlierRule::small_cluster);
    res.mean_knn_mm.push_back(mean[i]);
    (flag[i] == 1 ? res.isolated_count : res.cluster_count) += 1;
  }
  return res;
}

OutlierResult detect_outliers(const CloudPoints& points, const OutlierParams& params) {
  check_outlier_params(params);
  if (!params.enabled || points.rows() < 2) {
    OutlierResult r;
    r.k = params.k;
    return r;
  }
  const CloudKdTree tree(points);
  return detect_outliers(points, tree, point_spacing(points, tree, nullptr), params);
}

std::vector<std::uint8_t> outlier_mask(const OutlierResult& o, std::size_t point_count) {
  std::vector<std::uint8_t> m(point_count, 0);
  for (std::size_t i : o.index)
    if (i < point_count) m[i] = 1;
  return m;
}

CloudPoints kept_points(const CloudPoints& points, const OutlierResult& o) {
  CloudPoints out(points.rows() - static_cast<Eigen::Index>(o.size()), 3);
  Eigen::Index row = 0;
  std::size_t next = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (next < o.index.size() && o.index[next] == static_cast<std::size_t>(i)) {
      ++next;
      continue;
    }
    out.row(row++) = points.row(i);
  }
  return out;
}

CloudPoints outlier_points(const CloudPoints& points, const OutlierResult& o) {
  CloudPoints out(static_cast<Eigen::Index>(o.size()), 3);
  for (std::size_t t = 0; t < o.size(); ++t)
    out.row(static_cast<Eigen::Index>(t)) = points.row(static_cast<Eigen::Index>(o.index[t]));
  return out;
}

}  // namespace cloudrp
