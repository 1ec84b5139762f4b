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
#include "slicer/geometry/segment.h"

namespace cloudrp {

class RegionIndex {
 public:
  RegionIndex() = default;
  explicit RegionIndex(const Paths& loops, double cell_mm = 0.0);  // cell 0: automatic

  bool empty() const { return edges_.empty(); }

  // Distance (mm) from q to the nearest boundary edge if it is <= cutoff, else +inf.
  double boundary_distance(const Eigen::Vector2d& q, double cutoff) const;
  // Whether some boundary edge lies within cutoff of q (mm) and accept(its squared
  // distance, mm²) holds: edges are visited in no particular order and the first one
  // accepted ends the search. With an accept that is monotone in the distance (true for
  // d², then for every smaller d²), the answer is that of
  // accept(boundary_distance(q, cutoff)²) (when that is finite), sooner.
  template <class Accept>
  bool any_within(const Eigen::Vector2d& q, double cutoff, Accept&& accept) const;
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
  // visit(squared distance, mm²) for every edge listed in the cells within cutoff of q,
  // until it returns true (then true).
  template <class Visit>
  bool visit_within(const Eigen::Vector2d& q, double cutoff, Visit&& visit) const;
  double ring_min(const Eigen::Vector2d& q, int cx, int cy, int ring, double best2) const;

  std::vector<Edge> edges_;
  Eigen::Vector2d origin_{0, 0};
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;   // CSR offsets per cell, size nx*ny + 1
  std::vector<std::uint32_t> items_;   // edge indices per cell
  std::vector<std::uint8_t> centre_in_;  // inside state of each cell centre
};

template <class Visit>
bool RegionIndex::visit_within(const Eigen::Vector2d& q, double cutoff, Visit&& visit) const {
  if (edges_.empty()) return false;
  int x0, y0, x1, y1;
  cell_of(q - Eigen::Vector2d(cutoff, cutoff), x0, y0);
  cell_of(q + Eigen::Vector2d(cutoff, cutoff), x1, y1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
        const Edge& e = edges_[items_[k]];
        if (visit(point_segment_distance2(q, e.a, e.b, DistanceRounding::via_closest))) return true;
      }
    }
  return false;
}

template <class Accept>
bool RegionIndex::any_within(const Eigen::Vector2d& q, double cutoff, Accept&& accept) const {
  const double cut2 = cutoff * cutoff;
  return visit_within(q, cutoff, [&](double d2) { return d2 <= cut2 && accept(d2); });
}

}  // namespace cloudrp
