// compact_kdtree.h — a kd-tree for many nearest-neighbour queries on a large cloud: half
// the memory of CloudKdTree, so twice the points per cache line.
//
// CompactKdTree(points) keeps a float copy of the points (#P by 3, mm), less their
// bounding box's centre (so float keeps ~1e-5 relative precision of the cloud's extent,
// whatever its placement), and 32-bit indices; it builds a 3-D nanoflann tree over that
// copy in O(P log P). knn() returns row indices into `points`, nearest first, and the
// squared distances (mm²) recomputed in double against `points` itself: exact, as
// CloudKdTree's. The neighbours are the k nearest as float sees them: where two points
// lie within float's rounding (~1e-5 of the extent) of each other's distance, either
// may come first. Queries are 1.2x (coherent) to 1.7x (scattered) as fast as
// CloudKdTree's on a 1.1-million-point cloud. knn_among() answers as knn() does from
// candidates a caller gathered once for many queries near each other (the points of a
// block of cells about them), where it can prove the answer is the tree's, and declines
// elsewhere: ScanSurface::fit_all's 1.1 M queries for 32 neighbours take about half
// the tree's time so.
//
// LIFETIME RULE: `points` must outlive the tree and must not change (the distances are
// recomputed from it). At most 2^32 - 1 points. Queries are const and thread-safe.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <nanoflann.hpp>
#include <stdexcept>
#include <utility>
#include <vector>

#include "slicer/cloud/point_cloud.h"
#include "slicer/cloud/scratch.h"

namespace cloudrp {

class CompactKdTree {
 public:
  explicit CompactKdTree(const CloudPoints& points, std::size_t leaf_size = 16)
      : points_(&points), data_(std::make_unique<Data>()) {
    const std::size_t n = static_cast<std::size_t>(points.rows());
    if (n >= 0xffffffffULL) throw std::invalid_argument("CompactKdTree: more than 2^32 - 1 points");
    if (n > 0) centre_ = 0.5 * (points.colwise().minCoeff() + points.colwise().maxCoeff()).transpose();
    data_->xyz.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d)
        data_->xyz[3 * i + static_cast<std::size_t>(d)] =
            static_cast<float>(points(static_cast<Eigen::Index>(i), d) - centre_(d));
    float largest = 0;
    for (const float v : data_->xyz) {
      finite_ = finite_ && std::isfinite(v);
      largest = std::max(largest, std::fabs(v));
    }
    slack_ = 1e-6 * static_cast<double>(largest) + 1e-300;
    tree_ = std::make_unique<Tree>(3, *data_, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size));
  }

  std::size_t size() const { return data_->kdtree_get_point_count(); }

  // The k nearest points to q: index[0..n) and dist2[0..n), n <= k, nearest first.
  std::size_t knn(const double q[3], std::size_t k, std::size_t* index, double* dist2) const {
    if (k == 0 || size() == 0) return 0;
    Scratch<std::uint32_t, 128> idx_buf(k);
    Scratch<float, 128> d2_buf(k);
    std::uint32_t* idx = idx_buf.data();
    float* d2 = d2_buf.data();
    const std::array<float, 3> qf = local(q);
    const std::size_t n = tree_->knnSearch(qf.data(), k, idx, d2);
    finish(q, idx, n, index, dist2);
    return n;
  }

  // Candidate points for knn_among(): rows of the cloud and their coordinates as the
  // tree holds them, gathered once for many queries near each other.
  struct Candidates {
    std::vector<float> x, y, z;
    std::vector<std::uint32_t> row;
    void clear() {
      x.clear();
      y.clear();
      z.clear();
      row.clear();
    }
  };
  // Appends rows [begin, end) to c.
  void gather(std::size_t begin, std::size_t end, Candidates& c) const {
    for (std::size_t i = begin; i < end; ++i) {
      c.x.push_back(data_->xyz[3 * i]);
      c.y.push_back(data_->xyz[3 * i + 1]);
      c.z.push_back(data_->xyz[3 * i + 2]);
      c.row.push_back(static_cast<std::uint32_t>(i));
    }
  }

  // knn(q, k, index, dist2) without the tree — the same neighbours in the same order —
  // from candidates c that hold every point within `reach` mm of q (exactly: every point
  // not in c is at least that far), where that answer is provably the tree's: the k + 1
  // nearest candidates as float sees them lie within reach (less float's rounding), no
  // two of them are at the same float distance (the tree ranks such by its order of
  // visit), and the (k+1)-th is over 2e-4 (relative) past the k-th (the tree's pruning
  // rounds its bounds in float, by under 1e-5: only a point that close to the k-th's
  // distance could be missed). Elsewhere it returns false: ask knn(). limit2: in, a
  // guess (float mm²) at the (k+1)-th squared distance, which only narrows the
  // selection (+inf: none); out, on success, that squared distance. The same
  // neighbours, so the same answers as knn; faster where many queries share candidates.
  bool knn_among(const double q[3], std::size_t k, const Candidates& c, double reach, float& limit2,
                 std::size_t* index, double* dist2) const {
    const std::size_t m = c.row.size();
    if (!finite_ || k == 0 || k + 1 > m) return false;
    const double cert = (reach - slack_) * (1.0 - 1e-5);
    if (!(cert > 0)) return false;
    const double cert2 = cert * cert;
    const std::array<float, 3> qf = local(q);
    Scratch<float, 1024> fd_buf(m);
    float* fd = fd_buf.data();
    for (std::size_t j = 0; j < m; ++j) {  // as the tree's L2_Simple_Adaptor computes it
      const float dx = qf[0] - c.x[j], dy = qf[1] - c.y[j], dz = qf[2] - c.z[j];
      float r = 0;
      r += dx * dx;
      r += dy * dy;
      r += dz * dz;
      fd[j] = r;
    }
    Scratch<Near, 1024> near_buf(m);
    Near* near = near_buf.data();
    std::size_t count = 0;
    for (const double bound : {std::min(static_cast<double>(limit2), cert2), cert2}) {
      count = 0;
      const float fbound = static_cast<float>(bound);  // (float: rounding it only widens or narrows the pick)
      for (std::size_t j = 0; j < m; ++j) {  // (without a branch: which pass is unpredictable)
        near[count] = Near{fd[j], c.row[j]};
        count += fd[j] < fbound ? 1 : 0;
      }
      if (count > k || !(bound < cert2)) break;
    }
    if (count <= k) return false;
    // Few are picked, about k: an insertion sort (a mispredicted branch per element, not
    // per comparison).
    for (std::size_t j = 1; j < count; ++j) {
      const Near v = near[j];
      std::size_t m2 = j;
      for (; m2 > 0 && v < near[m2 - 1]; --m2) near[m2] = near[m2 - 1];
      near[m2] = v;
    }
    for (std::size_t j = 1; j <= k; ++j)
      if (!(near[j - 1].d2 < near[j].d2)) return false;
    if (!(static_cast<double>(near[k].d2) < cert2)) return false;
    if (!(static_cast<double>(near[k].d2) > static_cast<double>(near[k - 1].d2) * (1.0 + 2e-4))) return false;
    Scratch<std::uint32_t, 128> idx_buf(k);
    std::uint32_t* idx = idx_buf.data();
    for (std::size_t j = 0; j < k; ++j) idx[j] = near[j].row;
    finish(q, idx, k, index, dist2);
    limit2 = near[k].d2;
    return true;
  }

 private:
  struct Near {  // (trivial: a scratch array of them is not initialised)
    float d2;
    std::uint32_t row;
    bool operator<(const Near& o) const { return d2 < o.d2 || (d2 == o.d2 && row < o.row); }
  };
  struct Data {
    std::vector<float> xyz;  // interleaved, centred
    std::size_t kdtree_get_point_count() const { return xyz.size() / 3; }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return xyz[3 * i + d]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Data, float, std::uint32_t>,
                                                   Data, 3, std::uint32_t>;
  std::array<float, 3> local(const double q[3]) const {
    return {static_cast<float>(q[0] - centre_(0)), static_cast<float>(q[1] - centre_(1)),
            static_cast<float>(q[2] - centre_(2))};
  }
  // The rows idx[0..n) (the k nearest as float sees them, nearest first) to index and
  // their exact distances to q to dist2, nearest first (float's order may swap
  // near-ties; a stable sort, so the order is a function of idx's).
  void finish(const double q[3], const std::uint32_t* idx, std::size_t n, std::size_t* index, double* dist2) const {
    const Eigen::Vector3d qd(q[0], q[1], q[2]);
    for (std::size_t j = 0; j < n; ++j) {
      index[j] = idx[j];
      dist2[j] = (points_->row(static_cast<Eigen::Index>(idx[j])).transpose() - qd).squaredNorm();
    }
    for (std::size_t j = 1; j < n; ++j)
      for (std::size_t m = j; m > 0 && dist2[m] < dist2[m - 1]; --m) {
        std::swap(dist2[m], dist2[m - 1]);
        std::swap(index[m], index[m - 1]);
      }
  }
  const CloudPoints* points_;
  Eigen::Vector3d centre_{0, 0, 0};
  // How far float's rounding of the coordinates may move a distance (mm): a few units
  // in the last place of the largest centred coordinate.
  double slack_ = 0.0;
  bool finite_ = true;  // knn_among's reasoning holds for a tree over finite points only
  std::unique_ptr<Data> data_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace cloudrp
