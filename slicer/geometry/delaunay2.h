// delaunay2.h — the Delaunay triangulation of a few points in the plane (Bowyer–Watson).
//
// Input: n points (x, y), any units; n is small (tens: a local neighbourhood), the cost
// is O(n²). Output: triangles as index triples into the input, counter-clockwise, none
// touching the enclosing super-triangle. Points closer than 1e-12 times the set's extent
// to an earlier point are left out (duplicates). Deterministic for a given input order.
// Collinear or coincident input gives no triangle.
#pragma once

#include <array>
#include <vector>

namespace cloudrp {

std::vector<std::array<int, 3>> delaunay2(const std::vector<std::array<double, 2>>& pts);

}  // namespace cloudrp
