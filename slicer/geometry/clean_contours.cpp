#include "slicer/geometry/clean_contours.h"

#include "slicer/geometry/region_ops.h"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>

namespace cloudrp {

namespace {

// Exact even-odd point-in-polygon on fixed-point coordinates.
bool inside(const Path& poly, const Point2& p) {
  bool in = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2& a = poly[i];
    const Point2& b = poly[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      // x of the crossing compared with p.x exactly: sign of the orientation
      const int o = orientation(a, b, p);
      const bool left = (b.y > a.y) ? (o > 0) : (o < 0);  // p left of upward edge
      if (left) in = !in;
    }
  }
  return in;
}

}  // namespace

std::vector<int> nesting_depths(const Paths& loops) {
  std::vector<int> depth(loops.size(), 0);
  for (std::size_t i = 0; i < loops.size(); ++i) {
    if (loops[i].empty()) continue;
    for (std::size_t j = 0; j < loops.size(); ++j)
      if (j != i && loops[j].size() >= 3 && inside(loops[j], loops[i][0])) ++depth[i];
  }
  return depth;
}

Paths clean_contours(const std::vector<Loop2d>& loops, const CleanContoursParams& params) {
  Paths fixed;
  fixed.reserve(loops.size());
  for (const Loop2d& l : loops) {
    Path p;
    p.reserve(l.size());
    for (const Eigen::Vector2d& v : l) {
      Point2 q = to_point(v.x(), v.y());
      if (p.empty() || !(q == p.back())) p.push_back(q);
    }
    while (p.size() > 1 && p.front() == p.back()) p.pop_back();
    if (p.size() >= 3 && signed_area2(p) != 0) fixed.push_back(std::move(p));
  }
  const std::vector<int> depth = nesting_depths(fixed);

  ClipperLib::Clipper clipper;
  clipper.StrictlySimple(true);
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    ClipperLib::Path cp;
    cp.reserve(fixed[i].size());
    for (const Point2& q : fixed[i]) cp.emplace_back(q.x, q.y);
    const bool want_ccw = depth[i] % 2 == 0;
    if (ClipperLib::Orientation(cp) != want_ccw) ClipperLib::ReversePath(cp);
    clipper.AddPath(cp, ClipperLib::ptSubject, true);
  }
  ClipperLib::Paths solution;
  clipper.Execute(ClipperLib::ctUnion, solution, ClipperLib::pftPositive, ClipperLib::pftPositive);

  Paths out;
  out.reserve(solution.size());
  const double min_area2 = 2.0 * params.min_area_mm2 * kCoordPerMm * kCoordPerMm;
  for (const ClipperLib::Path& cp : solution) {
    if (cp.size() < 3) continue;
    Path p;
    p.reserve(cp.size());
    for (const ClipperLib::IntPoint& ip : cp) p.push_back({ip.X, ip.Y});
    const double a2 = std::fabs(static_cast<double>(signed_area2(p)));
    if (a2 <= 0.0 || a2 < min_area2) continue;
    out.push_back(std::move(p));
  }
  sort_contours(out);
  return out;
}

Paths to_paths(const std::vector<Loop2d>& loops) {
  Paths out;
  out.reserve(loops.size());
  for (const Loop2d& l : loops) {
    Path path;
    path.reserve(l.size());
    for (const Eigen::Vector2d& q : l) path.push_back(to_point(q.x(), q.y()));
    out.push_back(std::move(path));
  }
  return out;
}

}  // namespace cloudrp
