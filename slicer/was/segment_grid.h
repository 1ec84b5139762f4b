// segment_grid.h — distances from points to a polygon's edges, and the polygon's
// self-crossings, through a uniform grid of segments.
//
// Input: #V × 2 vertices (mm) in order; closed = true adds the edge V-1 → 0. Edge e runs
// from vertex e to vertex e+1 (mod V). Zero-length edges are allowed (distance to a point).
// The grid is copied from the input; building it is O(V + cells), with cells ~ 2·V and a
// cell no smaller than the mean edge length, so each edge lands in O(1) cells for a
// polygon whose edges are roughly even.
//
// nearest(): the exact nearest edge (ring search, stops once no unvisited cell can hold a
// nearer edge): O(1) expected for a query near the polygon. edges_within(): every edge at
// distance <= radius. crossings(): pairs of edges (i < j, not consecutive) that intersect
// or touch, decided exactly on the vertices rounded to coord_t nanometres (segment.h
// predicates); consecutive edges that fold back onto each other are not reported.
// All queries are const and thread-safe. Throws std::range_error (coord.h) from
// crossings() if a vertex is beyond kMaxCoordMm.
#pragma once

#include <Eigen/Dense>

#include <limits>
#include <utility>
#include <vector>

#include "slicer/geometry/segment.h"

namespace cloudrp {

class SegmentGrid {
 public:
  SegmentGrid(const Eigen::MatrixX2d& vertices, bool closed);

  struct Nearest {
    Eigen::Index edge = -1;                                     // -1: no edges
    double distance = std::numeric_limits<double>::infinity();  // mm
  };
  Nearest nearest(const Eigen::Vector2d& p) const;
  std::vector<Eigen::Index> edges_within(const Eigen::Vector2d& p, double radius) const;  // ascending
  std::vector<std::pair<Eigen::Index, Eigen::Index>> crossings() const;                  // sorted

  Eigen::Index edge_count() const { return edges_; }
  Eigen::Vector2d edge_start(Eigen::Index e) const { return v_.row(e).transpose(); }
  Eigen::Vector2d edge_end(Eigen::Index e) const { return v_.row((e + 1) % v_.rows()).transpose(); }
  double edge_distance(Eigen::Index e, const Eigen::Vector2d& p) const {
    return point_segment_distance(p, edge_start(e), edge_end(e), DistanceRounding::from_start);
  }

 private:
  Eigen::Index cell_x(double x) const;
  Eigen::Index cell_y(double y) const;

  Eigen::MatrixX2d v_;
  bool closed_ = true;
  Eigen::Index edges_ = 0;
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  Eigen::Index nx_ = 1, ny_ = 1;
  std::vector<Eigen::Index> start_;  // CSR: cell c holds edges items_[start_[c] .. start_[c+1])
  std::vector<Eigen::Index> items_;
};

}  // namespace cloudrp
