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
// CloudKdTree's on a 1.1-million-point cloud.
//
// LIFETIME RULE: `points` must outlive the tree and must not change (the distances are
// recomputed from it). At most 2^32 - 1 points. Queries are const and thread-safe.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <nanoflann.hpp>
#include <stdexcept>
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
    const float qf[3] = {static_cast<float>(q[0] - centre_(0)), static_cast<float>(q[1] - centre_(1)),
                         static_cast<float>(q[2] - centre_(2))};
    const std::size_t n = tree_->knnSearch(qf, k, idx, d2);
    const Eigen::Vector3d qd(q[0], q[1], q[2]);
    for (std::size_t j = 0; j < n; ++j) {
      index[j] = idx[j];
      dist2[j] = (points_->row(static_cast<Eigen::Index>(idx[j])).transpose() - qd).squaredNorm();
    }
    // Exact distances, nearest first (float's order may swap near-ties).
    for (std::size_t j = 1; j < n; ++j)
      for (std::size_t m = j; m > 0 && dist2[m] < dist2[m - 1]; --m) {
        std::swap(dist2[m], dist2[m - 1]);
        std::swap(index[m], index[m - 1]);
      }
    return n;
  }

 private:
  struct Data {
    std::vector<float> xyz;  // interleaved, centred
    std::size_t kdtree_get_point_count() const { return xyz.size() / 3; }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return xyz[3 * i + d]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Data, float, std::uint32_t>,
                                                   Data, 3, std::uint32_t>;
  const CloudPoints* points_;
  Eigen::Vector3d centre_{0, 0, 0};
  std::unique_ptr<Data> data_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace cloudrp
