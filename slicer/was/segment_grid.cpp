// segment_grid.cpp — see segment_grid.h.
#include "slicer/was/segment_grid.h"

#include <algorithm>
#include <cmath>

#include "core/coord.h"
#include "slicer/geometry/segment.h"

namespace cloudrp {
namespace {

using Index = Eigen::Index;

}  // namespace

SegmentGrid::SegmentGrid(const Eigen::MatrixX2d& vertices, bool closed)
    : v_(vertices), closed_(closed) {
  const Index n = v_.rows();
  edges_ = n == 0 ? 0 : (closed ? n : n - 1);
  if (n == 1 && closed) edges_ = 1;  // a single point: one zero-length edge
  if (edges_ <= 0) {
    edges_ = 0;
    start_.assign(2, 0);
    return;
  }
  const Eigen::Vector2d lo = v_.colwise().minCoeff().transpose(), hi = v_.colwise().maxCoeff().transpose();
  double total = 0.0;
  for (Index e = 0; e < edges_; ++e) total += (edge_end(e) - edge_start(e)).norm();
  const double w = hi.x() - lo.x(), h = hi.y() - lo.y();
  const double mean = total / static_cast<double>(edges_);
  double cell = std::max(mean, std::sqrt(w * h / (2.0 * static_cast<double>(edges_))));
  const double extent = std::max({w, h, 1e-9});
  cell = std::max(cell, extent / 4096.0);  // at most 4096 cells along a side
  if (!(cell > 0.0)) cell = 1.0;
  cell_ = cell;
  x0_ = lo.x();
  y0_ = lo.y();
  nx_ = std::max<Index>(1, static_cast<Index>(std::floor(w / cell)) + 1);
  ny_ = std::max<Index>(1, static_cast<Index>(std::floor(h / cell)) + 1);
  // CSR fill in two passes: each edge goes into every cell its bounding box overlaps.
  const auto cells = static_cast<std::size_t>(nx_ * ny_);
  start_.assign(cells + 1, 0);
  const auto for_cells = [&](Index e, auto&& fn) {
    const Eigen::Vector2d a = edge_start(e), b = edge_end(e);
    const Index cx0 = cell_x(std::min(a.x(), b.x())), cx1 = cell_x(std::max(a.x(), b.x()));
    const Index cy0 = cell_y(std::min(a.y(), b.y())), cy1 = cell_y(std::max(a.y(), b.y()));
    for (Index cy = cy0; cy <= cy1; ++cy)
      for (Index cx = cx0; cx <= cx1; ++cx) fn(static_cast<std::size_t>(cy * nx_ + cx));
  };
  for (Index e = 0; e < edges_; ++e) for_cells(e, [&](std::size_t c) { ++start_[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(static_cast<std::size_t>(start_[cells]));
  std::vector<Index> fill(start_.begin(), start_.end() - 1);
  for (Index e = 0; e < edges_; ++e)
    for_cells(e, [&](std::size_t c) { items_[static_cast<std::size_t>(fill[c]++)] = e; });
}

Index SegmentGrid::cell_x(double x) const {
  return std::clamp<Index>(static_cast<Index>(std::floor((x - x0_) / cell_)), 0, nx_ - 1);
}
Index SegmentGrid::cell_y(double y) const {
  return std::clamp<Index>(static_cast<Index>(std::floor((y - y0_) / cell_)), 0, ny_ - 1);
}

SegmentGrid::Nearest SegmentGrid::nearest(const Eigen::Vector2d& p) const {
  Nearest best;
  if (edges_ == 0) return best;
  const Index cx = cell_x(p.x()), cy = cell_y(p.y());
  const auto visit = [&](Index x, Index y) {
    const auto c = static_cast<std::size_t>(y * nx_ + x);
    for (Index k = start_[c]; k < start_[c + 1]; ++k) {
      const Index e = items_[static_cast<std::size_t>(k)];
      const double d = edge_distance(e, p);
      if (d < best.distance || (d == best.distance && e < best.edge)) best = {e, d};
    }
  };
  for (Index r = 0;; ++r) {
    // Ring r: the cells at Chebyshev distance r from (cx, cy).
    const Index x0 = cx - r, x1 = cx + r, y0 = cy - r, y1 = cy + r;
    for (Index x = std::max<Index>(x0, 0); x <= std::min(x1, nx_ - 1); ++x) {
      if (y0 >= 0) visit(x, y0);
      if (y1 < ny_ && y1 != y0) visit(x, y1);
    }
    for (Index y = std::max<Index>(y0 + 1, 0); y <= std::min(y1 - 1, ny_ - 1); ++y) {
      if (x0 >= 0) visit(x0, y);
      if (x1 < nx_ && x1 != x0) visit(x1, y);
    }
    if (x0 <= 0 && y0 <= 0 && x1 >= nx_ - 1 && y1 >= ny_ - 1) break;  // covered the grid
    // Any cell outside the block of rings <= r lies beyond one of the block's inner sides.
    double bound = std::numeric_limits<double>::infinity();
    if (x0 > 0) bound = std::min(bound, p.x() - (x0_ + static_cast<double>(x0) * cell_));
    if (x1 < nx_ - 1) bound = std::min(bound, x0_ + static_cast<double>(x1 + 1) * cell_ - p.x());
    if (y0 > 0) bound = std::min(bound, p.y() - (y0_ + static_cast<double>(y0) * cell_));
    if (y1 < ny_ - 1) bound = std::min(bound, y0_ + static_cast<double>(y1 + 1) * cell_ - p.y());
    if (best.distance <= bound) break;
  }
  return best;
}

std::vector<Index> SegmentGrid::edges_within(const Eigen::Vector2d& p, double radius) const {
  std::vector<Index> out;
  if (edges_ == 0 || !(radius >= 0.0)) return out;
  const Index cx0 = cell_x(p.x() - radius), cx1 = cell_x(p.x() + radius);
  const Index cy0 = cell_y(p.y() - radius), cy1 = cell_y(p.y() + radius);
  for (Index y = cy0; y <= cy1; ++y)
    for (Index x = cx0; x <= cx1; ++x) {
      const auto c = static_cast<std::size_t>(y * nx_ + x);
      for (Index k = start_[c]; k < start_[c + 1]; ++k) {
        const Index e = items_[static_cast<std::size_t>(k)];
        if (edge_distance(e, p) <= radius) out.push_back(e);
      }
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::pair<Index, Index>> SegmentGrid::crossings() const {
  std::vector<std::pair<Index, Index>> out;
  if (edges_ < 2) return out;
  std::vector<Point2> q(static_cast<std::size_t>(v_.rows()));
  for (Index i = 0; i < v_.rows(); ++i) q[static_cast<std::size_t>(i)] = to_point(v_(i, 0), v_(i, 1));
  const Index n = v_.rows();
  const auto consecutive = [&](Index a, Index b) {
    return b == a + 1 || (closed_ && a == 0 && b == edges_ - 1);
  };
  for (std::size_t c = 0; c + 1 < start_.size(); ++c)
    for (Index s = start_[c]; s < start_[c + 1]; ++s)
      for (Index t = s + 1; t < start_[c + 1]; ++t) {
        Index a = items_[static_cast<std::size_t>(s)], b = items_[static_cast<std::size_t>(t)];
        if (a > b) std::swap(a, b);
        if (a == b || consecutive(a, b)) continue;
        const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
        if (segments_intersect(q[ua], q[static_cast<std::size_t>((a + 1) % n)], q[ub],
                               q[static_cast<std::size_t>((b + 1) % n)]))
          out.emplace_back(a, b);
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace cloudrp
