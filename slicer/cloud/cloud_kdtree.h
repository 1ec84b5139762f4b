// cloud_kdtree.h — a kd-tree over a cloud's points (nanoflann), through a thin adaptor.
//
// CloudKdTree(points) builds a 3-D kd-tree (nanoflann::KDTreeSingleIndexAdaptor, L2)
// over points (#P by 3, mm) in O(P log P). Queries return squared distances (mm^2) and
// row indices into `points`, nearest first.
//
// LIFETIME RULE: the tree does not copy the points; it keeps a pointer to the matrix.
// `points` must outlive the tree and must not be resized or modified while the tree
// exists (rebuild the tree after any change). The tree itself may be moved (its adaptor
// lives on the heap, so nanoflann's reference to it stays valid); it cannot be copied.
// Queries are const and may run concurrently from several threads.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <nanoflann.hpp>
#include <vector>

#include "slicer/cloud/point_cloud.h"

namespace cloudrp {

// What nanoflann asks of a data set: the count and one coordinate.
struct CloudPointsAdaptor {
  const CloudPoints* points;  // not owned: see the lifetime rule above
  std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(points->rows()); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return (*points)(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }  // let nanoflann compute it
};

class CloudKdTree {
 public:
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<
      nanoflann::L2_Simple_Adaptor<double, CloudPointsAdaptor>, CloudPointsAdaptor, 3,
      std::size_t>;

  explicit CloudKdTree(const CloudPoints& points, std::size_t leaf_size = 16)
      : adaptor_(std::make_unique<CloudPointsAdaptor>(CloudPointsAdaptor{&points})),
        tree_(std::make_unique<Tree>(3, *adaptor_,
                                     nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size))) {}

  std::size_t size() const { return adaptor_->kdtree_get_point_count(); }

  // Every row index once, in the tree's leaf order: neighbours in this list are near
  // each other in space. A pass that queries every point goes much faster in this order
  // than in file order (the tree nodes and points it touches stay in cache).
  const std::vector<std::size_t>& leaf_order() const { return tree_->vAcc; }

  // The k nearest points to q (a query point may be in the cloud: it is then its own
  // first neighbour at distance 0). Fills index[0..n) and dist2[0..n), returns n <= k.
  std::size_t knn(const double q[3], std::size_t k, std::size_t* index, double* dist2) const {
    if (k == 0 || size() == 0) return 0;
    return tree_->knnSearch(q, k, index, dist2);
  }

  // All points within `radius` mm of q as (index, squared distance), nearest first.
  std::vector<std::pair<std::size_t, double>> within(const double q[3], double radius) const {
    std::vector<std::pair<std::size_t, double>> out;
    if (size() == 0) return out;
    tree_->radiusSearch(q, radius * radius, out, nanoflann::SearchParams(32, 0.0F, true));
    return out;
  }

 private:
  std::unique_ptr<CloudPointsAdaptor> adaptor_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace cloudrp
