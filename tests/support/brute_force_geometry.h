// brute_force_geometry.h — independent reference implementations for the slicer's
// geometry tests: a deterministic random source, real shapes (squares, circles, annuli)
// in fixed point, and brute-force answers written from the definitions in the headers
// under test (distance to every edge, even-odd point-in-polygon over every edge, exact
// integer predicates, the layered solid's surface as walls plus XOR caps).
//
// Header-only on purpose: tests/support/*.cpp are compiled into every test executable
// of every room, and most rooms do not link Eigen or the slicer.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "core/coord.h"
#include "core/layer_stack.h"

namespace cloudrp::test {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// splitmix64: deterministic across platforms and standard libraries.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double range(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double sym(double a) { return a * (2.0 * uniform() - 1.0); }                // [-a, a)
  std::int64_t integer(std::int64_t lo, std::int64_t hi) {                    // [lo, hi]
    return lo + static_cast<std::int64_t>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  std::size_t index(std::size_t n) { return static_cast<std::size_t>(next() % n); }
  double normal() {  // Box–Muller
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }
};

// ---- shapes (fixed point) --------------------------------------------------------------

inline Path reversed(Path p) {
  std::reverse(p.begin(), p.end());
  return p;
}

// Axis-aligned rectangle [x0, x1] × [y0, y1] (mm), counter-clockwise unless ccw = false.
inline Path rect_path(double x0, double y0, double x1, double y1, bool ccw = true) {
  Path p{to_point(x0, y0), to_point(x1, y0), to_point(x1, y1), to_point(x0, y1)};
  return ccw ? p : reversed(p);
}

// Square of half-side `half` centred on (cx, cy), turned by `angle` radians.
inline Path square_path(double cx, double cy, double half, double angle = 0.0, bool ccw = true) {
  Path p;
  for (int k = 0; k < 4; ++k) {
    const double a = angle + std::numbers::pi / 4 + k * std::numbers::pi / 2;
    p.push_back(to_point(cx + half * std::sqrt(2.0) * std::cos(a), cy + half * std::sqrt(2.0) * std::sin(a)));
  }
  return ccw ? p : reversed(p);
}

// Regular n-gon inscribed in the circle of radius r about (cx, cy).
inline Path circle_path(double cx, double cy, double r, int n, bool ccw = true, double phase = 0.0) {
  Path p;
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2.0 * std::numbers::pi * k / n;
    p.push_back(to_point(cx + r * std::cos(a), cy + r * std::sin(a)));
  }
  return ccw ? p : reversed(p);
}

inline Eigen::Vector2d mm_of(const Point2& p) { return {to_mm(p.x), to_mm(p.y)}; }

inline std::vector<Eigen::Vector2d> loop_mm(const Path& p) {
  std::vector<Eigen::Vector2d> l;
  l.reserve(p.size());
  for (const Point2& v : p) l.push_back(mm_of(v));
  return l;
}

// ---- exact segment predicates, from the definition --------------------------------------

// Is p on the closed segment cd? (p = c + t (d - c), t in [0, 1], exactly, 128-bit)
inline bool bf_point_on_segment(const Point2& p, const Point2& c, const Point2& d) {
  const auto cross = [](int128_t ux, int128_t uy, int128_t vx, int128_t vy) { return ux * vy - uy * vx; };
  const auto dot = [](int128_t ux, int128_t uy, int128_t vx, int128_t vy) { return ux * vx + uy * vy; };
  const coord_t sx = d.x - c.x, sy = d.y - c.y, wx = p.x - c.x, wy = p.y - c.y;
  if (sx == 0 && sy == 0) return p == c;
  if (cross(sx, sy, wx, wy) != 0) return false;
  const int128_t t = dot(wx, wy, sx, sy);
  return t >= 0 && t <= dot(sx, sy, sx, sy);
}

// The closed segments ab and cd share a point iff a + s (b - a) = c + t (d - c) for some
// s, t in [0, 1]: solved by Cramer's rule in exact rationals (numerator / denominator,
// 128-bit), with the parallel and degenerate cases by projection.
inline bool bf_segments_intersect(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const auto cross = [](int128_t ux, int128_t uy, int128_t vx, int128_t vy) { return ux * vy - uy * vx; };
  const auto dot = [](int128_t ux, int128_t uy, int128_t vx, int128_t vy) { return ux * vx + uy * vy; };
  const coord_t rx = b.x - a.x, ry = b.y - a.y, sx = d.x - c.x, sy = d.y - c.y;
  const coord_t wx = c.x - a.x, wy = c.y - a.y;
  int128_t den = cross(rx, ry, sx, sy);
  if (den != 0) {
    int128_t sn = cross(wx, wy, sx, sy), tn = cross(wx, wy, rx, ry);
    if (den < 0) den = -den, sn = -sn, tn = -tn;
    return sn >= 0 && sn <= den && tn >= 0 && tn <= den;
  }
  if (rx == 0 && ry == 0) return bf_point_on_segment(a, c, d);
  if (sx == 0 && sy == 0) return bf_point_on_segment(c, a, b);
  if (cross(rx, ry, wx, wy) != 0) return false;  // parallel, not on one line
  // One line: project both onto ab's direction and overlap the parameter intervals.
  const int128_t len2 = dot(rx, ry, rx, ry);
  const int128_t t0 = dot(wx, wy, rx, ry), t1 = dot(d.x - a.x, d.y - a.y, rx, ry);
  return std::max(t0, t1) >= 0 && std::min(t0, t1) <= len2;
}

// ---- planar brute force ----------------------------------------------------------------

// Distance (mm) from q to the closed segment ab: the foot of the perpendicular if it falls
// inside the segment, else the nearer end. Long double throughout.
inline double bf_segment_distance(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                                  const Eigen::Vector2d& b) {
  using L = long double;
  const L ax = a.x(), ay = a.y(), bx = b.x(), by = b.y(), qx = q.x(), qy = q.y();
  const L dx = bx - ax, dy = by - ay;
  const L da = std::sqrt((qx - ax) * (qx - ax) + (qy - ay) * (qy - ay));
  const L db = std::sqrt((qx - bx) * (qx - bx) + (qy - by) * (qy - by));
  const L len2 = dx * dx + dy * dy;
  if (len2 == 0) return static_cast<double>(da);
  const L along = (qx - ax) * dx + (qy - ay) * dy;
  if (along <= 0) return static_cast<double>(da);
  if (along >= len2) return static_cast<double>(db);
  const L cross = (qx - ax) * dy - (qy - ay) * dx;
  return static_cast<double>(std::fabs(cross) / std::sqrt(len2));
}

// Distance (mm) from q to the nearest edge of one loop; +inf without edges.
inline double bf_loop_distance(const Path& p, const Eigen::Vector2d& q) {
  double best = kInfinity;
  for (std::size_t i = 0; i < p.size(); ++i)
    best = std::min(best, bf_segment_distance(q, mm_of(p[i]), mm_of(p[(i + 1) % p.size()])));
  return best;
}

// Distance (mm) from q to the nearest edge of any loop; +inf without edges.
inline double bf_boundary_distance(const Paths& loops, const Eigen::Vector2d& q) {
  double best = kInfinity;
  for (const Path& p : loops) best = std::min(best, bf_loop_distance(p, q));
  return best;
}

// Does a ray from q towards +x cross the loop an odd number of times? (long double; exact
// away from the boundary, either answer on it)
inline bool bf_loop_parity(const Path& p, const Eigen::Vector2d& q) {
  using L = long double;
  bool in = false;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    const L ax = to_mm(p[i].x), ay = to_mm(p[i].y), bx = to_mm(p[j].x), by = to_mm(p[j].y);
    if ((ay > q.y()) != (by > q.y())) {
      const L x = ax + (static_cast<L>(q.y()) - ay) * (bx - ax) / (by - ay);
      if (static_cast<L>(q.x()) < x) in = !in;
    }
  }
  return in;
}

// Even-odd point-in-polygon over all loops.
inline bool bf_contains(const Paths& loops, const Eigen::Vector2d& q) {
  bool in = false;
  for (const Path& p : loops) in ^= bf_loop_parity(p, q);
  return in;
}

// Exact: does integer point q lie on the boundary of any loop?
inline bool on_boundary(const Paths& loops, const Point2& q) {
  for (const Path& p : loops)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Point2 &a = p[i], &b = p[(i + 1) % p.size()];
      const int128_t cr = static_cast<int128_t>(b.x - a.x) * (q.y - a.y) -
                          static_cast<int128_t>(b.y - a.y) * (q.x - a.x);
      if (cr == 0 && std::min(a.x, b.x) <= q.x && q.x <= std::max(a.x, b.x) &&
          std::min(a.y, b.y) <= q.y && q.y <= std::max(a.y, b.y))
        return true;
    }
  return false;
}

// Exact even-odd point-in-polygon for an integer point not on any boundary.
inline bool bf_contains_exact(const Paths& loops, const Point2& q) {
  bool in = false;
  for (const Path& p : loops)
    for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
      Point2 a = p[i], b = p[j];
      if ((a.y > q.y) == (b.y > q.y)) continue;
      if (a.y > b.y) std::swap(a, b);  // upward edge a -> b
      // q lies left of the upward edge <=> the ray to +x crosses it.
      const int128_t cr = static_cast<int128_t>(b.x - a.x) * (q.y - a.y) -
                          static_cast<int128_t>(b.y - a.y) * (q.x - a.x);
      if (cr > 0) in = !in;
    }
  return in;
}

// Sum of the loops' signed areas (mm²), exact shoelace in nm² first.
inline double signed_area_sum_mm2(const Paths& loops) {
  int128_t a2 = 0;
  for (const Path& p : loops) a2 += signed_area2(p);
  return static_cast<double>(a2) / (2.0 * kCoordPerMm * kCoordPerMm);
}

inline double perimeter_mm(const Paths& loops) {
  double len = 0;
  for (const Path& p : loops)
    for (std::size_t i = 0; i < p.size(); ++i) len += (mm_of(p[(i + 1) % p.size()]) - mm_of(p[i])).norm();
  return len;
}

// ---- the layered solid, from its definition (slicer/error/layered_solid.h) ------------

inline Paths layer_paths(const Layer& l) {
  Paths p;
  for (const Contour& c : l.contours) p.push_back(c.points);
  return p;
}

inline double bf_layer_distance(const Layer& l, const Eigen::Vector2d& q) {
  double best = kInfinity;
  for (const Contour& c : l.contours) best = std::min(best, bf_loop_distance(c.points, q));
  return best;
}

inline bool bf_layer_contains(const Layer& l, const Eigen::Vector2d& q) {
  bool in = false;
  for (const Contour& c : l.contours) in ^= bf_loop_parity(c.points, q);
  return in;
}

// Distance (mm) from p to the surface of the stack restricted to layers 0..last (all if
// last >= size), the plane above `last` a cap only when top_cap:
//   walls: every edge of every present layer, extruded over its slab [z_bottom, z_top];
//   caps:  on each plane z_i, i = 0..n (n present layers), the region A_{i-1} XOR A_i
//          (A_{-1} = A_n = empty); its points are at |p_z - z_i| when p's projection lies
//          in the region (even-odd over all loops of both layers), and its rim — on the
//          edges of the two layers — at sqrt(d_edge² + dz²).
// +inf when nothing is present.
inline double bf_solid_distance(const LayerStack& s, const Eigen::Vector3d& p,
                                std::size_t last = std::numeric_limits<std::size_t>::max(),
                                bool top_cap = true) {
  const std::size_t n = last >= s.size() ? s.size() : last + 1;
  const Eigen::Vector2d q(p.x(), p.y());
  double best = kInfinity;
  std::vector<double> edge_dist(n);
  std::vector<char> inside(n);
  for (std::size_t k = 0; k < n; ++k) {
    edge_dist[k] = bf_layer_distance(s.layers[k], q);
    inside[k] = bf_layer_contains(s.layers[k], q);
  }
  for (std::size_t k = 0; k < n; ++k) {  // walls
    const double zb = s.z_bottom(k), zt = s.layers[k].z_top;
    const double dz = p.z() < zb ? zb - p.z() : (p.z() > zt ? p.z() - zt : 0.0);
    if (edge_dist[k] < kInfinity) best = std::min(best, std::hypot(edge_dist[k], dz));
  }
  for (std::size_t i = 0; i <= n; ++i) {  // caps
    if (i == n && !top_cap) continue;
    const double zi = i == 0 ? s.z_platform : s.layers[i - 1].z_top;
    const double dz = std::fabs(p.z() - zi);
    const bool below = i > 0 && inside[i - 1];
    const bool above = i < n && inside[i];
    if (below != above) best = std::min(best, dz);
    double rim = kInfinity;
    if (i > 0) rim = std::min(rim, edge_dist[i - 1]);
    if (i < n) rim = std::min(rim, edge_dist[i]);
    if (rim < kInfinity) best = std::min(best, std::hypot(rim, dz));
  }
  return best;
}

}  // namespace cloudrp::test
