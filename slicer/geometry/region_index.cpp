#include "slicer/geometry/region_index.h"

#include <algorithm>
#include <cmath>

#include "slicer/geometry/segment.h"

namespace cloudrp {

namespace {
Eigen::Vector2d mm(const Point2& p) { return {to_mm(p.x), to_mm(p.y)}; }
}  // namespace

// Where edge e crosses the horizontal line at height y, by the half-open rule (exactly one
// end above the line: a vertex on the line belongs to the side below, so a line through a
// vertex is crossed once or not at all, never twice). The row scan and contains() both use
// this one expression, so they agree bit for bit on every crossing.
bool RegionIndex::row_crossing(const Edge& e, double y, double& x) {
  const double ya = e.a.y(), yb = e.b.y();
  if ((ya > y) == (yb > y)) return false;
  x = e.a.x() + (y - ya) / (yb - ya) * (e.b.x() - e.a.x());
  return true;
}

RegionIndex::RegionIndex(const Paths& loops, double cell_mm) {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  double total_len = 0;
  for (const Path& loop : loops) {
    const std::size_t n = loop.size();
    if (n < 2) continue;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d a = mm(loop[i]), b = mm(loop[(i + 1) % n]);
      if (a == b) continue;
      edges_.push_back({a, b});
      lo = lo.cwiseMin(a);
      hi = hi.cwiseMax(a);
      total_len += (b - a).norm();
    }
  }
  if (edges_.empty()) return;
  const Eigen::Vector2d ext = (hi - lo).cwiseMax(Eigen::Vector2d(1e-6, 1e-6));
  if (cell_mm <= 0) {
    // About two edges per occupied cell along the boundary, and a bounded grid.
    cell_mm = std::max(total_len / static_cast<double>(edges_.size()) * 2.0,
                       std::sqrt(ext.x() * ext.y() / 262144.0));
  }
  cell_ = std::max(cell_mm, 1e-6);
  // One cell of margin all around so that the outer cells are certainly outside.
  origin_ = lo - Eigen::Vector2d(cell_, cell_);
  nx_ = static_cast<int>(std::ceil(ext.x() / cell_)) + 3;
  ny_ = static_cast<int>(std::ceil(ext.y() / cell_)) + 3;
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;

  // Register each edge in every cell its bounding box overlaps.
  std::vector<std::uint32_t> count(cells + 1, 0);
  auto for_cells = [&](const Edge& e, auto&& f) {
    int x0, y0, x1, y1;
    cell_of(e.a.cwiseMin(e.b), x0, y0);
    cell_of(e.a.cwiseMax(e.b), x1, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) f(static_cast<std::size_t>(y) * nx_ + x);
  };
  for (const Edge& e : edges_) for_cells(e, [&](std::size_t c) { ++count[c + 1]; });
  start_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] = start_[c] + count[c + 1];
  items_.resize(start_[cells]);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::uint32_t i = 0; i < edges_.size(); ++i)
    for_cells(edges_[i], [&](std::size_t c) { items_[fill[c]++] = i; });

  // Inside state of each cell centre: scan each row's centre line left to right.
  centre_in_.assign(cells, 0);
  std::vector<double> xs;
  for (int y = 0; y < ny_; ++y) {
    const double yc = origin_.y() + (y + 0.5) * cell_;
    xs.clear();
    for (const Edge& e : edges_) {
      double x;
      if (row_crossing(e, yc, x)) xs.push_back(x);
    }
    std::sort(xs.begin(), xs.end());
    std::size_t k = 0;
    for (int x = 0; x < nx_; ++x) {
      const double xc = origin_.x() + (x + 0.5) * cell_;
      while (k < xs.size() && xs[k] < xc) ++k;
      centre_in_[static_cast<std::size_t>(y) * nx_ + x] = static_cast<std::uint8_t>(k & 1u);
    }
  }
}

void RegionIndex::cell_of(const Eigen::Vector2d& q, int& cx, int& cy) const {
  const double fx = std::floor((q.x() - origin_.x()) / cell_);
  const double fy = std::floor((q.y() - origin_.y()) / cell_);
  cx = fx < 0 ? 0 : (fx >= nx_ ? nx_ - 1 : static_cast<int>(fx));
  cy = fy < 0 ? 0 : (fy >= ny_ ? ny_ - 1 : static_cast<int>(fy));
}

bool RegionIndex::contains(const Eigen::Vector2d& q) const {
  if (edges_.empty()) return false;
  const double fx = std::floor((q.x() - origin_.x()) / cell_);
  const double fy = std::floor((q.y() - origin_.y()) / cell_);
  if (fx < 0 || fy < 0 || fx >= nx_ || fy >= ny_) return false;  // outside the margin
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  const std::size_t c = static_cast<std::size_t>(cy) * nx_ + cx;
  const double xc = origin_.x() + (cx + 0.5) * cell_, yc = origin_.y() + (cy + 0.5) * cell_;
  // The row scan stored the parity of the crossings left of the centre on the row line
  // (x < xc strictly). Walk from there to q in two legs, each counted by a rule that
  // matches the scan's: along the row line to (q.x, yc), then straight up or down to q.
  // Neither leg cares whether the centre itself lies on a vertex or an edge.
  const double qx = q.x(), qy = q.y();
  const double xlo = std::min(xc, qx), xhi = std::max(xc, qx);
  bool in = centre_in_[c] != 0;
  for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
    const Edge& e = edges_[items_[k]];
    double x;
    // Leg 1: crossings with x in [xlo, xhi) are those that "x < xc" and "x < qx" disagree on.
    if (row_crossing(e, yc, x) && x >= xlo && x < xhi) in = !in;
    // Leg 2, at x = qx (half-open in x, as the row is in y): the part of the edge that
    // crosses between the row line and q.
    if ((e.a.x() < qx) != (e.b.x() < qx)) {
      const double y = e.a.y() + (qx - e.a.x()) / (e.b.x() - e.a.x()) * (e.b.y() - e.a.y());
      if (qy > yc ? (y > yc && y <= qy) : (y <= yc && y > qy)) in = !in;
    }
  }
  return in;
}

double RegionIndex::ring_min(const Eigen::Vector2d& q, int cx, int cy, int ring,
                             double best2) const {
  auto visit = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return;
    const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
    for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
      const Edge& e = edges_[items_[k]];
      best2 = std::min(best2, point_segment_distance2(q, e.a, e.b, DistanceRounding::via_closest));
    }
  };
  if (ring == 0) {
    visit(cx, cy);
    return best2;
  }
  for (int x = cx - ring; x <= cx + ring; ++x) {
    visit(x, cy - ring);
    visit(x, cy + ring);
  }
  for (int y = cy - ring + 1; y <= cy + ring - 1; ++y) {
    visit(cx - ring, y);
    visit(cx + ring, y);
  }
  return best2;
}

double RegionIndex::boundary_distance(const Eigen::Vector2d& q, double cutoff) const {
  double best2 = cutoff * cutoff;
  bool found = false;
  visit_within(q, cutoff, [&](double d2) {
    if (d2 <= best2) {
      best2 = d2;
      found = true;
    }
    return false;
  });
  return found ? std::sqrt(best2) : kInf;
}

double RegionIndex::boundary_distance(const Eigen::Vector2d& q) const {
  if (edges_.empty()) return kInf;
  int cx, cy;
  cell_of(q, cx, cy);
  // Distance from q to the cell box of (cx, cy), for the ring stopping rule.
  const Eigen::Vector2d cell_lo(origin_.x() + cx * cell_, origin_.y() + cy * cell_);
  const Eigen::Vector2d outside = (cell_lo - q).cwiseMax(q - (cell_lo + Eigen::Vector2d(cell_, cell_)))
                                      .cwiseMax(Eigen::Vector2d::Zero());
  const double q_off = outside.norm();  // > 0 when q lies beyond the grid
  double best2 = kInf;
  const int max_ring = std::max(nx_, ny_);
  for (int ring = 0; ring <= max_ring; ++ring) {
    best2 = ring_min(q, cx, cy, ring, best2);
    // every edge not yet seen lies at least (ring * cell - q_off) away... conservatively:
    const double reach = std::max(0.0, ring * cell_ - q_off);
    if (best2 <= reach * reach) break;
  }
  return std::sqrt(best2);
}

}  // namespace cloudrp
