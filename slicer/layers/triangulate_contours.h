// triangulate_contours.h — triangulate a layer's polygons with holes (ear clipping with
// hole bridging, after earcut), with exact integer predicates on nm coordinates.
//
// group_contours: input a layer's closed contours (outer loops CCW, holes CW). Each ring
// is cleaned first (clean_ring: consecutive duplicates, collinear vertices and zero-width
// spikes removed — the shape is unchanged); rings left with < 3 vertices or zero area are
// dropped. Each hole goes to the smallest outer loop that strictly contains one of its
// vertices; a hole inside no outer loop is dropped (and counted in `orphan_holes`).
// Cost: O(holes x outers x n).
//
// triangulate: input one polygon with holes (outer CCW, holes CW, cleaned as above).
// Output: its vertices (outer ring, then each hole ring in order) and triangles as index
// triples into them, every triangle counter-clockwise with positive area. Holes are
// bridged to the outer ring (leftmost hole vertex first, earcut's bridge choice) and the
// resulting ring is ear-clipped; only vertices of the rings are used (no Steiner points),
// so the triangles' boundary edges are exactly the rings' edges. For a simple polygon
// whose holes lie strictly inside and do not touch, the triangles tile it: their areas sum
// to the polygon's area and every ring edge belongs to exactly one triangle. Degenerate
// input (self-intersections, overlapping holes) still terminates, with a best effort.
// Cost: O(n^2) typical, n = all vertices.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/layer_stack.h"

namespace cloudrp {

struct PolygonWithHoles {
  Path outer;   // counter-clockwise
  Paths holes;  // clockwise, inside outer
};

// Removes consecutive duplicate vertices (also across the closing edge), vertices on the
// straight line through their neighbours, and spikes; may return fewer than 3 vertices.
Path clean_ring(const Path& ring);

std::vector<PolygonWithHoles> group_contours(const std::vector<Contour>& contours,
                                             std::size_t* orphan_holes = nullptr);

struct Triangulation {
  std::vector<Point2> vertices;                         // outer ring, then the holes
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise
};

Triangulation triangulate(const PolygonWithHoles& polygon);

}  // namespace cloudrp
