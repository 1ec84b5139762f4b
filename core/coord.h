// coord.h — fixed-point planar coordinates for contours.
//
// Contour vertices are stored as 64-bit integers in nanometres (1 mm = 1e6 units),
// as PrusaSlicer's coord_t and Clipper2's Path64 do: exact predicates (orientation,
// intersection) with 128-bit cross products, and no drift when a layer stack is
// written and read back. Range: |coordinate| <= kMaxCoordMm (1e6 mm = 1 km), so any
// cross product of two coordinate differences fits easily in __int128.
//
// Doubles (mm) are used for computation and at the file/wire boundaries only;
// to_coord() range-checks and rounds to nearest, to_mm() is exact to 1 nm.
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace cloudrp {

using coord_t = std::int64_t;               // nanometres
__extension__ typedef __int128 int128_t;    // exact products of coordinate differences
inline constexpr double kCoordPerMm = 1e6;  // coord_t units per mm
inline constexpr double kMaxCoordMm = 1e6;  // largest |coordinate| accepted, mm

struct Point2 {
  coord_t x = 0;
  coord_t y = 0;
  friend bool operator==(const Point2&, const Point2&) = default;
};

// A closed polygon: vertices in order, the first vertex NOT repeated at the end.
using Path = std::vector<Point2>;
using Paths = std::vector<Path>;

// mm -> nm, rounded to nearest. Throws std::range_error for NaN/inf/out of range.
inline coord_t to_coord(double mm) {
  if (!std::isfinite(mm) || std::fabs(mm) > kMaxCoordMm)
    throw std::range_error("coordinate out of range (|x| must be <= 1e6 mm and finite)");
  return static_cast<coord_t>(std::llround(mm * kCoordPerMm));
}
inline double to_mm(coord_t c) { return static_cast<double>(c) / kCoordPerMm; }

inline Point2 to_point(double x_mm, double y_mm) { return {to_coord(x_mm), to_coord(y_mm)}; }

// Twice the signed area, exact, in nm^2 (positive: counter-clockwise seen from +z).
inline int128_t signed_area2(const Path& p) {
  int128_t a = 0;
  const std::size_t n = p.size();
  for (std::size_t i = 0, j = n ? n - 1 : 0; i < n; j = i++)
    a += static_cast<int128_t>(p[j].x) * p[i].y - static_cast<int128_t>(p[i].x) * p[j].y;
  return a;
}

// Signed area in mm^2 (positive: counter-clockwise).
inline double signed_area_mm2(const Path& p) {
  return static_cast<double>(signed_area2(p)) / (2.0 * kCoordPerMm * kCoordPerMm);
}

// Outer loops are counter-clockwise, holes clockwise (seen from +z).
inline bool is_hole(const Path& p) { return signed_area2(p) < 0; }

// Exact orientation of (a, b, c): >0 left turn (CCW), <0 right turn, 0 collinear.
inline int orientation(const Point2& a, const Point2& b, const Point2& c) {
  const int128_t v = static_cast<int128_t>(b.x - a.x) * (c.y - a.y) -
                     static_cast<int128_t>(b.y - a.y) * (c.x - a.x);
  return (v > 0) - (v < 0);
}

}  // namespace cloudrp
