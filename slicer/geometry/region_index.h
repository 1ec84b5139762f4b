// region_index.h — fast distance-to-boundary and point-in-region queries for the
// contours of one layer.
//
// Input: closed loops in fixed point (Path, nm); the region is their even-odd union
// (with clean contours — outer CCW, holes CW, no overlaps — that equals the nonzero
// region the orientation describes). Queries take planar points in mm.
//
// Structure: a uniform grid of cells (size chosen from the loops' extent and edge count),
// each listing the edges whose bounding box overlaps it, and the inside/outside state of
// every cell centre (one horizontal scan per grid row, half-open at vertices). contains(q)
// starts from the state of q's cell centre and flips it for each edge of that cell crossed
// on the way centre → (q.x, centre.y) → q, counted by the same half-open rules, so a centre
// or a path that meets a vertex exactly is no special case: exact up to floating point on
// the boundary itself, O(edges in the cell).
// boundary_distance(q, cutoff) visits only the cells within cutoff.
//
// Deterministic; immutable after construction; safe to query from many threads.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/coord.h"

namespace cloudrp {

class RegionIndex {
 public:
  RegionIndex() = default;
  explicit RegionIndex(const Paths& loops, double cell_mm = 0.0);  // cell 0: automatic

  bool empty() const { return edges_.empty(); }

  // Distance (mm) from q to the nearest boundary edge if it is <= cutoff, else +inf.
  double boundary_distance(const Eigen::Vector2d& q, double cutoff) const;
  // Distance (mm) from q to the nearest boundary edge, however far (expanding search).
  double boundary_distance(const Eigen::Vector2d& q) const;
  // Whether q lies inside the region (even-odd over all loops).
  bool contains(const Eigen::Vector2d& q) const;

  static constexpr double kInf = std::numeric_limits<double>::infinity();

 private:
  struct Edge {
    Eigen::Vector2d a, b;
  };
  static bool row_crossing(const Edge& e, double y, double& x);
  void cell_of(const Eigen::Vector2d& q, int& cx, int& cy) const;
  double ring_min(const Eigen::Vector2d& q, int cx, int cy, int ring, double best2) const;

  std::vector<Edge> edges_;
  Eigen::Vector2d origin_{0, 0};
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;   // CSR offsets per cell, size nx*ny + 1
  std::vector<std::uint32_t> items_;   // edge indices per cell
  std::vector<std::uint8_t> centre_in_;  // inside state of each cell centre
};

}  // namespace cloudrp
