// contour_validity.h — is a layer's set of contours valid?
//
// Valid means: every contour has >= 3 vertices and non-zero area; no contour touches or
// crosses itself; no two contours touch or cross; outer loops (even nesting depth) are
// counter-clockwise and holes (odd depth) clockwise, seen from +z. Exact: fixed-point
// coordinates and 128-bit orientation predicates (segment.h). Edges are bucketed in a grid so the
// pair tests stay near O(E) for well-spread contours.
//
// Returns one readable line per problem found (empty: valid), e.g.
//   "contour 3 crosses itself near (12.503, 4.110) mm"
#pragma once

#include <string>
#include <vector>

#include "core/coord.h"

namespace cloudrp {

std::vector<std::string> contour_problems(const Paths& contours, std::size_t max_problems = 20);

}  // namespace cloudrp
