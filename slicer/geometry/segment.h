// segment.h — one line segment in the plane: does a point lie on it, do two of them
// meet, how far is a point from it. The slicer's one home for these (contour validity,
// the WAS segment grid and polygon refinement, the ANSAS loop walk, the region index,
// loop simplification, and the simulator's vector check all call these).
//
// Coordinates, as the slicer holds them:
//   Point2 (coord.h): fixed-point int64 nm. Decisions are exact: orientation() is a
//     128-bit cross product, so touching, collinear and parallel cases are decided with
//     no tolerance. Callers holding mm doubles that need an exact answer round to Point2
//     first (to_point), as the WAS segment grid does.
//   Eigen::Vector2d: mm doubles.
//
// point_on_segment(a, b, p)        p lies on the closed segment [a, b] (a == b: p == a).
//                                  Exact.
// segments_intersect(a, b, c, d)   the closed segments [a, b] and [c, d] share a point:
//                                  a proper crossing, an end touching the other segment,
//                                  or a collinear overlap; a degenerate segment (a == b)
//                                  is a point. Exact.
// segments_intersect_mm(a, b, c, d)  the same on mm doubles, each rounded to the nearest
//                                  nm first (to_point): exact on those. The ANSAS loop
//                                  walk's self-crossing test; it decided them by the sign of
//                                  a double cross product until stop 19, and its stacks (the
//                                  five small cases, the random block, the cow) are the same
//                                  bytes either way. Throws std::range_error past ±1e6 mm.
// point_segment_distance2(q, a, b, rounding)
//                                  squared Euclidean distance, mm², from q to [a, b] (to a
//                                  if a == b): through the closest point a + t (b - a),
//                                  t = clamp((q - a)·(b - a) / |b - a|², 0, 1).
// point_segment_distance(q, a, b, rounding)
//                                  its square root, mm.
//
// `rounding` says how the last difference is formed: (q - a) - t (b - a) (from_start,
// the more accurate away from the origin; the WAS pipeline) or (a + t (b - a)) - q
// (via_closest; ANSAS, the region index, loop simplification, the simulator). The two
// agree to a few ulps but not bit for bit (about one query in six differs in the last
// bit), and each caller's outputs were fixed with its own, so each keeps it.
//
// All functions are pure, allocation-free and O(1).
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

#include "core/coord.h"

namespace cloudrp {

namespace segment_detail {

// p inside the bounding box of [a, b] (closed); with p collinear with a and b, that is
// p on the segment.
template <class P>
bool in_box(const P& a, const P& b, const P& p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// The closed-segment test from the four orientations: a strict straddle both ways, or an
// end point collinear with the other segment and inside its box.
template <class P, class Orient, class InBox>
bool meet(const P& a, const P& b, const P& c, const P& d, Orient orient, InBox box) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d);
  const int o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && box(a, b, c)) || (o2 == 0 && box(a, b, d)) || (o3 == 0 && box(c, d, a)) ||
         (o4 == 0 && box(c, d, b));
}

}  // namespace segment_detail

inline bool point_on_segment(const Point2& a, const Point2& b, const Point2& p) {
  return orientation(a, b, p) == 0 && segment_detail::in_box(a, b, p);
}

inline bool segments_intersect(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  return segment_detail::meet(a, b, c, d, orientation, segment_detail::in_box<Point2>);
}

inline bool segments_intersect_mm(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                  const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  auto nm = [](const Eigen::Vector2d& v) { return to_point(v.x(), v.y()); };
  return segments_intersect(nm(a), nm(b), nm(c), nm(d));
}

enum class DistanceRounding {
  from_start,   // (q - a) - t (b - a)
  via_closest,  // (a + t (b - a)) - q
};

inline double point_segment_distance2(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                                      const Eigen::Vector2d& b, DistanceRounding rounding) {
  // Plain scalars: this is the innermost loop of every distance query.
  const double abx = b.x() - a.x(), aby = b.y() - a.y();
  const double aqx = q.x() - a.x(), aqy = q.y() - a.y();
  const double len2 = abx * abx + aby * aby;
  const double t = len2 > 0.0 ? std::clamp((aqx * abx + aqy * aby) / len2, 0.0, 1.0) : 0.0;
  const bool from_start = rounding == DistanceRounding::from_start;
  const double dx = from_start ? aqx - t * abx : (a.x() + t * abx) - q.x();
  const double dy = from_start ? aqy - t * aby : (a.y() + t * aby) - q.y();
  return dx * dx + dy * dy;
}

inline double point_segment_distance(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                                     const Eigen::Vector2d& b, DistanceRounding rounding) {
  return std::sqrt(point_segment_distance2(q, a, b, rounding));  // not hypot: slow, and mm-sized
}

}  // namespace cloudrp
