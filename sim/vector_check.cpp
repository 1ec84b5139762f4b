#include "sim/vector_check.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "slicer/geometry/region_index.h"
#include "core/units.h"
#include "slicer/geometry/region_ops.h"
#include "slicer/geometry/segment.h"

namespace cloudrp::sim {

namespace {

constexpr double kTolMm = 1e-3;  // 1 µm: rounding of the sender's offsets and clipping

Eigen::Vector2d mm(const protocol::Vertex& v) { return {units::nm_to_mm(v.x_nm), units::nm_to_mm(v.y_nm)}; }

struct Segment {
  Eigen::Vector2d a, b;
};

// Segments bucketed in square cells, for "is any within r of q" with r <= cell.
class SegmentGrid {
 public:
  SegmentGrid(const std::vector<Segment>& segs, Eigen::Vector2d lo, Eigen::Vector2d hi, double cell)
      : segs_(segs), lo_(lo), cell_(cell) {
    nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / cell)) + 1);
    ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / cell)) + 1);
    cells_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const Segment& s = segs[i];
      // Cells along the segment, sampled at half a cell (a segment's cells are all hit).
      const double len = (s.b - s.a).norm();
      const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * len / cell)));
      int last = -1;
      for (int k = 0; k <= steps; ++k) {
        const int c = cell_of(s.a + (s.b - s.a) * (static_cast<double>(k) / steps));
        if (c != last && (cells_[static_cast<std::size_t>(c)].empty() ||
                          cells_[static_cast<std::size_t>(c)].back() != i))
          cells_[static_cast<std::size_t>(c)].push_back(i);
        last = c;
      }
    }
  }

  bool any_within(const Eigen::Vector2d& q, double r) const {
    const int cx = ix(q.x() - lo_.x()), cy = ix(q.y() - lo_.y(), ny_);
    for (int y = std::max(0, cy - 1); y <= std::min(ny_ - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(nx_ - 1, cx + 1); ++x)
        for (const std::size_t i : cells_[static_cast<std::size_t>(y) * nx_ + x])
          if (point_segment_distance2(q, segs_[i].a, segs_[i].b, DistanceRounding::via_closest) <= r * r) return true;
    return false;
  }

 private:
  int ix(double d, int n = -1) const {
    const int lim = n < 0 ? nx_ : n;
    return std::clamp(static_cast<int>(std::floor(d / cell_)), 0, lim - 1);
  }
  int cell_of(const Eigen::Vector2d& p) const {
    return ix(p.y() - lo_.y(), ny_) * nx_ + ix(p.x() - lo_.x());
  }
  const std::vector<Segment>& segs_;
  Eigen::Vector2d lo_;
  double cell_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::size_t>> cells_;
};

}  // namespace

VectorFigures check_vectors(const protocol::LayerPayload& p, double jump_speed_mm_s) {
  VectorFigures f;
  const protocol::ScanVectors& v = *p.vectors;
  const double h = units::nm_to_mm(v.hatch_spacing_nm);
  f.hatches = v.hatches.size();

  Paths loops;
  std::vector<Segment> vectors;
  std::optional<Eigen::Vector2d> at;
  auto travel = [&](const Eigen::Vector2d& start, const Eigen::Vector2d& end) {
    if (at) f.jump_mm += (start - *at).norm();
    at = end;
  };
  for (const auto& loop : p.loops) {
    Path path;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      path.push_back({loop[i].x_nm, loop[i].y_nm});
      const Segment s{mm(loop[i]), mm(loop[(i + 1) % loop.size()])};
      f.contour_mm += (s.b - s.a).norm();
      vectors.push_back(s);
    }
    if (!loop.empty()) travel(mm(loop.front()), mm(loop.front()));
    loops.push_back(std::move(path));
  }
  for (const protocol::Hatch& hh : v.hatches) {
    const Segment s{mm(hh.a), mm(hh.b)};
    f.hatch_mm += (s.b - s.a).norm();
    travel(s.a, s.b);
    vectors.push_back(s);
  }
  f.vector_mm = f.contour_mm + f.hatch_mm;
  const double t = units::nm_to_mm(p.thickness_nm);
  const double hatch_w = v.hatch.power_mw / 1e3, hatch_v = v.hatch.speed_um_s / 1e3;
  f.energy_j_mm3 = hatch_w / (hatch_v * h * t);
  f.scan_s = f.contour_mm / (v.contour.speed_um_s / 1e3) + f.hatch_mm / hatch_v +
             f.jump_mm / jump_speed_mm_s;

  const Paths region = region_union(loops, {});
  if (region.empty()) {
    f.hatches_outside = f.hatches;
    f.coverage = f.hatches ? 0.0 : 1.0;
    return f;
  }
  const RegionIndex index(region);
  auto inside = [&](const Eigen::Vector2d& q) {
    return index.contains(q) || index.boundary_distance(q, kTolMm) <= kTolMm;
  };
  for (std::size_t k = 0; k < v.hatches.size(); ++k) {
    const Eigen::Vector2d a = mm(v.hatches[k].a), b = mm(v.hatches[k].b);
    bool ok = true;
    for (int s = 0; s <= 8 && ok; ++s) ok = inside(a + (b - a) * (s / 8.0));
    if (!ok && f.hatches_outside++ == 0) f.first_outside = k;
  }

  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Path& q : region)
    for (const Point2& pt : q) {
      const Eigen::Vector2d m(to_mm(pt.x), to_mm(pt.y));
      lo = lo.cwiseMin(m);
      hi = hi.cwiseMax(m);
    }
  const double step = std::max(h / 2, std::max(hi.x() - lo.x(), hi.y() - lo.y()) / 150.0);
  const double r = h / 2 + kTolMm;
  const SegmentGrid grid(vectors, lo, hi, std::max(step, r));
  for (double y = lo.y() + step / 2; y < hi.y(); y += step)
    for (double x = lo.x() + step / 2; x < hi.x(); x += step) {
      const Eigen::Vector2d q(x, y);
      if (!index.contains(q)) continue;
      ++f.raster_points;
      f.uncovered += !grid.any_within(q, r);
    }
  f.coverage = f.raster_points ? 1.0 - static_cast<double>(f.uncovered) / f.raster_points : 1.0;
  return f;
}

}  // namespace cloudrp::sim
