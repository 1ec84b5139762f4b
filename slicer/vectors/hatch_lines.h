// hatch_lines.h — parallel scan lines filling a region, clipped exactly to it (issue 13
// item 2, docs/vectors.md).
//
// Input: the region (clean contours, nm; inside = positive winding, as region_ops.h),
// the hatch direction (degrees from +x, counter-clockwise), the spacing h (mm) and the
// strategy (meander, or stripes of stripe_width_mm).
// Output: segment ends in pairs (segment k from ends[2k] to ends[2k+1]), nm, in scan
// order. The lines lie on a grid fixed in the build frame, n·p = k·h for whole k (n the
// unit normal of the direction), so a layer's lines do not depend on where its region
// starts and every line that meets the region is there: no band between two lines or
// between a line and the boundary is wider than h.
// Clipping: each edge's crossings with the lines are computed from the edge's own
// endpoints (a half-open rule at vertices, so a line through a vertex or along an edge
// is neither doubled nor lost), sorted along the line and kept where the winding number
// of the region is positive; pieces that touch end to end are merged. A crossing lies on
// its edge exactly in real arithmetic and is rounded to the nm grid: ends are within
// 1 nm of the region.
// Order: meander — lines in ascending k, alternate lines scanned in opposite directions
// (a line with several pieces scans them in its direction). Stripes — every piece cut at
// the multiples of stripe_width_mm along the direction, stripes in ascending order, each
// scanned as a meander of its own.
// Deterministic. Cost: O(E + S log S), E edges, S pieces.
#pragma once

#include <vector>

#include "core/coord.h"
#include "core/scan_settings.h"

namespace cloudrp {

struct HatchPattern {
  double angle_deg = 0.0;
  double spacing_mm = 0.1;
  HatchStrategy strategy = HatchStrategy::meander;
  double stripe_width_mm = 5.0;
};

std::vector<Point2> hatch_lines(const Paths& region, const HatchPattern& pattern);

// The hatch direction of layer `index`: start + index · rotation, in [0, 180) degrees.
double layer_hatch_angle(const ScanSettings& settings, std::size_t index);

}  // namespace cloudrp
